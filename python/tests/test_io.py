import numpy as np
import pytest

import bfar
from conftest import real_clip


def test_npy_round_trip(tmp_path, scan_u8):
    for dtype in (np.uint8, np.float32):
        path = tmp_path / f"scan_{np.dtype(dtype).name}.npy"
        np.save(path, scan_u8.astype(dtype))
        scan = bfar.read_scan(path)
        assert isinstance(scan, bfar.Scan) and scan.format == "npy"
        assert scan.data.dtype == dtype and np.array_equal(scan.data, scan_u8.astype(dtype))
        assert scan.angles_rad.shape == (400,) and scan.valid.dtype == np.uint8
        assert scan.timestamps_us.dtype == np.int64
        assert scan.resolution_m == pytest.approx(0.0438)
    assert bfar.read_scan(path, format="npy", resolution=0.1).resolution_m == pytest.approx(0.1)


def test_file_errors(tmp_path):
    missing = tmp_path / "nope.png"
    with pytest.raises(bfar.FileNotFound) as info:
        bfar.read_scan(missing)
    assert isinstance(info.value, FileNotFoundError) and isinstance(info.value, bfar.IoError)
    assert info.value.filename == str(missing) and str(missing) in str(info.value)
    # The message is bfar's, not OSError's "[Errno None] None: 'path'".
    assert str(info.value) == f"{missing}: {info.value.problem}" and "does not exist" in str(info.value)
    junk = tmp_path / "junk.bin"
    junk.write_bytes(b"not a scan")
    with pytest.raises(bfar.IoError) as info:
        bfar.read_scan(junk)
    assert isinstance(info.value, OSError) and not isinstance(info.value, FileNotFoundError)
    with pytest.raises(bfar.ConfigError, match="format"):
        bfar.read_scan(junk, format="jpeg")
    with pytest.raises(bfar.IoError):
        bfar.Sequence(tmp_path)


def test_scan_object_feeds_the_detector(tmp_path, scan_u8):
    np.save(tmp_path / "s.npy", scan_u8)
    scan = bfar.read_scan(tmp_path / "s.npy", resolution=0.05)
    det = bfar.Detector(offset=20.0, min_range=5.0)
    out = det.detect(scan)  # the Scan's resolution applies
    assert np.allclose(out.range_m, (out.bin + 0.5) * 0.05) and out.range_m.min() >= 5.0


def test_oxford_clip():
    root = real_clip("oxford-2019-01-10-14-36-48-clip")
    seq = bfar.Sequence(root)
    assert len(seq) == 6 and seq.format == "oxford"
    assert seq.stamps_us.dtype == np.int64 and np.all(np.diff(seq.stamps_us) > 0)
    assert seq.has_ground_truth
    rel = seq.relative_poses
    assert rel.shape == (6, 3) and np.isnan(rel[0]).all()
    assert np.all((rel[1:, 0] > 1.8) & (rel[1:, 0] < 2.5))  # 1.88-2.40 m forward per pair
    scans = list(seq)
    assert [s.index for s in scans] == list(range(6))
    first = scans[0]
    assert first.data.shape == (400, 3768) and first.data.dtype == np.uint8
    assert first.stamp_us == seq.stamps_us[0]
    assert first.timestamps_us[0] == first.stamp_us and np.all(first.valid == 1)
    single = bfar.read_scan(root / "radar" / f"{first.stamp_us}.png")
    assert np.array_equal(single.data, first.data) and single.format == "oxford"
    out = bfar.Detector(offset=20.0, min_range=2.5).detect(first)
    assert 0 < len(out) < first.data.size // 10
    assert seq[-1].index == 5
    with pytest.raises(IndexError):
        seq[6]


def test_radiate_clip():
    root = real_clip("radiate-fog_6_0-clip")
    seq = bfar.Sequence(root)
    assert len(seq) == 18 and seq.format == "radiate" and not np.isfinite(seq.relative_poses).any()
    scan = seq[0]
    assert scan.data.shape == (400, 576)
    assert scan.resolution_m == pytest.approx(0.173611, rel=1e-5)


def test_reprs(tmp_path, scan_u8):
    np.save(tmp_path / "s.npy", scan_u8)
    scan = bfar.read_scan(tmp_path / "s.npy")
    assert repr(scan) == "bfar.Scan(shape=(400, 3768), dtype=uint8, format=npy, resolution_m=0.0438)"
    assert repr(bfar.Detector(offset=20.0)) == "bfar.Detector(bfar ca train=20 guard=2 a=1 b=20 raw)"
    assert repr(bfar.Detector(offset=20.0).detect(scan)).startswith("bfar.Detections(")
