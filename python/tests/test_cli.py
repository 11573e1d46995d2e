"""The Python masks equal the C++ command line's (`bfar detect --out-mask`) on
the same file and options, and so does the trajectory of the real Oxford clip
(`bfar odometry`). Needs the CLI: $BFAR_CLI, else build/apps/bfar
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


def test_trajectory_equals_the_cli_on_the_real_clip(tmp_path):
    if not CLI.is_file():
        pytest.skip(f"no CLI at {CLI} (set BFAR_CLI)")
    clip = REAL_DATA / "oxford-2019-01-10-14-36-48-clip"
    if not clip.is_dir():
        pytest.skip(f"real clip {clip} is absent (see ../shared/data/real/README.md)")
    subprocess.run([str(CLI), "odometry", str(clip), "--out", str(tmp_path), "--no-plot",
                    "--quiet"], check=True, capture_output=True)
    tum = np.loadtxt(next(tmp_path.glob("*/est_tum.txt")))
    run = bfar.run_odometry(bfar.Sequence(clip), preset="cfear3")
    assert run.poses.shape[0] == tum.shape[0] == 6
    # TUM rows: t x y z qx qy qz qw, the yaw in the (qz, qw) pair.
    yaw = 2.0 * np.arctan2(tum[:, 6], tum[:, 7])
    assert np.allclose(run.poses[:, :2], tum[:, 1:3], rtol=0, atol=1e-9)
    assert np.allclose(run.poses[:, 2], yaw, rtol=0, atol=1e-9)
