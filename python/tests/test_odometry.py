import shutil
import struct
import zlib

import numpy as np
import pytest

import bfar
from conftest import real_clip


@pytest.fixture(scope="module")
def drive():
    return bfar.simulate("urban", frames=12, seed=3)


def test_simulate_in_memory(drive):
    assert drive.scans.shape == (12, 400, 3768) and drive.scans.dtype == np.uint8
    assert drive.poses.shape == (12, 3) and drive.stamps_us.shape == (12,)
    assert np.all(np.diff(drive.stamps_us) > 0) and drive.length_m > 0
    again = bfar.simulate("urban", frames=12, seed=3, threads=1)
    assert np.array_equal(again.scans, drive.scans)  # deterministic, whatever the threads


@pytest.fixture(scope="module")
def sim_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sim") / "urban"
    summary = bfar.simulate("urban", frames=40, seed=2, out=folder)
    assert summary.frames == 40 and (folder / "radar.timestamps").is_file()
    return folder


def test_odometry_scan_by_scan_equals_the_run(sim_folder):
    seq = bfar.Sequence(sim_folder)
    odo = bfar.Odometry("cfear3", dataset="oxford")
    steps = [odo.process(scan) for scan in seq]  # bfar.Scan: stamps, angles, resolution
    assert odo.scans == 40 and steps[0].index == 0 and steps[0].pose == (0.0, 0.0, 0.0)
    assert steps[-1].pose == odo.pose and steps[-1].timings_ms["total"] > 0
    assert sum(s.keyframe for s in steps) > 1 and steps[-1].status == "converged"
    run = bfar.run_odometry(seq, preset="cfear3", threads=2, lengths_m=[5.0, 10.0], step=2)
    assert np.allclose(np.array([s.pose for s in steps]), run.poses, rtol=0, atol=1e-9)
    with pytest.raises(bfar.InputError):  # stamps must increase
        odo.process(seq[0])


def test_run_on_every_second_scan_is_the_scan_by_scan_run_on_those(sim_folder):
    seq = bfar.Sequence(sim_folder)
    run = bfar.run_odometry(seq, begin=1, every=2, end=21)
    odo = bfar.Odometry("cfear3", dataset="oxford")
    poses = np.array([odo.process(seq[i]).pose for i in range(1, 21, 2)])
    assert run.frames == 10 and np.array_equal(run.stamps_us, seq.stamps_us[1:21:2])
    assert np.allclose(poses, run.poses, rtol=0, atol=1e-9)
    with pytest.raises(bfar.ConfigError, match="every"):
        bfar.run_odometry(seq, every=0)


def test_odometry_on_arrays(drive):
    odo = bfar.Odometry("cfear3")
    for scan, stamp in zip(drive.scans, drive.stamps_us):
        step = odo.process(scan, int(stamp), resolution=drive.resolution_m)
    assert odo.scans == 12 and np.all(np.isfinite(step.pose)) and step.pose[0] > 5.0
    with pytest.raises(bfar.ConfigError, match="stamp_us"):
        odo.process(drive.scans[0])
    with pytest.raises(bfar.ConfigError, match="resolution"):
        odo.process(drive.scans[0], 1)


def test_odometry_flags_bad_scans_and_keeps_their_pose_a_prediction(drive):
    odo = bfar.Odometry("cfear3")
    steps = [odo.process(s, int(t), resolution=drive.resolution_m)
             for s, t in zip(drive.scans[:6], drive.stamps_us[:6])]
    assert all(s.faults == [] for s in steps)
    stamp = int(drive.stamps_us[6])
    blank = odo.process(np.zeros_like(drive.scans[6]), stamp, resolution=drive.resolution_m)
    assert blank.faults == ["blank"] and blank.degenerate
    full = np.full_like(drive.scans[7], 255)
    saturated = odo.process(full, stamp + 1, resolution=drive.resolution_m)
    assert "saturated" in saturated.faults and saturated.degenerate
    again = odo.process(drive.scans[7], int(drive.stamps_us[7]), resolution=drive.resolution_m)
    assert again.faults == []
    twice = odo.process(drive.scans[7], int(drive.stamps_us[7]) + 1, resolution=drive.resolution_m)
    assert twice.faults == ["duplicate"] and twice.degenerate
    assert np.all(np.isfinite([blank.pose, saturated.pose, twice.pose]))


def test_odometry_overrides_and_errors():
    det = bfar.Detector("kstrongest", k=20, z_min=60.0)
    bfar.Odometry("cfear1", detector=det, backend="scalar")
    with pytest.raises(bfar.ConfigError) as info:
        bfar.Odometry("cfear9")
    assert info.value.field == "preset"
    with pytest.raises(bfar.BackendError):
        bfar.Odometry(backend="nope").process(np.zeros((4, 64), np.uint8), 1, resolution=0.1)


