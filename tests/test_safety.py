"""Runability indices on signals with known answers."""
import math

import numpy as np
import pytest

from ttb_env.safety import (Limits, derailment_coefficient, lowpass, sliding_mean, sperling,
                            sperling_weighting, unloading_ratio)


def test_derailment_and_unloading():
    Q0 = 80e3
    Q = np.array([80e3, 40e3, 4e3, -1.0])
    Y = np.array([8e3, 20e3, 4e3, 0.0])
    yq = derailment_coefficient(Y, Q, Q0)
    assert yq[:2] == pytest.approx([0.1, 0.5])
    assert np.isnan(yq[2]) and np.isnan(yq[3])       # unloaded: reported by dQ/Q0 instead
    assert unloading_ratio(Q, Q0) == pytest.approx([0.0, 0.5, 0.95, 1.0 + 1 / Q0])


def test_prudhomme_limit():
    # P0 = 2 Q0 = 160 kN: 10 + 160/3 kN
    assert Limits().lateral_axle_force_N(80e3) == pytest.approx((10 + 160 / 3) * 1e3)
    assert Limits(axle_force_alpha=0.85).lateral_axle_force_N(80e3) == pytest.approx(
        0.85 * (10 + 160 / 3) * 1e3)


@pytest.mark.parametrize("direction,f", [("vertical", 2.0), ("vertical", 10.0), ("lateral", 1.5)])
def test_sperling_of_a_sine(direction, f):
    fs, T, A = 200.0, 20.0, 0.3                          # m/s^2; 20 s: bins 0.05 Hz apart
    t = np.arange(0, T, 1 / fs)
    W = sperling(A * np.sin(2 * math.pi * f * t), fs, direction)
    a_cm = A * 100
    exact = 0.896 * (a_cm**3 * float(sperling_weighting(f, direction)) / f) ** 0.1
    assert W == pytest.approx(exact, rel=1e-6)


def test_weighting_is_continuous_at_its_breaks():
    assert sperling_weighting(5.9 - 1e-9, "vertical") == pytest.approx(
        sperling_weighting(5.9 + 1e-9, "vertical"), rel=0.02)
    with pytest.raises(ValueError):
        sperling_weighting(1.0, "diagonal")


def test_sliding_mean_and_lowpass():
    x = np.arange(0, 100, 0.05)
    sig = np.where((x > 40) & (x < 40.5), 1.0, 0.0)      # a 0.5 m spike
    sm = sliding_mean(sig[:, None], x, 2.0)[:, 0]
    assert sm.max() == pytest.approx(sig.sum() * 0.05 / 2.0, rel=1e-9)   # spike length / 2 m
    assert sm.sum() == pytest.approx(sig.sum(), rel=1e-9)
    fs = 1000.0
    t = np.arange(0, 2, 1 / fs)
    lo = lowpass(np.sin(2 * math.pi * 2 * t) + np.sin(2 * math.pi * 200 * t), fs, 20.0)
    np.testing.assert_allclose(lo[200:-200], np.sin(2 * math.pi * 2 * t)[200:-200], atol=1e-3)
