// Shared by detect_u8.cl and detect_f64.cl (concatenated first).

// kernels/detector_config.hpp EstimatorKind
#define EST_CA 0
#define EST_GO 1
#define EST_SO 2
#define EST_OS 3
#define EST_TM 4

// The training window of bin i (kernels/window.hpp): left [lb, le), right [rb, re).
#define WINDOW(i)                                   \
  le = (i) >= guard ? (i) - guard : 0u;             \
  lb = le >= train ? le - train : 0u;               \
  rb = min(bins, (i) + guard + 1u);                 \
  re = min(bins, (i) + guard + 1u + train);

// Zeroes the row's mask outside the range gate [info.y, info.z) (all of it
// for an invalid azimuth, info.w == 0); true when nothing is left to test.
inline bool clear_outside_gate(global uchar* m, uint4 info) {
  const uint bins = info.x, g0 = info.y, g1 = info.z;
  if (info.w == 0u || g0 >= g1) {
    for (uint i = 0; i < bins; ++i) m[i] = 0;
    return true;
  }
  for (uint i = 0; i < g0; ++i) m[i] = 0;
  for (uint i = g1; i < bins; ++i) m[i] = 0;
  return false;
}

// Unaligned vector loads and stores. PoCL's vload16/vstore16 go element by
// element; with clang, a vector typedef of reduced alignment gives a single
// unaligned move (as clang's own x86 headers do for __m128i_u).
#if defined(__clang__)
typedef ushort16 ushort16_u __attribute__((aligned(2)));
typedef uchar16 uchar16_u __attribute__((aligned(1)));
#define LOAD16_LOCAL_U16(p) (*(const local ushort16_u*)(p))
#define STORE16_LOCAL_U16(v, p) (*(local ushort16_u*)(p) = (v))
#define LOAD16_U8(p) (*(const global uchar16_u*)(p))
#define STORE16_U8(v, p) (*(global uchar16_u*)(p) = (v))
#else
#define LOAD16_LOCAL_U16(p) vload16(0, p)
#define STORE16_LOCAL_U16(v, p) vstore16(v, 0, p)
#define LOAD16_U8(p) vload16(0, p)
#define STORE16_U8(v, p) vstore16(v, 0, p)
#endif


// ---- The tile decomposition (docs/architecture.md, *OpenCL kernels*) -----
// A tile kernel runs one work item per `width` consecutive cells of one row
// (a tile): get_global_id(0) is the tile within its row, get_global_id(1)
// the row of the batch. Neighbouring work items read neighbouring spans, so
// on a GPU the loads of a work-group coalesce; on a CPU device (PoCL) each
// work item is explicit vector code, one vector per window offset.

// The cells of the tile [c, c + width) of a row (info: bins, gate begin,
// gate end, valid). Zeroes the tile's cells outside the gate (all of them
// for an invalid azimuth) and returns false when nothing is left to test.
// Otherwise [*a, *b) are the tile's cells to test, and [*lo, *hi) those of
// them that the one vector at *v0 (width cells with full windows, *v0
// clamped into the row's full-window range [f0, f1)) decides; *lo == *hi ==
// *b when no vector applies (vector_ok false, or fewer than width full
// windows in the row).
inline bool tile_cells(global uchar* m, uint4 info, uint c, uint width, uint reach,
                       bool vector_ok, uint* a, uint* b, uint* lo, uint* hi, uint* v0) {
  const uint bins = info.x, end = min(c + width, bins);
  uint g0 = info.y, g1 = info.z;
  if (info.w == 0u || g0 >= g1) g0 = g1 = 0u;
  for (uint i = c; i < end; ++i)
    if (i < g0 || i >= g1) m[i] = 0;
  *a = max(c, g0);
  *b = min(end, g1);
  if (*a >= *b) return false;
  *lo = *hi = *b;
  *v0 = c;
  const uint f0 = max(g0, reach), f1 = bins > reach ? min(g1, bins - reach) : 0u;
  if (vector_ok && f1 >= f0 + width) {
    const uint l = max(*a, f0), h = min(*b, f1);
    if (l < h) {
      *lo = l;
      *hi = h;
      *v0 = clamp(c, f0, f1 - width);
    }
  }
  return true;
}

// Stores the lanes of `hit` (cells v0 .. v0 + 15) that fall in [lo, hi):
// one vector store when that is the whole 16-cell tile at c, else lane by
// lane, so that no cell of a neighbouring tile is written.
inline void store_tile16(uchar16 hit, global uchar* m, uint c, uint lo, uint hi, uint v0) {
  if (lo == c && hi == c + 16u) {
    STORE16_U8(hit, m + c);
    return;
  }
  uchar lanes[16];
  vstore16(hit, 0, lanes);
  for (uint i = lo; i < hi; ++i) m[i] = lanes[i - v0];
}
