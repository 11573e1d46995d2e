// TM on uint8 scans, one work item per tile of 16 cells (common.cl), the
// CPU's scheme (cpu/trimmed_sums.hpp, docs/architecture.md): the reference
// adds the fixed-point values of the sorted window's middle, an integer S
// that is the window's total less its lo smallest and hi largest cells, so
//   max(total - (lo + hi) fixed[max], kept fixed[min])  <=  S
//   S  <=  min(total - (lo + hi) fixed[min], kept fixed[max]),
// with max and min the window's extremes. A cell whose bounds fall on one side
// of limit[kept][x] is decided; the others get S itself. Detection is
// S < limit[kept * 256 + x] (cl_tables.hpp), as in the reference.

// The value next beyond `bound` among cells [b, e) (the largest below it, or
// the smallest above it), and how many cells hold it, merged into *best, *ties.
inline void tm_next(global const uchar* x, uint b, uint e, int bound, int largest, int* best,
                    uint* ties) {
  for (uint j = b; j < e; ++j) {
    const int v = x[j];
    if (largest ? v >= bound : v <= bound) continue;
    if (v == *best) ++*ties;
    else if (largest ? v > *best : v < *best) {
      *best = v;
      *ties = 1;
    }
  }
}

// Trims of up to TM_MAX_TRIM cells are kept in a sorted private list, and a
// tile's trims of up to TM_NET_TRIM cells a side in vectors (tm_vector).
#define TM_MAX_TRIM 32u
#define TM_NET_TRIM 8u

// Inserts v into the list of the `count` most extreme values seen (best[0]
// the most extreme), holding *have of them.
inline void tm_keep(uchar* best, uint* have, uint count, uchar v, int largest) {
  uint p = *have;
  if (p == count) {
    if (largest ? v <= best[count - 1u] : v >= best[count - 1u]) return;
    --p;  // the last one drops out
  } else {
    ++*have;
  }
  for (; p > 0u && (largest ? best[p - 1u] < v : best[p - 1u] > v); --p) best[p] = best[p - 1u];
  best[p] = v;
}

// The sum of fixed[] over the `count` largest (largest != 0) or smallest
// cells of the window [lb, le) + [rb, re) (count <= its cells): one pass
// with a sorted list, or, for more than TM_MAX_TRIM, one pass per distinct
// value taken (ties taken together).
inline ulong tm_extreme_sum(global const uchar* x, uint lb, uint le, uint rb, uint re, uint count,
                            int largest, global const ulong* fixed) {
  ulong sum = 0;
  if (count <= TM_MAX_TRIM) {
    uchar best[TM_MAX_TRIM];
    uint have = 0;
    if (count == 0u) return 0;
    for (uint j = lb; j < le; ++j) tm_keep(best, &have, count, x[j], largest);
    for (uint j = rb; j < re; ++j) tm_keep(best, &have, count, x[j], largest);
    for (uint j = 0; j < count; ++j) sum += fixed[best[j]];
    return sum;
  }
  int bound = largest ? 256 : -1;  // every cell beyond bound is taken
  while (count > 0u) {
    int best = largest ? -1 : 256;
    uint ties = 0;
    tm_next(x, lb, le, bound, largest, &best, &ties);
    tm_next(x, rb, re, bound, largest, &best, &ties);
    const uint take = min(ties, count);
    sum += fixed[best] * (ulong)take;
    count -= take;
    bound = best;
  }
  return sum;
}

// The window total's trimmed part for cell i: S of the header. A trim of
// more than half the window is taken as the total less the other cells (so
// no list holds more than train cells).
inline ulong tm_side_sum(global const uchar* x, uint lb, uint le, uint rb, uint re, uint count,
                         int largest, ulong total, global const ulong* fixed) {
  const uint n = (le - lb) + (re - rb);
  if (2u * count <= n) return tm_extreme_sum(x, lb, le, rb, re, count, largest, fixed);
  return total - tm_extreme_sum(x, lb, le, rb, re, n - count, !largest, fixed);
}

