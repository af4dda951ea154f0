"""Linear 35-dof coach model and trains.

Bodies of a coach (index): 0 car body, 1 front bogie, 2 rear bogie, 3-6 wheelsets
(front to rear). Each body has five dof ``(y, z, roll, pitch, yaw)`` about its centre of
mass; the wheelset "pitch" is its spin perturbation, which the axle bearings leave free,
so no suspension acts on it. Suspension elements are 3D spring-dampers between two
bodies at their real attachment points (small rotations: a point at ``r`` from the
centre moves by ``u + theta x r``), plus rotational yaw dampers and anti-roll bars
between bogie and car body. Lateral bumpstops (free gap, then a stiffness growing
linearly to ``bumpstop_k`` over ``bumpstop_travel``) are the non-linear part.

Coordinates: x forward (direction of travel), y to the left, z up; every coordinate is
a deviation from static equilibrium on straight, level, rigid track.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from .dampers import N_PAR
from .parameters import COACHES, TRAINS, CoachParams

NDOF_BODY = 5
N_BODIES = 7
NDOF_COACH = NDOF_BODY * N_BODIES      # 35
Y, Z, ROLL, PITCH, YAW = range(5)


def point_matrix(r) -> np.ndarray:
    """3 x 5 map from body dofs ``(y, z, roll, pitch, yaw)`` to the ``(ux, uy, uz)`` of a
    point at ``r = (rx, ry, rz)`` from the centre of mass (``u + theta x r``)."""
    rx, ry, rz = r
    return np.array([[0.0, 0.0, 0.0, rz, -ry],
                     [1.0, 0.0, -rz, 0.0, rx],
                     [0.0, 1.0, ry, -rx, 0.0]])


@dataclass(frozen=True)
class CoachModel:
    """Assembled matrices of one vehicle (a 35-dof coach, or any linear multibody
    vehicle whose wheelsets are 5-dof bodies) and its geometry.

    Attributes
    ----------
    M, K, C : (n, n) arrays
        Mass, stiffness and damping over the vehicle's dofs (5 per body).
    body_x, body_z : (n_bodies,) arrays, m
        Longitudinal position (relative to the vehicle's reference, the car body
        centre) and height above rail of each body's centre.
    wheelset_bodies : tuple of int
        Bodies in contact with the rails, front to rear.
    static_loads : (n_wheelsets,) array, N
        Static vertical load of each wheel (both wheels of a wheelset alike).
    bump_rows : (n_bump, n) array
        Relative lateral displacement at each bumpstop; ``bump_par`` its gap, travel and
        final stiffness.
    damper_rows : (n_d, n) array
        Elongation of each hydraulic damper group (the dampers of one kind on one side
        of one bogie, which share it); ``damper_par`` (n_d, N_PAR) its packed law
        (:meth:`~ttb_env.vehicle.dampers.HydraulicDamper.packed`, forces and stiffness
        times the group's count).
    """

    params: CoachParams | None
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    body_x: np.ndarray
    body_z: np.ndarray
    bump_rows: np.ndarray
    wheelset_bodies: tuple[int, ...] = (3, 4, 5, 6)
    static_loads: np.ndarray | None = None
    bump_par: tuple[float, float, float] = (0.03, 0.02, 5e6)
    length: float = 0.0
    name: str = ""
    damper_rows: np.ndarray | None = None
    damper_par: np.ndarray | None = None

    def __post_init__(self):
        n = self.M.shape[0]
        if self.damper_rows is None:
            object.__setattr__(self, "damper_rows", np.zeros((0, n)))
            object.__setattr__(self, "damper_par", np.zeros((0, N_PAR)))

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    @property
    def wheelset_x(self) -> np.ndarray:
        return self.body_x[list(self.wheelset_bodies)]

    def wheelset_dofs(self, k: int) -> np.ndarray:
        b = self.wheelset_bodies[k]
        return np.arange(NDOF_BODY * b, NDOF_BODY * (b + 1))


def build_coach(p: CoachParams) -> CoachModel:
    lc, lt = p.half_bogie_distance, p.half_wheelbase
    body_x = np.array([0.0, lc, -lc, lc + lt, lc - lt, -lc + lt, -lc - lt])
    body_z = np.array([p.h_c, p.h_b, p.h_b] + [p.wheel_radius] * 4)
    M = np.zeros((NDOF_COACH, NDOF_COACH))
    for b, (m, inertia) in enumerate([(p.m_c, p.I_c), (p.m_b, p.I_b), (p.m_b, p.I_b)]
                                     + [(p.m_w, p.I_w)] * 4):
        M[5 * b:5 * b + 5, 5 * b:5 * b + 5] = np.diag([m, m, *inertia])
    K = np.zeros_like(M)
    C = np.zeros_like(M)

    def rows(body: int, point, free_pitch: bool = False) -> np.ndarray:
        g = np.zeros((3, NDOF_COACH))
        r = np.asarray(point, float) - np.array([body_x[body], 0.0, body_z[body]])
        t = point_matrix(r)
        if free_pitch:
            t[:, PITCH] = 0.0
        g[:, 5 * body:5 * body + 5] = t
        return g

    def spring(a: int, b: int, point, k, c, wheelset_b: bool = False):
        g = rows(b, point, wheelset_b) - rows(a, point)
        K[:] += g.T @ np.diag(k) @ g
        C[:] += g.T @ np.diag(c) @ g

    def rotational(a: int, b: int, dof: int, k: float, c: float):
        g = np.zeros(NDOF_COACH)
        g[5 * b + dof], g[5 * a + dof] = 1.0, -1.0
        K[:] += k * np.outer(g, g)
        C[:] += c * np.outer(g, g)

    for bogie in (1, 2):
        xb = body_x[bogie]
        for side in (1.0, -1.0):
            spring(0, bogie, (xb, side * p.secondary_half_span, p.h_s), p.k_s, p.c_s)
        rotational(0, bogie, YAW, 0.0, p.yaw_damping)
        rotational(0, bogie, ROLL, p.anti_roll, 0.0)
        for w in ((3, 4) if bogie == 1 else (5, 6)):
            for side in (1.0, -1.0):
                spring(bogie, w, (body_x[w], side * p.primary_half_span, p.wheel_radius),
                       p.k_p, p.c_p, wheelset_b=True)
    bump = np.vstack([(rows(b, (body_x[b], 0.0, p.h_s)) - rows(0, (body_x[b], 0.0, p.h_s)))[1]
                      for b in (1, 2)])
    d_rows, d_par = [], []
    for d in p.dampers:
        # a group: the dampers of this kind on one side of one bogie share an elongation
        # (n of them: n times the force and the series stiffness)
        groups = ((1.0, d.per_bogie // 2), (-1.0, d.per_bogie // 2)) if d.axis == "x" \
            else ((0.0, d.per_bogie),)
        axis = 0 if d.axis == "x" else 1
        for bogie in (1, 2):
            for side, count in groups:
                pt = (body_x[bogie], side * d.half_span_m, d.height_m)
                d_rows.append((rows(bogie, pt) - rows(0, pt))[axis])
                d_par.append(d.packed(count))
    n = NDOF_COACH
    return CoachModel(p, M, K, C, body_x, body_z, bump, (3, 4, 5, 6),
                      np.full(4, p.static_wheel_load()),
                      (p.bumpstop_gap, p.bumpstop_travel, p.bumpstop_k), p.length, p.name,
                      np.array(d_rows).reshape(-1, n), np.array(d_par).reshape(-1, N_PAR))


def sprung_mass_vehicle(m_s: float, k_s: float, c_s: float = 0.0, m_w: float = 1.0,
                        I_w: float = 1.0, g: float = 9.81) -> CoachModel:
    """A single sprung mass ``m_s`` on a vertical spring-damper ``k_s``, ``c_s`` over
    one (light) wheelset of mass ``m_w``: the classic moving-oscillator vehicle (Yang &
    Yau 1997). The sprung body's other dofs carry a nominal inertia and no stiffness."""
    M = np.diag([m_s, m_s, 1.0, 1.0, 1.0, m_w, m_w, I_w, I_w, I_w])
    K = np.zeros((10, 10))
    C = np.zeros((10, 10))
    g_row = np.zeros(10)
    g_row[Z], g_row[5 + Z] = 1.0, -1.0
    K += k_s * np.outer(g_row, g_row)
    C += c_s * np.outer(g_row, g_row)
    # keep the idle sprung-body dofs on the wheelset (stiff, no effect on z)
    for d in (Y, ROLL, PITCH, YAW):
        r = np.zeros(10)
        r[d], r[5 + d] = 1.0, -1.0
        K += 1e6 * np.outer(r, r)
    return CoachModel(None, M, K, C, np.zeros(2), np.array([1.0, 0.46]), np.zeros((0, 10)),
                      (1,), np.array([(m_s + m_w) * g / 2]), length=1.0, name="sprung-mass")


def free_wheelset(m_w: float = 1500.0, I_w=(800.0, 100.0, 800.0), g: float = 9.81) -> CoachModel:
    """One wheelset with no suspension, loaded by its own weight (kinematic tests)."""
    M = np.diag([m_w, m_w, *I_w])
    return CoachModel(None, M, np.zeros((5, 5)), np.zeros((5, 5)), np.zeros(1),
                      np.array([0.46]), np.zeros((0, 5)), (0,), np.array([m_w * g / 2]),
                      length=1.0, name="free-wheelset")


@njit(cache=True)
def bumpstop(d: float, gap: float, travel: float, k_max: float) -> float:
    """Bumpstop force (N, in the direction of ``d``) for relative lateral displacement
    ``d`` (m): zero inside the gap, then ``k_max s^2/(2 travel)`` over the progressive
    travel ``s <= travel`` and linear with ``k_max`` beyond (compiled; the coupled step
    calls it)."""
    s = max(abs(d) - gap, 0.0)
    p = min(s, travel)
    f = k_max * (p * p / (2.0 * travel) + (s - p))
    return f if d >= 0.0 else -f


def bumpstop_force(d: np.ndarray, gap: float, travel: float, k_max: float) -> np.ndarray:
    """:func:`bumpstop` over an array of displacements."""
    return np.vectorize(bumpstop, otypes=[float])(d, gap, travel, k_max)


@dataclass(frozen=True)
class Train:
    """An ordered list of coaches; ``coach_x`` is each car body centre's position
    behind the head of the train (m, negative), so a wheelset of coach ``i`` is at
    ``s(t) + coach_x[i] + wheelset_x``."""

    name: str
    coaches: tuple[CoachModel, ...]
    coach_x: np.ndarray

    @property
    def n_coaches(self) -> int:
        return len(self.coaches)

    @property
    def length(self) -> float:
        return float(sum(c.length for c in self.coaches))

    @property
    def wheelset_offsets(self) -> np.ndarray:
        """(n_coaches * 4,) positions of every wheelset relative to the train head."""
        return np.concatenate([cx + c.wheelset_x for cx, c in zip(self.coach_x, self.coaches)])

    @property
    def static_wheel_loads(self) -> np.ndarray:
        """(n_wheelsets,) Q0 of each wheelset's wheels (N)."""
        return np.concatenate([c.static_loads for c in self.coaches])


def train_of(vehicles, name: str = "custom") -> Train:
    """A train from vehicle models in running order (head first)."""
    xs, acc = [], 0.0
    for m in vehicles:
        xs.append(-(acc + 0.5 * m.length))
        acc += m.length
    return Train(name, tuple(vehicles), np.array(xs))


def build_train(name: str, n_coaches: int | None = None) -> Train:
    """A bundled train (:data:`~ttb_env.registry.TRAINS`), optionally limited
    to its first ``n_coaches``."""
    if name not in TRAINS:
        raise ValueError(f"train.consist = {name!r}: must be one of {', '.join(TRAINS)}")
    names = TRAINS[name].coaches[: n_coaches or None]
    return train_of([build_coach(COACHES[n]) for n in names], name)


def longitudinal_loads(coach: CoachModel) -> np.ndarray:
    """(n_dof,) generalised forces on a coach per unit longitudinal acceleration of the
    train (N or N m per m/s^2; braking is a negative acceleration).

    The speed is prescribed, so the bodies have no longitudinal dof; what a traction or
    brake force does to the wheel loads comes from the moments of the longitudinal
    forces that carry each body's inertia, applied where they act: the car body is
    pulled at each bogie pivot (secondary-suspension height ``h_s``) by half its
    inertia, each bogie by that reaction and by its wheelsets at axle height, and each
    wheelset's brake (or traction) torque, which makes the rail supply the wheelset's
    share of the force through longitudinal creep, reacts on its bogie frame. The
    wheelset torque covers its own spin inertia too (``I_w a / r0``). A vehicle without
    parameters (the generic verification vehicles) gets no load.
    """
    g = np.zeros(coach.n_dof)
    p = coach.params
    if p is None:
        return g
    r0 = p.wheel_radius
    I_spin = p.I_w[1]
    cg = [np.array([coach.body_x[b], 0.0, coach.body_z[b]]) for b in range(N_BODIES)]

    def add(body: int, point, fx: float) -> None:
        g[NDOF_BODY * body:NDOF_BODY * (body + 1)] += point_matrix(np.asarray(point) - cg[body])[0] * fx

    share = p.m_c / 4 + p.m_b / 2                        # what a wheelset passes to its bogie
    for bogie, wheelsets in ((1, (3, 4)), (2, (5, 6))):
        pivot = (coach.body_x[bogie], 0.0, p.h_s)
        add(0, pivot, p.m_c / 2)
        add(bogie, pivot, -p.m_c / 2)
        for w in wheelsets:
            add(bogie, (coach.body_x[w], 0.0, r0), share)
            torque = r0 * (share + p.m_w) + I_spin / r0  # the brake's, per unit a
            g[NDOF_BODY * bogie + PITCH] -= torque        # its reaction on the frame
            g[NDOF_BODY * w + PITCH] += torque - I_spin / r0
    return g
