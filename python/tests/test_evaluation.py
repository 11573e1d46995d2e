"""Trajectory metrics on arrays: hand-computable cases, agreement with the
metrics of a whole run, and errors."""

import math

import numpy as np
import pytest

import bfar


def straight(n=101, step=1.0):
    poses = np.zeros((n, 3))
    poses[:, 0] = np.arange(n) * step
    return poses


def test_scaled_estimate_drifts_by_its_scale_error():
    gt = straight()
    est = gt.copy()
    est[:, 0] *= 1.01  # 1 % too long everywhere
    d = bfar.kitti_drift(est, gt, lengths_m=[10.0, 20.0], step=5)
    # The devkit's segment ends at the first frame beyond L (here L + 1 m of
    # path) and its error is divided by the nominal L: 0.01 (L + 1) / L.
    assert [row.length_m for row in d.per_length] == [10.0, 20.0]
    assert d.per_length[0].trans_err_pct == pytest.approx(1.1)
    assert d.per_length[1].trans_err_pct == pytest.approx(1.05)
    counts = [row.segments for row in d.per_length]
    assert d.segments == sum(counts) == 34
    assert d.trans_err_pct == pytest.approx((1.1 * counts[0] + 1.05 * counts[1]) / sum(counts))
    assert d.rot_err_deg_per_100m == pytest.approx(0.0, abs=1e-12)
    assert d.path_length_m == pytest.approx(100.0)
    r = bfar.rpe(est, gt)
    assert r.pairs == 100 and r.trans_mean_m == pytest.approx(0.01)
    assert r.trans_mean_pct == pytest.approx(1.0) and r.trans_m.shape == (100,)


def test_ate_ignores_the_world_frame_and_measures_the_rest():
    t = np.linspace(0.0, 3.0, 20)
    gt = np.column_stack([10 * np.sin(t), 10 * (1 - np.cos(t)), t])
    c, s = math.cos(0.7), math.sin(0.7)  # the same path in another world frame
    est = np.column_stack([c * gt[:, 0] - s * gt[:, 1] + 3.0, s * gt[:, 0] + c * gt[:, 1] - 1.0,
                           gt[:, 2] + 0.7])
    assert bfar.ate(est, gt).rmse_m == pytest.approx(0.0, abs=1e-9)
    assert bfar.ate(est, gt, align=False).rmse_m == pytest.approx(0.0, abs=1e-9)  # from pose 0
    jump = straight(20)
    jump[1:, 1] += 0.5  # half a metre sideways after the first frame
    unaligned = bfar.ate(jump, straight(20), align=False)
    assert unaligned.rmse_m == pytest.approx(0.5 * math.sqrt(19 / 20))
    assert unaligned.errors_m.shape == (20,) and unaligned.max_m == pytest.approx(0.5)
    assert bfar.ate(jump, straight(20)).rmse_m < unaligned.rmse_m


def test_rotation_error_in_degrees():
    gt = straight(11)
    est = gt.copy()
    est[:, 2] = np.arange(11) * math.radians(0.1)  # 0.1 degree per pair too much turning
    r = bfar.rpe(est, gt)
    assert r.rot_mean_deg == pytest.approx(0.1) and r.rot_max_deg == pytest.approx(0.1)
    assert bfar.rpe(est[:1], gt[:1]) is None  # no pair


def test_the_array_metrics_equal_those_of_a_run(tmp_path):
    folder = tmp_path / "urban"
    bfar.simulate("urban", frames=30, seed=4, out=folder)
    run = bfar.run_odometry(bfar.Sequence(folder), lengths_m=[5.0, 10.0], step=2)
    assert run.poses.shape == run.ground_truth.shape  # one ground-truth pose per scan
    m = run.metrics
    d = bfar.kitti_drift(run.poses, run.ground_truth, lengths_m=[5.0, 10.0], step=2)
    assert d.trans_err_pct == m.drift_trans_pct and d.segments == m.drift_segments
    assert bfar.ate(run.poses, run.ground_truth).rmse_m == pytest.approx(m.ate_m, rel=1e-12)
    assert bfar.rpe(run.poses, run.ground_truth).trans_rmse_m == pytest.approx(
        m.rpe_trans_rmse_m, rel=1e-12)


def test_errors_name_what_is_wrong():
    gt = straight(10)
    with pytest.raises(bfar.InputError, match="estimate has 9"):
        bfar.ate(gt[:9], gt)
    bad = gt.copy()
    bad[3, 1] = np.nan
    with pytest.raises(bfar.InputError, match="not finite"):
        bfar.rpe(bad, gt)
    with pytest.raises(bfar.ConfigError) as info:
        bfar.kitti_drift(gt, gt, step=0)
    assert info.value.field == "step"
    with pytest.raises(TypeError):  # (n, 2) is not a pose array
        bfar.ate(gt[:, :2].copy(), gt[:, :2].copy())
