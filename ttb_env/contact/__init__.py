"""Wheel-rail contact: profiles, contact geometry, equivalent conicity, Hertz, creep."""
from .conicity import equivalent_conicity, kinematic_wavelength

__all__ = ["equivalent_conicity", "kinematic_wavelength"]
