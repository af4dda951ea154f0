"""Track-structure longitudinal interaction (UIC 774-3, EN 1991-2 6.5.4): rail forces
from deck temperature, braking and deck bending on continuous welded rail.

The model (per track, both rails together):

- the **rails** are one axial bar (``EA`` of both rails) continuous over the decks and
  an embankment each side, fixed at the embankment's far ends (long enough that the
  interaction has died out there: a few times ``1 / lambda``, ``lambda = sqrt(k / EA)``);
- the **decks** are beams at their neutral axis (axial ``EA``, bending ``EI``) with a
  rigid arm ``e`` to the rail level, so a deck rotation ``theta`` moves the deck top by
  ``-e theta`` and vertical loads on the deck load the rails through bending too;
- each deck rests on **supports**: a longitudinal spring (a fixed bearing on its pier
  and foundation, or a rigid-frame pier) and a vertical support; a movable bearing is a
  vertical support only. Or, with :class:`FrameInteraction`, the decks, piers,
  bearings and foundations are one of the toolkit's FE bridges as built;
- between rail and deck top (or ground on the embankments) the **longitudinal
  resistance** per unit length is elastic - perfectly plastic: slope ``r / u0`` up to
  the plateau ``r``, unloaded ``r_u`` or, under the train, loaded ``r_l`` (UIC 774-3
  1.2.2: ballasted track 20 / 60 kN/m at u0 = 2 mm; on ballastless track the fastener's
  slip resistance over its spacing, ``TrackResistance.from_fasteners``).

The analysis is staged and path dependent (:func:`solve_stage`): the deck temperature
first, then the train (vertical load, braking, the loaded resistance under it) on the
deformed state, the slip state of every spring carried from stage to stage. Under the
train the resistance grows from ``r_u`` to ``r_l``: the extra ``r_l - r_u`` is a second
spring in parallel that starts unstressed where the rail is when the train arrives
(the vertical load adds friction from that state on; it does not re-stress what slipped
before). Each stage is applied in increments, each solved by Newton on the active set
of slipping springs (tangent ``r / u0`` where elastic, zero where slipping); an increment
that does not converge is halved, down to a limit, and then raises
:class:`InteractionError` with the stage, the load fraction and the residual.

SI inside: N, m, degC. The rail's own thermal stress ``-E alpha dT_rail`` of continuous
rail is uniform and reported separately by the rail check: a rail temperature change
produces interaction only where a rail expansion device (``expansion_devices_m``) cuts
the rail. There the rail's free end breathes over the length its resistance needs to
build up ``E A alpha dT``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla


class InteractionError(RuntimeError):
    """A stage of the interaction analysis did not converge."""


@dataclass(frozen=True)
class TrackResistance:
    """Longitudinal resistance of the track per unit length (both rails).

    Attributes
    ----------
    unloaded_N_m, loaded_N_m : float, N/m
        Plateaus without and under the train's vertical load.
    elastic_limit_m : float, m
        Displacement at which the plateau is reached (the elastic slope is
        ``plateau / elastic_limit_m``).
    """

    unloaded_N_m: float
    loaded_N_m: float
    elastic_limit_m: float

    def __post_init__(self):
        for name in ("unloaded_N_m", "loaded_N_m", "elastic_limit_m"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"track resistance {name} = {v!r}: must be finite and > 0")
        if self.loaded_N_m < self.unloaded_N_m:
            raise ValueError(f"track resistance loaded_N_m = {self.loaded_N_m:g} is below "
                             f"unloaded_N_m = {self.unloaded_N_m:g}")

    @classmethod
    def uic_ballasted(cls) -> "TrackResistance":
        """UIC 774-3 1.2.2: ballasted track of normal maintenance, 20 / 60 kN/m at 2 mm."""
        return cls(20e3, 60e3, 2e-3)

    @classmethod
    def from_fasteners(cls, resistance_per_fastener_N: float, spacing_m: float,
                       elastic_limit_m: float = 0.5e-3, rails: int = 2,
                       loaded_factor: float = 1.0) -> "TrackResistance":
        """Ballastless track: the fastener's longitudinal slip resistance (per rail seat)
        times ``rails`` over its spacing; ``loaded_factor`` scales the loaded plateau
        (1: the fastener's clamp decides, not the wheel load)."""
        if not (spacing_m > 0 and resistance_per_fastener_N > 0):
            raise ValueError("from_fasteners: resistance and spacing must be > 0")
        r = rails * resistance_per_fastener_N / spacing_m
        return cls(r, r * loaded_factor, elastic_limit_m)


@dataclass(frozen=True)
class DeckSupport:
    """A support of a deck at ``x_m`` (absolute position along the line).

    ``longitudinal_N_m``: stiffness of the longitudinal restraint (bearing + pier +
    foundation in series); 0 for a movable bearing. ``vertical``: whether it carries the
    deck vertically (False: a longitudinal restraint only)."""

    x_m: float
    longitudinal_N_m: float = 0.0
    vertical: bool = True


@dataclass(frozen=True)
class InteractionDeck:
    """A deck from ``x0_m`` over ``length_m`` (m) with its section and supports.

    Attributes
    ----------
    EA_N, EI_Nm2 : float
        Axial and bending stiffness.
    rail_arm_m : float, m
        Height of the rail level above the deck's neutral axis.
    alpha_1_degC : float
        Thermal expansion coefficient.
    supports : tuple of DeckSupport
    """

    x0_m: float
    length_m: float
    EA_N: float
    EI_Nm2: float
    rail_arm_m: float
    alpha_1_degC: float
    supports: tuple = ()

    @property
    def x1_m(self) -> float:
        return self.x0_m + self.length_m


@dataclass(frozen=True)
class TrackBridge:
    """The rails over one or more decks between two embankments.

    Attributes
    ----------
    decks : tuple of InteractionDeck
        In order along the line, not overlapping (a joint between two decks needs a gap
        of at least one element).
    rail_EA_N : float
        Axial stiffness of the track's rails together.
    rail_alpha_1_degC : float
    deck_resistance, embankment_resistance : TrackResistance
    embankment_m : float, m
        Embankment length modelled on each side.
    element_m : float, m
        Target element length.
    expansion_devices_m : tuple of float, m
        Rail expansion devices: the rail element at each is cut (it passes no axial
        force), so the rail's own temperature change loads the track there.
    """

    decks: tuple
    rail_EA_N: float
    rail_alpha_1_degC: float
    deck_resistance: TrackResistance
    embankment_resistance: TrackResistance
    embankment_m: float = 300.0
    element_m: float = 0.5
    expansion_devices_m: tuple = ()

    def __post_init__(self):
        if not self.decks:
            raise ValueError("TrackBridge: at least one deck")
        if not (self.element_m > 0 and self.embankment_m > 0 and self.rail_EA_N > 0):
            raise ValueError("TrackBridge: element_m, embankment_m and rail_EA_N must be > 0")
        for a, b in zip(self.decks[:-1], self.decks[1:]):
            if b.x0_m < a.x1_m + self.element_m - 1e-9:
                raise ValueError(f"decks at {a.x0_m:g} and {b.x0_m:g} m overlap or touch: "
                                 f"leave a joint of at least element_m = {self.element_m:g} m")
        for d in self.decks:
            if not any(s.longitudinal_N_m > 0 for s in d.supports):
                raise ValueError(f"deck at {d.x0_m:g} m: no longitudinal support (a fixed "
                                 "bearing or pier with longitudinal_N_m > 0)")
            if sum(s.vertical for s in d.supports) < 2:
                raise ValueError(f"deck at {d.x0_m:g} m: needs two vertical supports")
            for s in d.supports:
                if not d.x0_m - 1e-9 <= s.x_m <= d.x1_m + 1e-9:
                    raise ValueError(f"support at {s.x_m:g} m is not on the deck "
                                     f"[{d.x0_m:g}, {d.x1_m:g}] m")


@dataclass(frozen=True)
class StageLoads:
    """What a stage adds to the state it starts from.

    ``deck_dT_degC``: uniform temperature change of every deck; ``rail_dT_degC``: of the
    rails; ``vertical_N_m`` over ``train_m = (start, end)`` on the decks (downwards);
    ``braking_N_m`` over the same stretch on the rails (in +x); the loaded resistance
    acts under ``train_m``."""

    deck_dT_degC: float = 0.0
    rail_dT_degC: float = 0.0
    vertical_N_m: float = 0.0
    braking_N_m: float = 0.0
    train_m: tuple | None = None


@dataclass
class InteractionState:
    """The evolving state, carried between stages: the displacements (rail nodes, then
    each deck's ``u, w, theta`` per node), each spring's plastic slip, the slip of its
    loaded extra spring (where the rail was when the train arrived, plus what it slipped
    since), which springs are under the train, and the stage loads reached."""

    u: np.ndarray
    slip: np.ndarray
    slip_extra: np.ndarray
    loaded: np.ndarray
    deck_dT: float = 0.0
    rail_dT: float = 0.0
    vertical: float = 0.0
    braking: float = 0.0
    train_m: tuple | None = None

    def copy(self) -> "InteractionState":
        return replace(self, u=self.u.copy(), slip=self.slip.copy(),
                       slip_extra=self.slip_extra.copy(), loaded=self.loaded.copy())


@dataclass(frozen=True)
class InteractionResult:
    """Outputs of a solved state (SI).

    ``x_m`` rail nodes; ``rail_force_N`` per rail element (at ``x_elem_m``, tension
    positive): the axial force ``EA (u' - alpha dT_rail)``, so with a rail temperature
    change it includes the restrained rail's ``-EA alpha dT_rail`` (zero at an expansion
    device);
    ``spring_force_N`` per rail node (the resistance's force on the rail, +x);
    ``slipping`` per node (any of its springs on its plateau);
    ``deck_top_disp_m`` per rail node on a deck (nan elsewhere); ``support_force_N``
    per deck, per support (on the deck, +x)."""

    x_m: np.ndarray
    x_elem_m: np.ndarray
    rail_force_N: np.ndarray
    rail_disp_m: np.ndarray
    spring_force_N: np.ndarray
    slipping: np.ndarray
    deck_top_disp_m: np.ndarray
    deck_disp_m: list
    support_force_N: list


# ---------------------------------------------------------------------- assembly
@dataclass(frozen=True)
class _Mesh:
    x: np.ndarray                  # rail nodes
    deck_of: np.ndarray            # deck index per rail node (-1: embankment)
    deck_nodes: list               # per deck: indices of its rail nodes (its own nodes)
    deck_dof0: list                # per deck: first dof of its nodes (u, w, theta per node)
    n_dof: int
    fixed: np.ndarray              # fixed dofs
    K: sp.csr_matrix               # linear stiffness (rails, decks, supports)
    top: sp.csr_matrix             # (n_rail, n_dof): deck-top displacement under each node
    s_node: np.ndarray             # per spring: its rail node
    s_len: np.ndarray              # per spring: its length of track (m)
    s_deck: np.ndarray             # per spring: the deck it holds (-1: the embankment)
    D: sp.csr_matrix               # (n_springs, n_dof): rail minus deck top (or ground)
    rail_cut: np.ndarray = None    # (n_rail - 1,) bool: rail elements cut by an expansion device


def _grid(a: float, b: float, h: float) -> np.ndarray:
    n = max(1, int(math.ceil((b - a) / h - 1e-9)))
    return np.linspace(a, b, n + 1)


def _springs_of(x: np.ndarray, extents: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The resistance springs of a rail grid: each half element of track holds its rail
    node to what lies under that half (the deck ``k`` whose extent holds it, -1: the
    embankment); the halves at a node that hold it to the same thing are one spring, so
    a deck end node has one spring to the deck and one to the embankment. Returns each
    spring's node, length of track and deck."""
    dx = np.diff(x)
    s_node, s_len, s_deck = [], [], []
    for e in range(x.size - 1):
        xm = 0.5 * (x[e] + x[e + 1])
        dk = next((k for k, (a, b) in enumerate(extents) if a - 1e-9 <= xm <= b + 1e-9), -1)
        for i in (e, e + 1):
            s_node.append(i)
            s_len.append(0.5 * dx[e])
            s_deck.append(dk)
    s_node, s_len, s_deck = np.array(s_node), np.array(s_len), np.array(s_deck)
    n_ext = len(extents) + 1
    key = s_node * n_ext + (s_deck + 1)
    uniq, inv = np.unique(key, return_inverse=True)
    length = np.zeros(uniq.size)
    np.add.at(length, inv, s_len)
    return uniq // n_ext, length, uniq % n_ext - 1


def _elongations(node: np.ndarray, deck: np.ndarray, n_dof: int, top_rows) -> sp.csr_matrix:
    """(n_springs, n_dof): each spring's elongation, its rail node's displacement minus,
    for a spring on a deck, the deck top under it (``top_rows``: one row per spring on a
    deck, in spring order; the embankment's springs hold to the ground)."""
    ns = node.size
    B = sp.csr_matrix((np.ones(ns), (np.arange(ns), node)), shape=(ns, n_dof))
    on = np.flatnonzero(deck >= 0)
    sel = sp.csr_matrix((np.ones(on.size), (on, np.arange(on.size))), shape=(ns, on.size))
    return (B - sel @ sp.csr_matrix(top_rows)).tocsr()


def _mesh(tb: TrackBridge) -> _Mesh:
    h = tb.element_m
    x1 = tb.decks[-1].x1_m + tb.embankment_m
    cursor = tb.decks[0].x0_m - tb.embankment_m
    pts = [cursor]
    for d in tb.decks:
        pts += list(_grid(cursor, d.x0_m, h)[1:])
        inner = sorted({d.x0_m, d.x1_m, *(s.x_m for s in d.supports)})
        for a, b in zip(inner[:-1], inner[1:]):
            if b - a > 1e-9:
                pts += list(_grid(a, b, h)[1:])
        cursor = d.x1_m
    pts += list(_grid(cursor, x1, h)[1:])
    x = np.array(pts)
    n = x.size
    deck_of = np.full(n, -1)
    deck_nodes, deck_dof0 = [], []
    n_dof = n
    for k, d in enumerate(tb.decks):
        on = np.flatnonzero((x >= d.x0_m - 1e-9) & (x <= d.x1_m + 1e-9))
        deck_of[on] = k
        deck_nodes.append(on)
        deck_dof0.append(n_dof)
        n_dof += 3 * on.size
    rows, cols, vals = [], [], []

    def add(i, j, v):
        rows.append(i)
        cols.append(j)
        vals.append(v)

    # decks: beams (u, w, theta) per node
    fixed = [0, n - 1]
    for k, d in enumerate(tb.decks):
        on, o = deck_nodes[k], deck_dof0[k]
        for m in range(on.size - 1):
            L = x[on[m + 1]] - x[on[m]]
            ka = d.EA_N / L
            du = (o + 3 * m, o + 3 * (m + 1))
            for a, b, sg in ((0, 0, 1), (1, 1, 1), (0, 1, -1), (1, 0, -1)):
                add(du[a], du[b], sg * ka)
            kb = d.EI_Nm2 / L**3 * np.array([[12, 6 * L, -12, 6 * L],
                                             [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                                             [-12, -6 * L, 12, -6 * L],
                                             [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
            bd = (o + 3 * m + 1, o + 3 * m + 2, o + 3 * (m + 1) + 1, o + 3 * (m + 1) + 2)
            for a in range(4):
                for b in range(4):
                    add(bd[a], bd[b], kb[a, b])
        for sup in d.supports:
            m = int(np.argmin(np.abs(x[on] - sup.x_m)))
            if sup.longitudinal_N_m > 0:
                add(o + 3 * m, o + 3 * m, sup.longitudinal_N_m)
            if sup.vertical:
                fixed.append(o + 3 * m + 1)
    cut = _rail_cuts(x, tb.expansion_devices_m)
    K = (sp.csr_matrix((vals, (rows, cols)), shape=(n_dof, n_dof))
         + sp.block_diag([_rail_bars(x, tb.rail_EA_N, cut), sp.csr_matrix((n_dof - n, n_dof - n))]))
    K = K.tocsr()
    # deck top under each rail node on a deck: u - e theta
    tr, tc, tv = [], [], []
    for k, d in enumerate(tb.decks):
        for m, i in enumerate(deck_nodes[k]):
            o = deck_dof0[k] + 3 * m
            tr += [i, i]
            tc += [o, o + 2]
            tv += [1.0, -d.rail_arm_m]
    top = sp.csr_matrix((tv, (tr, tc)), shape=(n, n_dof))
    node, L, deck = _springs_of(x, [(d.x0_m, d.x1_m) for d in tb.decks])
    D = _elongations(node, deck, n_dof, top[node[deck >= 0]])
    return _Mesh(x, deck_of, deck_nodes, deck_dof0, n_dof, np.array(sorted(set(fixed))), K,
                 top, node, L, deck, D, cut)


class TrackBridgeInteraction:
    """The assembled interaction model of a :class:`TrackBridge` (see the module
    docstring); :meth:`initial_state`, :func:`solve_stage`, :meth:`result`."""

    def __init__(self, tb: TrackBridge):
        self.tb = tb
        self._setup(_mesh(tb), tb.rail_EA_N, tb.rail_alpha_1_degC, tb.deck_resistance,
                    tb.embankment_resistance)

    def _setup(self, mesh: _Mesh, rail_EA_N: float, rail_alpha: float,
               deck: TrackResistance, embankment: TrackResistance) -> None:
        self.mesh = m = mesh
        self.rail_EA_N, self.rail_alpha = float(rail_EA_N), float(rail_alpha)
        on_deck = m.s_deck >= 0
        res_u = np.where(on_deck, deck.unloaded_N_m, embankment.unloaded_N_m)
        res_l = np.where(on_deck, deck.loaded_N_m, embankment.loaded_N_m)
        u0 = np.where(on_deck, deck.elastic_limit_m, embankment.elastic_limit_m)
        self.R = res_u * m.s_len                         # plateau (N) per spring
        self.k = self.R / u0                             # elastic slope (N/m)
        self.R_extra = (res_l - res_u) * m.s_len
        self.k_extra = self.R_extra / u0
        free = np.ones(m.n_dof, bool)
        free[m.fixed] = False
        self.free = np.flatnonzero(free)
        self.D = m.D                 # spring elongations (rail minus deck top or ground)

    def _rail_loads(self, ld, f: np.ndarray) -> None:
        """The rails' part of the load vector: their temperature (the fixed far ends
        take it) and braking over the train."""
        x = self.mesh.x
        Nr = self.rail_EA_N * self.rail_alpha * ld.rail_dT
        if Nr:
            # each bar's free strain as its end loads (they cancel along a continuous
            # rail: the fixed far ends and an expansion device's free ends take them)
            on = ~self.mesh.rail_cut
            np.add.at(f, np.flatnonzero(on), -Nr)
            np.add.at(f, np.flatnonzero(on) + 1, Nr)
        if ld.train_m is not None and ld.braking:
            f[:x.size] += ld.braking * _overlap(x, *ld.train_m)

    def _rail_result(self, st: InteractionState):
        """Rail axial forces, spring forces on the rail and slipping, per
        element and node."""
        m = self.mesh
        delta = self.D @ st.u
        fs, _, _, _, sl = self._springs(delta, st.slip, st.slip_extra, st.loaded)
        n = m.x.size
        on_rail = np.zeros(n)
        np.add.at(on_rail, m.s_node, -fs)
        slipping = np.zeros(n, bool)
        np.logical_or.at(slipping, m.s_node, sl)
        ur = st.u[:n]
        N = self.rail_EA_N * (np.diff(ur) / np.diff(m.x) - self.rail_alpha * st.rail_dT)
        N[m.rail_cut] = 0.0                         # an expansion device passes none
        return fs, N, ur, on_rail, slipping

    # -------------------------------------------------------------- loads
    def _load_vector(self, ld: StageLoads | InteractionState) -> np.ndarray:
        """External and thermal nodal loads of the stage's totals."""
        m, tb = self.mesh, self.tb
        f = np.zeros(m.n_dof)
        # deck temperature: a free strain alpha dT in each deck's axial bars
        for k, d in enumerate(tb.decks):
            on, o = m.deck_nodes[k], m.deck_dof0[k]
            N = d.EA_N * d.alpha_1_degC * ld.deck_dT
            f[o] -= N
            f[o + 3 * (on.size - 1)] += N
        self._rail_loads(ld, f)
        if ld.train_m is not None and ld.vertical:
            a, b = ld.train_m
            x = m.x
            # vertical load on the decks: consistent beam loads of q over [a, b]
            for k, d in enumerate(tb.decks):
                on, o = m.deck_nodes[k], m.deck_dof0[k]
                for j in range(on.size - 1):
                    xa, xb = x[on[j]], x[on[j + 1]]
                    lo, hi = max(xa, a), min(xb, b)
                    if hi <= lo:
                        continue
                    L = xb - xa
                    # exact consistent loads of a partial uniform load (Hermite shapes)
                    fe = _hermite_partial(L, lo - xa, hi - xa)
                    q = -ld.vertical
                    dofs = (o + 3 * j + 1, o + 3 * j + 2, o + 3 * (j + 1) + 1, o + 3 * (j + 1) + 2)
                    for dd, v in zip(dofs, fe):
                        f[dd] += q * v
        return f

    def initial_state(self) -> InteractionState:
        n = self.mesh.s_node.size
        return InteractionState(np.zeros(self.mesh.n_dof), np.zeros(n), np.zeros(n),
                                np.zeros(n, bool))

    # -------------------------------------------------------------- springs
    def _springs(self, delta, slip, slip_x, loaded):
        """Spring forces on the rail (-) and tangents, with the trial slips."""
        f_tr = self.k * (delta - slip)
        # on the plateau (a committed slip leaves the force exactly there) counts as slipping
        slipping = np.abs(f_tr) > self.R * (1.0 - 1e-12)
        f = np.where(slipping, np.sign(f_tr) * self.R, f_tr)
        s_new = np.where(slipping, delta - f / np.where(self.k > 0, self.k, 1.0), slip)
        kt = np.where(slipping, 0.0, self.k)
        fx = self.k_extra * (delta - slip_x)
        sl_x = loaded & (np.abs(fx) > self.R_extra * (1.0 - 1e-12))
        fx = np.where(sl_x, np.sign(fx) * self.R_extra, fx)
        fx = np.where(loaded, fx, 0.0)
        sx_new = np.where(sl_x, delta - fx / np.where(self.k_extra > 0, self.k_extra, 1.0), slip_x)
        kx = np.where(loaded & ~sl_x, self.k_extra, 0.0)
        return f + fx, kt + kx, s_new, sx_new, slipping | sl_x

    def _solve_increment(self, st: InteractionState, target: InteractionState, tol_N: float,
                         max_iter: int) -> InteractionState:
        F = self._load_vector(target)
        u = st.u.copy()
        fr = self.free
        for it in range(1, max_iter + 1):
            delta = self.D @ u
            fs, kt, s_new, sx_new, _ = self._springs(delta, st.slip, st.slip_extra, target.loaded)
            r = self.mesh.K @ u + self.D.T @ fs - F
            res = np.abs(r[fr]).max()
            if res < tol_N and it > 1:
                return replace(target, u=u, slip=s_new, slip_extra=sx_new)
            Kt = (self.mesh.K + self.D.T @ sp.diags(kt) @ self.D).tocsc()
            du = sla.spsolve(Kt[fr][:, fr], -r[fr])
            u[fr] += du
        raise _NotConverged(float(res))

    def result(self, st: InteractionState) -> InteractionResult:
        m, tb = self.mesh, self.tb
        _, N, ur, on_rail, slipping = self._rail_result(st)
        top = m.top @ st.u
        top[m.deck_of < 0] = np.nan
        deck_disp, support = [], []
        for k, d in enumerate(tb.decks):
            on, o = m.deck_nodes[k], m.deck_dof0[k]
            uu = st.u[o:o + 3 * on.size].reshape(-1, 3)
            deck_disp.append(uu)
            forces = []
            for s in d.supports:
                j = int(np.argmin(np.abs(m.x[on] - s.x_m)))
                forces.append(-s.longitudinal_N_m * uu[j, 0])
            support.append(np.array(forces))
        return InteractionResult(m.x.copy(), 0.5 * (m.x[1:] + m.x[:-1]), N, ur.copy(), on_rail,
                                 slipping, top, deck_disp, support)


class FrameInteraction(TrackBridgeInteraction):
    """The rails over one of the toolkit's FE bridges (a :class:`~ttb_env.bridge.model.
    FrameModel`), with its deck, piers, bearings, foundations and joints as built.

    The FE frame's free dofs join the rails' in one sparse system: each spring on the
    deck holds its rail node to the deck line's longitudinal displacement at the rail
    level (rigidly offset by ``rail_offset_m`` from the deck axis), so the piers'
    longitudinal stiffness and the deck's bending are the frame's own, and the stage's
    structural loads (the deck temperature with each element's own expansion
    coefficient, the train's vertical load) are the FE frame's load vectors.
    ``joints_m``: positions where the deck line is discontinuous (an approach span's
    end on its pier): the rail there holds each side separately.
    ``expansion_devices_m``: rail expansion devices (see :class:`TrackBridge`).
    :meth:`frame_displacement` gives the FE frame's free dofs in a state (pier tops,
    bearings).
    """

    def __init__(self, fe, *, length_m: float, rail_offset_m=(0.0, 0.0, 0.0),
                 joints_m=(), rail_EA_N: float, rail_alpha_1_degC: float,
                 deck_resistance: TrackResistance, embankment_resistance: TrackResistance,
                 embankment_m: float = 300.0, element_m: float = 1.0, deck_line: str = "deck",
                 expansion_devices_m=()):
        if not (length_m > 0 and element_m > 0 and embankment_m > 0 and rail_EA_N > 0):
            raise ValueError("FrameInteraction: length_m, element_m, embankment_m and "
                             "rail_EA_N must be > 0")
        self.fe, self.deck_line = fe, deck_line
        self.rail_offset = np.asarray(rail_offset_m, float)
        cuts = sorted({0.0, float(length_m), *(float(j) for j in joints_m
                                               if 0 < j < length_m)})
        pts = [-embankment_m]
        for lo, hi in zip([-embankment_m, *cuts], [*cuts, length_m + embankment_m]):
            pts += list(_grid(lo, hi, element_m)[1:])
        x = np.array(pts)
        n = x.size
        node, L, part = _springs_of(x, list(zip(cuts[:-1], cuts[1:])))
        on = np.flatnonzero(part >= 0)
        # each deck spring's rail-level longitudinal displacement, on its side of a joint
        eps = 1e-6
        rows = []
        for j in on:
            lo, hi = cuts[part[j]], cuts[part[j] + 1]
            xs = float(np.clip(x[node[j]], lo + eps, hi - eps))
            rows.append(fe.point_matrix(deck_line, xs, self.rail_offset)[0])
        T = sp.vstack(rows).tocsr()
        n_f = fe.n_dof
        cut = _rail_cuts(x, expansion_devices_m)
        K = sp.block_diag([_rail_bars(x, rail_EA_N, cut), sp.csr_matrix(fe.K)]).tocsr()
        D = _elongations(node, part, n + n_f, sp.hstack([sp.csr_matrix((on.size, n)), T]))
        deck_of = np.full(n, -1)
        deck_of[node[on]] = part[on]
        self._on, self._T = on, T
        self._unit_dT = None
        self._vertical_key, self._vertical = None, None
        mesh = _Mesh(x, deck_of, [], [], n + n_f, np.array([0, n - 1]), K,
                     sp.csr_matrix((n, n + n_f)), node, L, part, D, cut)
        self._setup(mesh, rail_EA_N, rail_alpha_1_degC, deck_resistance, embankment_resistance)

    def _frame_load(self, ld) -> np.ndarray:
        """The FE frame's load vector of the stage totals (free dofs)."""
        fe = self.fe
        F = np.zeros(fe.n_dof)
        if ld.deck_dT:
            if self._unit_dT is None:
                from ..events.thermal import thermal_load_vector
                self._unit_dT = thermal_load_vector(fe, {"deck": (1.0, 0.0)})
            F += ld.deck_dT * self._unit_dT
        if ld.train_m is not None and ld.vertical:
            F += ld.vertical * self._unit_vertical(*ld.train_m)
        return F

    def _unit_vertical(self, a: float, b: float) -> np.ndarray:
        """The FE load vector of 1 N/m downwards at the rail level over [a, b] (kept for
        the last train position: every increment of a stage reuses it)."""
        if self._vertical_key == (a, b):
            return self._vertical
        fe = self.fe
        F = np.zeros(fe.n_dof)
        lo, hi = max(a, 0.0), min(b, float(self.mesh.x[self.mesh.s_node[self._on]].max()))
        if hi > lo:
            # the line load at the rail level: 3-point Gauss over pieces of 0.25 m at
            # most (exact for the elements' cubic shapes within a piece)
            k = max(1, int(math.ceil((hi - lo) / 0.25)))
            dx = (hi - lo) / k
            g, w = np.polynomial.legendre.leggauss(3)
            for x0 in lo + dx * np.arange(k):
                for gi, wi in zip(g, w):
                    xm = x0 + 0.5 * dx * (gi + 1.0)
                    P = fe.point_matrix(self.deck_line, float(xm), self.rail_offset)
                    F -= 0.5 * dx * wi * np.asarray(P[2].todense()).ravel()
        self._vertical_key, self._vertical = (a, b), F
        return F

    def _load_vector(self, ld) -> np.ndarray:
        m = self.mesh
        f = np.zeros(m.n_dof)
        self._rail_loads(ld, f)
        f[m.x.size:] = self._frame_load(ld)
        return f

    def frame_displacement(self, st: InteractionState) -> np.ndarray:
        """The FE frame's free-dof displacements in ``st``."""
        return st.u[self.mesh.x.size:]

    def result(self, st: InteractionState) -> InteractionResult:
        m = self.mesh
        _, N, ur, on_rail, slipping = self._rail_result(st)
        top = np.full(m.x.size, np.nan)
        top[m.s_node[self._on]] = self._T @ self.frame_displacement(st)
        return InteractionResult(m.x.copy(), 0.5 * (m.x[1:] + m.x[:-1]), N, ur.copy(), on_rail,
                                 slipping, top, [], [])


def _rail_cuts(x: np.ndarray, devices_m) -> np.ndarray:
    """The rail element holding each expansion device (its rail is cut there: the
    device passes no axial force), as a mask over the elements."""
    cut = np.zeros(x.size - 1, bool)
    mid = 0.5 * (x[1:] + x[:-1])
    for xd in devices_m:
        if not x[0] < xd < x[-1]:
            raise ValueError(f"expansion device at {xd:g} m: outside the modelled track "
                             f"({x[0]:g} to {x[-1]:g} m)")
        cut[int(np.argmin(np.abs(mid - xd)))] = True
    return cut


def _rail_bars(x: np.ndarray, EA: float, cut: np.ndarray | None = None) -> sp.csr_matrix:
    """Stiffness of the rail as linear bars between the nodes ``x`` (none where
    ``cut``)."""
    k = EA / np.diff(x)
    if cut is not None:
        k = np.where(cut, 0.0, k)
    n = x.size
    main = np.zeros(n)
    main[:-1] += k
    main[1:] += k
    return sp.diags([main, -k, -k], [0, -1, 1], format="csr")


class _NotConverged(Exception):
    pass


def _overlap(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """Nodal shares (m) of a unit uniform load over [a, b] on the linear bar elements."""
    w = np.zeros(x.size)
    for e in range(x.size - 1):
        xa, xb = x[e], x[e + 1]
        lo, hi = max(xa, a), min(xb, b)
        if hi <= lo:
            continue
        L = xb - xa
        # integral of the two linear shapes over [lo, hi]
        s0, s1 = (lo - xa) / L, (hi - xa) / L
        w[e] += L * ((s1 - s1**2 / 2) - (s0 - s0**2 / 2))
        w[e + 1] += L * (s1**2 / 2 - s0**2 / 2)
    return w


def _hermite_partial(L: float, a: float, b: float) -> np.ndarray:
    """Consistent loads (w1, theta1, w2, theta2) of a unit uniform load over [a, b] of a
    beam element of length L (Gauss-Legendre, exact for the cubic shapes)."""
    g, wts = np.polynomial.legendre.leggauss(4)
    xs = 0.5 * (b - a) * g + 0.5 * (a + b)
    s = xs / L
    N = np.array([1 - 3 * s**2 + 2 * s**3, L * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3,
                  L * (-s**2 + s**3)])
    return N @ (wts * 0.5 * (b - a))


def solve_stage(model: TrackBridgeInteraction, state: InteractionState, loads: StageLoads, *,
                increments: int = 10, tol_N: float = 1e-3, max_iter: int = 50,
                min_fraction: float = 1e-4, name: str = "stage") -> InteractionState:
    """Add ``loads`` to ``state`` in ``increments`` steps (path dependent: each spring's
    slip carries on) and return the new state; the train's loaded resistance starts at
    this stage for the nodes under ``loads.train_m`` (a new train position starts its
    extra springs afresh). Raises :class:`InteractionError` if an increment does not
    converge even at ``min_fraction`` of the stage."""
    if increments < 1:
        raise ValueError(f"increments = {increments}: must be >= 1")
    st = state.copy()
    x = model.mesh.x[model.mesh.s_node]                   # each spring's position
    if loads.train_m is not None:
        a, b = loads.train_m
        if not b > a:
            raise ValueError(f"train_m = {loads.train_m!r}: must be (start, end) with end > start")
        under = (x >= a - 1e-9) & (x <= b + 1e-9)
        new = under & ~st.loaded
        st.slip_extra[new] = (model.D @ st.u)[new]        # starts unstressed here
        st.loaded = under
        st.train_m = (float(a), float(b))
    base = (st.deck_dT, st.rail_dT, st.vertical, st.braking)
    add = (loads.deck_dT_degC, loads.rail_dT_degC, loads.vertical_N_m, loads.braking_N_m)
    done, step = 0.0, 1.0 / increments
    while done < 1.0 - 1e-12:
        frac = min(1.0, done + step)
        tgt = replace(st, deck_dT=base[0] + frac * add[0], rail_dT=base[1] + frac * add[1],
                      vertical=base[2] + frac * add[2], braking=base[3] + frac * add[3])
        try:
            st = model._solve_increment(st, tgt, tol_N, max_iter)
        except _NotConverged as exc:
            step /= 2.0
            if step < min_fraction:
                raise InteractionError(
                    f"{name}: no convergence at {100 * frac:.2f} % of the stage (residual "
                    f"{exc.args[0]:.3g} N > {tol_N:g} N) even with increments of "
                    f"{100 * min_fraction:g} %; check the supports (a deck free to move?) or "
                    f"raise increments") from None
            continue
        done = frac
    return st


EN1991_BRAKING_N_M = 20e3       # EN 1991-2 6.5.3 (2): braking 20 kN/m (at most 6000 kN)


def braking_from_train(train, adhesion: float = 0.25) -> tuple[float, float]:
    """Braking of a :class:`~ttb_env.vehicle.model.Train` on the rails: ``adhesion``
    times its weight on the wheels, spread over its length (case E: 0.25). Returns
    ``(braking_N_m, length_m)``."""
    if not 0.0 < adhesion <= 1.0:
        raise ValueError(f"adhesion = {adhesion!r}: must be in (0, 1]")
    weight = 2.0 * float(np.sum(train.static_wheel_loads))      # two wheels per wheelset
    return adhesion * weight / train.length, float(train.length)
