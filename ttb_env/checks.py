"""One way to check a value and say what is wrong: the scenario schema, the environments'
arguments and reset options, and the surrogate's inputs all use :func:`number` and
:func:`choice`, so a bad value reads the same wherever it is given:

    ``<name> = <value>: expected a number`` / ``must be finite`` /
    ``must be >= lo and <= hi (unit)`` / ``must be one of 'a', 'b'``.
"""
from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

#: the largest vessel impact force the toolkit accepts (MN): EN 1991-1-7 Table 4.5's
#: largest sea-going class (very large ships, 100 000 DWT) gives 460 MN frontal
MAX_IMPACT_FORCE_MN = 460.0
#: EN 13848-5's track gauge range for the 1435 mm design gauge (mm) and EN 13260's
#: back-to-back distance of standard-gauge wheelsets, 1360 +- 3 mm
GAUGE_RANGE_MM = (1430.0, 1470.0)
BACK_TO_BACK_RANGE_MM = (1357.0, 1363.0)
#: the Chinese wheelsets' back-to-back distance (TB/T practice), 1353 +- 3 mm: EN 13260's
#: range excludes 1353 mm, so the Chinese wheels (LMA, S1002CN) are checked against this
#: one instead of widening EN's (which would accept 1350-1356 mm for EN wheelsets too);
#: see ``ttb_env.contact.pairs.back_to_back_range_mm``
BACK_TO_BACK_RANGE_CN_MM = (1350.0, 1356.0)


def _unit(unit: str) -> str:
    return f" ({unit})" if unit and unit != "-" else ""


def number(name: str, value, lo: float | None = None, hi: float | None = None, *,
           unit: str = "", lo_open: bool = False, hi_open: bool = False,
           integer: bool = False, error: type[Exception] = ValueError,
           type_name: str | None = None) -> float | int:
    """``value`` as a float (an int with ``integer``), or ``error`` naming ``name``, the
    value and the allowed range ``lo <= value <= hi`` (``lo < value`` with
    ``lo_open``, ``value < hi`` with ``hi_open``)."""
    kind = type_name or ("integer" if integer else "number")
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                     np.floating)):
        raise error(f"{name} = {value!r}: expected {'an' if kind[0] in 'aeiou' else 'a'} {kind}")
    if integer and not float(value).is_integer():
        raise error(f"{name} = {value!r}: expected an integer")
    v = int(value) if integer else float(value)
    if not math.isfinite(v):
        raise error(f"{name} = {value!r}: must be finite")
    below = lo is not None and (v < lo or (lo_open and v == lo))
    above = hi is not None and (v > hi or (hi_open and v == hi))
    if below or above:
        rng = " and ".join(([f"{'>' if lo_open else '>='} {lo:g}"] if lo is not None else [])
                           + ([f"{'<' if hi_open else '<='} {hi:g}"] if hi is not None else []))
        raise error(f"{name} = {value!r}: must be {rng}{_unit(unit)}")
    return v


def choice(name: str, value, choices: Iterable, *, error: type[Exception] = ValueError):
    """``value`` if it is one of ``choices``, else ``error`` naming them."""
    choices = tuple(choices)
    if isinstance(value, np.generic):
        value = value.item()
    if value not in choices:
        raise error(f"{name} = {value!r}: must be one of {', '.join(map(repr, choices))}")
    return value


def warn_solver_version(what: str, recorded: str | None, rebuild: str) -> bool:
    """Warn (``UserWarning``) that ``what`` was built by another solver version than the
    installed one, naming both and how to ``rebuild`` it; True if it was (one that
    records no version, made outside a campaign, has nothing to compare)."""
    import warnings

    from .solver import SOLVER_VERSION

    if recorded is None or recorded == SOLVER_VERSION:
        return False
    warnings.warn(f"{what} was built with solver {recorded}, the installed solver "
                  f"is {SOLVER_VERSION}: its results describe that solver; rebuild it with "
                  f"{rebuild}", UserWarning, stacklevel=3)
    return True
