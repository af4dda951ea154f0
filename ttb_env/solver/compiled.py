"""The compiled coupled step (numba): one physics for both structure operators.

Everything a step does to the train, the contact and the modal bridge runs here over
preallocated arrays (what a step still allocates is a few small temporaries: the BLAS
products' results and per-coach flags; the rare contact re-linearisation allocates its
Jacobians). The functions take their data as named tuples, each defined beside the
class that builds it:

- ``veh`` (:class:`~ttb_env.solver.model.VehicleArrays`): vehicle matrices, wheelset
  maps, contact table and its equilibrium forces;
- ``mb`` (:class:`~ttb_env.solver.structure.ModalArrays`): the modal bridge (Newmark
  inverses per step level, mode shapes at the rails per deck element as cubic
  monomials, sensors);
- ``ex`` (:class:`~ttb_env.solver.excitation.ExcitationArrays`): rail irregularity on a
  uniform grid and the impact record;
- ``st`` (:class:`~ttb_env.solver.state.StateArrays`): the evolving state; ``wk``
  (:class:`~ttb_env.solver.state.WorkArrays`): scratch and the tangent cache.

The structure's response at the rails enters the coupling iteration through the
point displacements ``d = Bu0 + dBu(f)`` and slopes ``Bxu0 + dBxu(f)`` of the rail loads
``f``: for the modal operator matrix-free (``dBu = B K_eff^-1 B^T f``; its preparation
and commit are :mod:`rom.step`'s), for the full order through the point compliance
``G = B K_eff^-1 B^T`` formed by sparse solves (:mod:`ttb_env.solver.full_step`). The
iteration, the vehicle Newmark, contact and bumpstops are this module's, for both.

Status codes of a step: :data:`OK`, :data:`NOT_CONVERGED` (``max_iter`` reached),
:data:`DIVERGED` (a vehicle coordinate non-finite or above 1 m / 1 rad),
:data:`OFF_TABLE` (a wheelset left the contact table), :data:`BRIDGE_DIVERGED`.
"""
from __future__ import annotations

import math
import numpy as np
from numba import njit

from ..contact.kernel import ContactForces, WheelsetMotion, wheel_rail_forces
from ..vehicle.dampers import maxwell_step, tangent_at_rest
from ..vehicle.model import bumpstop
from .newmark import history_vectors, newmark_rates

OK, NOT_CONVERGED, DIVERGED, OFF_TABLE, BRIDGE_DIVERGED = 0, 1, 2, 3, 4
PENDING = -1               # a step the structure has not attempted (BridgeStep.run)
MODAL, COMPLIANCE = 0, 1

# scalar state slots (StateArrays.scal)
T, X_HEAD, V, T_IMPACT, KEPT_KEY = 0, 1, 2, 3, 4
# diagnostic counters (StateArrays.count)
MAX_ITER, UNCONVERGED, STEPS, ITERATIONS, TANGENT_UPDATES, HALVED = range(6)
# floating-point diagnostics (StateArrays.stat)
MAX_RESIDUAL = 0


# ----------------------------------------------------------------------- helpers
@njit(cache=True)
def advance_train(scal, accel, dt, ws_offsets, x):
    """Kinematics of the step: new speed, mean speed, time and head position; wheel
    positions ``x``. Returns ``(V1, Vm, t1, s1)``."""
    V0 = scal[V]
    V1 = max(V0 + accel * dt, 0.0)
    Vm = 0.5 * (V0 + V1)
    t1 = scal[T] + dt
    s1 = scal[X_HEAD] + Vm * dt
    for i in range(x.size):
        x[i] = s1 + ws_offsets[i]
    return V1, Vm, t1, s1


@njit(cache=True, inline="always")
def _grid_cell(x, x0, dx, n):
    """The interval ``k`` of a uniform grid of ``n`` points from ``x0`` at spacing ``dx``
    that holds ``x`` and the weight ``w`` of its right end (the last point belongs to
    the last interval); ``k = -1`` outside the grid or with fewer than two points."""
    if n < 2:
        return -1, 0.0
    f = (x - x0) / dx
    k = int(math.floor(f))
    if k < 0 or k > n - 1 or (k == n - 1 and f > k):
        return -1, 0.0
    if k == n - 1:
        return n - 2, 1.0
    return k, f - k


