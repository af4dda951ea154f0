import os
import sys
from pathlib import Path

import pytest

from ttb_env.scenario import load

sys.path.insert(0, str(Path(__file__).parent))  # test helpers (opensees_bridge)

SHARED_DATA = Path(__file__).resolve().parents[2] / "shared" / "reference" / "data"
SLOW_REDUCED = os.environ.get("TTB_SLOW_REDUCED") == "1"
# case A without its train, at the bridge-only time step of the verification runs
BRIDGE_ONLY = ["train.enabled=false", "solver.dt_s=0.005"]


def reference_data(*parts) -> Path:
    """Path of a public benchmark file in ../shared/reference/data (skip when absent)."""
    p = SHARED_DATA.joinpath(*parts)
    if not p.exists():
        pytest.skip(f"reference data {p} not present (it lives in ../shared/reference/data)")
    return p


@pytest.fixture(scope="session")
def case_a():
    return load("sea-bridge-ship-impact", BRIDGE_ONLY)


@pytest.fixture(scope="session")
def ss_beam():
    return load("simply-supported-beam")
