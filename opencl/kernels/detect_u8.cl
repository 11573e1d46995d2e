// uint8 scans. detect_u8: one work item per row (scan x azimuth) of a whole
// batch, for CA/GO/SO (sliding or prefix sums), fixed and k-strongest;
// os_u8_tiles: OS, one work item per tile of 32 cells (common.cl); TM is
// tm_u8.cl's.
//
// Every test but one is an integer comparison against tables the host built
// with the reference arithmetic (opencl/cl_tables.cpp), so masks are
// bit-identical to the scalar oracle whatever the device's floating point
// does. The exception, limit_row_prefix, evaluates the reference expression
// itself in IEEE double (cl_khr_fp64, no contraction) for full raw windows.
// The tables:
//   limit[m*256 + x]  number of window sums U of m cells with T(U) < v(x)
//   q[x]              largest y with T(v(y)) < v(x), or -1 (OS)
//   per_n[2n], [2n+1] OS rank / TM trims for a window of n training cells
// Window sums are exact 64-bit integers (wrapping is harmless: the true sums
// fit, and modular add/subtract of a sliding window stays exact).

#if BFAR_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif

// Inclusive prefix sum of 16 lanes (mod 2^16). Lane shifts within each
// 64-bit group of four lanes are 64-bit shifts (PoCL compiles the equivalent
// lane swizzles to slow element-wise code); the additions stay 16-bit, so no
// carry crosses a lane. Then each group adds the exclusive sum of the groups
// before it, broadcast to its four lanes by a multiply.
inline ushort16 scan16(ushort16 v) {
  v += as_ushort16(as_ulong4(v) << (ulong4)16);
  v += as_ushort16(as_ulong4(v) << (ulong4)32);
  const ulong4 totals = as_ulong4(v) >> (ulong4)48;  // each group's sum, < 2^16
  ulong4 before = (ulong4)(0, totals.s0, totals.s1, totals.s2);
  before += (ulong4)(0, before.s0, before.s1, before.s2);
  before += (ulong4)(0, 0, before.s0, before.s1);
  return v + as_ushort16((before & (ulong4)0xFFFF) * (ulong4)0x0001000100010001UL);
}

// CA/GO/SO on exact side sums L (ml cells) and R (mr cells) of a possibly
// truncated window. T(max(zl, zr)) = max(T(zl), T(zr)) as T is
// nondecreasing, and likewise for min: GO/SO test each side against its own
// table; with one side empty they are CA over the other.
inline bool window_hit(int est, ulong L, ulong R, uint ml, uint mr, global const ulong* limit,
                       uint xi) {
  if (est == EST_CA || ml == 0u || mr == 0u) return (L + R) < limit[(ml + mr) * 256u + xi];
  const bool left = L < limit[ml * 256u + xi];
  const bool right = R < limit[mr * 256u + xi];
  return est == EST_GO ? (left && right) : (left || right);
}

#define MODE_LIMIT 0
// (U8Mode 1 and 2, OS and TM, are the tile kernels'.)
#define MODE_LEVEL 3
#define MODE_KSTRONGEST 4


