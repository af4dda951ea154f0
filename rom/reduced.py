"""The reductor (:class:`ModalReductor`) and the reduced structure operator.

Following pyMOR, the reductor is a separate object that turns a full-order structure
into a reduced one with the same interface (:class:`ttb_env.solver.StructureOperator`).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from ttb_env.solver.structure import FullOrderStructure

from .modal import ModalBasis, modal_analysis


class ReducedStructure:
    """Modal coordinates of the FE bridge.

    ``M_r = Phi^T M Phi = I``, ``K_r = Phi^T K Phi = diag(omega^2)``, and
    ``C_r = Phi^T C Phi`` is the *full* projected damping matrix: the discrete
    foundation and bearing dampers make it non-diagonal, and it is kept so.

    With ``static_correction`` the residual flexibility ``K^-1 P - Phi Omega^-2 Phi^T P``
    of fixed-pattern loads ``P`` (pier impact) is added quasi-statically to the
    displacements, the mode-acceleration correction for the truncated modes.
    """

    kind = "reduced"

    def __init__(self, full: FullOrderStructure, basis: ModalBasis, static_correction: bool = True):
        self.fe = full.fe
        self.basis = basis
        self.static_correction = bool(static_correction)
        phi = basis.shapes
        self._phi = phi
        self._M = phi.T @ (self.fe.M @ phi)
        self._K = phi.T @ (self.fe.K @ phi)
        self._C = phi.T @ (self.fe.C @ phi)
        self._K_lu = None

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_K_lu"] = None          # a SuperLU object: rebuilt where needed
        return state

    @property
    def n(self) -> int:
        return self.basis.n_modes

    @property
    def M(self) -> np.ndarray:
        return self._M

    @property
    def C(self) -> np.ndarray:
        return self._C

    @property
    def K(self) -> np.ndarray:
        return self._K

    def to_generalized(self, f: np.ndarray) -> np.ndarray:
        return self._phi.T @ f

    def observation(self, S: sp.spmatrix) -> np.ndarray:
        return np.asarray(S @ self._phi)

    def expand(self, q: np.ndarray) -> np.ndarray:
        """Physical free-dof vector(s) of modal coordinates ``q``."""
        return self._phi @ q

    def static_residual(self, P: np.ndarray) -> np.ndarray | None:
        """Residual static flexibility of the load patterns ``P`` (n_dof x p), or None
        when the correction is off."""
        if not self.static_correction:
            return None
        if self._K_lu is None:
            self._K_lu = sla.splu(sp.csc_matrix(self.fe.K))
        P = np.asarray(P, float).reshape(self.fe.n_dof, -1)
        exact = self._K_lu.solve(P)
        modal = self._phi @ ((self._phi.T @ P) / self.basis.omega[:, None] ** 2)
        return exact - modal

    def point_operator(self, coef: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """(k*c, n_modes) mode shapes at the points (``coef @ Phi[idx]``)."""
        k, c, _ = coef.shape
        return np.einsum("kcj,kjm->kcm", coef, self._phi[idx]).reshape(k * c, self.n)

    def stepper(self, sampler, rail_offsets: np.ndarray, sensors, obs, impact,
                dts: np.ndarray):
        """This structure's side of a coupled step (:class:`rom.step.ModalStep`: the
        mode shapes at the rails, compiled stretches of steps)."""
        from .step import ModalStep
        return ModalStep(self, sampler, rail_offsets, sensors, obs, impact, dts)

    def describe(self) -> dict:
        return {"solver": self.kind, "n_dof": self.fe.n_dof, "n_modes": self.n,
                "cutoff_hz": self.basis.cutoff_hz, "static_correction": self.static_correction}


class ModalReductor:
    """Reduce a full-order structure to its modes below a cutoff (or a count).

    Parameters
    ----------
    cutoff_hz : float, optional
        Keep every mode up to this frequency; default ``max(30 Hz, 1.5 f1, f3)``.
    n_modes : int, optional
        Keep the lowest ``n_modes`` instead (overrides ``cutoff_hz``).
    static_correction : bool
        Add the residual flexibility of fixed-pattern loads.
    """

    def __init__(self, cutoff_hz: float | None = None, n_modes: int | None = None,
                 static_correction: bool = True):
        self.cutoff_hz = cutoff_hz
        self.n_modes = n_modes
        self.static_correction = static_correction

    def reduce(self, full: FullOrderStructure, basis: ModalBasis | None = None) -> ReducedStructure:
        """The reduced structure; the modal analysis is kept in the disk cache
        (:mod:`ttb_env.cache`) under a hash of the FE mass and stiffness matrices, the
        mode selection and the source of :mod:`rom.modal`."""
        if basis is None:
            basis = cached_modal_analysis(full.fe, self.n_modes, self.cutoff_hz)
        return ReducedStructure(full, basis, self.static_correction)


def cached_modal_analysis(fe, n_modes: int | None, cutoff_hz: float | None) -> ModalBasis:
    """:func:`rom.modal.modal_analysis` through the disk cache."""
    from ttb_env.cache import cached, digest

    M, K = sp.csr_matrix(fe.M), sp.csr_matrix(fe.K)
    # the free-dof map enters the effective masses and dominant directions
    key = digest([M.shape, M.data, M.indices, M.indptr, K.data, K.indices, K.indptr,
                  np.asarray(fe.global_to_free), n_modes, cutoff_hz],
                 ("rom.modal", "ttb_env.bridge.model"))

    def build() -> dict:
        b = modal_analysis(fe, n_modes=n_modes, cutoff_hz=cutoff_hz)
        return {"frequencies_hz": b.frequencies_hz, "shapes": b.shapes,
                "effective_mass_kg": b.effective_mass_kg,
                "effective_mass_fraction": b.effective_mass_fraction,
                "dominant": np.array(b.dominant, dtype=str),
                "cutoff_hz": np.array(np.nan if b.cutoff_hz is None else b.cutoff_hz)}

    a = cached("modal", key, build)
    cut = float(a["cutoff_hz"])
    return ModalBasis(a["frequencies_hz"], a["shapes"], a["effective_mass_kg"],
                      a["effective_mass_fraction"], tuple(str(d) for d in a["dominant"]),
                      None if np.isnan(cut) else cut)
