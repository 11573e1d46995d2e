#include "scan.hpp"

#include <nanobind/stl/string.h>

#include <span>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::python {
namespace {

template <class T>
std::span<const T> span_of(const InputArray& a) {
  return {static_cast<const T*>(a.data()), a.size()};
}

// A Scan's metadata spans, checked against the view by validate_view later.
template <class T>
void attach(ScanView<T>& view, const ScanInput& in) {
  view.angles_rad = span_of<double>(*in.angles);
  view.valid = span_of<std::uint8_t>(*in.valid_flags);
  view.timestamps_us = span_of<std::int64_t>(*in.stamps);
}

}  // namespace

template <class T>
PyScan to_python(Scan<T>&& scan) {
  PyScan r;
  r.stamp_us = scan.timestamps_us.empty() ? 0 : scan.timestamps_us.front();
  r.data = nb::cast(to_numpy(std::move(scan.data), {scan.azimuths, scan.bins}));
  r.timestamps_us = nb::cast(to_numpy(std::move(scan.timestamps_us)));
  r.angles_rad = nb::cast(to_numpy(std::move(scan.angles_rad)));
  r.valid = nb::cast(to_numpy(std::move(scan.valid)));
  r.resolution_m = scan.resolution_m;
  r.range_offset_m = scan.range_offset_m;
  return r;
}
template PyScan to_python(ScanU8&&);
template PyScan to_python(ScanF32&&);

ScanInput scan_input(nb::handle scan, std::optional<double> resolution, std::string_view what) {
  ScanInput in;
  if (nb::isinstance<PyScan>(scan)) {
    const auto& s = nb::cast<const PyScan&>(scan);
    in.array = nb::cast<InputArray>(s.data);
    in.angles = nb::cast<InputArray>(s.angles_rad);
    in.valid_flags = nb::cast<InputArray>(s.valid);
    in.stamps = nb::cast<InputArray>(s.timestamps_us);
    in.resolution = resolution.value_or(s.resolution_m);
    in.range_offset_m = s.range_offset_m;
    in.view = scan_view(*in.array, what);
    std::visit([&](auto& view) { attach(view, in); }, in.view);
  } else {
    InputArray array;
    if (!nb::try_cast(scan, array, false))
      throw nb::type_error((std::string(what) + ": expected a 2-D numpy array or a bfar.Scan, not " +
                            nb::inst_name(scan).c_str()).c_str());
    in.array = array;
    in.resolution = resolution;
    in.view = scan_view(*in.array, what);
  }
  std::visit([&](auto& view) { view.resolution_m = in.resolution.value_or(0.0438); }, in.view);
  return in;
}

BatchInput batch_input(nb::handle scans, std::optional<double> resolution) {
  BatchInput b;
  b.resolution = resolution;
  const auto push = [&](const AnyView& view, std::size_t i) {
    const bool is_float = std::holds_alternative<ScanViewF32>(view);
    if (i == 0) b.is_float = is_float;
    if (is_float != b.is_float)
      throw InputError("scans[" + std::to_string(i) + "]: every scan of a batch must have the "
                       "same dtype (uint8 or float32)");
    if (is_float) b.f32.push_back(std::get<ScanViewF32>(view));
    else b.u8.push_back(std::get<ScanViewU8>(view));
  };
  InputArray array;
  if (!nb::isinstance<PyScan>(scans) && nb::try_cast(scans, array, false) && array.ndim() != 2) {
    if (array.ndim() != 3)
      throw InputError("scans: a batch array must be 3-D (scans, azimuths, bins), not " +
                       std::to_string(array.ndim()) + "-D");
    b.array = array;
    for (std::size_t i = 0; i < array.shape(0); ++i) {
      AnyView view = scan_view_3d(*b.array, i, "scans[" + std::to_string(i) + "]");
      std::visit([&](auto& v) { v.resolution_m = resolution.value_or(0.0438); }, view);
      push(view, i);
    }
    return b;
  }
  if (!nb::isinstance<nb::sequence>(scans) || nb::isinstance<nb::str>(scans))
    throw nb::type_error("scans: expected a 3-D array or a list of 2-D arrays / bfar.Scan");
  const std::size_t n = nb::len(scans);
  b.keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    b.keep.push_back(scan_input(scans[i], resolution, "scans[" + std::to_string(i) + "]"));
    push(b.keep.back().view, i);
    if (i == 0) {
      b.resolution = b.keep.back().resolution;
      b.range_offset_m = b.keep.back().range_offset_m;
    }
  }
  return b;
}

void bind_scan(nb::module_& m) {
  nb::class_<PyScan>(m, "Scan",
                     "One polar scan with its metadata: data (uint8 or float32, azimuths x "
                     "bins), per azimuth timestamps_us (int64, 0 where unknown), angles_rad "
                     "(float64) and valid (uint8, 1 = measured); resolution_m and "
                     "range_offset_m (bin i at (i + 0.5) * resolution_m + range_offset_m); the "
                     "format and dataset preset it was read with; stamp_us and index in its "
                     "sequence. Detector.detect and Odometry.process take it directly.")
      .def_ro("data", &PyScan::data)
      .def_ro("timestamps_us", &PyScan::timestamps_us)
      .def_ro("angles_rad", &PyScan::angles_rad)
      .def_ro("valid", &PyScan::valid)
      .def_ro("resolution_m", &PyScan::resolution_m)
      .def_ro("range_offset_m", &PyScan::range_offset_m)
      .def_ro("format", &PyScan::format)
      .def_ro("preset", &PyScan::preset)
      .def_ro("stamp_us", &PyScan::stamp_us)
      .def_ro("index", &PyScan::index)
      .def("__repr__", [](const PyScan& s) {
        return nb::str("bfar.Scan(shape={}, dtype={}, format={}, resolution_m={})")
            .format(s.data.attr("shape"), s.data.attr("dtype"), s.format, s.resolution_m);
      });
}

}  // namespace bfar::python
