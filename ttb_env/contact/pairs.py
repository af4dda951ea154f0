"""Named wheel-rail profile pairs (``contact.profile`` in a scenario) and cached tables.

| name | wheel | rail | gauge | back-to-back | tan(gamma_e), 3 mm | case |
|---|---|---|---|---|---|---|
| ``new`` | S1002 | 60E1, 1:20 | 1435 mm | 1360 mm | 0.0094 | A new (study: ~0.05, below) |
| ``worn`` | S1002 worn (:func:`worn_wheel`) | 60E1, 1:20 | 1435 mm | 1360 mm | 0.156 | A worn |
| ``mbench`` | S1002 | 60E1, 1:40 | 1435 mm | 1360 mm | 0.18 | Manchester benchmark |

Gauge measured 14 mm below the top of rail (EN 13848-1), flange-back (back-to-back)
distance per EN 13260, nominal wheel radius 0.46 m unless given. Both are the nominal
values: **no gauge or back-to-back calibration is applied**, for the reason below.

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
method, would explain it). ``worn`` (tuned at 1435/1360) is in turn very
sensitive to the gauge (0.124 at 1437 mm, 0.093 at 1438 mm), another reason to keep both
pairs at the nominal values.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .geometry import ContactTable, Materials, contact_table
from .profiles import Profile, rail_60e1, s1002_wheel, worn_wheel

PAIRS = ("new", "worn", "mbench")


def profile_pair(name: str, r0: float = 0.46) -> tuple[Profile, Profile]:
    """(wheel, rail) of a named pair."""
    if name == "new":
        return s1002_wheel(r0), rail_60e1(1 / 20)
    if name == "worn":
        return worn_wheel(r0), rail_60e1(1 / 20)
    if name == "mbench":
        return s1002_wheel(r0), rail_60e1(1 / 40)
    raise ValueError(f"contact.profile = {name!r}: must be one of {', '.join(PAIRS)}")


_TABLE_ARRAYS = ("y", "z0", "phi0", "gap", "delta", "r", "Yc", "A", "B", "C_H", "a_coef",
                 "b_coef", "C11", "C22", "C23")
_TABLE_SOURCES = ("ttb_env.contact.geometry", "ttb_env.contact.hertz", "ttb_env.contact.creep",
                  "ttb_env.contact.profiles")


@lru_cache(maxsize=16)
def named_table(name: str, r0: float = 0.46, y_max: float = 0.015, dy: float = 2e-5) -> ContactTable:
    """Contact table of a named pair: built once per process and kept in the disk cache
    (:mod:`ttb_env.cache`) under a hash of both profiles, the table settings and the
    source of the modules that compute it."""
    from ..cache import cached, digest

    wheel, rail = profile_pair(name, r0)
    mat = Materials()
    key = digest([name, r0, y_max, dy, wheel.s, wheel.value, rail.s, rail.value,
                  mat.E, mat.nu, mat.mu], _TABLE_SOURCES)

    def build() -> dict:
        t = contact_table(wheel, rail, y_max=y_max, dy=dy, name=name, materials=mat)
        return {**{f: getattr(t, f) for f in _TABLE_ARRAYS}, "r0": np.array(t.r0)}

    arr = cached("contact", key, build)
    return ContactTable(**{f: arr[f] for f in _TABLE_ARRAYS}, r0=float(arr["r0"]),
                        materials=mat, name=name)
