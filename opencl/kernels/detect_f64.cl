// float32 scans, mapped to the domain on the host (std::pow, in double) and
// evaluated here in double with the reference expressions and summation
// order (kernels/reference_rows.hpp); contraction is off for the program.
// detect_f64: one work item per row of the batch (TM, fixed, k-strongest);
// detect_f64_tiles: CA/GO/SO/OS, one work item per tile of 16 cells
// (common.cl). Only built when the device has fp64.
#if BFAR_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

#define KIND_BFAR 0
#define KIND_CFAR 1
#define KIND_FIXED 3

// Modes of detect_f64 (F64Mode in opencl_backend.cpp); detect_u8 has its own.
#define F64_MODE_ESTIMATE 0
#define F64_MODE_FIXED 1
#define F64_MODE_KSTRONGEST 2

// reference::threshold_of
inline double threshold_of(int kind, double a, double b, double z) {
  if (kind == KIND_CFAR) return a * z;
  if (kind == KIND_BFAR) return a * z + b;
  return b;
}

// One cell with the reference arithmetic, any window (truncated ones too).
// `sorted` is TM's scratch of 2*train doubles (unused otherwise).
inline uchar f64_cell(global const double* v, uint i, uint bins, int kind, int est, uint train,
                      uint guard, uint min_cells, double a, double b, global const int* per_n,
                      global double* sorted) {
  uint lb, le, rb, re;
  WINDOW(i);
  const uint ml = le - lb, mr = re - rb, n = ml + mr;
  if (n < min_cells) return 0;
  if (est == EST_OS) {
    // The rank-th smallest z has T(z) < v iff at least rank cells do
    // (T is nondecreasing in z).
    int count = 0;
    for (uint j = lb; j < le; ++j) count += threshold_of(kind, a, b, v[j]) < v[i];
    for (uint j = rb; j < re; ++j) count += threshold_of(kind, a, b, v[j]) < v[i];
    return count >= per_n[2u * n];
  }
  double z;
  if (est == EST_TM) {
    // Insertion sort of the window, then the ascending sum of the kept cells.
    uint c = 0;
    for (uint j = lb; j < le; ++j) sorted[c++] = v[j];
    for (uint j = rb; j < re; ++j) sorted[c++] = v[j];
    for (uint p = 1; p < n; ++p) {
      const double y = sorted[p];
      uint s = p;
      while (s > 0u && sorted[s - 1u] > y) {
        sorted[s] = sorted[s - 1u];
        --s;
      }
      sorted[s] = y;
    }
    const uint lo = (uint)per_n[2u * n], hi = n - (uint)per_n[2u * n + 1u];
    double sum = 0.0;
    for (uint j = lo; j < hi; ++j) sum += sorted[j];
    z = sum * (1.0 / (double)(hi - lo));
  } else if (est == EST_CA || ml == 0u || mr == 0u) {
    double sum = 0.0;
    for (uint j = lb; j < le; ++j) sum += v[j];
    for (uint j = rb; j < re; ++j) sum += v[j];
    z = sum * (1.0 / (double)n);
  } else {
    double sl = 0.0, sr = 0.0;
    for (uint j = lb; j < le; ++j) sl += v[j];
    for (uint j = rb; j < re; ++j) sr += v[j];
    const double left = sl * (1.0 / (double)ml), right = sr * (1.0 / (double)mr);
    // std::max / std::min, exactly.
    z = est == EST_GO ? (left < right ? right : left) : (right < left ? right : left);
  }
  return v[i] > threshold_of(kind, a, b, z);
}

kernel void detect_f64(global const double* in, global const float* stored, global uchar* mask,
                       global const ulong* row_off, global const uint4* row_info, uint rows,
                       global const int* per_n, global double* scratch, int mode, int kind,
                       int est, uint train, uint guard, uint min_cells, double a, double b,
                       double z_min, uint k) {
  const uint r = (uint)get_global_id(0);
  if (r >= rows) return;
  const uint4 info = row_info[r];
  const uint bins = info.x, g0 = info.y, g1 = info.z;
  global const double* v = in + row_off[r];
  global uchar* m = mask + row_off[r];
  if (clear_outside_gate(m, info)) return;
  uint lb, le, rb, re;

  if (mode == F64_MODE_FIXED) {
    for (uint i = g0; i < g1; ++i) m[i] = v[i] > b;
    return;
  }

  if (mode == F64_MODE_KSTRONGEST) {
    // The k best candidates (v >= z_min) in the order (stored value, then the
    // farther bin): find the k-th best key by k selection passes, then keep
    // every candidate at or above it.
    global const float* x = stored + row_off[r];
    float last_x = 0.0f;
    uint last_bin = 0, found = 0;
    for (uint pass = 0; pass < k; ++pass) {
      int have = 0;
      float best_x = 0.0f;
      uint best_bin = 0;
      for (uint i = g0; i < g1; ++i) {
        if (!(v[i] >= z_min)) continue;
        if (found > 0u && !(x[i] < last_x || (x[i] == last_x && i < last_bin))) continue;
        if (!have || x[i] > best_x || (x[i] == best_x && i > best_bin)) {
          have = 1;
          best_x = x[i];
          best_bin = i;
        }
      }
      if (!have) break;
      last_x = best_x;
      last_bin = best_bin;
      ++found;
    }
    for (uint i = g0; i < g1; ++i)
      m[i] = found > 0u && v[i] >= z_min && (x[i] > last_x || (x[i] == last_x && i >= last_bin));
    return;
  }

  global double* sorted = scratch + (ulong)r * (2u * train);
  for (uint i = g0; i < g1; ++i)
    m[i] = f64_cell(v, i, bins, kind, est, train, guard, min_cells, a, b, per_n, sorted);
}

