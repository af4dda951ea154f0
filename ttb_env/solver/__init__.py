"""Time integration: the structure protocol, Newmark, bridge-only simulation."""
from .newmark import DivergenceError, Newmark, NewmarkState
from .structure import FullOrderStructure, StructureOperator

__all__ = ["DivergenceError", "FullOrderStructure", "Newmark", "NewmarkState",
           "StructureOperator"]
