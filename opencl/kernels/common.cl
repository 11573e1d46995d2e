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
