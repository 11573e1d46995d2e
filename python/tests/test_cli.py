"""The Python masks equal the C++ command line's (`bfar detect --out-mask`) on
the same file and options. Needs the CLI: $BFAR_CLI, else build/apps/bfar
(scripts/test sets BFAR_CLI); skipped without it."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import bfar
from conftest import REAL_DATA

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = pathlib.Path(os.environ.get("BFAR_CLI", ROOT / "build" / "apps" / "bfar"))

CASES = [
    ({}, []),
    (dict(scale=1.2, offset=15.0, min_range=5.0, max_range=150.0),
     ["--scale", "1.2", "--offset", "15", "--min-range", "5", "--max-range", "150"]),
    (dict(detector="cfar", estimator="os", pfa_ub=1e-3, domain="power"),
     ["--detector", "cfar", "--estimator", "os", "--pfa-ub", "1e-3", "--domain", "power"]),
    (dict(detector="bfar", estimator="tm", trim=(2, 6), train=16, guard=3, scale=1.5, offset=3.0,
          domain="amplitude"),
     ["--estimator", "tm", "--trim", "2", "6", "--train", "16", "--guard", "3", "--scale", "1.5",
      "--offset", "3", "--domain", "amplitude"]),
    (dict(detector="kstrongest", k=40, z_min=60.0), ["--detector", "kstrongest", "--k", "40", "--zmin", "60"]),
]


def inputs(tmp_path, scan_u8):
    np.save(tmp_path / "speckle.npy", scan_u8)
    paths = [tmp_path / "speckle.npy"]
    clip = REAL_DATA / "oxford-2019-01-10-14-36-48-clip" / "radar"
    if clip.is_dir():
        paths.append(sorted(clip.glob("*.png"))[0])
    return paths


@pytest.mark.skipif(not CLI.is_file(), reason=f"no bfar CLI at {CLI} (set BFAR_CLI)")
@pytest.mark.parametrize("kwargs, flags", CASES, ids=["default", "gated", "os-pfa", "tm", "kstrongest"])
def test_masks_equal_the_cli(tmp_path, scan_u8, kwargs, flags):
    det = bfar.Detector(**kwargs)
    for path in inputs(tmp_path, scan_u8):
        mask_file = tmp_path / "mask.npy"
        subprocess.run([str(CLI), "detect", str(path), "--out-mask", str(mask_file), *flags],
                       check=True, capture_output=True)
        want = det.detect(bfar.read_scan(path)).mask
        assert np.array_equal(np.load(mask_file), want), path.name
