"""Equivalent conicity (EN 15302 integration method) against Annex E benchmarks."""
import numpy as np
import pytest

from conftest import reference_data
from ttb_env.contact import equivalent_conicity, kinematic_wavelength

# tabulated dr grids of the Annex E cases (README of the data folder)
GRIDS = {1: (-6.8, 6.8), 2: (-6.8, 6.8), 3: (-6.8, 6.8), 4: (-7.1, 7.1), 5: (-6.8, 6.8),
         6: (-6.9, 6.8)}


@pytest.mark.parametrize("case", range(1, 7))
def test_annex_e_cases_within_annex_f_tolerance(case):
    dr = np.loadtxt(reference_data("en15302", f"dr_ce_E{case}.dat"))
    ben = np.loadtxt(reference_data("en15302", f"ben_E{case}.dat"))
    lo, hi = GRIDS[case]
    y = np.linspace(lo, hi, dr.size)
    amp, upper, lower = ben[:, 0], ben[:, 2], ben[:, 3]
    g, centre = equivalent_conicity(y * 1e-3, dr * 1e-3, amp * 1e-3, return_centre=True)
    fits = ~np.isnan(g)
    # the Annex F band at every amplitude that has a result
    assert np.all(g[fits] <= upper[fits] + 1e-9) and np.all(g[fits] >= lower[fits] - 1e-9)
    # and no result is missing except where the oscillation leaves the table: for the
    # symmetric cases that is 2 y_hat beyond the table width; for E5/E6 the centre shifts
    missing = amp[~fits]
    if case <= 4:
        assert np.all(missing >= min(-lo, hi) - 1e-9)
    else:
        assert missing.min() > 5.0           # 3 mm (the reported amplitude) is inside
        assert np.abs(centre[fits]).max() > 0.2e-3
    assert fits[np.isclose(amp, 3.0)].all()


def test_cone_gives_its_conicity_at_every_amplitude():
    gamma = 0.15
    y = np.linspace(-10e-3, 10e-3, 201)
    g = equivalent_conicity(y, 2 * gamma * y, np.array([1e-3, 3e-3, 6e-3]))
    np.testing.assert_allclose(g, gamma, rtol=1e-9)


def test_result_independent_of_e0_r0_and_klingel_wavelength():
    # tan(gamma_e) = e0 r0 (2 pi/lambda)^2 with lambda ~ sqrt(e0 r0): the pair cancels,
    # so the function takes none; the wavelength itself does depend on them
    lam = kinematic_wavelength(0.05, 0.75, 0.46)
    assert lam == pytest.approx(2 * np.pi * np.sqrt(0.75 * 0.46 / 0.05))
    with pytest.raises(ValueError):
        kinematic_wavelength(0.0, 0.75, 0.46)


def test_bad_input():
    with pytest.raises(ValueError, match="increasing"):
        equivalent_conicity([0, 2, 1], [0, 1, 2], 1e-3)
    with pytest.raises(ValueError, match="amplitude"):
        equivalent_conicity([0, 1, 2], [0, 1, 2], -1e-3)
