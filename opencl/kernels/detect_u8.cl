// uint8 scans: one work item per row (scan x azimuth) of a whole batch.
//
// Every test is an integer comparison against tables the host built with the
// reference arithmetic (opencl/cl_tables.cpp), so masks are bit-identical to
// the scalar oracle whatever the device's floating point does:
//   limit[m*256 + x]  number of window sums U of m cells with T(U) < v(x)
//   q[x]              largest y with T(v(y)) < v(x), or -1 (OS)
//   per_n[2n], [2n+1] OS rank / TM trims for a window of n training cells
// Window sums are exact 64-bit integers (wrapping is harmless: the true sums
// fit, and modular add/subtract of a sliding window stays exact).

#define MODE_LIMIT 0
#define MODE_OS 1
#define MODE_TM 2
#define MODE_LEVEL 3
#define MODE_KSTRONGEST 4

#define EST_CA 0
#define EST_GO 1
#define EST_SO 2

// The training window of bin i (kernels/window.hpp): left [lb, le), right [rb, re).
#define WINDOW(i)                                   \
  le = (i) >= guard ? (i) - guard : 0u;             \
  lb = le >= train ? le - train : 0u;               \
  rb = min(bins, (i) + guard + 1u);                 \
  re = min(bins, (i) + guard + 1u + train);