#if BFAR_FP64
// MODE_LIMIT for the raw domain with 2*train*255 < 2^16 and fp64 (the host
// checks all three), the whole gate [g0, g1) of one row. PoCL does not
// vectorize the sliding loop of detect_u8, so this path is written with
// explicit vectors. First an exact prefix sum of the row, mod 2^16:
//   prefix[j] = x[0] + ... + x[j-1]  (mod 2^16), j in [0, bins].
// A window side (at most train cells) or CA's total (at most 2*train cells)
// is below 2^16, so its difference of prefixes mod 2^16 is the exact sum,
// equal to the sliding sums of the general path (fixed[x] == x here).
//   Edge cells (partial windows) use those sums with the limit tables, as the
//   general path does.
//   The interior [f0, f1) (full windows) goes 16 cells at a time: U from four
//   prefix loads, then the reference test itself, as limit_test of
//   cpu/avx2_rows.cpp does: v(x) = x, Z = double(U) * inv with inv the
//   host's mean_factor (1/m), T = a*Z + b (b = 0 for CFAR: a*Z + 0 only turns
//   -0 into +0, which compares the same), hit iff double(x) > T. The limit
//   table is built from the same expression, so both forms agree. For GO/SO,
//   max/min of the side sums gives the max/min of the side means (multiplying
//   by inv and rounding are nondecreasing). Contraction is off for the whole
//   program, so a*Z + b is not fused.
void limit_row_prefix(global const uchar* x, global uchar* m, uint bins, uint g0, uint g1,
                      global const ulong* limit, int est, uint train, uint guard,
                      uint min_cells, local ushort* prefix, double inv, double a, double b) {
  prefix[0] = 0;
  uint j = 0;
  // The running total stays in a vector (its last lane broadcast), which
  // keeps the loop-carried chain short.
  ushort16 carry = (ushort16)0;
  for (; j + 16u <= bins; j += 16u) {
    const ushort16 p = scan16(convert_ushort16(LOAD16_U8(x + j))) + carry;
    STORE16_LOCAL_U16(p, prefix + j + 1u);
    carry = p.sffffffffffffffff;
  }
  ushort run = carry.s0;
  for (; j < bins; ++j) {
    run += x[j];
    prefix[j + 1u] = run;
  }
  // Full windows: cells [f0, f1) of the gate; vectors only where 16 fit.
  const uint reach = train + guard;
  uint f0 = max(g0, reach);
  uint f1 = bins > reach ? min(g1, bins - reach) : 0u;
  if (f1 < f0 + 16u) f0 = f1 = g1;  // all cells through the scalar loop
  uint lb, le, rb, re;
  for (uint i = g0; i < g1; ++i) {
    if (i == f0) {
      const uint lo_l = guard + train, lo_r = guard + 1u;  // offsets of the four loads
      for (uint c = f0; c < f1; c += 16u) {
        if (c + 16u > f1) c = f1 - 16u;  // one overlapping vector, no scalar tail
        const ushort16 left =
            LOAD16_LOCAL_U16(prefix + c - guard) - LOAD16_LOCAL_U16(prefix + c - lo_l);
        const ushort16 right =
            LOAD16_LOCAL_U16(prefix + c + lo_r + train) - LOAD16_LOCAL_U16(prefix + c + lo_r);
        const ushort16 u = est == EST_CA   ? left + right
                           : est == EST_GO ? max(left, right)
                                           : min(left, right);
        const double16 z = convert_double16(convert_int16(u)) * inv;
        const double16 t = a * z + b;
        const long16 hit = convert_double16(convert_int16(LOAD16_U8(x + c))) > t;  // -1 or 0
        STORE16_U8(convert_uchar16(convert_int16(hit) & 1), m + c);
      }
      i = f1;
      if (i >= g1) break;
    }
    WINDOW(i);
    const uint ml = le - lb, mr = re - rb, n = ml + mr;
    const uint L = (ushort)(prefix[le] - prefix[lb]), R = (ushort)(prefix[re] - prefix[rb]);
    m[i] = n >= min_cells && window_hit(est, L, R, ml, mr, limit, x[i]);
  }
}
#endif

kernel void detect_u8(global const uchar* in, global uchar* mask, global const ulong* row_off,
                      global const uint4* row_info, uint rows, global const ulong* fixed,
                      global const ulong* limit, global const int* q, global const int* per_n,
                      int mode, int est, uint train, uint guard, uint min_cells, int level, uint k,
                      int identity, local ushort* prefix, int vector_test, ulong inv_bits,
                      ulong a_bits, ulong b_bits) {
  const uint r = (uint)get_global_id(0);
  if (r >= rows) return;
  const uint4 info = row_info[r];  // bins, gate begin, gate end, valid
  const uint bins = info.x, g0 = info.y, g1 = info.z;
  global const uchar* x = in + row_off[r];
  global uchar* m = mask + row_off[r];
  if (clear_outside_gate(m, info)) return;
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

#if BFAR_FP64
  if (mode == MODE_LIMIT && vector_test) {
    limit_row_prefix(x, m, bins, g0, g1, limit, est, train, guard, min_cells, prefix,
                     as_double(inv_bits), as_double(a_bits), as_double(b_bits));
    return;
  }
#endif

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
      m[i] = n >= min_cells && window_hit(est, L, R, ml, mr, limit, x[i]);
    }
    return;
  }

  // OS and TM are the tile kernels' (os_u8_tiles, tm_u8.cl).
}

// OS, one cell: the rank-th smallest training cell is <= q[x] iff at least
// rank cells are (q[x] = -1: no estimate lies below x).
inline uchar os_cell(global const uchar* x, uint i, uint bins, uint train, uint guard,
                     uint min_cells, global const int* q, global const int* per_n) {
  uint lb, le, rb, re;
  WINDOW(i);
  const uint n = (le - lb) + (re - rb);
  const int level_i = q[x[i]];
  if (n < min_cells || level_i < 0) return 0;
  int count = 0;
  for (uint j = lb; j < le; ++j) count += (int)x[j] <= level_i;
  for (uint j = rb; j < re; ++j) count += (int)x[j] <= level_i;
  return count >= per_n[2u * n];
}