@njit(cache=True)
def rails_at(ex, x, V1, d, dv, psi):
    """Rail irregularity at the wheels: displacement, time rate (n_ws, 2, 2) and the
    track yaw (n_ws,); zero outside the sample (linear interpolation on its grid)."""
    n_x = ex.irr.shape[0]
    for i in range(x.size):
        for s in range(2):
            for c in range(2):
                d[i, s, c] = 0.0
                dv[i, s, c] = 0.0
        psi[i] = 0.0
        k, w = _grid_cell(x[i], ex.irr_x0, ex.irr_dx, n_x)
        if k < 0:
            continue
        for s in range(2):
            for c in range(2):
                d[i, s, c] = (1.0 - w) * ex.irr[k, s, c] + w * ex.irr[k + 1, s, c]
                dv[i, s, c] = (1.0 - w) * ex.irr_slope[k, s, c] + w * ex.irr_slope[k + 1, s, c]
        psi[i] = 0.5 * (dv[i, 0, 0] + dv[i, 1, 0])
        for s in range(2):
            for c in range(2):
                dv[i, s, c] *= V1


@njit(cache=True)
def supports_at(ex, x, dk):
    """The vertical rail support factor - 1 under the wheels ``x`` (0 outside the
    support terms' grid; linear between its points, as :func:`rails_at`)."""
    n_s = ex.sup_dk.shape[0]
    for i in range(x.size):
        dk[i] = 0.0
        k, w = _grid_cell(x[i], ex.sup_x0, ex.sup_dx, n_s)
        if k >= 0:
            dk[i] = (1.0 - w) * ex.sup_dk[k] + w * ex.sup_dk[k + 1]


@njit(cache=True)
def impact_amplitude(ex, scal, t1, s1, Vm, head_coach_x):
    """The impact force (N) at the end of the step; sets the impact time in ``scal``
    when the trigger fires (by time, or when the head coach passes the pier)."""
    if ex.imp_F.size == 0:
        return 0.0
    if math.isnan(scal[T_IMPACT]):
        if ex.trigger == 1:
            xc = s1 + head_coach_x
            if xc >= ex.onset_x_m:
                scal[T_IMPACT] = t1 - (xc - ex.onset_x_m) / max(Vm, 1e-9)
        else:
            scal[T_IMPACT] = ex.onset_s
    if math.isnan(scal[T_IMPACT]):
        return 0.0
    tau = t1 - scal[T_IMPACT]
    tt = ex.imp_t
    if tau < tt[0] or tau > tt[-1]:
        return 0.0
    k = np.searchsorted(tt, tau, side="right") - 1
    if k >= tt.size - 1:
        return ex.imp_F[-1]
    w = (tau - tt[k]) / (tt[k + 1] - tt[k])
    return (1.0 - w) * ex.imp_F[k] + w * ex.imp_F[k + 1]


@njit(cache=True)
def locate_on_deck(x, elem_x0, elem_L, x_end, on, elem, sloc):
    """Wheelsets on the deck, their element and local coordinate; returns how many."""
    n_on = 0
    ne = elem_x0.size
    for i in range(x.size):
        if x[i] < elem_x0[0] or x[i] > x_end:
            continue
        xi = min(max(x[i], elem_x0[0]), x_end)
        e = np.searchsorted(elem_x0, xi, side="right") - 1
        e = min(max(e, 0), ne - 1)
        on[n_on] = i
        elem[n_on] = e
        sloc[n_on] = min(max((xi - elem_x0[e]) / elem_L[e], 0.0), 1.0)
        n_on += 1
    return n_on


@njit(cache=True)
def _rolling_weight(V, v_min):
    """Share of the rolling equilibrium forces at speed ``V`` (1 from ``v_min`` on)."""
    if V >= v_min:
        return 1.0
    return V / v_min


