"""Named wheel-rail profile pairs (``contact.profile`` in a scenario) and cached tables.

| name | wheel | rail | note |
|---|---|---|---|
| ``new`` | S1002 | 60E1, 1:20 | case A new profiles |
| ``worn`` | moderately worn S1002 (:func:`worn_wheel`) | 60E1, 1:20 | case A worn, conicity ~0.15 |
| ``mbench`` | S1002 | 60E1, 1:40 | Manchester benchmark set-up |

All at gauge 1435 mm (measured 14 mm below the top of rail), flange-back distance
1360 mm, nominal wheel radius 0.46 m unless given.
"""
from __future__ import annotations

from functools import lru_cache

from .geometry import ContactTable, contact_table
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


@lru_cache(maxsize=16)
def named_table(name: str, r0: float = 0.46, y_max: float = 0.015, dy: float = 2e-5) -> ContactTable:
    """Contact table of a named pair (built once per process)."""
    wheel, rail = profile_pair(name, r0)
    return contact_table(wheel, rail, y_max=y_max, dy=dy, name=name)
