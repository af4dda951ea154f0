"""Progress reporting on stderr for long work: named build stages and stepping loops.

On a terminal the loops show a tqdm bar; elsewhere (a log file, CI, a pipe) they print a
plain line every few seconds, so a long run is visibly alive without filling the log
with carriage returns. Nothing is printed when reporting is off.
"""
from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

from tqdm.auto import tqdm

LINE_EVERY_S = 5.0


@contextmanager
def stage(name: str, enabled: bool) -> Iterator[None]:
    """Report a build stage: ``ttb: <name> ...`` and its duration when it ends."""
    if not enabled:
        yield
        return
    t0 = time.perf_counter()
    print(f"ttb: {name} ...", file=sys.stderr, flush=True)
    yield
    print(f"ttb: {name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)


def steps(n: int, desc: str, enabled: bool, every_s: float = LINE_EVERY_S, block: int = 1,
          total: int | None = None) -> Iterator[int]:
    """``range(n)`` that reports its progress on stderr when ``enabled``; each item may
    stand for ``block`` steps (``total`` steps in all), which is what is reported."""
    if not enabled:
        yield from range(n)
        return
    total = n * block if total is None else total
    if sys.stderr.isatty():
        with tqdm(total=total, desc=desc, unit="step", mininterval=0.5, file=sys.stderr) as bar:
            for i in range(n):
                yield i
                bar.update(min(block, total - i * block))
        return
    t0 = last = time.perf_counter()
    for i in range(n):
        yield i
        now = time.perf_counter()
        if now - last >= every_s or i == n - 1:
            last = now
            k = min((i + 1) * block, total)
            done = k / total
            left = (now - t0) * (1 - done) / done
            print(f"ttb: {desc}: {k}/{total} steps ({100 * done:.0f} %), {now - t0:.0f} s "
                  f"elapsed, ~{left:.0f} s left", file=sys.stderr, flush=True)