@njit(cache=True)
def contact_forces(veh, q, v, d_rail, v_rail, psi, V1, wk, F):
    """Wheel-rail forces for the vehicle state ``q, v`` over rails moving with
    ``d_rail, v_rail`` (plus the elastic rail deflection from the vehicle state). Fills
    ``wk.wheel``, ``wk.rl``, ``wk.status`` and the deviation from equilibrium of the
    contact forces on the vehicle (and rail) dofs ``F``."""
    n_ws = veh.ws_coach.size
    n_r = veh.rail_dofs.shape[1]
    for w in range(n_ws):
        c = veh.ws_coach[w]
        for k in range(5):
            wk.qw[w, k] = q[c, veh.ws_dofs[w, k]]
            wk.vw[w, k] = v[c, veh.ws_dofs[w, k]]
        for s in range(2):
            for j in range(2):
                wk.d[w, s, j] = d_rail[w, s, j]
                wk.dv[w, s, j] = v_rail[w, s, j]
                if n_r:
                    wk.d[w, s, j] += q[c, veh.rail_dofs[w, 2 * s + j]]
                    wk.dv[w, s, j] += v[c, veh.rail_dofs[w, 2 * s + j]]
    wheel_rail_forces(veh.contact, veh.a0, WheelsetMotion(wk.qw, wk.vw, wk.d, wk.dv, psi), V1,
                      ContactForces(wk.gen, wk.wheel, wk.rl, wk.status))
    # the equilibrium forces: standing, plus the spin-creep forces of rolling, which
    # below v_min grow with the speed like the regularised creep law itself
    wr = _rolling_weight(V1, veh.contact.v_min)
    F[:] = 0.0
    for w in range(n_ws):
        c = veh.ws_coach[w]
        for k in range(5):
            F[c, veh.ws_dofs[w, k]] = wk.gen[w, k] - ((1.0 - wr) * veh.gen0[0, w, k]
                                                      + wr * veh.gen0[1, w, k])
        if n_r:
            for s in range(2):
                for j in range(2):
                    F[c, veh.rail_dofs[w, 2 * s + j]] = wk.rl[w, s, j] - (
                        (1.0 - wr) * veh.rl0[0, w, s, j] + wr * veh.rl0[1, w, s, j])
            if wk.sup_dk[w] != 0.0:
                # the support's change from the track's under this wheel (an expansion
                # device), on the rail's whole deflection: its static sag (k w_s = the
                # static rail load) and the deviation q from it
                for s in range(2):
                    r_ = veh.rail_dofs[w, 2 * s + 1]
                    static = (1.0 - wr) * veh.rl0[0, w, s, 1] + wr * veh.rl0[1, w, s, 1]
                    F[c, r_] -= wk.sup_dk[w] * (static + veh.sup_k[1] * q[c, r_])