kernel void detect_u8(global const uchar* in, global uchar* mask, global const ulong* row_off,
                      global const uint4* row_info, uint rows, global const ulong* fixed,
                      global const ulong* limit, global const int* q, global const int* per_n,
                      int mode, int est, uint train, uint guard, uint min_cells, int level, uint k,
                      int identity) {
  const uint r = (uint)get_global_id(0);
  if (r >= rows) return;
  const uint4 info = row_info[r];  // bins, gate begin, gate end, valid
  const uint bins = info.x, g0 = info.y, g1 = info.z;
  global const uchar* x = in + row_off[r];
  global uchar* m = mask + row_off[r];
  if (info.w == 0u || g0 >= g1) {
    for (uint i = 0; i < bins; ++i) m[i] = 0;
    return;
  }
  for (uint i = 0; i < g0; ++i) m[i] = 0;
  for (uint i = g1; i < bins; ++i) m[i] = 0;
  uint lb, le, rb, re;

  if (mode == MODE_LEVEL) {
    for (uint i = g0; i < g1; ++i) m[i] = (int)x[i] >= level;
    return;
  }

  if (mode == MODE_KSTRONGEST) {
    // The k-th largest value tau of the candidates (v >= z_min, i.e. x >= level),
    // every cell above it and the farthest cells equal to it.
    uint histogram[256];
    for (int v = 0; v < 256; ++v) histogram[v] = 0;
    for (uint i = g0; i < g1; ++i) histogram[x[i]]++;
    uint above = 0;
    for (int v = 255; v >= level; --v) {
      if (above + histogram[v] >= k) {
        uint needed = k - above;
        for (uint i = g0; i < g1; ++i) m[i] = (int)x[i] > v;
        for (uint i = g1; i > g0 && needed > 0u; --i)
          if ((int)x[i - 1] == v) {
            m[i - 1] = 1;
            --needed;
          }
        return;
      }
      above += histogram[v];
    }
    for (uint i = g0; i < g1; ++i) m[i] = (int)x[i] >= level;  // fewer than k candidates
    return;
  }

  if (mode == MODE_LIMIT) {
    // Sliding exact sums: the window bounds only move forward with i.
    WINDOW(g0);
    uint clb = lb, cle = lb, crb = rb, cre = rb;
    ulong L = 0, R = 0;
    // Full windows: cells [f0, f1) of the gate.
    const uint reach = train + guard;
    const uint f0 = max(g0, reach);
    const uint f1 = bins > reach ? min(g1, bins - reach) : 0u;
    for (uint i = g0; i < g1; ++i) {
      if (i == f0 && f0 < f1) {
        // The interior: both sides hold train cells, each step moves each
        // side by one cell; then the general loop takes the far end.
        WINDOW(i);
        while (cle < le) L += fixed[x[cle++]];
        while (clb < lb) L -= fixed[x[clb++]];
        while (cre < re) R += fixed[x[cre++]];
        while (crb < rb) R -= fixed[x[crb++]];
        global const ulong* full = limit + 2u * train * 256u;
        global const ulong* side = limit + train * 256u;
        if (identity && est == EST_CA) {
          // Raw domain (fixed[x] == x): 32-bit sums (2*train cells of 255
          // fit) without table lookups. The first cell's sum is L + R.
          uint sum = (uint)(L + R);
          m[i] = sum < full[x[i]];
          for (++i; i < f1; ++i) {
            sum += ((uint)x[i - guard - 1u] + (uint)x[i + guard + train]) -
                   ((uint)x[i - guard - 1u - train] + (uint)x[i + guard]);
            m[i] = sum < full[x[i]];
          }
          // CA tests only L + R, so the total (of cell f1 - 1's window) may
          // sit in L: the sliding below goes on exactly (modular sums).
          L = sum;
          R = 0;
        } else {
          for (; i < f1; ++i) {
            if (i > f0) {
              L += fixed[x[i - guard - 1u]] - fixed[x[i - guard - 1u - train]];
              R += fixed[x[i + guard + train]] - fixed[x[i + guard]];
            }
            const uint xi = x[i];
            uchar hit;
            if (est == EST_CA) hit = (L + R) < full[xi];
            else if (est == EST_GO) hit = (L < side[xi]) & (R < side[xi]);
            else hit = (L < side[xi]) | (R < side[xi]);
            // 2*train >= min_cells always (validated).
            m[i] = hit;
          }
        }
        // The cursors of cell i - 1's window, where the sums now are.
        cle = i - 1u - guard;
        clb = cle - train;
        crb = i + guard;
        cre = i + guard + train;
        if (i >= g1) break;
      }
      WINDOW(i);
      while (cle < le) L += fixed[x[cle++]];
      while (clb < lb) L -= fixed[x[clb++]];
      while (cre < re) R += fixed[x[cre++]];
      while (crb < rb) R -= fixed[x[crb++]];
      const uint ml = le - lb, mr = re - rb, n = ml + mr;
      const uint xi = x[i];
      uchar hit = 0;
      if (n >= min_cells) {
        if (est == EST_CA || ml == 0u || mr == 0u) {
          hit = (L + R) < limit[n * 256u + xi];
        } else {
          // T(max(zl, zr)) = max(T(zl), T(zr)) as T is nondecreasing, and
          // likewise for min: test each side against its own table.
          const uchar left = L < limit[ml * 256u + xi];
          const uchar right = R < limit[mr * 256u + xi];
          hit = est == EST_GO ? (left && right) : (left || right);
        }
      }
      m[i] = hit;
    }
    return;
  }

  if (mode == MODE_OS) {
    // The rank-th smallest cell is <= q[x] iff at least rank cells are.
    for (uint i = g0; i < g1; ++i) {
      WINDOW(i);
      const uint n = (le - lb) + (re - rb);
      const int level_i = q[x[i]];
      uchar hit = 0;
      if (n >= min_cells && level_i >= 0) {
        int count = 0;
        for (uint j = lb; j < le; ++j) count += (int)x[j] <= level_i;
        for (uint j = rb; j < re; ++j) count += (int)x[j] <= level_i;
        hit = count >= per_n[2u * n];
      }
      m[i] = hit;
    }
    return;
  }

  // MODE_TM: a sliding histogram of the window; the kept cells' exact sum
  // is read off it in ascending order.
  uint histogram[256];
  for (int v = 0; v < 256; ++v) histogram[v] = 0;
  WINDOW(g0);
  uint clb = lb, cle = lb, crb = rb, cre = rb;
  for (uint i = g0; i < g1; ++i) {
    WINDOW(i);
    while (cle < le) histogram[x[cle++]]++;
    while (clb < lb) histogram[x[clb++]]--;
    while (cre < re) histogram[x[cre++]]++;
    while (crb < rb) histogram[x[crb++]]--;
    const uint n = (le - lb) + (re - rb);
    uchar hit = 0;
    if (n >= min_cells) {
      const uint lo = (uint)per_n[2u * n], hi = (uint)per_n[2u * n + 1u];
      const uint kept = n - lo - hi;
      uint skip = lo, take = kept;
      ulong sum = 0;
      for (int v = 0; v < 256 && take > 0u; ++v) {
        uint c = histogram[v];
        const uint s = min(c, skip);
        skip -= s;
        c -= s;
        const uint t = min(c, take);
        take -= t;
        sum += fixed[v] * (ulong)t;
      }
      hit = sum < limit[kept * 256u + x[i]];
    }
    m[i] = hit;
  }
}
