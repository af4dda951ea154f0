"""Irregularity spectra and samples."""
import math

import numpy as np
import pytest

from ttb_env.track import SPECTRUM_NAMES, by_name, fra, generate, german


def test_fra_formula_in_si():
    # class 6 vertical at omega = Omega_c: S = k Av / (2 Omega_c^2) cm^2/(rad/m)
    s = fra(6)("vertical", 0.8245)
    assert s == pytest.approx(0.25 * 0.0339 / (2 * 0.8245**2) * 1e-4, rel=1e-12)
    # classes are ordered: class 1 is the roughest
    v = [fra(k).variance("vertical", 2.0, 100.0) for k in range(1, 7)]
    assert all(a > b for a, b in zip(v, v[1:]))


def test_german_high_is_rougher_than_low_and_cross_level_is_a_height():
    lo, hi = german("low"), german("high")
    assert hi.variance("vertical", 3, 150) > lo.variance("vertical", 3, 150)
    w = 0.5
    angle_psd = 4.032e-7 / 0.75**2 * 0.8246**2 * w**2 / ((w**2 + 0.0206**2) * (w**2 + 0.8246**2)
                                                          * (w**2 + 0.4380**2))
    assert lo("cross_level", w) == pytest.approx(angle_psd * 1.5**2, rel=1e-12)


def test_chinese_spectrum_is_nearly_continuous_at_its_breakpoints():
    s = by_name("chinese_ballastless")
    for comp, brk in (("vertical", (0.0187, 0.0474, 0.1533)), ("alignment", (0.0450, 0.1234)),
                      ("cross_level", (0.0258, 0.1163)), ("gauge", (0.1090, 0.2938))):
        for f in brk:
            a, b = s(comp, 2 * math.pi * f * (1 - 1e-9)), s(comp, 2 * math.pi * f * (1 + 1e-9))
            # the published fit is piecewise: its pieces meet to within a few per cent
            assert a == pytest.approx(b, rel=0.08), (comp, f)


@pytest.mark.parametrize("method", ["fft", "harmonic"])
def test_sample_variance_matches_spectrum(method):
    spec = german("low")
    std = []
    for seed in range(6):
        irr = generate(spec, 0.0, 3000.0, seed=seed, dx_m=0.5, wavelength_range_m=(3.0, 150.0),
                       n_harmonics=1000, components=("vertical",), method=method)
        std.append(irr.std("vertical"))
    target = math.sqrt(spec.variance("vertical", 3.0, 150.0))
    # ensemble mean of sample std over 3 km (20 longest wavelengths): sampling error of the
    # long waves is ~5 % per sample, ~2 % for six
    assert np.mean(std) == pytest.approx(target, rel=0.06)


def test_target_std_seed_and_rail_convention():
    spec = fra(5)
    tgt = {"vertical": 5.4e-3, "alignment": 2.8e-3, "cross_level": 1.4e-3 * 1.5}
    a = generate(spec, -50.0, 300.0, seed=7, dx_m=0.1, target_std=tgt)
    b = generate(spec, -50.0, 300.0, seed=7, dx_m=0.1, target_std=tgt)
    c = generate(spec, -50.0, 300.0, seed=8, dx_m=0.1, target_std=tgt)
    for comp, s in tgt.items():
        assert a.std(comp) == pytest.approx(s, rel=1e-12)
    np.testing.assert_array_equal(a.values["vertical"], b.values["vertical"])
    assert not np.allclose(a.values["vertical"], c.values["vertical"])
    r = a.rails()
    np.testing.assert_allclose(r["z_left"] - r["z_right"], a.values["cross_level"])
    np.testing.assert_allclose(0.5 * (r["y_left"] + r["y_right"]), a.values["alignment"])
    # slopes are the exact derivative of the tabulated values
    num = np.gradient(a.values["vertical"], a.x_m)
    assert np.abs(num - a.slopes["vertical"])[5:-5].max() < 0.02 * np.abs(a.slopes["vertical"]).max()


def test_fft_sample_has_the_spectrum_in_every_octave():
    # the FFT draw puts its harmonics on the frequency grid of twice the sample: the
    # variance of each octave of the band must be the spectrum's. Over the sample (half
    # the period) neighbouring harmonics are not orthogonal, so an octave's sample
    # variance scatters by 10-30 % per seed (most in the longest octave, ~40 harmonics);
    # the mean of eight seeds came within 1-9 % of the spectrum, 15 % leaves room for
    # other platforms' round-off only, a wrong amplitude (a factor 2 in dw, a lost
    # one-sided factor) is far outside it
    spec = german("low")
    lam = (3.0, 96.0)
    edges = [3.0, 6.0, 12.0, 24.0, 48.0, 96.0]
    got = np.zeros(len(edges) - 1)
    for seed in range(8):
        irr = generate(spec, 0.0, 2000.0, seed=seed, dx_m=0.25, wavelength_range_m=lam,
                       components=("vertical",))
        z = irr.values["vertical"]
        f = np.fft.rfftfreq(z.size, irr.dx) * 2 * math.pi
        P = np.abs(np.fft.rfft(z)) ** 2 * 2 / z.size**2
        for i in range(len(edges) - 1):
            band = (f >= 2 * math.pi / edges[i + 1]) & (f < 2 * math.pi / edges[i])
            got[i] += P[band].sum() / 8
    want = [spec.variance("vertical", edges[i], edges[i + 1]) for i in range(len(edges) - 1)]
    np.testing.assert_allclose(got, want, rtol=0.15)


def test_harmonic_method_reproduces_the_earlier_samples():
    # values of this draw computed by the code of commit d7a3a59 (harmonic synthesis
    # was the only method then): cases recorded before the engine stay reproducible
    a = generate(fra(5), -50.0, 300.0, seed=7, dx_m=0.1, method="harmonic")
    i = [0, 777, 2999]
    np.testing.assert_allclose(a.values["vertical"][i], [0.013788867023090724, -0.003684076180763805,
                                                         0.015217171783678922], rtol=1e-12)
    np.testing.assert_allclose(a.slopes["alignment"][i], [-0.002703269865591237, -0.0015855186731409602,
                                                          -0.0009948027340291252], rtol=1e-12)
    with pytest.raises(ValueError, match="method = 'spline'"):
        generate(fra(5), 0.0, 100.0, seed=0, method="spline")


def test_rail_deformation_superposition():
    irr = generate(fra(6), 0.0, 100.0, seed=0)
    x = np.linspace(0, 100, 11)
    out = irr.with_rail_deformation(x, 0.01 * np.ones(11), 0.0 * x, 0 * x, 0 * x)
    r0, r1 = irr.rails(), out.rails()
    np.testing.assert_allclose(r1["z_left"] - r0["z_left"], 0.01, atol=1e-15)
    np.testing.assert_allclose(r1["z_right"], r0["z_right"], atol=1e-15)


def test_every_named_spectrum_and_bad_input():
    for name in SPECTRUM_NAMES:
        assert by_name(name).variance("vertical", 5.0, 50.0) > 0
    with pytest.raises(ValueError, match="spectrum"):
        by_name("fra9x")
    with pytest.raises(ValueError, match="dx_m"):
        generate(fra(5), 0, 100, seed=0, dx_m=2.0)
    with pytest.raises(ValueError, match="target_std"):
        generate(fra(5), 0, 100, seed=0, target_std={"twist": 1.0})