@njit(cache=True)
def tangent_inverse(veh, level, coaches, q, v, d_rail, v_rail, psi, V1, out):
    """Inverse condensed tangents ``out[c] = (I - S J)^-1`` (m, m) of the coaches with
    ``coaches[c]``: ``S`` the coach's compliance on its condensed coordinates
    (suspension, inertia and rail support at the step of ``level``), ``J`` the contact
    linearised about ``q, v`` over the given rails (one central difference of the
    kernel per contact dof, along the Newmark direction ``(dq, c1 dq)``) and the
    hydraulic dampers' rows at rest (:func:`~ttb_env.vehicle.dampers.tangent_at_rest`:
    a stiff dashpot would not converge without it). The kernel is called on those
    coaches' wheelsets only."""
    n_ws = veh.ws_coach.size
    m = veh.contact_dofs.shape[1]
    sel = np.zeros(n_ws, np.int64)
    k_ = 0
    for w in range(n_ws):
        if coaches[veh.ws_coach[w]]:
            sel[k_] = w
            k_ += 1
    ns = k_
    if ns == 0:
        return
    qw = np.zeros((ns, 5))
    vw = np.zeros((ns, 5))
    d = np.zeros((ns, 2, 2))
    dv = np.zeros((ns, 2, 2))
    ps = np.zeros(ns)
    a0 = np.zeros(ns)
    for i in range(ns):
        w = sel[i]
        c = veh.ws_coach[w]
        for k in range(5):
            qw[i, k] = q[c, veh.ws_dofs[w, k]]
            vw[i, k] = v[c, veh.ws_dofs[w, k]]
        for s in range(2):
            for j in range(2):
                d[i, s, j] = d_rail[w, s, j]
                dv[i, s, j] = v_rail[w, s, j]
                if m > 5:
                    d[i, s, j] += q[c, veh.rail_dofs[w, 2 * s + j]]
                    dv[i, s, j] += v[c, veh.rail_dofs[w, 2 * s + j]]
        ps[i] = psi[w]
        a0[i] = veh.a0[sel[i]]
    gen = np.zeros((2, ns, 5))
    wheel = np.zeros((ns, 2, 4))
    rl = np.zeros((2, ns, 2, 2))
    status = np.zeros(ns, np.int64)
    motion = WheelsetMotion(qw, vw, d, dv, ps)
    # the iteration moves q and v together (v1 = c1 q1 + const, Newmark): difference
    # the kernel along that direction, dF/dq + c1 dF/dv in one central difference
    c1 = veh.gamma / (veh.beta * veh.dts[level])
    # the step moves the velocity by c1 h: keep the creepage it makes (c1 h / V, the
    # divisor held at v_min below it) at 1e-4 or less, inside the linear creep range
    h = min(1e-6, 1e-4 * max(V1, veh.contact.v_min) / c1)
    J = np.zeros((ns, m, m))
    for k in range(m):
        for sg in range(2):
            sign = 1.0 if sg == 0 else -1.0
            # perturb contact dof k of every selected wheelset (they are independent)
            for i in range(ns):
                if k < 5:
                    qw[i, k] += sign * h
                    vw[i, k] += sign * c1 * h
                else:
                    sd, jd = (k - 5) // 2, (k - 5) % 2
                    d[i, sd, jd] += sign * h
                    dv[i, sd, jd] += sign * c1 * h
            wheel_rail_forces(veh.contact, a0, motion, V1,
                              ContactForces(gen[sg], wheel, rl[sg], status))
            for i in range(ns):
                if k < 5:
                    qw[i, k] -= sign * h
                    vw[i, k] -= sign * c1 * h
                else:
                    sd, jd = (k - 5) // 2, (k - 5) % 2
                    d[i, sd, jd] -= sign * h
                    dv[i, sd, jd] -= sign * c1 * h
        for i in range(ns):
            for r in range(m):
                if r < 5:
                    J[i, r, k] = (gen[0, i, r] - gen[1, i, r]) / (2.0 * h)
                else:
                    sr, jr = (r - 5) // 2, (r - 5) % 2
                    J[i, r, k] = (rl[0, i, sr, jr] - rl[1, i, sr, jr]) / (2.0 * h)
    # condensed: (I - S J)^-1, J block-diagonal over the coach's wheelsets
    n_c = veh.M.shape[0]
    n_wc = n_ws // n_c
    mz = veh.S.shape[3]
    for c in range(n_c):
        if not coaches[c]:
            continue
        S = veh.S[level, c]
        A = np.eye(mz)
        for i in range(ns):
            w = sel[i]
            if veh.ws_coach[w] != c:
                continue
            o = (w - c * n_wc) * m
            for r in range(mz):
                for j in range(m):
                    acc = 0.0
                    for k in range(m):
                        acc += S[r, o + k] * J[i, k, j]
                    A[r, o + j] -= acc
        # the hydraulic dampers' rows: their force -F(z) has the tangent -k at rest
        for d in range(veh.damp_row.shape[1]):
            k = veh.damp_row[c, d]
            kd = tangent_at_rest(veh.damp_par[c, d], veh.dts[level])
            for r in range(mz):
                A[r, k] += S[r, k] * kd
        out[c] = np.linalg.inv(A)


@njit(cache=True)
def speed_key(V):
    """The speed bin of a tangent: 0.1 m/s, 0.01 m/s below 2 m/s (the creep stiffness
    goes with 1/V)."""
    return round(V, 2) if V < 2.0 else round(V, 1)


@njit(cache=True)
def equilibrium_tangent(veh, level, V1, wk):
    """The cached equilibrium tangent of this level for speed ``V1`` (rebuilt when the
    speed changes by 0.1 m/s, 0.01 m/s below 2 m/s, or crosses ``v_min``, where the
    creep law's regularisation ends); returns whether it was rebuilt."""
    key = speed_key(V1)
    creep = 1.0 if V1 >= veh.contact.v_min else 0.0
    if wk.Kinv_key[level, 0] == key and wk.Kinv_key[level, 1] == creep:
        return False
    z = np.zeros_like(wk.q1)
    zb = np.zeros_like(wk.base_d)
    every = np.ones(veh.M.shape[0], np.bool_)
    tangent_inverse(veh, level, every, z, z, zb, zb, np.zeros_like(wk.psi), V1, wk.Kinv[level])
    wk.Kinv_key[level, 0] = key
    wk.Kinv_key[level, 1] = creep
    return True


