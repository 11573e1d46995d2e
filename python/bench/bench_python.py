#!/usr/bin/env python3
"""One run, one scan: bfar against the usual Python ways of running CFAR.

On the same 400 x 3768 uint8 scan (the Oxford clip's first scan when
../shared/data/real is there, else reproducible speckle), times
  CA-CFAR   numpy cumsum window sums | scipy.ndimage.correlate1d | bfar
  OS-CFAR   the oscfar package (os_cfar_1d, one row at a time; timed on a few
            rows and scaled to the scan, it is a Python loop per cell) |
            numpy sliding_window_view + partition | bfar
and bfar's per-call overhead on a tiny 4 x 64 scan. Prints medians and the
ratios peer / bfar as a Markdown table, with the CPU it ran on.

    build/python-venv/bin/pip install oscfar   # once; scipy comes with the test extra
    build/python-venv/bin/python python/bench/bench_python.py [--repeats N]
"""

import argparse
import importlib.util
import pathlib
import platform
import statistics
import time

import numpy as np

import bfar
from numpy_cfar import ca_correlate, ca_cumsum, os_partition

TRAIN, GUARD, A, B = 20, 2, 1.0, 20.0  # CA-BFAR T = a * mean + b (raw counts)
RANK, A_OS = 30, 1.5                    # OS: rank 30 of 40 cells


def load_scan() -> tuple:
    clip = pathlib.Path(__file__).resolve().parents[2] / ".." / "shared/data/real/oxford-2019-01-10-14-36-48-clip"
    if clip.is_dir():
        seq = bfar.Sequence(clip)
        return seq[0].data, "Oxford clip, scan 0"
    rng = np.random.default_rng(7)
    return np.clip(rng.exponential(12.0, (400, 3768)), 0, 255).astype(np.uint8), "synthetic speckle"


def median_s(fn, repeats: int) -> float:
    fn()  # warm-up (allocations, caches, lazy set-up)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def load_oscfar():
    """oscfar's cfar module. Importing the package itself needs `fitburst`
    (not on PyPI), which os_cfar_1d does not use: load cfar.py alone."""
    spec = importlib.util.find_spec("oscfar")
    if spec is None:
        return None
    path = pathlib.Path(list(spec.submodule_search_locations)[0]) / "cfar.py"
    module_spec = importlib.util.spec_from_file_location("oscfar_cfar", path)
    module = importlib.util.module_from_spec(module_spec)
    module_spec.loader.exec_module(module)
    return module


def cpu_line() -> str:
    """`grep -m1 'model name' /proc/cpuinfo` and the AVX flags bfar's backends use."""
    model, flags = platform.processor() or "unknown CPU", set()
    try:
        lines = open("/proc/cpuinfo").read().splitlines()
    except OSError:
        lines = []
    model = next((l.split(":", 1)[1].strip() for l in lines if l.startswith("model name")), model)
    flags = next((set(l.split(":", 1)[1].split()) for l in lines if l.startswith("flags")), flags)
    isa = [f for f in ("avx2", "avx512f", "avx512bw") if f in flags]
    return f"{model}; {', '.join(isa) or 'no AVX2'}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--oscfar-rows", type=int, default=4)
    args = parser.parse_args()

    scan, source = load_scan()
    best = next(b.name for b in bfar.backends() if b.active)
    ca = bfar.Detector("bfar", estimator="ca", train=TRAIN, guard=GUARD, scale=A, offset=B)
    os_det = bfar.Detector("cfar", estimator="os", train=TRAIN, guard=GUARD, rank=RANK, scale=A_OS)

    # The numpy references decide as bfar does (ties aside).
    agree = np.mean(ca_cumsum(scan, TRAIN, GUARD, A, B)[0] == ca.detect(scan).mask.astype(bool))
    rows = []

    t_bfar_ca = median_s(lambda: ca.detect(scan), args.repeats)
    for name, fn in (("CA numpy cumsum", ca_cumsum), ("CA scipy.ndimage.correlate1d", ca_correlate)):
        t = median_s(lambda: fn(scan, TRAIN, GUARD, A, B), args.repeats)
        rows.append((name, t, t_bfar_ca))
    rows.append((f"CA bfar ({best})", t_bfar_ca, t_bfar_ca))

    t_bfar_os = median_s(lambda: os_det.detect(scan), args.repeats)
    oscfar = load_oscfar()
    if oscfar is not None:
        k = args.oscfar_rows
        power = scan[:k].astype(np.float64)
        t_rows = median_s(lambda: [oscfar.os_cfar_1d(r, GUARD, TRAIN, RANK, A_OS) for r in power], 3)
        rows.append((f"OS oscfar.os_cfar_1d ({k} rows, x{scan.shape[0] // k})",
                     t_rows * scan.shape[0] / k, t_bfar_os))
    t = median_s(lambda: os_partition(scan, TRAIN, GUARD, RANK, A_OS), max(3, args.repeats // 3))
    rows.append(("OS numpy sliding_window_view + partition", t, t_bfar_os))
    rows.append((f"OS bfar ({best})", t_bfar_os, t_bfar_os))

    tiny = np.ascontiguousarray(scan[:4, :64])
    small = bfar.Detector("bfar", estimator="ca", train=8, guard=2, scale=A, offset=B)
    t_tiny = median_s(lambda: small.detect(tiny), 200)
    t_tiny_np = median_s(lambda: ca_cumsum(tiny, 8, 2, A, B), 200)

    print(f"scan: {scan.shape[0]} x {scan.shape[1]} {scan.dtype} ({source}); CPU: {cpu_line()}")
    print(f"bfar backend: {best}; numpy CA mask agrees with bfar on {100 * agree:.4f} % of cells\n")
    print("| method | median | peer / bfar |")
    print("| --- | ---: | ---: |")
    for name, t, ref in rows:
        print(f"| {name} | {t * 1e3:.2f} ms | {t / ref:.1f}x |")
    print(f"| per-call overhead, 4 x 64 scan: bfar | {t_tiny * 1e6:.1f} µs | |")
    print(f"| per-call, 4 x 64 scan: numpy cumsum CA | {t_tiny_np * 1e6:.1f} µs | |")


if __name__ == "__main__":
    main()