// OS tiles are 32 cells: one AVX2 register of uchar lanes on PoCL. OpenCL C
// has no 32-lane vectors; clang's ext_vector_type gives them, other
// compilers take two uchar16 halves.
#define OS_TILE 32u
#if defined(__clang__)
typedef uchar os_uchar32 __attribute__((ext_vector_type(32)));
typedef char os_char32 __attribute__((ext_vector_type(32)));
typedef os_uchar32 os_uchar32_u __attribute__((aligned(1)));
#define OS_LOAD(as, p) (*(const as os_uchar32_u*)(p))
#define OS_STORE(v, as, p) (*(as os_uchar32_u*)(p) = (v))
#define OS_VECTOR os_uchar32
#define OS_COUNT os_char32
#define OS_AS_UCHAR(v) __builtin_astype((v), os_uchar32)
#define OS_HALVES 1u
#else
#define OS_LOAD(as, p) vload16(0, p)
#define OS_STORE(v, as, p) vstore16(v, 0, p)
#define OS_VECTOR uchar16
#define OS_COUNT char16
#define OS_AS_UCHAR(v) as_uchar16(v)
#define OS_HALVES 2u
#endif

// OS for the OS_TILE full-window cells at p (p = x + v0): the same count as
// os_cell, lane by lane, in uchar lanes (2 * train <= 255, checked by the
// host), stored like store_tile16 (whole tile at once, else only the lanes
// of [lo, hi)). Each lane's level is gathered from level8 = max(q, 0); q is
// -1 exactly for x <= never_max (q is nondecreasing: the host checks), so
// those lanes are masked off by one comparison. A comparison is -1 where true.
inline void os_vector(global const uchar* p, global uchar* m, uint c, uint lo, uint hi, uint v0,
                      global const uchar* level8, int never_max, uint train, uint guard,
                      uchar rank) {
  uchar level_lanes[OS_TILE], hit_lanes[OS_TILE];
  for (uint l = 0; l < OS_TILE; ++l) level_lanes[l] = level8[p[l]];
  const uint lanes = OS_TILE / OS_HALVES;
  for (uint h = 0; h < OS_HALVES; ++h) {
    const OS_VECTOR level = OS_LOAD(private, level_lanes + h * lanes);
    global const uchar* left = p + h * lanes - guard - train;
    global const uchar* right = p + h * lanes + guard + 1u;
    // One count per side, so the two chains of additions overlap.
    OS_COUNT cl = (OS_COUNT)0, cr = (OS_COUNT)0;
    for (uint j = 0; j < train; ++j) {
      cl -= OS_LOAD(global, left + j) <= level;
      cr -= OS_LOAD(global, right + j) <= level;
    }
    const OS_VECTOR cut = OS_LOAD(global, p + h * lanes);
    OS_VECTOR hit = OS_AS_UCHAR(OS_AS_UCHAR(cl + cr) >= (OS_VECTOR)rank) & (OS_VECTOR)1;
    if (never_max >= 0) hit &= OS_AS_UCHAR(cut > (OS_VECTOR)(uchar)never_max);
    if (lo == c && hi == c + OS_TILE) OS_STORE(hit, global, m + c + h * lanes);
    else OS_STORE(hit, private, hit_lanes + h * lanes);
  }
  if (lo == c && hi == c + OS_TILE) return;
  for (uint i = lo; i < hi; ++i) m[i] = hit_lanes[i - v0];
}

// OS on uint8 scans, one work item per tile of OS_TILE cells (common.cl).
kernel void os_u8_tiles(global const uchar* in, global uchar* mask, global const ulong* row_off,
                        global const uint4* row_info, uint rows, global const int* q,
                        global const int* per_n, uint train, uint guard, uint min_cells,
                        int vector_ok, global const uchar* level8, int never_max) {
  const uint r = (uint)get_global_id(1), c = (uint)get_global_id(0) * OS_TILE;
  if (r >= rows) return;
  const uint4 info = row_info[r];
  global const uchar* x = in + row_off[r];
  global uchar* m = mask + row_off[r];
  uint a, b, lo, hi, v0;
  if (!tile_cells(m, info, c, OS_TILE, train + guard, vector_ok != 0, &a, &b, &lo, &hi, &v0))
    return;
  const uint bins = info.x;
  if (lo < hi)
    os_vector(x + v0, m, c, lo, hi, v0, level8, never_max, train, guard,
              (uchar)per_n[2u * 2u * train]);
  for (uint i = a; i < lo; ++i) m[i] = os_cell(x, i, bins, train, guard, min_cells, q, per_n);
  for (uint i = hi; i < b; ++i) m[i] = os_cell(x, i, bins, train, guard, min_cells, q, per_n);
}
