import threading
import time

import numpy as np
import pytest

import bfar
from numpy_cfar import ca_cumsum, os_partition

CONFIGS = [
    dict(detector="bfar", estimator="ca", train=20, guard=2, scale=1.0, offset=20.0),
    dict(detector="cfar", estimator="go", train=16, guard=3, pfa_ub=1e-3, domain="power"),
    dict(detector="bfar", estimator="so", train=12, guard=2, scale=1.2, offset=5.0, domain="amplitude"),
    dict(detector="cfar", estimator="os", train=20, guard=2, rank=30, scale=2.0),
    dict(detector="bfar", estimator="tm", train=20, guard=2, trim=(4, 8), scale=1.0, offset=10.0),
    dict(detector="kstrongest", k=12, z_min=60.0),
    dict(detector="fixed", offset=50.0),
]


def test_ca_matches_numpy_reference(scan_u8):
    det = bfar.Detector("bfar", estimator="ca", train=20, guard=2, scale=1.0, offset=20.0)
    out = det.detect(scan_u8, want_threshold=True)
    ref, threshold = ca_cumsum(scan_u8, 20, 2, 1.0, 20.0)
    # Away from exact ties the decision cannot depend on rounding.
    clear = np.abs(scan_u8 - threshold) > 1e-6
    assert np.array_equal(out.mask.astype(bool)[clear], ref[clear])
    tested = ~np.isnan(out.threshold)
    assert np.allclose(out.threshold[tested], threshold[tested], rtol=1e-6)


def test_os_matches_numpy_reference(scan_u8):
    scan = scan_u8[:64].astype(np.float32)
    det = bfar.Detector("cfar", estimator="os", train=20, guard=2, rank=30, scale=1.5)
    out = det.detect(scan, want_threshold=True)
    ref = os_partition(scan, 20, 2, 30, 1.5)
    inner = slice(22, -22)  # the reference tests full windows only
    clear = np.abs(scan - out.threshold)[:, inner] > 1e-4
    assert np.array_equal(out.mask.astype(bool)[:, inner][clear], ref[:, inner][clear])


@pytest.mark.parametrize("config", CONFIGS, ids=lambda c: f"{c['detector']}-{c.get('estimator', '')}")
@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_backends_bit_for_bit(scan_u8, supported_backends, config, dtype):
    scan = scan_u8[:96].astype(dtype)  # a quarter scan: the scalar OS/TM oracle is slow
    want = config["detector"] in ("bfar", "cfar")
    ref = bfar.Detector(**config, backend="scalar").detect(scan, want_threshold=want, want_noise=want)
    assert ref.mask.dtype == np.uint8 and ref.mask.shape == scan.shape
    for name in supported_backends:
        got = bfar.Detector(**config, backend=name).detect(scan, want_threshold=want, want_noise=want)
        assert np.array_equal(got.mask, ref.mask), name
        assert np.array_equal(got.azimuth, ref.azimuth) and np.array_equal(got.bin, ref.bin), name
        if want:
            assert np.array_equal(got.threshold, ref.threshold, equal_nan=True), name
            assert np.array_equal(got.noise, ref.noise, equal_nan=True), name


def test_points_agree_with_mask(scan_u8):
    out = bfar.Detector(scale=1.0, offset=20.0).detect(scan_u8, resolution=0.0438)
    assert len(out) == int(out.mask.sum()) > 0
    assert np.array_equal(np.argwhere(out.mask), np.stack([out.azimuth, out.bin], axis=1))
    assert np.array_equal(out.value, scan_u8[out.azimuth, out.bin].astype(np.float32))
    assert np.allclose(out.range_m, (out.bin + 0.5) * 0.0438)
    assert out.threshold is None and out.noise is None
    assert bfar.Detector().detect(scan_u8).range_m is None


def test_outputs_own_their_memory(scan_u8):
    det = bfar.Detector(offset=20.0)
    first = det.detect(scan_u8).mask
    second = det.detect(np.zeros_like(scan_u8)).mask
    assert first.sum() > 0 and second.sum() == 0  # the second call did not overwrite the first
    first[:] = 0  # writable


def test_range_gate(scan_u8):
    out = bfar.Detector(offset=20.0, min_range=10.0, max_range=50.0).detect(scan_u8, resolution=0.0438)
    assert out.range_m.min() >= 10.0 and out.range_m.max() <= 50.0
    with pytest.raises(bfar.ConfigError, match="resolution"):
        bfar.Detector(min_range=10.0).detect(scan_u8)


