"""Model order reduction of the FE bridge (modal truncation with static correction)."""
from .modal import DIRECTIONS, ModalBasis, default_cutoff_hz, dominant_directions, modal_analysis
from .reduced import ModalReductor, ReducedStructure

__all__ = ["DIRECTIONS", "ModalBasis", "ModalReductor", "ReducedStructure", "default_cutoff_hz",
           "dominant_directions", "modal_analysis"]
