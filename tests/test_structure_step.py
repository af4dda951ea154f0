"""One physics, two structure operators: the full order and the reduced structure with
every mode kept are the same linear system in other coordinates, so a coupled run on
each must agree to round-off, with the vessel impact and the deck's longitudinal
wheel-rail loads on.

Both runs converge every step to 1e-11 Q0 (so the iteration's stopping point cannot
differ between them by more than that) and the 2-coach train brakes while the barge
hits pier 3. What remains is round-off through the modal transformation and two
factorisations of the 443-dof system (measured: 1.4e-9 of the range of Q, 7e-11 of Y,
4e-9 of the deck and pier displacements): the comparison allows 1e-8 of each
history's range. A wrong term in either operator's step (the impact's static residual,
the longitudinal loads on the deck, the convective rail velocity) is orders above it.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.linalg as la

from rom.modal import ModalBasis, dominant_directions
from rom.reduced import ReducedStructure
from ttb_env.scenario import load
from ttb_env.simulation import compile_bridge, excitation_for, impact_loads, rail_offsets
from ttb_env.solver import FullOrderStructure, build_model, initial_state, step
from ttb_env.contact import named_table
from ttb_env.vehicle import build_train

COARSE = ["bridge.deck.element_length_m=10.0", "bridge.pier.element_length_m=10.0",
          "train.n_coaches=2", "event.type='barge'", "event.peak_force_MN=40",
          "event.start_time_s=0.05", "event.trigger='time'", "solver.coupling_tol=1e-11"]


def _all_modes(full: FullOrderStructure) -> ReducedStructure:
    fe = full.fe
    w, v = la.eigh(fe.K.toarray(), fe.M.toarray())
    v = v / np.sqrt(np.einsum("ij,ij->j", v, fe.M @ v))
    R = np.column_stack([fe.influence_vector(d) for d in range(3)])
    eff = (v.T @ (fe.M @ R)) ** 2
    total = np.einsum("ij,ij->j", R, fe.M @ R)
    basis = ModalBasis(frequencies_hz=np.sqrt(np.maximum(w, 0.0)) / (2 * np.pi), shapes=v,
                       effective_mass_kg=eff, effective_mass_fraction=eff / total,
                       dominant=dominant_directions(fe, v), cutoff_hz=None)
    return ReducedStructure(full, basis, static_correction=True)


def test_full_order_equals_the_reduced_structure_with_every_mode():
    s = load("sea-bridge-ship-impact", COARSE)
    cb = compile_bridge(s, "full")
    full = cb.structure
    reduced = _all_modes(full)
    assert reduced.n == full.n
    train = build_train(s.train.consist, s.train.n_coaches)
    table = named_table(s.contact.profile, r0=train.coaches[0].params.wheel_radius)
    out = {}
    for name, op in (("full", full), ("reduced", reduced)):
        cb_op = replace(cb, structure=op)
        model = build_model(train, table, op, cb.sensors, s.solver.dt_s,
                            rail_offsets=rail_offsets(s), impact=impact_loads(cb_op),
                            mu=s.contact.friction, tol=s.solver.coupling_tol,
                            contact_damping=s.contact.normal_damping_Ns_m,
                            deck_longitudinal_loads=True)
        assert model.kind == op.kind
        ex = excitation_for(s, model, start_x_m=60.0)
        st = initial_state(model, s.train.speed_m_s, 60.0)
        Q, Y, sd, imp = [], [], [], []
        for _ in range(150):
            r = step(model, ex, st, 2, accel=-0.8)
            Q.append(r.Q[0].copy())
            Y.append(r.Y[0].copy())
            sd.append(r.sensor_disp[0].copy())
            imp.append(r.impact_N[0])
        d = st.diagnostics
        assert d.unconverged_steps == 0
        out[name] = dict(Q=np.array(Q), Y=np.array(Y), sd=np.array(sd), imp=np.array(imp),
                         long=np.abs(st.arrays.long_force).max())
    f, r = out["full"], out["reduced"]
    assert f["imp"].max() > 1e6 and f["long"] > 1e3      # the impact and braking act
    for k in ("Q", "Y", "sd"):
        scale = np.ptp(f[k]) + np.abs(f[k]).max() * 1e-3
        np.testing.assert_allclose(r[k], f[k], rtol=0, atol=1e-8 * scale, err_msg=k)
