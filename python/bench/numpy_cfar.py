"""CFAR in plain NumPy / SciPy: the peers bench_python.py times and the
reference tests/test_detector.py checks bfar against. Same window rule as
bfar (core/window.hpp): `guard` then up to `train` cells per side, truncated
at the ends of the range axis, a cell tested when it has >= `train` cells."""

import numpy as np
import scipy.ndimage


def _window_counts(bins: int, train: int, guard: int):
    i = np.arange(bins)
    lb, le = np.clip(i - guard - train, 0, bins), np.clip(i - guard, 0, bins)
    rb, re = np.clip(i + guard + 1, 0, bins), np.clip(i + guard + 1 + train, 0, bins)
    return lb, le, rb, re, (le - lb) + (re - rb)


def ca_cumsum(scan, train, guard, a, b):
    """CA-BFAR T = a * mean + b from cumulative sums; returns (mask, threshold)."""
    x = scan.astype(np.float64)
    lb, le, rb, re, n = _window_counts(x.shape[1], train, guard)
    c = np.concatenate([np.zeros((x.shape[0], 1)), np.cumsum(x, axis=1)], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        threshold = a * (c[:, le] - c[:, lb] + c[:, re] - c[:, rb]) / n + b
    return (x > threshold) & (n >= train), threshold


def ca_correlate(scan, train, guard, a, b):
    """The same with scipy.ndimage.correlate1d window sums; returns the mask."""
    kernel = np.r_[np.ones(train), np.zeros(2 * guard + 1), np.ones(train)]
    x = scan.astype(np.float64)
    total = scipy.ndimage.correlate1d(x, kernel, axis=1, mode="constant")
    n = scipy.ndimage.correlate1d(np.ones(x.shape[1]), kernel, mode="constant")
    return (x > a * total / n + b) & (n >= train)


def os_partition(scan, train, guard, rank, a):
    """OS-CFAR T = a * (rank-th smallest cell), full windows only (the ends
    of each row are left untested); returns the mask."""
    half = train + guard
    w = np.lib.stride_tricks.sliding_window_view(scan, 2 * half + 1, axis=1)
    cells = np.concatenate([w[..., :train], w[..., -train:]], axis=-1)
    z = np.partition(cells, rank - 1, axis=-1)[..., rank - 1].astype(np.float32)
    mask = np.zeros(scan.shape, bool)
    mask[:, half:-half] = scan[:, half:-half] > a * z
    return mask
