"""Wheel-rail profile pairs as data (``contact.profile`` and the ``contact.*`` keys of a
scenario) and their cached contact tables.

A pair (:class:`ProfilePair`) is a wheel (``S1002``, ``S1002-worn``, ``LMA``, ``S1002CN``
or a profile file), a rail (``60E1``, ``60N`` or a file), the rail inclination, the track
gauge and the wheelset's back-to-back distance. The named pairs are entries of
:data:`ttb_env.registry.PROFILE_PAIRS`; a scenario may name one and change any of its parts
(``contact.wheel_file``, ``contact.rail_file``, ``contact.rail_inclination``,
``contact.gauge_mm``, ``contact.back_to_back_mm``).

| name | wheel | rail | gauge | back-to-back | tan(gamma_e), 3 mm | flange contact | case |
|---|---|---|---|---|---|---|---|
| ``new`` | S1002 | 60E1, 1:20 | 1435 mm | 1360 mm | 0.0094 | 6.38 mm | A new (study: ~0.05, below) |
| ``worn`` | S1002 hollow-worn (:func:`worn_wheel`) | 60E1, 1:40 | 1440.3 mm | 1360 mm | 0.150 | 8.48 mm | A worn, on A's track (new-0.05's) |
| ``mbench`` | S1002 | 60E1, 1:40 | 1435 mm | 1360 mm | 0.18 | 6.26 mm | Manchester benchmark |
| ``new-0.05`` | S1002 | 60E1, 1:40 | 1440.3 mm | 1360 mm | 0.051 | 8.90 mm | A new, calibrated to the study's 0.05 (below) |
| ``lma-60n`` | LMA | 60N, 1:40 | 1435 mm | 1353 mm | 0.029 | 9.62 mm | Chinese high-speed (CRH2, CRH380A, CR400AF), new wheels |
| ``s1002cn-60n`` | S1002CN | 60N, 1:40 | 1435 mm | 1353 mm | 0.023 | 10.08 mm | Chinese high-speed (CRH3C, CRH380B), new wheels |

Gauge measured 14 mm below the top of rail (EN 13848-1), 16 mm for 60N (Chinese
practice), flange-back (back-to-back) distance per EN 13260, 1353 mm (TB/T practice) on
the Chinese pairs, nominal wheel radius 0.46 m unless given. All are the nominal values,
except ``new-0.05``, whose gauge is calibrated (the last paragraph), and ``worn``, which
runs on that same track (its band slope calibrated to 0.15, ``scripts/
calibrate_worn_pair.py``). ``tan(gamma_e)`` is
EN 15302's equivalent conicity (:meth:`ContactTable.conicity`), the flange contact the
smallest lateral displacement with a contact angle above 1 rad
(:meth:`ContactTable.flange_contact_onset`), both on the full table (2e-5 m steps).

The Chinese pairs (``../shared/reference/chinese-network.md``): LMA and 60N built from
their arc definitions (:mod:`ttb_env.contact.chinese_profiles`); S1002CN is the S1002
shape on the Chinese wheelset (1353 mm back-to-back, rolling circle 70 mm from the back
face). Their conicity from 1 to 4 mm: 0.026 / 0.026 / 0.029 / 0.032 (LMA) and 0.020 /
0.021 / 0.023 / 0.025 (S1002CN), the low conicity of new wheels on 60N.

**Why ``new`` is not calibrated to the study's 0.05 (issue 7).** The vessel-collision
case study gives "about 0.05" for its new S1002 / UIC60 1:20 pair (and ~0.15 worn). The
bundled profiles are the published ones (S1002 within 1 um of the Manchester-benchmark
wheel file's tread; the 60E1 head within 0.05 mm of the EN 13674-1 drawing: R300 / R80 /
R13 ending at 20.456 / 52.053 / 72.0 mm widths, 1:20 flank; both checked in
``tests/test_contact_geometry.py``), and the pair at
1:40 gives the known 0.18. At 1:20 the canted head's crown lies on its R80 arc, 11.7 mm
to the field side of the head centre, so a centred wheelset touches S1002 13.5 mm outside
the tape circle: the flattest part of S1002 (slope 0.0087 at 14 mm, against 0.034 at the
tape circle). The contact rolls along that flat band, so ``tan(gamma_e)`` is the local
slope, 0.009 to 0.010 from 1 to 4 mm, and it hardly moves with the assumed values: one
millimetre of gauge or of back-to-back shifts the contact 0.5 mm on the wheel, and the
slope only reaches 0.05 15 to 18 mm away (y = -4.6 or +28.7 mm). A sweep over the
standard ranges (EN 13260 back-to-back 1357 to 1363 mm; gauge 1432 to 1440 mm, wider
than the 1435 to 1437 mm new track is laid and measured at) gives 0.0091 to 0.0118 at
3 mm wherever the 3 mm oscillation stays on the tread, for example 0.0094 at 1435/1360,
0.0091 at 1437/1360, 0.0092 at 1437/1357, 0.0105 at 1435/1363. Only at the tightest corner,
G = 1432 mm with 1363 mm, does the 3 mm oscillation reach the gauge corner (flange contact
from 3.0 mm) and the value jumps, 0.03 to 0.05 depending on the table step: a flange
contact artefact at a limit value, not a tread conicity, so it is not used. Conclusion:
0.05 +- 0.01 cannot be reached with standard-conform gauge and back-to-back values (the
paper does not say how its value was obtained: measured or ground profiles, or another
method, would explain it). (The earlier ``worn``, tuned on this 1:20 track, was very
sensitive to the gauge: 0.124 at 1437 mm, 0.093 at 1438 mm; issue 31 moved it onto case
A's 1:40 track, next paragraph.)

**The calibrated pair ``new-0.05`` (issue 22).** The 1:20 conclusion stands. At 1:40 the
pair gives 0.18 at 1435 / 1360 mm and falls as the gauge widens: the centred contact
moves from the tread's steeper part near the flange root to its flat band. It passes 0.05
at a gauge of 1440.3 mm. That is inside EN 13848-5's range for the 1435 mm design gauge,
though 5 mm wider than new track is laid. At 1:30 it would pass at 1436.3 mm, but 1:30 is
not a standard cant for 60E1. The conicity depends on the gauge minus the back-to-back
only, so the back-to-back stays at its nominal 1360 mm.

The flank is steep: 0.055 at 0.1 mm narrower, 0.044 at 0.1 mm wider. The pair reproduces
the study's number; it does not describe a robust track state.

**Case A on one track (issue 31).** Case A runs the study's two conicities on one track,
``new-0.05`` (new S1002, 0.051) and ``worn`` (the hollow-worn S1002 on the same rail,
inclination and gauge, 0.150): the scenario's default is ``new-0.05``. On the earlier
``worn`` track (1:20, 1435 mm) the worn wheel met its flange 2.6 mm before the new pair's
did, and that clearance, not the conicity, decided the comparison; on one track the two
pairs reach flange contact at 8.48 and 8.90 mm.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..checks import (BACK_TO_BACK_RANGE_CN_MM, BACK_TO_BACK_RANGE_MM, GAUGE_RANGE_MM, choice,
                      number)
from ..registry import PROFILE_PAIRS
from .chinese_profiles import lma_wheel, rail_60n
from .geometry import ContactTable, Materials, contact_table
from .profiles import (Profile, rail_60e1, read_profile_csv, read_simpack_profile, s1002_wheel,
                       worn_wheel)

#: wheels and rails the toolkit builds itself (else a profile file)
WHEELS = ("S1002", "S1002-worn", "LMA", "S1002CN")
RAILS = ("60E1", "60N")
#: the wheels of Chinese wheelsets, whose back-to-back distance follows TB/T (1353 mm)
CHINESE_WHEELS = ("LMA", "S1002CN")
#: depth of the gauge point below the top of a built rail (m): EN 13848-1's 14 mm for
#: 60E1, the Chinese practice's 16 mm for 60N
GAUGE_HEIGHTS = {"60E1": 0.014, "60N": 0.016}
INCLINATIONS = {"1:20": 1 / 20, "1:30": 1 / 30, "1:40": 1 / 40, "0": 0.0}


@dataclass(frozen=True)
class ProfilePair:
    """A wheel-rail profile pair and its track geometry.

    Attributes
    ----------
    wheel : str
        ``"S1002"``, ``"S1002-worn"`` (:func:`~ttb_env.contact.profiles.worn_wheel`),
        ``"LMA"`` (:func:`~ttb_env.contact.chinese_profiles.lma_wheel`), ``"S1002CN"``
        (the S1002 shape on a Chinese wheelset: its back-to-back distance is the pair's)
        or a wheel profile file (SIMPACK ``.prw`` or the CSV ``ttb contact`` reads).
    rail : str
        ``"60E1"``, ``"60N"`` (:func:`~ttb_env.contact.chinese_profiles.rail_60n`) or a
        rail profile file (``.prr`` or CSV).
    inclination : str
        Rail cant of a built 60E1 or 60N: ``"1:20"``, ``"1:30"``, ``"1:40"`` or ``"0"``
        (a ``.prr`` file is canted already).
    gauge_mm, back_to_back_mm : float
        Track gauge, 14 mm below the top of rail (EN 13848-1; 16 mm for 60N, the
        Chinese practice), and the wheelset's flange-back distance (EN 13260's
        1357-1363 mm; TB/T's 1350-1356 mm for LMA and S1002CN and for a wheel file on
        60N), mm. A CSV profile carries its own placement and ignores them.
    note : str
        Where the pair comes from, or how it was chosen.
    """

    wheel: str
    rail: str
    inclination: str = "1:40"
    gauge_mm: float = 1435.0
    back_to_back_mm: float = 1360.0
    note: str = ""

    def __post_init__(self):
        check_pair(self)

    def profiles(self, r0: float = 0.46) -> tuple[Profile, Profile]:
        """(wheel, rail) of the left side, placed by the gauge and back-to-back."""
        fb, g = self.back_to_back_mm * 1e-3, self.gauge_mm * 1e-3
        if self.wheel == "S1002":
            wheel = s1002_wheel(r0, flange_back_distance=fb)
        elif self.wheel == "S1002CN":
            wheel = replace(s1002_wheel(r0, flange_back_distance=fb), name="S1002CN")
        elif self.wheel == "S1002-worn":
            wheel = worn_wheel(r0, flange_back_distance=fb)
        elif self.wheel == "LMA":
            wheel = lma_wheel(r0, flange_back_distance=fb)
        else:
            wheel = read_profile(self.wheel, r0=r0, flange_back_distance=fb, gauge=g)
        inc = INCLINATIONS[self.inclination]
        if self.rail == "60E1":
            rail = rail_60e1(inc, gauge=g, gauge_height=GAUGE_HEIGHTS["60E1"])
        elif self.rail == "60N":
            rail = rail_60n(inc, gauge=g, gauge_height=GAUGE_HEIGHTS["60N"])
        else:
            rail = read_profile(self.rail, r0=r0, flange_back_distance=fb, gauge=g)
        if wheel.kind != "wheel" or rail.kind != "rail":
            raise ValueError(f"profile pair: {self.wheel!r} is a {wheel.kind} and {self.rail!r} "
                             f"a {rail.kind} profile; give a wheel and a rail")
        return wheel, rail


def read_profile(path: str | Path, *, r0: float = 0.46, flange_back_distance: float = 1.360,
                 gauge: float = 1.435) -> Profile:
    """A profile file by its suffix: SIMPACK (``.prw`` / ``.prr``, placed by ``r0``, the
    flange-back distance and the gauge) or the plain CSV (:func:`~ttb_env.contact.
    profiles.read_profile_csv`, which carries its own placement). Here rather than in
    ``profiles.py``, whose source keys the cached contact tables."""
    p = Path(path)
    if p.suffix.lower() in (".prr", ".prw"):
        return read_simpack_profile(p, r0=r0, flange_back_distance=flange_back_distance,
                                    gauge=gauge)
    return read_profile_csv(p)


def back_to_back_range_mm(pair: ProfilePair) -> tuple[float, float]:
    """The back-to-back range (mm) of the pair's wheelset standard: TB/T's for the
    Chinese wheels (LMA, S1002CN) and for a wheel file on 60N, else EN 13260's."""
    chinese = pair.wheel in CHINESE_WHEELS or (pair.wheel not in WHEELS and pair.rail == "60N")
    return BACK_TO_BACK_RANGE_CN_MM if chinese else BACK_TO_BACK_RANGE_MM


