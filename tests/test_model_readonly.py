"""The coupled Model is read-only: it depends on the scenario's model fields only, one
model serves any number of states, and it pickles.

``EXCITATION_FIELDS`` names the scenario keys a run reads through its excitation,
initial state or post-processing only. Changing any one of them must leave the Model's
fingerprint (a SHA-256 of every array a run reads) unchanged; the slow test checks the
converse on case A: every other key that the case-A model can read changes it.
"""
from __future__ import annotations

import dataclasses
import math
import pickle
import typing

import numpy as np
import pytest

from ttb_env.events.kinds import THERMAL_FIELDS
from ttb_env.scenario import Scenario, ScenarioError, choices_of, load, schema_rows
from ttb_env.simulation import EXCITATION_FIELDS, build_train_model, excitation_for
from ttb_env.solver import initial_state, step
from ttb_env.solver.model import fingerprint

CASE_A = "sea-bridge-ship-impact"
ONE = ["train.n_coaches=1"]


def _field(key: str):
    """The dataclass field of a dotted scenario key and its type."""
    cls, f, tp = Scenario, None, None
    for part in key.split("."):
        hints = typing.get_type_hints(cls)
        f = next(x for x in dataclasses.fields(cls) if x.name == part)
        tp = cls = hints[part]
    return f, tp


def _value(s: Scenario, key: str):
    v = s
    for part in key.split("."):
        v = getattr(v, part)
    return v


def _literal(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_literal(x) for x in v) + "]"
    return repr(v)


def _candidates(s: Scenario, key: str) -> list:
    """Other valid-looking values of ``key`` in ``s`` (tried in order)."""
    f, tp = _field(key)
    v = _value(s, key)
    m = f.metadata
    if typing.get_origin(tp) in (list, tuple):
        v = list(v)
        if v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            return [[v[0] * 1.1 + 0.01] + v[1:]]      # same length, first entry moved
        return [v[:-1]] if len(v) > 1 else []
    if choices_of(m):
        # contact.profile = 'train' names the consist's own pair: for case A (new-0.05)
        # the same pair, not another value
        return [c for c in choices_of(m) if c != v
                and not (key == "contact.profile" and c == "train")]
    if tp is bool:
        return [not v]
    if tp is str:
        return [v + "-changed"]
    lo, hi = m.get("lo"), m.get("hi")
    out = []
    for c in ((v + 1, v - 1) if tp is int else
              (v * 1.1 + 0.01, v * 0.9 - 0.01, 0.5 * v,
               (lo or 0.0) + 0.5 * ((hi or 2 * v + 1) - (lo or 0.0)))):
        if (lo is None or c >= lo) and (hi is None or c <= hi) and c != v:
            out.append(int(c) if tp is int else float(c))
    return out


def _changed(base: str, overrides: list[str], key: str) -> Scenario | None:
    """The scenario with ``key`` changed to the first candidate that validates."""
    s = load(base, overrides)
    for c in _candidates(s, key):
        try:
            return load(base, overrides + [f"{key}={_literal(c)}"])
        except ScenarioError:
            continue
    return None


def _keys(block: str, name: str) -> list[str]:
    """The leaf keys under an EXCITATION_FIELDS entry (lists of tables left out)."""
    prefix = f"{block}.{name}" if block else name
    return [r["key"] for r in schema_rows()
            if (r["key"] == prefix or r["key"].startswith(prefix + ".")) and "[]" not in r["key"]]


def _excitation_keys() -> list[str]:
    return [k for block, names in EXCITATION_FIELDS.items() for n in names for k in _keys(block, n)]


THERMAL = ["event.type='thermal'", "event.delta_T_degC=20.0"]


@pytest.mark.parametrize("key", _excitation_keys())
def test_an_excitation_field_leaves_the_model_unchanged(key):
    # the thermal keys on a thermal event (where they act), the others on the barge
    base = THERMAL if key.startswith("event.") and key.split(".")[1] in THERMAL_FIELDS \
        else ["event.type='barge'"]
    s0 = load(CASE_A, ONE + base)
    s1 = _changed(CASE_A, ONE + base, key)
    if s1 is None:
        # event.tower_face_delta_T_degC, tower/cable_extra_degC: case A has no towers or
        # cables, so the schema refuses any other value
        pytest.skip(f"{key}: the schema refuses any other value on case A")
    assert _value(s1, key) != _value(s0, key)
    assert fingerprint(build_train_model(s1)[1]) == fingerprint(build_train_model(s0)[1])


