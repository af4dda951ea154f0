"""Random track irregularity samples and their superposition with rail deformation.

Components and the rail convention used throughout the toolkit (left rail at +y):

    z_left  = vertical + cross_level / 2      y_left  = alignment + gauge / 2
    z_right = vertical - cross_level / 2      y_right = alignment - gauge / 2

so ``cross_level`` is the height of the left rail over the right one and ``gauge`` the
widening of the track (m).

Samples are sums of harmonics,
``z(x) = sum_k sqrt(2 S(w_k) dw) cos(w_k x + phi_k)`` with ``S`` one-sided over the band
``[2 pi/lam_max, 2 pi/lam_min]`` and ``phi_k`` uniform in [0, 2 pi), drawn per component
from independent streams of one seed, in one of two ways:

- ``method="fft"`` (default): ``w_k`` are the frequencies ``2 pi k / P`` of a period
  ``P`` at least twice the sample (so it never repeats within it) and the sum is one
  inverse FFT for the values and one for the exact derivatives: milliseconds per seed;
- ``method="harmonic"``: the band split into ``n_harmonics`` equal bins, ``w_k`` drawn
  uniformly inside its bin, the sum evaluated directly (seconds per seed; the samples
  made before the engine, commit d7a3a59 and earlier).

Both have the spectrum's variance in the band. Values and exact x-derivatives are
tabulated on a fine grid; wheel inputs interpolate them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .spectra import COMPONENTS, Spectrum


@dataclass(frozen=True)
class TrackIrregularity:
    """Irregularity components on a uniform grid ``x_m`` (m), with x-derivatives."""

    x_m: np.ndarray
    values: dict[str, np.ndarray]
    slopes: dict[str, np.ndarray]

    @property
    def dx(self) -> float:
        return float(self.x_m[1] - self.x_m[0])

    def std(self, component: str) -> float:
        return float(np.std(self.values[component]))

    def rails(self) -> dict[str, np.ndarray]:
        """``z_left, z_right, y_left, y_right`` (m) and their x-slopes (``dz_left`` ...)."""
        v, s = self.values, self.slopes
        out = {}
        for src, tag in ((v, ""), (s, "d")):
            out[f"{tag}z_left"] = src["vertical"] + 0.5 * src["cross_level"]
            out[f"{tag}z_right"] = src["vertical"] - 0.5 * src["cross_level"]
            out[f"{tag}y_left"] = src["alignment"] + 0.5 * src["gauge"]
            out[f"{tag}y_right"] = src["alignment"] - 0.5 * src["gauge"]
        return out

    def at(self, component: str, x) -> np.ndarray:
        """Linear interpolation of a component at positions ``x`` (m); zero outside."""
        return np.interp(x, self.x_m, self.values[component], left=0.0, right=0.0)

    def with_rail_deformation(self, x_m, vertical_left, vertical_right, lateral_left,
                              lateral_right) -> "TrackIrregularity":
        """Add a deterministic rail deformation (e.g. the thermal deformation of the
        deck, :class:`ttb_env.events.RailProfiles`) given at ``x_m``; outside ``x_m`` it
        is taken as zero."""
        add = {
            "vertical": 0.5 * (np.asarray(vertical_left) + vertical_right),
            "cross_level": np.asarray(vertical_left) - vertical_right,
            "alignment": 0.5 * (np.asarray(lateral_left) + lateral_right),
            "gauge": np.asarray(lateral_left) - lateral_right,
        }
        vals, slopes = dict(self.values), dict(self.slopes)
        for c, arr in add.items():
            extra = np.interp(self.x_m, x_m, arr, left=0.0, right=0.0)
            vals[c] = vals[c] + extra
            slopes[c] = slopes[c] + np.gradient(extra, self.x_m)
        return replace(self, values=vals, slopes=slopes)


def _harmonic_sum(x, amp, w, phi, chunk: int = 256):
    val = np.zeros_like(x)
    der = np.zeros_like(x)
    for i in range(0, w.size, chunk):
        arg = np.outer(x, w[i:i + chunk]) + phi[i:i + chunk]
        val += np.cos(arg) @ amp[i:i + chunk]
        der -= np.sin(arg) @ (amp[i:i + chunk] * w[i:i + chunk])
    return val, der


def _fft_sum(n: int, dx: float, spectrum: Spectrum, comp: str, w_lo: float, w_hi: float,
             rng: np.random.Generator):
    """Values and x-derivatives at ``x = dx * arange(n)`` of harmonics on the frequency
    grid of a period of at least ``2 n dx`` (a power of two in samples)."""
    n_fft = 1 << int(math.ceil(math.log2(2 * n)))
    dw = 2 * math.pi / (n_fft * dx)
    k = np.arange(int(math.ceil(w_lo / dw)), int(math.floor(w_hi / dw)) + 1)
    k = k[(k > 0) & (k < n_fft // 2)]
    if k.size < 10:
        raise ValueError(f"sample of {n * dx:g} m resolves only {k.size} harmonics in the band "
                         "(give a longer sample or a wider wavelength range)")
    w = k * dw
    phi = 2 * math.pi * rng.random(k.size)
    c = np.zeros(n_fft, complex)
    c[k] = np.sqrt(2.0 * spectrum(comp, w) * dw) * np.exp(1j * phi)
    val = np.fft.ifft(c).real[:n] * n_fft
    c[k] *= 1j * w
    der = np.fft.ifft(c).real[:n] * n_fft
    return val, der


METHODS = ("fft", "harmonic")


def generate(spectrum: Spectrum, x_start_m: float, length_m: float, *, seed: int,
             dx_m: float = 0.05, wavelength_range_m: tuple[float, float] | None = None,
             n_harmonics: int = 1000, target_std: dict[str, float] | None = None,
             components=COMPONENTS, method: str = "fft") -> TrackIrregularity:
    """Draw an irregularity sample.

    Parameters
    ----------
    spectrum : Spectrum
        See :mod:`ttb_env.track.spectra`.
    x_start_m, length_m : float, m
        Stretch of line covered.
    seed : int
        Seed of the draw; components use independent child streams of it.
    dx_m : float, m
        Tabulation step (default 0.05 m, a twentieth of the shortest default wavelength).
    wavelength_range_m : (float, float), optional
        (lam_min, lam_max) in m; defaults to the spectrum's validity band.
    n_harmonics : int
        Harmonics per component (>= 100; ``method="harmonic"`` only).
    target_std : dict, optional
        component -> standard deviation (m) the sample is scaled to (e.g. case A:
        ``{"vertical": 5.4e-3, "alignment": 2.8e-3, "cross_level": 1.4e-3 * 1.5}``).
    method : {"fft", "harmonic"}
        Synthesis (see the module docstring).
    """
    if method not in METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(METHODS)}")
    lam_min, lam_max = wavelength_range_m or spectrum.wavelength_range_m
    if not 0 < lam_min < lam_max:
        raise ValueError(f"wavelength range ({lam_min}, {lam_max}) m: need 0 < min < max")
    if length_m <= 0 or dx_m <= 0 or dx_m > lam_min / 4:
        raise ValueError(f"length_m = {length_m} must be > 0 and dx_m = {dx_m} in (0, "
                         f"lam_min/4 = {lam_min / 4:g}] m")
    if n_harmonics < 100:
        raise ValueError(f"n_harmonics = {n_harmonics}: must be >= 100")
    unknown = set(target_std or {}) - set(COMPONENTS)
    if unknown:
        raise ValueError(f"target_std: unknown component {sorted(unknown)[0]!r}; "
                         f"components are {', '.join(COMPONENTS)}")
    n = int(math.floor(length_m / dx_m + 1e-9)) + 1
    x = x_start_m + dx_m * np.arange(n)
    w_lo, w_hi = 2 * math.pi / lam_max, 2 * math.pi / lam_min
    dw = (w_hi - w_lo) / n_harmonics
    streams = np.random.SeedSequence(seed).spawn(len(COMPONENTS))
    values, slopes = {}, {}
    for comp, ss in zip(COMPONENTS, streams):
        if comp not in components:
            values[comp] = np.zeros(n)
            slopes[comp] = np.zeros(n)
            continue
        rng = np.random.default_rng(ss)
        if method == "fft":
            val, der = _fft_sum(n, dx_m, spectrum, comp, w_lo, w_hi, rng)
        else:
            w = w_lo + dw * (np.arange(n_harmonics) + rng.random(n_harmonics))
            phi = 2 * math.pi * rng.random(n_harmonics)
            amp = np.sqrt(2.0 * spectrum(comp, w) * dw)
            val, der = _harmonic_sum(x - x_start_m, amp, w, phi)
        if target_std and comp in target_std:
            scale = target_std[comp] / np.std(val)
            val, der = val * scale, der * scale
        values[comp], slopes[comp] = val, der
    return TrackIrregularity(x, values, slopes)