# ------------------------------------------------------------ the iteration
@njit(cache=True)
def _point_response(mode, mb, level, n_pts, wk):
    """Point displacements ``wk.Bu`` and slopes ``wk.Bxu`` under the rail loads
    ``wk.fvec``: modal (matrix-free, also the modal increment ``wk.du``) or through the
    point compliance."""
    f = wk.fvec[:n_pts]
    if mode == MODAL:
        B = wk.B[:n_pts]
        Bx = wk.Bx[:n_pts]
        wk.g[:] = np.dot(f, B)
        wk.du[:] = np.dot(mb.Kinv[level], wk.g)
        wk.Bu[:n_pts] = wk.Bu0[:n_pts] + np.dot(B, wk.du)
        wk.Bxu[:n_pts] = wk.Bxu0[:n_pts] + np.dot(Bx, wk.du)
    else:
        G = wk.G[:n_pts * n_pts].reshape((n_pts, n_pts))
        Gx = wk.Gx[:n_pts * n_pts].reshape((n_pts, n_pts))
        wk.Bu[:n_pts] = wk.Bu0[:n_pts] + np.dot(G, f)
        wk.Bxu[:n_pts] = wk.Bxu0[:n_pts] + np.dot(Gx, f)


@njit(cache=True)
def _vehicle_rates(q1, q, v, a, a_h, c0, dt, g_, a1, v1):
    """Newmark acceleration and velocity of the vehicles at t + dt for ``q1``."""
    n_c, nd = q.shape
    for c in range(n_c):
        for k in range(nd):
            a1[c, k] = c0 * q1[c, k] + a_h[c, k]
            v1[c, k] = v[c, k] + dt * ((1.0 - g_) * a[c, k] + g_ * a1[c, k])


@njit(cache=True)
def _predict_vehicles(veh, level, st, wk, accel, c0, dt, g_, b_):
    """The step's vehicle predictor: the Newmark history (``a_h``, ``v_h``), the
    displacement predictor ``q1``, and the step condensed onto z (VehicleArrays.Ut):
    z = a + S f(z), b = K_eff^-1 (load of the acceleration - M a_h - C v_h), a = Ut b
    (the vehicles' rates are linear in q1: the history part at q1 = 0)."""
    q, v, a = st.q, st.v, st.a
    n_c, nd = q.shape
    for c in range(n_c):
        for k in range(nd):
            wk.a_h[c, k] = -c0 * (q[c, k] + dt * v[c, k]) - (0.5 / b_ - 1.0) * a[c, k]
            wk.v_h[c, k] = v[c, k] + dt * ((1.0 - g_) * a[c, k] + g_ * wk.a_h[c, k])
            wk.q1[c, k] = q[c, k] + dt * v[c, k] + 0.5 * dt * dt * a[c, k]
        wk.b[c] = (accel * veh.KiL[level, c] - np.dot(veh.KiM[level, c], wk.a_h[c])
                   - np.dot(veh.KiC[level, c], wk.v_h[c]))
        wk.za[c] = np.dot(veh.Ut[c], wk.b[c])
        wk.z[c] = np.dot(veh.Ut[c], wk.q1[c])
    _vehicle_rates(wk.q1, q, v, a, wk.a_h, c0, dt, g_, wk.a1, wk.v1)


@njit(cache=True)
def _rails_under_loads(mode, mb, level, wk, n_on, c1_bridge, V1):
    """The structure under the current rail loads and the rails' motion: ``d_rail`` and
    ``v_rail`` of the wheelsets on the deck (the base plus the structure's response)."""
    for p in range(n_on):
        w = wk.on[p]
        for s in range(2):
            for j in range(2):
                wk.fvec[4 * p + 2 * s + j] = wk.rail_force[w, s, j]
    if n_on:
        _point_response(mode, mb, level, 4 * n_on, wk)
    wk.d_rail[:] = wk.base_d
    wk.v_rail[:] = wk.base_v
    for p in range(n_on):
        w = wk.on[p]
        for s in range(2):
            for j in range(2):
                i = 4 * p + 2 * s + j
                wk.d_rail[w, s, j] += wk.Bu[i] + wk.resid[i]
                wk.v_rail[w, s, j] += c1_bridge * wk.Bu[i] + wk.Bvc[i] + V1 * wk.Bxu[i]