// Unaligned double16 loads (see LOAD16_U8 in common.cl): rows start at any cell.
#if defined(__clang__)
typedef double16 double16_u __attribute__((aligned(8)));
#define LOAD16_F64(p) (*(const global double16_u*)(p))
#else
#define LOAD16_F64(p) vload16(0, p)
#endif

inline double16 threshold16(int kind, double a, double b, double16 z) {
  return kind == KIND_CFAR ? a * z : a * z + b;
}

// CA, GO, SO and OS for the 16 full-window cells at p: f64_cell's
// expressions lane by lane, in the same order (each lane sums its left side
// then its right side, ascending, in one accumulator for CA and one per side
// for GO/SO), so every lane rounds as the reference does. Comparisons are
// -1 (true) or 0 per lane.
inline uchar16 f64_vector(global const double* p, int kind, int est, uint train, uint guard,
                          double a, double b, long rank) {
  const double16 cut = LOAD16_F64(p);
  global const double* left = p - guard - train;
  global const double* right = p + guard + 1u;
  long16 hit;
  if (est == EST_OS) {
    long16 count = (long16)0;
    for (uint j = 0; j < train; ++j) count -= threshold16(kind, a, b, LOAD16_F64(left + j)) < cut;
    for (uint j = 0; j < train; ++j) count -= threshold16(kind, a, b, LOAD16_F64(right + j)) < cut;
    hit = count >= (long16)rank;
  } else {
    double16 z;
    if (est == EST_CA) {
      double16 sum = (double16)0.0;
      for (uint j = 0; j < train; ++j) sum += LOAD16_F64(left + j);
      for (uint j = 0; j < train; ++j) sum += LOAD16_F64(right + j);
      z = sum * (1.0 / (double)(2u * train));
    } else {
      double16 sl = (double16)0.0, sr = (double16)0.0;
      for (uint j = 0; j < train; ++j) sl += LOAD16_F64(left + j);
      for (uint j = 0; j < train; ++j) sr += LOAD16_F64(right + j);
      const double inv = 1.0 / (double)train;
      const double16 l = sl * inv, r = sr * inv;
      // select(x, y, c) = c ? y : x, so these are std::max and std::min.
      z = est == EST_GO ? select(l, r, l < r) : select(l, r, r < l);
    }
    hit = cut > threshold16(kind, a, b, z);
  }
  return convert_uchar16(convert_int16(hit) & 1);
}

// CA/GO/SO/OS on float scans, one work item per tile of 16 cells (common.cl):
// 16 doubles are four AVX2 registers on PoCL, 128 bytes per load on a GPU.
kernel void detect_f64_tiles(global const double* in, global const float* stored,
                             global uchar* mask, global const ulong* row_off,
                             global const uint4* row_info, uint rows, global const int* per_n,
                             int kind, int est, uint train, uint guard, uint min_cells, double a,
                             double b) {
  const uint r = (uint)get_global_id(1), c = (uint)get_global_id(0) * 16u;
  if (r >= rows) return;
  const uint4 info = row_info[r];
  global const double* v = in + row_off[r];
  global uchar* m = mask + row_off[r];
  uint lo_a, hi_b, lo, hi, v0;
  if (!tile_cells(m, info, c, 16u, train + guard, true, &lo_a, &hi_b, &lo, &hi, &v0)) return;
  const uint bins = info.x;
  if (lo < hi)
    store_tile16(f64_vector(v + v0, kind, est, train, guard, a, b, per_n[2u * 2u * train]), m, c,
                 lo, hi, v0);
  for (uint i = lo_a; i < lo; ++i)
    m[i] = f64_cell(v, i, bins, kind, est, train, guard, min_cells, a, b, per_n, 0);
  for (uint i = hi; i < hi_b; ++i)
    m[i] = f64_cell(v, i, bins, kind, est, train, guard, min_cells, a, b, per_n, 0);
}
#endif
