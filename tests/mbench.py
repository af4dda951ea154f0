"""Reader of CONTACT's Manchester-benchmark reference output (``mbench_a22_*.ref_out``)."""
from __future__ import annotations

import re
from pathlib import Path


def read_ref_out(path: Path) -> list[dict]:
    """One dict per case: ``y_ws`` (mm), ``roll`` (rad) and ``patches``: a list of
    ``{"ycp": mm, "delta": rad, "fn": N}`` in track coordinates."""
    lines = Path(path).read_text().splitlines()
    cases, cur = [], None
    for i, line in enumerate(lines):
        if re.match(r"^\s*Case\s+\d+", line):
            cur = {"patches": []}
            cases.append(cur)
        elif "S_WS        Y_WS" in line and cur is not None:
            vals = lines[i + 1].split()
            cur["y_ws"], cur["roll"] = float(vals[1]), float(vals[3])
        elif "XCP(TR)     YCP(TR)" in line and cur is not None:
            vals = lines[i + 1].split()
            cur["patches"].append({"ycp": float(vals[1]), "delta": float(vals[3])})
        elif line.strip().startswith("FN          FX") and cur is not None and cur["patches"]:
            cur["patches"][-1]["fn"] = float(lines[i + 1].split()[0])
    return cases
