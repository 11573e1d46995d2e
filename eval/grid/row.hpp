// One finished grid job — an (a, b) cell on one training sequence — as a
// value and as a line of the grid's CSV file (store.hpp).
//
// CSV columns (header row kGridCsvHeader, comma-separated, no quoting):
//   a, b            the cell (a = the scale on the mean the detector used)
//   pfa_ub          the Pfa_ub it came from; empty for a grid given by a
//   sequence        the training sequence's folder name
//   fingerprint     16 hex digits: everything else that affects the result
//                   (fingerprint.hpp)
//   trans_err_pct, rot_err_deg_per_100m   KITTI drift over all pairs
//   ate_m, ate_unaligned_m                ATE RMSE, aligned / not
//   frames, degenerate                    scans run, scans whose pose is a prediction
//   detections_per_scan, hz, wall_s       run statistics (hz, wall_s vary between runs)
// An undefined metric (no segment long enough, no ground truth) is an empty
// field, never 0. Numbers are written in the shortest form that reads back
// to the same double (std::to_chars), so a row read back, or sent between
// MPI ranks as text, is bit-identical to the result it came from.
//
// Errors: parse_grid_row throws IoError(path, "line N: ...") naming the
// column that is missing or malformed. Pure functions, thread-safe.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace bfar::eval {

inline constexpr std::string_view kGridCsvHeader =
    "a,b,pfa_ub,sequence,fingerprint,trans_err_pct,rot_err_deg_per_100m,ate_m,ate_unaligned_m,"
    "frames,degenerate,detections_per_scan,hz,wall_s";

struct GridRow {
  double a = 0.0, b = 0.0;
  std::optional<double> pfa_ub;
  std::string sequence;
  std::string fingerprint;
  std::optional<double> trans_err_pct, rot_err_deg_per_100m, ate_m, ate_unaligned_m;
  std::size_t frames = 0, degenerate = 0;
  double detections_per_scan = 0.0, hz = 0.0, wall_s = 0.0;

  /// Same job: equal a, b (exactly) and sequence.
  bool same_key(const GridRow& other) const noexcept {
    return a == other.a && b == other.b && sequence == other.sequence;
  }
  /// Same job and the same metric values (run statistics hz, wall_s ignored).
  bool same_result(const GridRow& other) const noexcept;
};

/// The CSV line of `row` (no newline). `sequence` and `fingerprint` must not
/// contain ',' or a line break (Grid refuses such names).
std::string format_grid_row(const GridRow& row);

/// Parses one CSV line; `path` and `line` (1-based) name it in errors.
GridRow parse_grid_row(std::string_view text, const std::filesystem::path& path,
                       std::size_t line);

}  // namespace bfar::eval
