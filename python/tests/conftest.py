"""Shared fixtures: a reproducible Oxford-sized scan and the real clips."""

import sys
from pathlib import Path

import numpy as np
import pytest

import bfar

# The NumPy reference CFARs live beside the benchmark that times them.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))

# ../shared/data/real relative to the repository root (README, tests/real_data.hpp).
REAL_DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "real"


def real_clip(name: str) -> Path:
    path = REAL_DATA / name
    if not path.is_dir():
        pytest.skip(f"real clip {path} is absent (see ../shared/data/real/README.md)")
    return path


@pytest.fixture(scope="session")
def scan_u8() -> np.ndarray:
    """400 x 3768 uint8, exponential-like speckle plus a few strong targets."""
    rng = np.random.default_rng(7)
    scan = np.clip(rng.exponential(12.0, size=(400, 3768)), 0, 255).astype(np.uint8)
    scan[::37, 500:505] = 200
    scan[5, 3000] = 255
    return scan


@pytest.fixture(scope="session")
def supported_backends():
    return [b.name for b in bfar.backends() if b.supported]
