"""Linear running stability of a vehicle on tangent track: eigenvalues against speed,
the linear critical speed and the mode that goes unstable.

The vehicle (its assembled ``M``, ``C``, ``K``) is coupled to the rails through the
wheel-rail forces of each wheelset, linearised about centred running on rigid, level,
tangent track. The forces are the solver's own kernel
(:func:`~ttb_env.contact.kernel.wheel_rail_forces`), so the linear model and the
nonlinear simulation share one physics, evaluated on the pair's **equivalent linear
contact geometry** at the amplitude ``y_hat`` (:func:`equivalent_table`): the
quasi-linear model of railway stability (Wickens, Fundamentals of Rail Vehicle Dynamics,
2003, ch. 2-4; True, VSD 31 (1999) 176), one consistent linearisation for every column:

| quantity | in the linear model |
|---|---|
| rolling-radius difference | ``r_L - r_R = 2 lambda_e y`` with ``lambda_e`` EN 15302's equivalent conicity at ``y_hat`` |
| contact angles, contact positions, axle roll on the rigid-contact path | first harmonic at ``y_hat`` (the equivalent contact-angle parameter, roll coefficient and contact shift) |
| Hertz stiffness, ellipse, Kalker's coefficients | at the centred wheelset, one patch per wheel carrying the static load |
| creep law | Kalker's linear theory (friction unlimited) |

Every column (``y``, ``z``, roll, yaw and every rate) is then a centred derivative of the
kernel on that geometry: the yaw moment per unit ``y`` is ``2 f11 b lambda_e / r0`` with the
same ``f11`` and ``b`` as the yaw-rate damping ``2 f11 b^2 / V``, so the conicity the
analysis runs on is EN 15302's (``tests/test_stability.py``). A harmonic of the real
table's forces in ``y`` alone (the earlier method) weighs the rolling-radius difference
by ``f11`` and by the load split between patches along the path, which the centred yaw
and rate columns do not: the two disagreed by -27 % to +67 % in effective conicity. The
nonlinear simulation keeps every patch, the saturation and the flange.

The spin angles of the wheelsets enter no force, so they are left out of the state
(their rates stay in it). The eigenvalues ``s = sigma +- i omega`` of the first-order
system give the damping ratio ``zeta = -sigma/|s|`` of each mode; the linear critical
speed is the lowest speed at which the least damped mode's ``zeta`` crosses zero (found
on a speed grid, then by Brent's method between the two grid speeds around the
crossing).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..contact.geometry import ContactTable
from ..contact.kernel import (ContactForces, WheelsetMotion, contact_law, static_approach,
                              wheel_rail_forces)
from .dampers import low_velocity_slope
from .model import NDOF_BODY, PITCH, CoachModel
from .modes import MOTIONS, _body_names

DEFAULT_AMPLITUDE_M = 3e-3
"""Reference amplitude of the quasi-linearisation (EN 15302 / EN 14363: 3 mm)."""
_N_HARMONIC = 96            # samples of one period in the harmonic linearisation
_N_LINEAR = 8               # grid points each side of centre in the equivalent table
_H_Q = np.array([1e-7, 1e-8, 1e-8, 1e-6, 1e-7])   # steps in (y, z, roll, spin, yaw)
_H_V = 1e-4                 # rate steps (m/s, rad/s)
_UNSATURATED = 1e12          # friction coefficient of the kernel: Kalker linear theory
_GEOMETRY = ("delta", "r", "Yc")                     # per-patch fields that follow y
_MECHANICS = ("A", "B", "C_H", "a_coef", "b_coef", "C11", "C22", "C23")   # held at y = 0


@dataclass(frozen=True)
class ContactLinearisation:
    """Linear wheel-rail forces on one wheelset at speed ``V`` about centred running:
    the generalised force on ``(y, z, roll, spin, yaw)`` is ``-K q - C q'``.

    Attributes
    ----------
    K : (5, 5) array
        Stiffness (N/m, N, N m/rad).
    C : (5, 5) array
        Damping at ``speed_m_s`` (N s/m ...).
    speed_m_s : float
    amplitude_m : float
        Amplitude ``y_hat`` of the equivalent linear geometry.
    info : dict
        What the matrices embody: ``conicity`` (EN 15302 at ``y_hat``, the slope of
        ``(r_L - r_R)/2`` the analysis runs on), ``effective_conicity`` (read back from
        the matrices, ``K[yaw, y] r0 b / (C[yaw, yaw] V)``, equal to it),
        ``harmonic_conicity`` (first harmonic of the table's ``(r_L - r_R)/2``, for comparison),
        ``roll_coefficient`` (first harmonic of ``d phi0/dy``),
        ``contact_angle_slope`` (first harmonic of the left contact angle per unit
        ``y``), ``gravitational_stiffness_N_m`` (the lateral stiffness with ``z`` and
        roll condensed out: the normal forces' lateral components), the static wheel
        load, the normal force, semi-axes, ``half_contact_base_m`` and Kalker's
        ``f11``, ``f22`` (N) and ``f23`` (N m) of the centred patch.
    """

    K: np.ndarray
    C: np.ndarray
    speed_m_s: float
    amplitude_m: float
    info: dict = field(default_factory=dict)


def _first_harmonic(f, amplitude: float) -> float:
    """``(1/(pi y_hat)) int_0^2pi f(y_hat sin t) sin t dt`` (periodic midpoint rule): the
    slope of the first-harmonic (describing-function) line through ``f`` at ``y_hat``."""
    t = 2 * np.pi * (np.arange(_N_HARMONIC) + 0.5) / _N_HARMONIC
    vals = f(amplitude * np.sin(t))
    return float(2.0 / (_N_HARMONIC * amplitude) * (np.sin(t) @ vals))


def equivalent_table(table: ContactTable, amplitude_m: float = DEFAULT_AMPLITUDE_M) -> ContactTable:
    """The pair's equivalent linear contact geometry at the amplitude ``amplitude_m``
    (m), as a small :class:`ContactTable` the kernel reads (module docstring).

    One patch per wheel, the rigid contact's: its rolling radius ``r0 +- lambda_e y``
    with ``lambda_e`` EN 15302's conicity at the amplitude; its contact angle, lateral
    position and the axle's roll on the rigid-contact path linear with the slope of
    their first harmonic; its curvatures, Hertz and Kalker constants those of the
    centred wheelset. The axle height, even in ``y``, has no first harmonic and stays.

    Raises
    ------
    ValueError
        An amplitude outside the table, or one whose kinematic oscillation does not fit
        in it (no EN 15302 conicity).
    """
    y = np.asarray(table.y, float)
    if not 0 < amplitude_m < -y[0]:
        raise ValueError(f"amplitude = {amplitude_m * 1e3:g} mm: must be in (0, "
                         f"{-y[0] * 1e3:g}) mm, the contact table's half width")
    lam = table.conicity(amplitude_m)
    if not np.isfinite(lam):
        raise ValueError(f"amplitude = {amplitude_m * 1e3:g} mm: the kinematic oscillation "
                         f"does not fit in the contact table '{table.name}', no EN 15302 "
                         "conicity")
    i0 = int(np.argmin(np.abs(y)))
    dy = float(y[1] - y[0])
    yl = dy * np.arange(-_N_LINEAR, _N_LINEAR + 1)
    n = yl.size

    def line(values: np.ndarray) -> np.ndarray:
        slope = _first_harmonic(lambda v: np.interp(v, y, values), amplitude_m)
        return values[i0] + slope * yl

    shape = (n, 2, 2)
    f = {k: np.full(shape, np.nan) for k in _GEOMETRY + _MECHANICS}
    gap = np.full(shape, np.inf)
    gap[:, :, 0] = 0.0
    for s, sgn in ((0, 1.0), (1, -1.0)):
        f["delta"][:, s, 0] = line(table.delta[:, s, 0])
        f["Yc"][:, s, 0] = line(table.Yc[:, s, 0])
        f["r"][:, s, 0] = table.r[i0, s, 0] + sgn * lam * yl
        for k in _MECHANICS:
            f[k][:, s, 0] = getattr(table, k)[i0, s, 0]
    return ContactTable(y=yl, z0=np.full(n, table.z0[i0]), phi0=line(table.phi0), gap=gap,
                        r0=table.r0, materials=table.materials,
                        name=f"{table.name} (equivalent, {amplitude_m * 1e3:g} mm)", **f)


class _Kernel:
    """The solver's force kernel for one wheelset on rigid level track."""

    def __init__(self, table: ContactTable, Q0: float, contact_damping: float,
                 v_min: float = 0.1):
        self.table = table
        self.Q0 = float(Q0)
        self.law = contact_law(table, _UNSATURATED, v_min, damping=contact_damping)
        self.a0 = static_approach(table, np.array([Q0]))
        self._rail = np.zeros((1, 2, 2))
        self._out = ContactForces(np.zeros((1, 5)), np.zeros((1, 2, 4)), np.zeros((1, 2, 2)),
                                  np.zeros(1, np.int64))

    def gen(self, q, v, V: float) -> np.ndarray:
        motion = WheelsetMotion(np.asarray(q, float).reshape(1, 5),
                                np.asarray(v, float).reshape(1, 5), self._rail, self._rail,
                                np.zeros(1))
        wheel_rail_forces(self.law, self.a0, motion, float(V), self._out)
        if self._out.status[0]:
            raise ValueError(f"y = {q[0] * 1e3:.2f} mm lies outside the contact table "
                             f"'{self.table.name}'")
        return self._out.gen[0].copy()


def _derivative(f, h: float) -> np.ndarray:
    """``f'(0)`` by central differences at ``h`` and ``2h``, Richardson-combined (fourth
    order for smooth ``f``; on the equivalent geometry with the unsaturated creep law the
    kernel is smooth in every dof and rate about the centred state)."""
    d1 = (f(h) - f(-h)) / (2 * h)
    d2 = (f(2 * h) - f(-2 * h)) / (4 * h)
    return 2 * d1 - d2


def linearise_contact(table: ContactTable, Q0: float, speed_m_s: float, *,
                      amplitude_m: float = DEFAULT_AMPLITUDE_M,
                      contact_damping: float = 0.0) -> ContactLinearisation:
    """Linearise the wheel-rail forces of one wheelset (static wheel load ``Q0``, N) at
    ``speed_m_s`` about centred running on ``table`` (module docstring).

    Raises
    ------
    ValueError
        A non-positive speed, load or amplitude, or an amplitude beyond the table.
    """
    if not speed_m_s > 0:
        raise ValueError(f"speed = {speed_m_s} m/s: must be > 0")
    if not Q0 > 0:
        raise ValueError(f"Q0 = {Q0} N: must be > 0")
    eq = equivalent_table(table, amplitude_m)
    return _linearise(_Kernel(eq, Q0, contact_damping), speed_m_s, amplitude_m, table)


def _linearise(kern: _Kernel, V: float, amplitude: float,
               table: ContactTable) -> ContactLinearisation:
    zero = np.zeros(5)
    J = np.zeros((5, 5))
    D = np.zeros((5, 5))
    for j in range(5):
        e = np.zeros(5)
        e[j] = 1.0
        J[:, j] = _derivative(lambda h: kern.gen(h * e, zero, V), _H_Q[j])
        D[:, j] = _derivative(lambda h: kern.gen(zero, h * e, V), _H_V)
    K, C = -J, -D
    return ContactLinearisation(K, C, float(V), float(amplitude),
                                _info(kern, K, C, V, amplitude, table))


def _info(kern: _Kernel, K: np.ndarray, C: np.ndarray, V: float, amplitude: float,
          table: ContactTable) -> dict:
    eq = kern.table
    # lateral stiffness of the contact with z and roll condensed out (Hertz is stiff)
    vert = [1, 2]
    k_grav = K[0, 0] - K[0, vert] @ np.linalg.solve(K[np.ix_(vert, vert)], K[vert, 0])
    i0 = _N_LINEAR
    d = float(eq.delta[i0, 0, 0])
    n0 = float(eq.C_H[i0, 0, 0] * max((kern.a0[0] - eq.gap[i0, 0, 0]) * np.cos(d), 0) ** 1.5)
    a, b = (float(c * np.cbrt(n0)) for c in (eq.a_coef[i0, 0, 0], eq.b_coef[i0, 0, 0]))
    e0 = 0.5 * float(eq.Yc[i0, 0, 0] - eq.Yc[i0, 1, 0])
    G = kern.law.G
    dy = float(eq.y[1] - eq.y[0])
    return {"conicity": float((eq.r[i0 + 1, 0, 0] - eq.r[i0, 0, 0]) / dy),
            "effective_conicity": float(K[4, 0] * eq.r0 * e0 / (C[4, 4] * V)),
            "harmonic_conicity": 0.5 * _first_harmonic(
                lambda v: np.interp(v, table.y, table.delta_r), amplitude),
            "roll_coefficient": float((eq.phi0[i0 + 1] - eq.phi0[i0]) / dy),
            "contact_angle_slope": float((eq.delta[i0 + 1, 0, 0] - eq.delta[i0, 0, 0]) / dy),
            "gravitational_stiffness_N_m": float(k_grav),
            "wheel_load_N": kern.Q0, "contact_angle_rad": d, "normal_force_N": n0,
            "semi_axes_m": [a, b], "half_contact_base_m": e0,
            "f11_N": G * a * b * float(eq.C11[i0, 0, 0]),
            "f22_N": G * a * b * float(eq.C22[i0, 0, 0]),
            "f23_Nm": G * (a * b) ** 1.5 * float(eq.C23[i0, 0, 0])}


@dataclass(frozen=True)
class StabilityPoint:
    """Eigenvalues of the linearised vehicle at one speed.

    Attributes
    ----------
    speed_m_s : float
    eigenvalues : (n,) complex array, 1/s
        Every eigenvalue with ``Im >= 0`` (one of each conjugate pair), sorted by
        damping ratio, least damped first.
    damping_ratios : (n,) array
        ``-Re(s)/|s|`` of each.
    labels : list of str
        The body and motion holding the largest share of each mode's kinetic energy.
    """

    speed_m_s: float
    eigenvalues: np.ndarray
    damping_ratios: np.ndarray
    labels: list

    def least_damped(self, band_hz: tuple[float, float] | None = None) -> int:
        """Index of the least damped mode, or of the least damped whose frequency lies in
        ``band_hz`` (-1 if none does)."""
        if band_hz is None:
            return 0 if self.eigenvalues.size else -1
        f = np.abs(self.eigenvalues.imag) / (2 * np.pi)
        hit = np.flatnonzero((f >= band_hz[0]) & (f <= band_hz[1]))
        return int(hit[0]) if hit.size else -1

    def frequency_hz(self, i: int = 0) -> float:
        return float(abs(self.eigenvalues[i].imag) / (2 * np.pi))


class LinearStability:
    """A vehicle linearised on a contact table: eigenvalues against speed and the linear
    critical speed.

    Parameters
    ----------
    vehicle : CoachModel
        The assembled vehicle (``M``, ``C``, ``K`` over its dofs, 5 per body).
    table : ContactTable
        Contact geometry of the profile pair.
    amplitude_m : float
        Amplitude ``y_hat`` of the equivalent linear contact geometry (m), default 3 mm.
    contact_damping : float
        Normal patch damping (N s/m), as in the solver (0: pure Hertz).
    max_frequency_hz : float
        Modes above it (the wheelsets on their Hertz springs, 100-1000 Hz) are left out
        of the critical mode search and the plots (default 30 Hz; hunting is 1-10 Hz).
    """

    def __init__(self, vehicle: CoachModel, table: ContactTable, *,
                 amplitude_m: float = DEFAULT_AMPLITUDE_M, contact_damping: float = 0.0,
                 max_frequency_hz: float = 30.0):
        self.vehicle, self.table = vehicle, table
        self.amplitude_m = float(amplitude_m)
        self.max_frequency_hz = float(max_frequency_hz)
        if vehicle.static_loads is None:
            raise ValueError(f"vehicle {vehicle.name!r} has no static wheel loads")
        eq = equivalent_table(table, self.amplitude_m)
        self._kernels = {float(Q0): _Kernel(eq, float(Q0), contact_damping)
                         for Q0 in np.unique(vehicle.static_loads)}
        par = vehicle.damper_par
        self._c0 = np.array([low_velocity_slope(row) for row in par])
        self._dashpots = np.isinf(par[:, 0])
        m = ~self._dashpots
        # Maxwell dampers linearised at their low-velocity slope: rows, k_s, c_0
        self._maxwell = (vehicle.damper_rows[m], par[m, 0], self._c0[m])
        n = vehicle.n_dof
        spin = [int(vehicle.wheelset_dofs(k)[PITCH]) for k in range(len(vehicle.wheelset_bodies))]
        self._keep = np.setdiff1d(np.arange(n), spin)       # positions in the state
        self._names = _body_names(vehicle)

    def contact(self, speed_m_s: float, wheelset: int = 0) -> ContactLinearisation:
        """The linearised wheel-rail forces of one wheelset at ``speed_m_s``."""
        Q0 = float(self.vehicle.static_loads[wheelset])
        return _linearise(self._kernels[Q0], speed_m_s, self.amplitude_m, self.table)

    def matrices(self, speed_m_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M, C, K)`` of the vehicle with the linearised wheel-rail forces and the
        hydraulic dampers without series stiffness at their low-velocity slope (those
        with one are internal states of :meth:`at`)."""
        v = self.vehicle
        K, C = v.K.copy(), v.C.copy()
        G, c_0 = v.damper_rows[self._dashpots], self._c0[self._dashpots]
        C += G.T @ (c_0[:, None] * G)           # the dampers without series stiffness
        cache = {}
        for k in range(len(v.wheelset_bodies)):
            Q0 = float(v.static_loads[k])
            if Q0 not in cache:
                cache[Q0] = _linearise(self._kernels[Q0], speed_m_s, self.amplitude_m,
                                       self.table)
            lin = cache[Q0]
            d = v.wheelset_dofs(k)
            K[np.ix_(d, d)] += lin.K
            C[np.ix_(d, d)] += lin.C
        return v.M, C, K

    def at(self, speed_m_s: float) -> StabilityPoint:
        """Eigenvalues at one speed (m/s)."""
        if not speed_m_s > 0:
            raise ValueError(f"speed = {speed_m_s} m/s: must be > 0")
        M, C, K = self.matrices(speed_m_s)
        n, keep = M.shape[0], self._keep
        nk = keep.size
        G, k_s, c_0 = self._maxwell
        nm = k_s.size
        Minv = np.linalg.inv(M)
        # state (q without the spin angles, all rates, the Maxwell dampers' forces):
        # F' = k_s (g v - F / c_0), the bodies take -g^T F
        A = np.zeros((nk + n + nm, nk + n + nm))
        A[np.arange(nk), nk + keep] = 1.0
        A[nk:nk + n, :nk] = -Minv @ K[:, keep]
        A[nk:nk + n, nk:nk + n] = -Minv @ C
        if nm:
            A[nk:nk + n, nk + n:] = -Minv @ G.T
            A[nk + n:, nk:nk + n] = k_s[:, None] * G
            A[nk + n:, nk + n:] = np.diag(-k_s / c_0)
        s, X = np.linalg.eig(A)
        f = np.abs(s.imag) / (2 * np.pi)
        # one of each conjugate pair, the rigid spin-rate roots (s ~ 0) out, low modes only
        sel = (s.imag >= 0) & (np.abs(s) > 1e-6) & (f <= self.max_frequency_hz)
        s, X = s[sel], X[:, sel]
        zeta = -s.real / np.abs(s)
        order = np.argsort(zeta)
        s, zeta, X = s[order], zeta[order], X[:, order]
        labels = [self._label(X[nk:nk + n, i]) for i in range(s.size)]
        return StabilityPoint(float(speed_m_s), s, zeta, labels)

    def _label(self, rates: np.ndarray) -> str:
        e = np.real(np.conj(rates) * (self.vehicle.M @ rates))
        d = int(np.argmax(e))
        return f"{self._names[d // NDOF_BODY]} {MOTIONS[d % NDOF_BODY]}"

    def sweep(self, speeds_m_s) -> list[StabilityPoint]:
        return [self.at(float(V)) for V in speeds_m_s]

    def critical_speed(self, speeds_m_s, band_hz: tuple[float, float] | None = None) -> dict:
        """The lowest speed on or within the grid ``speeds_m_s`` (m/s) at which the least
        damped mode's damping ratio crosses zero, refined between the grid speeds around
        the crossing (Brent, ``xtol`` 0.01 m/s). ``band_hz`` restricts the search to the
        modes whose frequency lies in it (e.g. bogie hunting above 2 Hz, car-body
        modes below).

        Returns
        -------
        dict
            ``critical_speed_m_s`` (``None`` if stable over the whole grid, the first
            grid speed if already unstable there: ``unstable_from_start``),
            ``frequency_hz`` and ``mode`` of the mode that goes unstable, ``points``
            (the sweep).
        """
        speeds = np.asarray(speeds_m_s, float)
        if speeds.ndim != 1 or speeds.size < 2 or np.any(np.diff(speeds) <= 0) or speeds[0] <= 0:
            raise ValueError("speeds: need two or more increasing speeds > 0")

        def zeta(p: StabilityPoint) -> float:
            i = p.least_damped(band_hz)
            return float(p.damping_ratios[i]) if i >= 0 else np.inf

        points = self.sweep(speeds)
        z = np.array([zeta(p) for p in points])
        out = {"critical_speed_m_s": None, "frequency_hz": None, "mode": None,
               "points": points, "unstable_from_start": bool(z[0] < 0), "band_hz": band_hz}
        hit = np.flatnonzero(z < 0)
        if hit.size == 0:
            return out
        i = int(hit[0])
        if i == 0:
            Vc, p = float(speeds[0]), points[0]
        else:
            Vc = brentq(lambda V: min(zeta(self.at(V)), 1.0), speeds[i - 1], speeds[i],
                        xtol=1e-2)
            p = self.at(Vc * (1 + 1e-6))
        j = max(p.least_damped(band_hz), 0)
        out.update(critical_speed_m_s=float(Vc), frequency_hz=p.frequency_hz(j),
                   mode=p.labels[j])
        return out


def plot_root_locus(points: list[StabilityPoint], path, title: str = "",
                    critical_speed_m_s: float | None = None, n_modes: int = 8) -> None:
    """Root locus (``Re s`` against frequency, coloured by speed) and the damping ratio
    of the least damped modes against speed, written to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    V = np.array([p.speed_m_s for p in points]) * 3.6
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for p, v in zip(points, V):
        s = p.eigenvalues[:n_modes]
        sc = ax1.scatter(s.real, s.imag / (2 * np.pi), c=np.full(s.size, v), s=8,
                         cmap="viridis", vmin=V.min(), vmax=V.max())
    fig.colorbar(sc, ax=ax1, label="speed [km/h]")
    ax1.axvline(0.0, color="k", lw=0.8)
    ax1.set_xlabel("Re s [1/s]")
    ax1.set_ylabel("frequency [Hz]")
    ax1.set_title("root locus (least damped modes)")
    z = np.array([p.damping_ratios[:n_modes] for p in points if p.damping_ratios.size >= n_modes])
    if z.size:
        ax2.plot(V[: z.shape[0]], z[:, 0], "r-", lw=1.8, label="least damped")
        ax2.plot(V[: z.shape[0]], z[:, 1:], "-", color="0.6", lw=0.7)
    ax2.axhline(0.0, color="k", lw=0.8)
    if critical_speed_m_s:
        ax2.axvline(critical_speed_m_s * 3.6, color="r", ls="--", lw=0.8,
                    label=f"critical {critical_speed_m_s * 3.6:.0f} km/h")
    ax2.set_xlabel("speed [km/h]")
    ax2.set_ylabel("damping ratio [-]")
    ax2.set_ylim(-0.1, 0.5)
    ax2.legend(loc="upper right")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