@njit(cache=True)
def _forces_on_z(veh, st, wk, n_wc, m_ws, n_zc, dt):
    """The nonlinear forces on the condensed coordinates: the contact's, the bumpstops'
    (on their rows' relative displacement), then the hydraulic dampers' (on their
    elongation, from the internal state at the step's start: ``maxwell_step``)."""
    n_c, mz = wk.z.shape
    for w in range(veh.ws_coach.size):
        c = veh.ws_coach[w]
        o = (w - c * n_wc) * m_ws
        for j in range(m_ws):
            wk.fz[c, o + j] = wk.F[c, veh.contact_dofs[w, j]]
    for c in range(n_c):
        for k in range(n_zc, mz):
            wk.fz[c, k] = 0.0
        for bb in range(veh.n_bump):
            wk.fz[c, n_zc + bb] = -bumpstop(wk.z[c, n_zc + bb], veh.bump_par[c, 0],
                                            veh.bump_par[c, 1], veh.bump_par[c, 2])
        for d in range(veh.damp_row.shape[1]):
            k = veh.damp_row[c, d]
            F1, _, _, _ = maxwell_step(veh.damp_par[c, d], dt, wk.z[c, k], st.damper[c, d, 0],
                                       st.damper[c, d, 1])
            wk.fz[c, k] -= F1


@njit(cache=True)
def _newton_update(S, Kinv, Kit, use, wk, omega):
    """The modified-Newton update of z - a - S f(z) = 0 (the step's equations
    M a1 + C v1 + K q1 = forces, condensed), each coach on its tangent."""
    n_c, mz = wk.z.shape
    for c in range(n_c):
        wk.gz[c] = wk.z[c] - wk.za[c] - np.dot(S[c], wk.fz[c])
        wk.dz[c] = np.dot(Kit[c] if use[c] else Kinv[c], wk.gz[c])
        for k in range(mz):
            wk.z[c, k] -= omega * wk.dz[c, k]


@njit(cache=True)
def _contact_dofs_follow_z(veh, st, wk, n_wc, m_ws, c0, dt, g_):
    """The contact dofs and their Newmark rates follow z; False if one diverged."""
    v, a = st.v, st.a
    for w in range(veh.ws_coach.size):
        c = veh.ws_coach[w]
        o = (w - c * n_wc) * m_ws
        for j in range(m_ws):
            k = veh.contact_dofs[w, j]
            x_ = wk.z[c, o + j]
            if not math.isfinite(x_) or (veh.bounded[c, k] and abs(x_) > 1.0):
                return False
            wk.q1[c, k] = x_
            wk.a1[c, k] = c0 * x_ + wk.a_h[c, k]
            wk.v1[c, k] = v[c, k] + dt * ((1.0 - g_) * a[c, k] + g_ * wk.a1[c, k])
    return True


@njit(cache=True)
def _take_forces(veh, wk, dFc, wr):
    """Take the new wheel-rail forces as the iterate's (``contact``, and the deck's
    ``rail_force``: the forces themselves on rigid rails, the pad forces on elastic
    ones), with each coach's largest change in ``dFc``."""
    n_r = veh.rail_dofs.shape[1]
    dFc[:] = 0.0
    for w in range(veh.ws_coach.size):
        c = veh.ws_coach[w]
        for s in range(2):
            for j in range(2):
                dFc[c] = max(dFc[c], abs(wk.rl[w, s, j] - wk.contact[w, s, j]))
                wk.contact[w, s, j] = wk.rl[w, s, j]
                if n_r == 0:
                    wk.rail_force[w, s, j] = wk.rl[w, s, j]
                else:
                    # the deck carries the pad forces: static share plus the
                    # support's response
                    r = veh.rail_dofs[w, 2 * s + j]
                    static = (1.0 - wr) * veh.rl0[0, w, s, j] + wr * veh.rl0[1, w, s, j]
                    ld = static + veh.sup_k[j] * wk.q1[c, r] + veh.sup_c[j] * wk.v1[c, r]
                    if j == 1 and wk.sup_dk[w] != 0.0:
                        # an expansion device's support on the whole deflection
                        ld += wk.sup_dk[w] * (static + veh.sup_k[1] * wk.q1[c, r])
                    dFc[c] = max(dFc[c], abs(ld - wk.rail_force[w, s, j]))
                    wk.rail_force[w, s, j] = ld


@njit(cache=True)
def _finish_vehicles(veh, level, st, wk, c0, dt, g_):
    """Every vehicle coordinate from z (exact for the step's linear equations) and its
    rates; False if one diverged."""
    q, v, a = st.q, st.v, st.a
    n_c, nd = q.shape
    mz = wk.z.shape[1]
    for c in range(n_c):
        for k in range(mz):
            wk.dz[c, k] = wk.z[c, k] - wk.za[c, k]
        wk.q1[c] = wk.b[c] + np.dot(veh.E[level, c], wk.dz[c])
    _vehicle_rates(wk.q1, q, v, a, wk.a_h, c0, dt, g_, wk.a1, wk.v1)
    for c in range(n_c):
        for k in range(nd):
            x_ = wk.q1[c, k]
            if not math.isfinite(x_) or (veh.bounded[c, k] and abs(x_) > 1.0):
                return False
    return True


