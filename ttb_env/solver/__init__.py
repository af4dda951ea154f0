"""Time integration: the structure protocol, Newmark, bridge-only simulation, and the
coupled train-bridge engine (:class:`Model`, :class:`Excitation`, :class:`State`,
:func:`step`, :func:`simulate`)."""
# The numerical version of the coupled solver: bump it with every change that moves a
# run's numbers (the reference of tests/test_engine_reference.py is then re-recorded),
# so that stored campaigns and trained surrogates can tell whether they still describe
# this solver (surrogates and policies record it and warn when loaded under another:
# ttb_env.checks.warn_solver_version).
SOLVER_VERSION = "2026.12.2"

from .engine import Records, simulate, step
from .excitation import Excitation, Impact, RailTerm
from .model import ImpactLoads, Model, build_model
from .newmark import DivergenceError, Newmark, NewmarkState, WheelsetOffTable
from .result import TrainResult
from .state import Diagnostics, State, initial_state
from .structure import BridgeStep, FullOrderStructure, StructureOperator

__all__ = ["SOLVER_VERSION", "BridgeStep", "Diagnostics", "DivergenceError", "Excitation", "FullOrderStructure", "Impact",
           "ImpactLoads", "Model", "Newmark", "NewmarkState", "RailTerm", "Records", "State",
           "StructureOperator", "TrainResult", "WheelsetOffTable", "build_model",
           "initial_state", "simulate", "step"]