def test_a_thermal_event_is_an_excitation_term_on_the_model_of_no_event():
    # the rail deformation of a thermal state lives in the excitation: the model built
    # for the thermal scenario is the one of no event at all
    s_none = load(CASE_A, ONE + ["event.type='none'"])
    s_th = load(CASE_A, ONE + THERMAL)
    cb, m = build_train_model(s_th)
    assert fingerprint(m) == fingerprint(build_train_model(s_none)[1])
    ex = excitation_for(s_th, m, bridge=cb)
    (term,) = ex.rail_terms
    assert term.scale == 1.0 and np.abs(term.values[:, :, 1]).max() > 1e-3
    with pytest.raises(ValueError, match="bridge="):
        excitation_for(s_th, m)


def test_one_model_serves_interleaved_states_and_pickles():
    # two runs stepped alternately on one model give what each gives alone: nothing of
    # a run is kept in the model. A pickled model has the same fingerprint and steps
    # bit for bit as the original
    s = load(CASE_A, ONE + ["event.type='barge'", "event.start_time_s=0.05"])
    cb, m = build_train_model(s)
    ex = excitation_for(s, m, bridge=cb, start_x_m=60.0)
    ex2 = excitation_for(dataclasses.replace(s, seed=7), m, bridge=cb, start_x_m=75.0)
    a, b = initial_state(m, 40.0, 60.0), initial_state(m, 30.0, 75.0)
    qa, qb = [], []
    for _ in range(6):
        qa.append(step(m, ex, a, 25).Q[0].copy())
        qb.append(step(m, ex2, b, 25).Q[0].copy())
    alone = initial_state(m, 30.0, 75.0)
    for k in range(6):
        np.testing.assert_array_equal(step(m, ex2, alone, 25).Q[0], qb[k])
    m2 = pickle.loads(pickle.dumps(m))
    assert fingerprint(m2) == fingerprint(m)
    again = initial_state(m2, 40.0, 60.0)
    for k in range(6):
        np.testing.assert_array_equal(step(m2, ex, again, 25).Q[0], qa[k])


# keys the case-A model does not read because case A does not use what they configure
# (another bridge type's block, the thermal event's beam-end zone, the bridge-only
# run), each with the reason; every other model key must change the model
NOT_READ_BY_CASE_A = {
    "bridge.rigid_frame": "case A is a continuous girder (bridge.type), not a rigid frame",
    "bridge.cable_stayed": "case A has no cables or towers",
    "bridge.deck.truss": "case A's deck is a box girder spine",
    "track.beam_end": "the beam-end zone serves thermal rail profiles (bridge-only runs)",
    "event.pier": "the model holds the unit loads of every pier; the excitation picks one",
    "event.force_kN": "the moving force is a bridge-only event",
    "event.speed_kmh": "the moving force is a bridge-only event",
    "bridge.type": "another bridge type needs its own block (and builds another bridge)",
    "solver.kind": "built with the scenario's own kind; the full order is checked elsewhere",
    "bridge.damping.f1_hz": "case A sets its Rayleigh damping by coefficients",
    "bridge.damping.f2_hz": "case A sets its Rayleigh damping by coefficients",
    "bridge.damping.zeta1": "case A sets its Rayleigh damping by coefficients",
    "bridge.damping.zeta2": "case A sets its Rayleigh damping by coefficients",
    "track.support": "case A's rails are rigid (track.support.model)",
    # read by the thermal state only (an excitation term), but kept in model_key: a
    # campaign over them rebuilds a model it could share, which costs time, not results
    "bridge.deck.depth_m": "the deck's thermal gradient only (case A's sections are given)",
    "bridge.deck.width_m": "the deck's thermal gradient only (case A's sections are given)",
    "bridge.pier.depth_m": "the pier's thermal gradient only (case A's sections are given)",
    "bridge.pier.width_m": "the pier's thermal gradient only (case A's sections are given)",
    "bridge.deck.alpha_T_1_degC": "the thermal state only",
    "bridge.abutment_heights_m": "the pier rule's thermal rise at the abutments only",
    "bridge.pier.alpha_T_1_degC": "the thermal state only",
}


@pytest.mark.slow
def test_every_other_key_changes_the_case_a_model():
    base = ONE + ["event.type='barge'"]
    ref = fingerprint(build_train_model(load(CASE_A, base))[1])
    excitation = set(_excitation_keys())
    silent, compared = [], 0
    for row in schema_rows():
        key = row["key"]
        if key in excitation or "[]" in key or key == "event.type":
            continue
        if any(key == p or key.startswith(p + ".") for p in NOT_READ_BY_CASE_A):
            continue
        s1 = _changed(CASE_A, base, key)
        if s1 is None:
            continue
        try:
            changed = fingerprint(build_train_model(s1)[1])
        except (ScenarioError, ValueError, RuntimeError):
            continue                  # the changed value gives no model (a mechanism)
        compared += 1
        if changed == ref:
            silent.append(key)
    print(f"{compared} model keys compared")
    assert compared >= 45              # case A's bridge, train, contact and solver keys
    assert not silent, f"keys that do not change the model but are not EXCITATION_FIELDS: {silent}"