def check_pair(pair: ProfilePair, prefix: str = "contact") -> None:
    """Refuse a pair outside the standards, naming the key, the value and the range
    (the back-to-back range by the wheelset's standard, :func:`back_to_back_range_mm`)."""
    for key, value, built in (("wheel_file", pair.wheel, WHEELS), ("rail_file", pair.rail, RAILS)):
        if value not in built and not Path(value).is_file():
            raise ValueError(f"{prefix}.{key} = {value!r}: one of {', '.join(built)} or an "
                             "existing profile file (.prw / .prr or CSV)")
    choice(f"{prefix}.rail_inclination", pair.inclination, tuple(INCLINATIONS))
    number(f"{prefix}.gauge_mm", pair.gauge_mm, *GAUGE_RANGE_MM, unit="mm")
    number(f"{prefix}.back_to_back_mm", pair.back_to_back_mm, *back_to_back_range_mm(pair),
           unit="mm")


# the named pairs (ttb_env.registry.PROFILE_PAIRS), one entry each
PROFILE_PAIRS.register("new", ProfilePair(
    "S1002", "60E1", "1:20", note="case A new: S1002 / 60E1 at 1:20, nominal gauge and "
    "back-to-back (tan(gamma_e) 0.0094 at 3 mm; the study's ~0.05 is out of reach, above)"))