@njit(cache=True)
def iterate(mode, veh, mb, level, st, wk, n_on, V1, c1_bridge, accel):
    """The coupling iteration of one step (see :mod:`ttb_env.solver.engine`); leaves the
    vehicle iterate in ``wk.q1, v1, a1`` and the forces in ``wk.rail_force``,
    ``wk.contact``, ``wk.wheel``. Returns a status code; ``wk.out_int`` holds the
    iteration count and the failing wheelset.

    Each coach takes a modified-Newton update on its tangent: the equilibrium one, or,
    where its forces stop contracting (a wheel on its flange or lifting), the contact
    re-linearised at the current iterate for that coach alone. One iteration: the
    rails under the current loads (:func:`_rails_under_loads`), the contact forces, the
    forces on z (:func:`_forces_on_z`), the update (:func:`_newton_update`), the contact
    dofs from z (:func:`_contact_dofs_follow_z`) and the new forces
    (:func:`_take_forces`)."""
    dt = veh.dts[level]
    g_, b_ = veh.gamma, veh.beta
    c0 = 1.0 / (b_ * dt * dt)
    n_c = st.q.shape[0]
    n_ws = veh.ws_coach.size
    mz = veh.S.shape[3]
    m_ws = veh.contact_dofs.shape[1]
    n_wc = n_ws // n_c
    n_zc = n_wc * m_ws                 # contact coordinates of a coach; bumpstops after
    _predict_vehicles(veh, level, st, wk, accel, c0, dt, g_, b_)
    S = veh.S[level]
    wk.rail_force[:] = st.rail_force
    wk.contact[:] = st.contact_force
    Kinv = wk.Kinv[level]
    # True: the coach iterates on its re-linearised tangent. With keep_tangents a coach
    # keeps the last one from step to step at the run's step (the contact state changes
    # little over a step, so it stays a better tangent than equilibrium while a wheel
    # is on its flange); otherwise, and at the finer steps of a halved step, every step
    # starts from equilibrium.
    if level == 0:
        use = st.kept
        Kit = st.Kinv_kept
        key = speed_key(V1) + (1000.0 if V1 >= veh.contact.v_min else 0.0)
        if not veh.keep_tangents or st.scal[KEPT_KEY] != key:
            use[:] = False                 # made at another speed: start from equilibrium
            st.scal[KEPT_KEY] = key
    else:
        use = wk.use_it[level]
        Kit = wk.Kinv_it[level]
        use[:] = False
    wk.out_int[2] = 1 if use.any() else 0
    use_prev = np.zeros(n_c, np.bool_)
    redo = np.zeros(n_c, np.bool_)
    dFc = np.zeros(n_c)
    tol_N = veh.tol * veh.Q0.max()
    wr = _rolling_weight(V1, veh.contact.v_min)
    dF = np.inf
    dF_prev = np.inf
    last_tangent = 0
    relinearise = True
    omega = 1.0
    status = NOT_CONVERGED
    it = 0
    wk.out_int[1] = -1
    for it in range(1, veh.max_iter + 1):
        omega_used = omega
        _rails_under_loads(mode, mb, level, wk, n_on, c1_bridge, V1)
        contact_forces(veh, wk.q1, wk.v1, wk.d_rail, wk.v_rail, wk.psi, V1, wk, wk.F)
        for w in range(n_ws):
            if wk.status[w]:
                wk.out_int[0] = it
                wk.out_int[1] = w
                return OFF_TABLE
        _forces_on_z(veh, st, wk, n_wc, m_ws, n_zc, dt)
        _newton_update(S, Kinv, Kit, use, wk, omega)
        if not _contact_dofs_follow_z(veh, st, wk, n_wc, m_ws, c0, dt, g_):
            wk.out_int[0] = it
            return DIVERGED
        _take_forces(veh, wk, dFc, wr)
        dF = dFc.max()
        # a damped update changes the forces by omega of the full correction
        if dF < tol_N * omega_used:
            status = OK
            break
        if dF > dF_prev:
            # growing: the iterates jump across a contact-point change; damp the update
            omega = max(0.5 * omega, 1.0 / 16.0)
        else:
            omega = min(1.0, 1.5 * omega)
        if last_tangent and it == last_tangent + 1 and dF > dF_prev:
            # the re-linearised tangents made it worse (the iterate sits where a contact
            # patch emerges): back to the previous ones for the rest of the step
            for c in range(n_c):
                if redo[c]:
                    if use_prev[c]:
                        Kit[c] = wk.Kinv_prev[c]
                    use[c] = use_prev[c]
            relinearise = False
        elif relinearise and it - last_tangent >= 2 and dF > 0.5 * dF_prev:
            # not contracting: a wheel is on its flange or lifting, far from the
            # equilibrium tangent; re-linearise the contact of the coaches that have
            # not converged, at the current iterate
            for c in range(n_c):
                redo[c] = dFc[c] >= tol_N * omega_used
                if redo[c]:
                    use_prev[c] = use[c]
                    if use[c]:
                        wk.Kinv_prev[c] = Kit[c]
                    use[c] = True
            tangent_inverse(veh, level, redo, wk.q1, wk.v1, wk.d_rail, wk.v_rail, wk.psi, V1,
                            Kit)
            last_tangent = it
            st.count[TANGENT_UPDATES] += 1
        dF_prev = dF
    wk.out_int[0] = it
    wk.out_f[1] = dF
    if not _finish_vehicles(veh, level, st, wk, c0, dt, g_):
        return DIVERGED
    return status


