"""3D frame finite-element bridge: elements, assembly, builders, damping."""
from .builders import DECK, build_bridge, build_frame, pier_line, section_from_spec
from .damping import rayleigh_from_frequencies, rayleigh_ratio
from .model import BeamSection, FrameBuilder, FrameModel

__all__ = ["DECK", "BeamSection", "FrameBuilder", "FrameModel", "build_bridge", "build_frame",
           "pier_line", "rayleigh_from_frequencies", "rayleigh_ratio", "section_from_spec"]