PROFILE_PAIRS.register("mbench", ProfilePair(
    "S1002", "60E1", "1:40", note="Manchester benchmark: S1002 / 60E1 at 1:40 (0.18)"))
# CALIBRATED (scripts/calibrate_new_pair.py): the case-A study gives ~0.05 for its new pair
# and names neither profiles nor track geometry. S1002 / 60E1 at 1:20 stays at 0.009-0.015
# over the standards' whole gauge range; at 1:40 the conicity falls from 0.18 (1435 mm)
# as the gauge widens and passes 0.05 at 1440.3 mm (back-to-back nominal, 1360 mm: only
# their difference matters). The gauge is the one value fitted, to that one target. It
# sits on a steep flank, 0.055 / 0.044 at -+0.1 mm: the pair reproduces the study's
# number, not a robust track state.
_CASE_A_TRACK = dict(rail="60E1", inclination="1:40", gauge_mm=1440.3, back_to_back_mm=1360.0)
PROFILE_PAIRS.register("new-0.05", ProfilePair(
    "S1002", **_CASE_A_TRACK,
    note="CALIBRATED: S1002 / 60E1 at 1:40 with the gauge (1440.3 mm, EN 13848-5 range) "
         "fitted to the case-A study's new-pair conicity 0.05 at 3 mm (0.051)"))