def test_views_in_place_and_refusals(scan_u8):
    det = bfar.Detector(offset=20.0)
    part = scan_u8[10:200, 100:900]  # rows contiguous, row stride > bins: read in place
    assert not part.flags.c_contiguous
    assert np.array_equal(det.detect(part).mask, det.detect(np.ascontiguousarray(part)).mask)
    with pytest.raises(bfar.InputError, match="contiguous"):
        det.detect(scan_u8[:, ::2])
    with pytest.raises(TypeError, match="uint8 or float32"):
        det.detect(scan_u8.astype(np.float64))
    with pytest.raises(bfar.InputError, match="2-D"):
        det.detect(scan_u8[0])
    with pytest.raises(TypeError):
        det.detect([[1, 2, 3]])
    bad = scan_u8.astype(np.float32)
    bad[3, 4] = np.nan
    with pytest.raises(bfar.InputError):
        det.detect(bad)


def test_batch_equals_single(scan_u8):
    det = bfar.Detector(scale=1.1, offset=15.0)
    stack = np.stack([np.roll(scan_u8, k, axis=1) for k in range(5)])
    singles = [det.detect(s).mask for s in stack]
    for threads in (1, 2, 0):
        batch = det.detect_batch(stack, threads=threads)
        assert [np.array_equal(b.mask, s) for b, s in zip(batch, singles)] == [True] * 5
    as_list = det.detect_batch(list(stack), threads=2)
    assert all(np.array_equal(b.mask, s) for b, s in zip(as_list, singles))
    with pytest.raises(bfar.InputError, match="dtype"):
        det.detect_batch([stack[0], stack[1].astype(np.float32)])


def test_threads_share_nothing_wrong(scan_u8):
    # The GIL is released in detect(): concurrent calls give the same results.
    det = bfar.Detector(offset=20.0)
    expected = det.detect(scan_u8).mask
    results = [None] * 4

    def work(i):
        own = bfar.Detector(offset=20.0)
        results[i] = [np.array_equal(own.detect(scan_u8).mask, expected),
                      np.array_equal(det.detect(scan_u8).mask, expected)]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [[True, True]] * 4


def test_python_runs_while_a_batch_is_detected(scan_u8):
    # With the GIL held for the whole call, a Python thread could not take one
    # step while it runs; released, it keeps counting.
    det = bfar.Detector(estimator="os", train=20, guard=2, scale=1.0, offset=20.0)
    stack = np.stack([scan_u8] * 16)
    ticks, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        time.sleep(0.01)
        before = ticks[0]
        det.detect_batch(stack, threads=1)
        during = ticks[0] - before
    finally:
        stop.set()
        counter.join()
    assert during > 1000, f"only {during} Python steps ran during detection"


def test_config_errors_name_the_field():
    with pytest.raises(bfar.ConfigError) as info:
        bfar.Detector(train=0)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, bfar.Error)
    assert e.field == "train" and e.value == "0" and e.reason
    assert str(e).startswith("train = 0: ")
    with pytest.raises(bfar.ConfigError, match="estimator"):
        bfar.Detector(estimator="median")
    with pytest.raises(bfar.ConfigError, match="trim"):
        bfar.Detector(estimator="tm", trim=(30, 30))
    with pytest.raises(bfar.ConfigError, match="pfa_ub"):
        bfar.Detector(scale=1.0, pfa_ub=1e-3)


def test_pfa_ub_sets_the_scale():
    det = bfar.Detector("cfar", estimator="ca", train=20, pfa_ub=1e-4)
    assert det.scale == pytest.approx(bfar.scale_for_pfa_ub(1e-4, estimator="ca", train=20))


def test_backends():
    rows = bfar.backends()
    assert rows[-1].name == "scalar" or "scalar" in [r.name for r in rows]
    assert sum(r.active for r in rows) == 1
    active = next(r for r in rows if r.active)
    assert active.supported and bfar.Detector().backend == active.name
    with pytest.raises(bfar.BackendError) as info:
        bfar.Detector(backend="nope")
    assert isinstance(info.value, RuntimeError)
    assert bfar.Detector(backend="scalar").backend == "scalar"