@njit(cache=True)
def commit_vehicles(veh, st, wk, level, it, t1, s1, V1):
    """Take the iterate as the state at the end of the step (the dampers' internal
    state at the elongation it ends with)."""
    dt = veh.dts[level]
    for c in range(st.q.shape[0]):
        for d in range(veh.damp_row.shape[1]):
            _, _, ud, w_ = maxwell_step(veh.damp_par[c, d], dt, wk.z[c, veh.damp_row[c, d]],
                                        st.damper[c, d, 0], st.damper[c, d, 1])
            st.damper[c, d, 0] = ud
            st.damper[c, d, 1] = w_
    st.q[:] = wk.q1
    st.v[:] = wk.v1
    st.a[:] = wk.a1
    st.rail_force[:] = wk.rail_force
    st.contact_force[:] = wk.contact
    for w in range(st.long_force.shape[0]):
        for s_ in range(2):
            st.long_force[w, s_] = wk.wheel[w, s_, 3]
    st.scal[T] = t1
    st.scal[X_HEAD] = s1
    st.scal[V] = V1
    st.count[MAX_ITER] = max(st.count[MAX_ITER], it)
    st.count[STEPS] += 1
    st.count[ITERATIONS] += it
    st.stat[MAX_RESIDUAL] = max(st.stat[MAX_RESIDUAL], wk.out_f[1])


@njit(cache=True)
def record(veh, st, wk, sens_d, sens_a, amp, it, row, rec_tsv, rec_Q, rec_Y, rec_carbody, rec_yw,
           rec_sd, rec_sa, rec_imp, rec_it):
    """Write the step's outputs into row ``row`` of the records."""
    rec_tsv[row, 0] = st.scal[T]
    rec_tsv[row, 1] = st.scal[X_HEAD]
    rec_tsv[row, 2] = st.scal[V]
    n_ws = veh.ws_coach.size
    for w in range(n_ws):
        for s in range(2):
            rec_Q[row, w, s] = wk.wheel[w, s, 0]
            rec_Y[row, w, s] = wk.wheel[w, s, 1]
        rec_yw[row, w] = wk.qw[w, 0] - 0.5 * (wk.d[w, 0, 0] + wk.d[w, 1, 0])
    acc = st.a
    for c in range(acc.shape[0]):
        for p in range(2):
            xs = veh.carbody_x[c, p]
            rec_carbody[row, c, p, 0] = acc[c, 0] + acc[c, 4] * xs       # y'' + x psi''
            rec_carbody[row, c, p, 1] = acc[c, 1] - acc[c, 3] * xs       # z'' - x theta''
    rec_sd[row] = sens_d
    rec_sa[row] = sens_a
    rec_imp[row] = amp
    rec_it[row] = it


@njit(cache=True)
def record_row(i, every, last):
    """Row of step ``i`` in a record of every ``every``-th step and the ``last``; -1 for
    a step not recorded."""
    if i % every == 0:
        return i // every
    if i == last:
        return i // every + 1
    return -1