# case A's worn pair on the same track: a track keeps its rail, inclination and gauge when
# the wheels wear (issue 31; the worn wheel's band slope CALIBRATED, calibrate_worn_pair.py)
PROFILE_PAIRS.register("worn", ProfilePair(
    "S1002-worn", **_CASE_A_TRACK,
    note="case A worn: the hollow-worn S1002 (band slope CALIBRATED to 0.150 at 3 mm) on "
         "case A's track, the new-0.05 pair's (60E1 1:40, gauge 1440.3 mm)"))

# the Chinese network's new-wheel pairs (../shared/reference/chinese-network.md): LMA
# (CRH2 / CRH380A / CR400AF) and S1002CN (CRH3C / CRH380B) on 60N at 1:40, gauge 1435 mm
# measured 16 mm below the top, back-to-back 1353 mm, rolling circle 70 mm from the back
PROFILE_PAIRS.register("lma-60n", ProfilePair(
    "LMA", "60N", "1:40", 1435.0, 1353.0,
    note="Chinese high-speed: LMA / 60N at 1:40, gauge 1435 mm (16 mm below the top), "
         "back-to-back 1353 mm (TB/T); profiles from their arc definitions "
         "(../shared/reference/chinese-network.md)"))
PROFILE_PAIRS.register("s1002cn-60n", ProfilePair(
    "S1002CN", "60N", "1:40", 1435.0, 1353.0,
    note="Chinese high-speed: S1002CN (the S1002 shape on a 1353 mm wheelset) / 60N at "
         "1:40, gauge 1435 mm (16 mm below the top); profiles from their definitions "
         "(../shared/reference/chinese-network.md)"))