def test_cfear_parameters_on_top_of_the_preset(sim_folder):
    seq = bfar.Sequence(sim_folder)
    preset = bfar.run_odometry(seq, end=12)
    denser = bfar.run_odometry(seq, end=12, resample_factor=2.0)
    assert denser.mean_surface_points > 1.5 * preset.mean_surface_points
    odo = bfar.Odometry("cfear3", resample_factor=2.0)
    poses = np.array([odo.process(seq[i]).pose for i in range(12)])
    assert np.allclose(poses, denser.poses, rtol=0, atol=1e-9)
    other = bfar.run_odometry(seq, end=12, grid_resolution_m=2.5, window_size=2, cost="p2l")
    assert not np.allclose(other.poses, preset.poses)
    keyframes = bfar.run_odometry(seq, end=12, keyframe_resample_factor=3.0)
    # The scans keep their own grid (the counts move only with the de-skew's velocity).
    assert keyframes.mean_surface_points == pytest.approx(preset.mean_surface_points, rel=0.05)
    assert not np.allclose(keyframes.poses, preset.poses)
    for keyword, value in [("resample_factor", 0.5), ("keyframe_resample_factor", 0.5),
                           ("window_size", 0),
                           ("grid_resolution_m", -3.0), ("cost", "p3p")]:
        with pytest.raises(bfar.ConfigError) as info:
            bfar.run_odometry(seq, end=12, **{keyword: value})
        assert info.value.field == keyword
        with pytest.raises(bfar.ConfigError) as info:
            bfar.Odometry(**{keyword: value})
        assert info.value.field == keyword


def test_run_over_a_simulated_sequence(sim_folder, tmp_path):
    run = bfar.run_odometry(sim_folder, preset="cfear3", threads=2, lengths_m=[5.0, 10.0], step=2)
    assert run.frames == 40 and run.poses.shape == (40, 3) and run.stamps_us.shape == (40,)
    assert run.ground_truth.shape == (40, 3) and run.hz > 0
    m = run.metrics
    assert m is not None and m.drift_segments > 0 and m.drift_trans_pct < 5.0
    assert m.ate_m < 1.0 and m.rpe_trans_rmse_m < 0.1
    again = bfar.run_odometry(bfar.Sequence(sim_folder), threads=1, lengths_m=[5.0, 10.0], step=2)
    assert np.array_equal(again.poses, run.poses)  # identical for every thread count
    with pytest.raises(bfar.FileNotFound):
        bfar.run_odometry(tmp_path / "missing")


def blank_oxford_png(path):
    """Rewrites an Oxford radar PNG (as bfar writes it: 8-bit gray, no row
    filters) with every power byte 0 and the 11 metadata columns kept."""
    data = path.read_bytes()
    pos, chunks = 8, []
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunks.append((kind, data[pos + 8:pos + 8 + length]))
        pos += 12 + length
    width, height = struct.unpack(">II", chunks[0][1][:8])
    rows = bytearray(zlib.decompress(b"".join(c for k, c in chunks if k == b"IDAT")))
    assert len(rows) == height * (width + 1)
    for r in range(height):
        start = r * (width + 1)
        assert rows[start] == 0  # filter None
        rows[start + 12:start + 1 + width] = bytes(width - 11)

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    path.write_bytes(data[:8] + chunk(b"IHDR", chunks[0][1]) + chunk(b"IDAT", zlib.compress(bytes(rows)))
                     + chunk(b"IEND", b""))


def test_run_reports_skipped_and_flagged_scans(sim_folder, tmp_path):
    clean = bfar.run_odometry(sim_folder, lengths_m=[5.0, 10.0], step=2)
    assert clean.flagged == [] and clean.skipped == []
    folder = tmp_path / "urban"
    shutil.copytree(sim_folder, folder)
    scans = sorted((folder / "radar").glob("*.png"))
    cut = scans[10].read_bytes()
    scans[10].write_bytes(cut[: len(cut) // 2])  # a partly written file
    with pytest.raises(bfar.IoError) as info:
        bfar.run_odometry(folder, lengths_m=[5.0, 10.0], step=2)
    assert info.value.filename == str(scans[10]) and "truncated" in str(info.value)
    run = bfar.run_odometry(folder, lengths_m=[5.0, 10.0], step=2, skip_bad=True)
    assert [k.index for k in run.skipped] == [10] and run.frames == 39
    assert run.skipped[0].path.endswith(scans[10].name) and "truncated" in run.skipped[0].reason
    assert run.flagged == []
    blank_oxford_png(scans[20])
    run = bfar.run_odometry(folder, lengths_m=[5.0, 10.0], step=2, skip_bad=True)
    assert [(f.index, f.faults) for f in run.flagged] == [(20, ["blank"])]
    assert run.flagged[0].stamp_us == int(scans[20].stem) and np.all(np.isfinite(run.poses))


def test_oxford_clip_odometry():
    root = real_clip("oxford-2019-01-10-14-36-48-clip")
    run = bfar.run_odometry(root, preset="cfear3")
    assert run.frames == 6
    # Per-pair error of a few centimetres (README of the clips); no KITTI drift on 10 m.
    assert run.metrics.rpe_trans_rmse_m < 0.1