inline ulong tm_trimmed(global const uchar* x, uint lb, uint le, uint rb, uint re, uint lo,
                        uint hi, ulong total, global const ulong* fixed) {
  return total - tm_side_sum(x, lb, le, rb, re, lo, 0, total, fixed) -
         tm_side_sum(x, lb, le, rb, re, hi, 1, total, fixed);
}

// One cell with any window (truncated ones too), exactly.
inline uchar tm_cell(global const uchar* x, uint i, uint bins, uint train, uint guard,
                     uint min_cells, global const ulong* fixed, global const ulong* limit,
                     global const int* per_n) {
  uint lb, le, rb, re;
  WINDOW(i);
  const uint n = (le - lb) + (re - rb);
  if (n < min_cells) return 0;
  const uint lo = (uint)per_n[2u * n], hi = (uint)per_n[2u * n + 1u];
  ulong total = 0;
  for (uint j = lb; j < le; ++j) total += fixed[x[j]];
  for (uint j = rb; j < re; ++j) total += fixed[x[j]];
  const ulong s = tm_trimmed(x, lb, le, rb, re, lo, hi, total, fixed);
  return s < limit[(n - lo - hi) * 256u + x[i]];
}

// The 16 full-window cells at p (p = x + v0), stored like store_tile16: the
// window extremes of all lanes in uchar16 vectors; the totals in uint16
// vectors where fixed[x] == x (the raw domain: 2 * train cells of 255 fit,
// checked by the host), else slid along the tile lane by lane (exact: modular
// sums of a total that fits); the screen, then S for the lanes it leaves open.
inline void tm_vector(global const uchar* p, global uchar* m, uint c, uint lo_cell, uint hi_cell, uint v0,
                      uint train, uint guard, uint lo, uint hi, int identity,
                      global const ulong* fixed, global const ulong* limit) {
  global const uchar* left = p - guard - train;
  global const uchar* right = p + guard + 1u;
  const uint kept = 2u * train - lo - hi, trims = lo + hi;
  global const ulong* lim = limit + kept * 256u;
  uchar16 mx = (uchar16)0, mn = (uchar16)255;
  uint16 sum = (uint16)0;
  for (uint j = 0; j < train; ++j) {
    const uchar16 l = LOAD16_U8(left + j), r = LOAD16_U8(right + j);
    mx = max(mx, max(l, r));
    mn = min(mn, min(l, r));
    if (identity) sum += convert_uint16(l) + convert_uint16(r);
  }
  ulong total[16], t[16];
  uchar hit[16], open[16];
  if (identity) {
    // Every value below 2^32 (2 * train * 255 does): the bounds in uint lanes.
    uint limits[16];
    for (uint l = 0; l < 16u; ++l) limits[l] = (uint)lim[p[l]];
    const uint16 t16 = vload16(0, limits), wmx = convert_uint16(mx), wmn = convert_uint16(mn);
    const uint16 over = (uint16)trims * wmx;
    const uint16 lower = max(select((uint16)0, sum - over, sum >= over), (uint16)kept * wmn);
    const uint16 upper = min(sum - (uint16)trims * wmn, (uint16)kept * wmx);
    vstore16(convert_uchar16(upper < t16) & (uchar16)1, 0, hit);
    vstore16(convert_uchar16((upper >= t16) & (lower < t16)) & (uchar16)1, 0, open);
    vstore16(convert_ulong16(sum), 0, total);
    vstore16(convert_ulong16(t16), 0, t);
  } else {
    uchar mx_lanes[16], mn_lanes[16];
    vstore16(mx, 0, mx_lanes);
    vstore16(mn, 0, mn_lanes);
    ulong sl = 0, sr = 0;
    for (uint j = 0; j < train; ++j) {
      sl += fixed[left[j]];
      sr += fixed[right[j]];
    }
    for (uint l = 0; l < 16u; ++l) {
      if (l > 0u) {
        sl += fixed[left[l - 1u + train]] - fixed[left[l - 1u]];
        sr += fixed[right[l - 1u + train]] - fixed[right[l - 1u]];
      }
      const ulong s = sl + sr, fmax = fixed[mx_lanes[l]], fmin = fixed[mn_lanes[l]];
      const ulong over = (ulong)trims * fmax;
      const ulong lower = max(s >= over ? s - over : 0ul, (ulong)kept * fmin);
      const ulong upper = min(s - (ulong)trims * fmin, (ulong)kept * fmax);
      total[l] = s;
      t[l] = lim[p[l]];
      hit[l] = upper < t[l];
      open[l] = upper >= t[l] && lower < t[l];
    }
  }
  uchar any_open = 0;
  for (uint i = lo_cell; i < hi_cell; ++i) any_open |= open[i - v0];
  if (any_open && lo <= TM_NET_TRIM && hi <= TM_NET_TRIM) {
    // The trims of all 16 lanes at once: the lo smallest and hi largest
    // cells of every lane's window by compare-exchange into sorted lists
    // (padding 255 and 0 only ties with cells of those values: the values
    // taken, and so the sums, are the window's own).
    uchar16 low[TM_NET_TRIM], high[TM_NET_TRIM];
    for (uint k = 0; k < lo; ++k) low[k] = (uchar16)255;
    for (uint k = 0; k < hi; ++k) high[k] = (uchar16)0;
    for (uint j = 0; j < 2u * train; ++j) {
      const uchar16 v = LOAD16_U8(j < train ? left + j : right + (j - train));
      uchar16 up = v, down = v;
      for (uint k = 0; k < hi; ++k) {
        const uchar16 h = high[k];
        high[k] = max(h, up);
        up = min(h, up);
      }
      for (uint k = 0; k < lo; ++k) {
        const uchar16 d = low[k];
        low[k] = min(d, down);
        down = max(d, down);
      }
    }
    uchar trim_lanes[2u * TM_NET_TRIM][16];
    for (uint k = 0; k < lo; ++k) vstore16(low[k], 0, trim_lanes[k]);
    for (uint k = 0; k < hi; ++k) vstore16(high[k], 0, trim_lanes[lo + k]);
    for (uint l = 0; l < 16u; ++l) {
      if (!open[l]) continue;
      ulong s = total[l];
      for (uint k = 0; k < trims; ++k) s -= fixed[trim_lanes[k][l]];
      hit[l] = s < t[l];
    }
  } else if (any_open) {
    for (uint i = lo_cell; i < hi_cell; ++i) {
      const uint l = i - v0;
      if (open[l])
        hit[l] = tm_trimmed(p - v0, i - guard - train, i - guard, i + guard + 1u,
                            i + guard + 1u + train, lo, hi, total[l], fixed) < t[l];
    }
  }
  store_tile16(vload16(0, hit), m, c, lo_cell, hi_cell, v0);
}

