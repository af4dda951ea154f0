"""Rail vehicles: 35-dof coaches, trains, bundled parameter sets."""
from .model import (CoachModel, Train, build_coach, build_train, bumpstop_force, free_wheelset,
                    sprung_mass_vehicle, train_of)
from .parameters import COACHES, TRAINS, CoachParams

__all__ = ["COACHES", "CoachModel", "CoachParams", "TRAINS", "Train", "build_coach",
           "build_train", "bumpstop_force", "free_wheelset", "sprung_mass_vehicle", "train_of"]
