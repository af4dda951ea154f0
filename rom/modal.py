"""Modal analysis of the FE bridge: frequencies, mass-normalised shapes, effective modal
mass per direction, dominant direction of each mode, truncation rules."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse.linalg as sla

from ttb_env.bridge.model import FrameModel

DIRECTIONS = ("longitudinal", "lateral", "vertical", "torsional")
_DENSE_LIMIT = 400  # below this many dofs a dense generalised eigen-solution is cheaper


def default_cutoff_hz(frequencies_hz: np.ndarray) -> float:
    """Default truncation frequency: ``max(30 Hz, 1.5 f1, f3)``."""
    f = np.asarray(frequencies_hz)
    f3 = f[2] if f.size >= 3 else f[-1]
    return float(max(30.0, 1.5 * f[0], f3))


@dataclass(frozen=True)
class ModalBasis:
    """Kept modes of a :class:`FrameModel`.

    Attributes
    ----------
    frequencies_hz : (m,) array
        Undamped natural frequencies, ascending.
    shapes : (n_dof, m) array
        Mode shapes over the free dofs, normalised to unit modal mass
        (``shapes.T @ M @ shapes = I``).
    effective_mass_kg : (m, 3) array
        Effective modal mass in x, y, z (``(phi^T M r_d)^2``).
    effective_mass_fraction : (m, 3) array
        The same divided by the structure's mass in that direction.
    dominant : tuple of str
        Direction holding the largest share of each mode's kinetic energy (see
        :func:`dominant_directions`).
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    effective_mass_kg: np.ndarray
    effective_mass_fraction: np.ndarray
    dominant: tuple[str, ...]
    cutoff_hz: float | None

    @property
    def n_modes(self) -> int:
        return int(self.frequencies_hz.size)

    @property
    def omega(self) -> np.ndarray:
        return 2 * np.pi * self.frequencies_hz

    @property
    def cumulative_fraction(self) -> np.ndarray:
        """(m, 3) cumulative effective-mass share in x, y, z."""
        return np.cumsum(self.effective_mass_fraction, axis=0)

    def evaluate(self, fe: FrameModel, line: str, s: float, offset=(0.0, 0.0, 0.0)) -> np.ndarray:
        """(6, m) mode shapes ``(ux, uy, uz, rx, ry, rz)`` at arc length ``s`` of ``line``
        (optionally at a rigid offset), with the beam element's own shape functions."""
        return fe.point_matrix(line, s, offset) @ self.shapes

    def table(self) -> list[dict]:
        """One JSON-ready row per mode."""
        return [{"index": i + 1, "frequency_hz": float(f), "dominant": d,
                 "effective_mass_fraction": dict(zip("xyz", map(float, emf)))}
                for i, (f, d, emf) in enumerate(zip(self.frequencies_hz, self.dominant,
                                                    self.effective_mass_fraction))]


def _solve(fe: FrameModel, k: int) -> tuple[np.ndarray, np.ndarray]:
    n = fe.n_dof
    if n <= _DENSE_LIMIT or k >= n - 1:
        w, v = la.eigh(fe.K.toarray(), fe.M.toarray())
        w, v = w[:k], v[:, :k]
    else:
        # shift-invert about a small negative shift: fastest convergence at the lowest
        # modes, and K - sigma M stays non-singular even for a floating structure. A fixed
        # start vector (ARPACK's default is random) makes runs bit-reproducible.
        v0 = np.random.default_rng(0).standard_normal(n)
        w, v = sla.eigsh(fe.K, k=k, M=fe.M, sigma=-1.0, which="LM", v0=v0)
    order = np.argsort(w)
    return w[order], v[:, order]


def dominant_directions(fe: FrameModel, shapes: np.ndarray) -> tuple[str, ...]:
    """Dominant direction of each mode: the largest of the kinetic-energy shares held by
    the x, y and z translations (``phi_d^T M_dd phi_d``) and by rotation about the
    longitudinal axis (``rx``, torsion of the deck)."""
    kind = fe.dof_kind()
    energies = []
    for d in range(4):
        idx = np.flatnonzero(kind == d)
        Mdd = fe.M[idx][:, idx]
        ph = shapes[idx]
        energies.append(np.einsum("ij,ij->j", ph, Mdd @ ph))
    e = np.vstack(energies)
    return tuple(DIRECTIONS[i] for i in np.argmax(e, axis=0))


def modal_analysis(fe: FrameModel, n_modes: int | None = None,
                   cutoff_hz: float | None = None) -> ModalBasis:
    """Modes of ``fe`` up to ``cutoff_hz`` (default rule :func:`default_cutoff_hz` when
    both arguments are None) or the lowest ``n_modes``.

    Raises
    ------
    ValueError
        If ``n_modes`` exceeds the number of dofs or is not positive.
    """
    n = fe.n_dof
    if n_modes is not None:
        if not 1 <= n_modes < n:
            raise ValueError(f"n_modes = {n_modes}: must be between 1 and {n - 1}")
        w, v = _solve(fe, n_modes)
        cut = None
    else:
        k = min(n - 1, 30)
        while True:
            w, v = _solve(fe, k)
            f = np.sqrt(np.maximum(w, 0.0)) / (2 * np.pi)
            cut = cutoff_hz if cutoff_hz else default_cutoff_hz(f)
            if f[-1] > cut or k >= n - 1:
                break
            k = min(n - 1, 2 * k)
        keep = f <= cut
        w, v = w[keep], v[:, keep]
    # normalise to unit modal mass (eigsh already does; dense eigh too; be explicit)
    mm = np.einsum("ij,ij->j", v, fe.M @ v)
    v = v / np.sqrt(mm)
    f = np.sqrt(np.maximum(w, 0.0)) / (2 * np.pi)
    R = np.column_stack([fe.influence_vector(d) for d in range(3)])
    gamma = v.T @ (fe.M @ R)
    eff = gamma**2
    total = np.einsum("ij,ij->j", R, fe.M @ R)
    return ModalBasis(frequencies_hz=f, shapes=v, effective_mass_kg=eff,
                      effective_mass_fraction=eff / total,
                      dominant=dominant_directions(fe, v), cutoff_hz=cut)