kernel void tm_u8_tiles(global const uchar* in, global uchar* mask, global const ulong* row_off,
                        global const uint4* row_info, uint rows, global const ulong* fixed,
                        global const ulong* limit, global const int* per_n, uint train,
                        uint guard, uint min_cells, int identity) {
  const uint r = (uint)get_global_id(1), c = (uint)get_global_id(0) * 16u;
  if (r >= rows) return;
  const uint4 info = row_info[r];
  global const uchar* x = in + row_off[r];
  global uchar* m = mask + row_off[r];
  uint a, b, lo_cell, hi_cell, v0;
  if (!tile_cells(m, info, c, 16u, train + guard, true, &a, &b, &lo_cell, &hi_cell, &v0)) return;
  const uint bins = info.x, full = 2u * train;
  if (lo_cell < hi_cell)
    tm_vector(x + v0, m, c, lo_cell, hi_cell, v0, train, guard, (uint)per_n[2u * full],
              (uint)per_n[2u * full + 1u], identity, fixed, limit);
  for (uint i = a; i < lo_cell; ++i)
    m[i] = tm_cell(x, i, bins, train, guard, min_cells, fixed, limit, per_n);
  for (uint i = hi_cell; i < b; ++i)
    m[i] = tm_cell(x, i, bins, train, guard, min_cells, fixed, limit, per_n);
}