PAIRS = tuple(PROFILE_PAIRS)
"""The bundled pair names (the registry may hold more)."""


def profile_pair(name: str, r0: float = 0.46) -> tuple[Profile, Profile]:
    """(wheel, rail) of a named pair."""
    return PROFILE_PAIRS.get_entry(name).profiles(r0)


def pair_for(contact, consist: str | None = None) -> tuple[str, ProfilePair]:
    """The name and pair of a scenario's ``contact`` table: ``contact.profile`` (``"train"``:
    the pair of the train ``consist``'s line, its ``TrainEntry.profile``) with any of its
    parts changed by ``contact.wheel_file``, ``rail_file``, ``rail_inclination``,
    ``gauge_mm`` and ``back_to_back_mm`` (empty or 0: the named pair's)."""
    name = contact.profile
    if name == "train":
        from ..registry import TRAINS

        if consist is None:
            raise ValueError("contact.profile = 'train': the train's pair needs its consist")
        name = TRAINS.get_entry(consist).profile
        if name not in PROFILE_PAIRS:
            raise ValueError(f"contact.profile = 'train': the '{consist}' train's pair "
                             f"{name!r} is not a profile pair ({', '.join(PROFILE_PAIRS)})")
        contact = replace(contact, profile=name)
    base = PROFILE_PAIRS.get_entry(contact.profile)
    changes = {k: v for k, v in (("wheel", contact.wheel_file), ("rail", contact.rail_file),
                                 ("inclination", contact.rail_inclination),
                                 ("gauge_mm", contact.gauge_mm),
                                 ("back_to_back_mm", contact.back_to_back_mm)) if v}
    if not changes:
        return contact.profile, base
    try:
        pair = replace(base, **changes, note=f"{contact.profile} with {changes}")
    except ValueError as exc:
        from ..scenario import ScenarioError
        raise ScenarioError(str(exc)) from None
    tag = ",".join(f"{k}={v}" for k, v in sorted(changes.items()))
    return f"{contact.profile}[{tag}]", pair


_TABLE_ARRAYS = ("y", "z0", "phi0", "gap", "delta", "r", "Yc", "A", "B", "C_H", "a_coef",
                 "b_coef", "C11", "C22", "C23")
_TABLE_SOURCES = ("ttb_env.contact.geometry", "ttb_env.contact.hertz", "ttb_env.contact.creep",
                  "ttb_env.contact.profiles")


def pair_table(name: str, pair: ProfilePair, r0: float = 0.46, y_max: float = 0.015,
               dy: float = 2e-5) -> ContactTable:
    """Contact table of ``pair`` (called ``name``), kept in the disk cache
    (:mod:`ttb_env.cache`) under a hash of both profiles, the table settings and the
    source of the modules that compute it."""
    from ..cache import cached, digest

    wheel, rail = pair.profiles(r0)
    mat = Materials()
    key = digest([name, r0, y_max, dy, wheel.s, wheel.value, rail.s, rail.value,
                  mat.E, mat.nu, mat.mu], _TABLE_SOURCES)

    def build() -> dict:
        t = contact_table(wheel, rail, y_max=y_max, dy=dy, name=name, materials=mat)
        return {**{f: getattr(t, f) for f in _TABLE_ARRAYS}, "r0": np.array(t.r0)}

    arr = cached("contact", key, build)
    return ContactTable(**{f: arr[f] for f in _TABLE_ARRAYS}, r0=float(arr["r0"]),
                        materials=mat, name=name)


@lru_cache(maxsize=16)
def named_table(name: str, r0: float = 0.46, y_max: float = 0.015, dy: float = 2e-5) -> ContactTable:
    """Contact table of a named pair (built once per process, then from the disk cache)."""
    return pair_table(name, PROFILE_PAIRS.get_entry(name), r0, y_max, dy)
