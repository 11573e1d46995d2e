#include "arrays.hpp"

#include <cstdint>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::python {
namespace {

std::string dtype_name(const nb::dlpack::dtype& t) {
  const char* kind = "?";
  switch (static_cast<nb::dlpack::dtype_code>(t.code)) {
    case nb::dlpack::dtype_code::Int: kind = "int"; break;
    case nb::dlpack::dtype_code::UInt: kind = "uint"; break;
    case nb::dlpack::dtype_code::Float: kind = "float"; break;
    case nb::dlpack::dtype_code::Bool: return "bool";
    case nb::dlpack::dtype_code::Complex: kind = "complex"; break;
    default: break;
  }
  return kind + std::to_string(t.bits);
}

// rows x bins elements from `data`, rows `row_stride` elements apart.
template <class T>
ScanView<T> make_view(const void* data, std::size_t rows, std::size_t bins, std::int64_t row_stride) {
  ScanView<T> view;
  view.data = static_cast<const T*>(data);
  view.azimuths = rows;
  view.bins = bins;
  view.stride = static_cast<std::size_t>(row_stride);
  return view;
}

AnyView view_at(const InputArray& a, const void* data, int row_axis, std::string_view what) {
  const auto rows = a.shape(row_axis), bins = a.shape(row_axis + 1);
  const std::int64_t bin_stride = a.stride(row_axis + 1), row_stride = a.stride(row_axis);
  // Strides are in elements (DLPack). Length-1 axes may carry any stride.
  if ((bins > 1 && bin_stride != 1) || (rows > 1 && row_stride < static_cast<std::int64_t>(bins)))
    throw InputError(std::string(what) +
                     ": the bins of each azimuth must be contiguous (C order); "
                     "pass numpy.ascontiguousarray(scan) to copy it once");
  const std::int64_t stride = rows > 1 ? row_stride : static_cast<std::int64_t>(bins);
  if (a.dtype() == nb::dtype<std::uint8_t>())
    return make_view<std::uint8_t>(data, rows, bins, stride);
  if (a.dtype() == nb::dtype<float>()) return make_view<float>(data, rows, bins, stride);
  throw nb::type_error((std::string(what) + ": dtype must be uint8 or float32, not " +
                        dtype_name(a.dtype()) + "; convert once with scan.astype(numpy.float32)")
                           .c_str());
}

}  // namespace

AnyView scan_view(const InputArray& a, std::string_view what) {
  if (a.ndim() != 2)
    throw InputError(std::string(what) + ": must be 2-D (azimuths, bins), not " +
                     std::to_string(a.ndim()) + "-D");
  return view_at(a, a.data(), 0, what);
}

AnyView scan_view_3d(const InputArray& a, std::size_t i, std::string_view what) {
  const auto* base = static_cast<const std::uint8_t*>(a.data());
  const std::size_t item = a.dtype().bits / 8;
  const void* data = base + static_cast<std::int64_t>(i) * a.stride(0) * static_cast<std::int64_t>(item);
  return view_at(a, data, 1, what);
}

nb::object record(const nb::dict& fields) {
  // Leaked on purpose: a static nb::object would be released after the
  // interpreter has shut down.
  static nb::handle namespace_type =
      nb::object(nb::module_::import_("types").attr("SimpleNamespace")).release();
  return namespace_type(**fields);
}

}  // namespace bfar::python
