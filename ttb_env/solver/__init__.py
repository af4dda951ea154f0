"""Time integration: the structure protocol, Newmark, bridge-only simulation, and the
coupled train-bridge engine (:class:`Model`, :class:`Excitation`, :class:`State`,
:func:`step`, :func:`simulate`)."""
from .engine import Records, simulate, step
from .excitation import Excitation, Impact
from .model import ImpactLoads, Model, build_model
from .newmark import DivergenceError, Newmark, NewmarkState, WheelsetOffTable
from .result import TrainResult
from .state import Diagnostics, State, initial_state
from .structure import FullOrderStructure, StructureOperator

__all__ = ["Diagnostics", "DivergenceError", "Excitation", "FullOrderStructure", "Impact",
           "ImpactLoads", "Model", "Newmark", "NewmarkState", "Records", "State",
           "StructureOperator", "TrainResult", "WheelsetOffTable", "build_model",
           "initial_state", "simulate", "step"]
