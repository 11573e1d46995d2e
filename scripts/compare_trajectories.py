#!/usr/bin/env python3
"""Compare every est_tum.txt under two `bfar odometry --out` folders.

Prints, per file, the worst translation difference (m) and yaw difference
(rad) between matching lines, and exits 1 if any exceeds the tolerances
(1e-6 m, 1e-7 rad) or the stamps differ.
"""
import math
import pathlib
import sys


def read_tum(path):
    rows = []
    for line in path.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        t, x, y, z, qx, qy, qz, qw = map(float, line.split())
        yaw = 2.0 * math.atan2(qz, qw)
        rows.append((t, x, y, yaw))
    return rows


def main(a, b, tol_m=1e-6, tol_rad=1e-7):
    a, b = pathlib.Path(a), pathlib.Path(b)
    bad = False
    files = sorted(p.relative_to(a) for p in a.rglob("est_tum.txt"))
    if not files:
        print("no est_tum.txt under", a)
        return 1
    worst_m = worst_rad = 0.0
    for rel in files:
        ra, rb = read_tum(a / rel), read_tum(b / rel) if (b / rel).exists() else None
        if rb is None or len(ra) != len(rb):
            print(f"{rel}: missing or different length")
            bad = True
            continue
        dm = dr = 0.0
        for (ta, xa, ya, wa), (tb, xb, yb, wb) in zip(ra, rb):
            if ta != tb:
                bad = True
            dm = max(dm, math.hypot(xa - xb, ya - yb))
            dr = max(dr, abs(math.remainder(wa - wb, 2 * math.pi)))
        worst_m, worst_rad = max(worst_m, dm), max(worst_rad, dr)
        flag = "" if dm <= tol_m and dr <= tol_rad else "  <-- over tolerance"
        bad |= bool(flag)
        print(f"{rel}: {len(ra)} poses, max |dt| {dm:.3e} m, max |dyaw| {dr:.3e} rad{flag}")
    print(f"worst: {worst_m:.3e} m, {worst_rad:.3e} rad over {len(files)} files")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
