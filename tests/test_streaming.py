"""Streaming indices: causal processing and running maxima per block of steps."""
import numpy as np
import pytest

from ttb_env.safety import Limits, train_summary
from ttb_env.safety.streaming import StreamingIndices, _TrailingMean
from ttb_env.scenario import load
from ttb_env.simulation import compile_train
from ttb_env.solver import simulate


def test_trailing_mean_is_over_distance_at_any_speed_and_holds_at_standstill():
    # speed 10 m/s, then standing for 1 s, then 40 m/s; v(d) = d: the mean over the
    # last 2 m of the distance-weighted samples is d - 1 up to the step's own length
    dt = 1e-3
    V = np.r_[np.full(1000, 10.0), np.zeros(1000), np.full(1000, 40.0)]
    d = np.cumsum(V * dt)
    m = _TrailingMean(2.0, ())(d, d.copy())
    ok = d > 2.5
    err = np.abs(m[ok] - (d[ok] - 1.0))
    assert err.max() <= 0.5 * 40.0 * dt + 1e-9          # half a step at the highest speed
    stand = slice(1000, 2000)
    assert np.ptp(m[stand]) == 0.0                       # nothing travelled, nothing new


def test_blocks_of_any_size_give_the_same_indices():
    rng = np.random.default_rng(0)
    n, n_ws, n_c = 900, 4, 1
    x = np.cumsum(np.full(n, 0.04)) - 5.0
    Q = 8e4 * (1 + 0.1 * rng.standard_normal((n, n_ws, 2)))
    Y = 1e4 * rng.standard_normal((n, n_ws, 2))
    cb = rng.standard_normal((n, n_c, 2, 2))
    out = []
    for block in (1, 7, 100, n):
        s = StreamingIndices(np.full(n_ws, 8e4), np.array([0.0, -2.5, -17.5, -20.0]),
                             np.array([[-3.0, -17.0]]), 30.0, 1e-3)
        for i in range(0, n, block):
            s.update(x[i:i + block], Q[i:i + block], Y[i:i + block], cb[i:i + block])
        out.append(s.maxima)
    for o in out[1:]:
        for k in ("max_derailment_coefficient", "max_unloading_ratio", "max_lateral_axle_force_N"):
            assert o[k] == pytest.approx(out[0][k], rel=1e-10)
        for k in ("lateral", "vertical"):
            assert o["max_carbody_acc_m_s2"][k] == pytest.approx(out[0]["max_carbody_acc_m_s2"][k],
                                                                 rel=1e-10)


@pytest.fixture(scope="module")
def crossing():
    s = load("sea-bridge-ship-impact", ["train.n_coaches=2", "event.peak_force_MN=25"])
    cb, model, ex, st, n = compile_train(s)
    return s, model, simulate(model, ex, st, n)


def _streamed(s, model, res):
    si = StreamingIndices(model.Q0, model.veh.ws_offsets, res.carbody_offsets, s.bridge.length_m,
                          s.solver.dt_s)
    for i in range(0, res.time_s.size, 100):                  # the environment's 0.1 s
        sl = slice(i, i + 100)
        si.update(res.head_x_m[sl], res.Q[sl], res.Y[sl], res.carbody_acc[sl])
    return si.maxima


def test_streaming_wheel_indices_agree_with_the_offline_processing_at_constant_speed(crossing):
    # 2 coaches under a 25 MN barge, fed 0.1 s at a time. The causal low-pass has the
    # zero-phase filter's magnitude, and the trailing 2 m mean equals the centred one
    # shifted by a metre, so only the filter delay (a few ms) and the phase distortion
    # of a peak separate them: measured +1.0 % (Y/Q), -0.5 % (dQ/Q0), -0.2 % (H); 3 %
    # bounds that with room for other seeds, far below a missing filter (raw Y/Q is 1.5
    # times the processed one here, on case A's new-0.05 pair; several times where the
    # coaches used to hunt into their flanges)
    s, model, res = crossing
    off = train_summary(res, Limits(), "en14363")
    m = _streamed(s, model, res)
    for k in ("max_derailment_coefficient", "max_unloading_ratio", "max_lateral_axle_force_N"):
        assert m[k] == pytest.approx(off[k], rel=0.03), k
    assert off["raw"]["max_derailment_coefficient"] > 1.3 * off["max_derailment_coefficient"]


def test_streaming_carbody_acceleration_is_the_causal_band_pass(crossing):
    # the 0.4-10 Hz band-pass has a long group delay near 0.4 Hz: on the impact
    # transient a causal filter and the zero-phase one of a whole record give different
    # peaks (here 2.23 against 2.93 m/s^2 lateral, -24 %; -4 % vertical). The streaming
    # value must be exactly the causal filter run over the whole record
    from scipy.signal import butter, sosfilt
    s, model, res = crossing
    m = _streamed(s, model, res)
    bp = butter(4, [0.4, 10.0], btype="band", fs=1.0 / s.solver.dt_s, output="sos")
    two = np.vstack([bp, bp])
    a = res.carbody_acc
    # the streaming filter starts from its steady state for the first sample
    from scipy.signal import sosfilt_zi
    zi = sosfilt_zi(two)[:, :, None, None, None] * a[:1]
    f = sosfilt(two, a, axis=0, zi=zi)[0]
    on = res.carbody_on_bridge(0.0)
    for j, k in enumerate(("lateral", "vertical")):
        want = np.abs(np.where(on, f[..., j], 0.0)).max()
        assert m["max_carbody_acc_m_s2"][k] == pytest.approx(want, rel=1e-9)
