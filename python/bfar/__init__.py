"""bfar: bounded false-alarm-rate radar detection and odometry.

The C++ library (``bfar::detector``, ``bfar::io``, ``bfar::sim``,
``bfar::odometry``, ``bfar::eval``) behind a NumPy interface::

    import numpy as np, bfar
    det = bfar.Detector("bfar", estimator="ca", train=20, guard=2, scale=1.0, offset=20.0)
    out = det.detect(scan)          # scan: 2-D uint8 or float32, rows = azimuths
    out.mask, out.azimuth, out.bin, out.value

Inputs are read in place (rows must be contiguous; other dtypes raise
TypeError rather than being converted); outputs own their memory; the GIL is
released while detection, odometry and simulation run.
"""

from typing import List, NamedTuple

from . import _bfar
from ._bfar import (
    BackendError,
    ConfigError,
    Detections,
    Detector,
    Error,
    FileNotFound,
    InputError,
    IoError,
    Odometry,
    Scan,
    Sequence,
    ate,
    kitti_drift,
    pd,
    pfa,
    pfa_ub,
    read_scan,
    rpe,
    run_odometry,
    scale_for_pfa_ub,
    simulate,
)

__version__ = "0.1.0"


class BackendInfo(NamedTuple):
    """One compiled backend: its name, whether this machine runs it, whether
    it is the one used when none is named, and one line about it."""

    name: str
    supported: bool
    active: bool
    description: str


def backends() -> List[BackendInfo]:
    """Every backend compiled in, best first."""
    return [BackendInfo(*row) for row in _bfar.backends()]


__all__ = [
    "BackendError", "BackendInfo", "ConfigError", "Detections", "Detector", "Error",
    "FileNotFound", "InputError", "IoError", "Odometry", "Scan", "Sequence", "ate", "backends",
    "kitti_drift", "pd", "pfa", "pfa_ub", "read_scan", "rpe", "run_odometry", "scale_for_pfa_ub",
    "simulate",
]
