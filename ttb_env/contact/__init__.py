"""Wheel-rail contact: profiles, contact geometry, equivalent conicity, Hertz, creep."""
from .conicity import equivalent_conicity, kinematic_wavelength
from .creep import fastsim, kalker_coefficients, she_saturation
from .geometry import LEFT, RIGHT, ContactTable, Materials, contact_table
from .hertz import HertzPatch, effective_modulus, hertz
from .pairs import PAIRS, named_table, profile_pair
from .profiles import (Profile, cone_wheel, rail_60e1, read_profile_csv, read_simpack_profile,
                       s1002_wheel, worn_wheel)

__all__ = ["LEFT", "PAIRS", "RIGHT", "ContactTable", "HertzPatch", "Materials", "Profile",
           "cone_wheel", "contact_table", "effective_modulus", "equivalent_conicity", "fastsim",
           "hertz", "kalker_coefficients", "kinematic_wavelength", "named_table", "profile_pair",
           "rail_60e1", "read_profile_csv", "read_simpack_profile", "s1002_wheel",
           "she_saturation", "worn_wheel"]
