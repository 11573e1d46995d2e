// bfar.Scan (a scan read from a file, with its per-azimuth metadata) and the
// one place where Python scans become ScanViews: a 2-D array (arrays.hpp) or
// a bfar.Scan, whose resolution, angles and valid flags then apply.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arrays.hpp"

namespace bfar::python {

struct PyScan {
  nb::object data;           ///< uint8 or float32, (azimuths, bins)
  nb::object timestamps_us;  ///< int64 per azimuth (0 where unknown)
  nb::object angles_rad;     ///< float64 per azimuth
  nb::object valid;          ///< bool per azimuth
  double resolution_m = 0.0438;
  double range_offset_m = 0.0;
  std::string format, preset;
  std::int64_t stamp_us = 0;  ///< the scan's stamp (sequences), else the first azimuth's
  std::size_t index = 0;      ///< index in its sequence (0 for a single file)
};

/// Moves a C++ scan into a PyScan (no copies of the cells).
template <class T>
PyScan to_python(Scan<T>&& scan);

struct ScanInput {
  AnyView view;
  std::optional<double> resolution;  ///< known resolution (argument or Scan)
  double range_offset_m = 0.0;
  // Keep the Python objects the view points into alive (and their metadata).
  std::optional<InputArray> array, angles, valid_flags, stamps;
};

/// `resolution` overrides a Scan's; `what` names the argument in errors.
ScanInput scan_input(nb::handle scan, std::optional<double> resolution, std::string_view what);

struct BatchInput {
  bool is_float = false;
  std::vector<ScanViewU8> u8;
  std::vector<ScanViewF32> f32;
  std::vector<ScanInput> keep;  ///< list input: each element's arrays
  std::optional<InputArray> array;  ///< 3-D input
  std::optional<double> resolution;
  double range_offset_m = 0.0;
};

/// A 3-D array or a sequence of scans of one dtype.
BatchInput batch_input(nb::handle scans, std::optional<double> resolution);

void bind_scan(nb::module_& m);

}  // namespace bfar::python
