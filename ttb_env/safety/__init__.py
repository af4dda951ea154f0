"""Runability indices: Y/Q, dQ/Q0, lateral axle force, car body accelerations, Sperling."""
from .indices import (LIMIT_SOURCES, Limits, derailment_coefficient, lowpass, sliding_mean,
                      sperling, sperling_weighting, train_summary, unloading_ratio)

__all__ = ["LIMIT_SOURCES", "Limits", "derailment_coefficient", "lowpass", "sliding_mean",
           "sperling", "sperling_weighting", "train_summary", "unloading_ratio"]
