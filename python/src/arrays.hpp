// NumPy arrays in and out without copies.
//
// In: a 2-D uint8 or float32 array whose rows are contiguous (C order, or a
// slice of one along azimuths or bins) is viewed in place as a ScanView; any
// other dtype raises TypeError and rows that are not contiguous raise
// bfar.InputError, each saying how to convert once (numpy.ascontiguousarray,
// astype). Nothing is ever converted silently.
// Out: vectors are moved into arrays that own them (a capsule frees them).
#pragma once

#include <nanobind/ndarray.h>

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "bfar/core/scan.hpp"
#include "bfar/io/pose2.hpp"
#include "bindings.hpp"

namespace bfar::python {

/// Any array on the CPU, read-only access: dtype and layout are checked here.
using InputArray = nb::ndarray<nb::ro, nb::device::cpu>;
using AnyView = std::variant<ScanViewU8, ScanViewF32>;

/// The scan view of a 2-D array (see the file comment); `what` names it in
/// errors ("scan", "scans[3]"). The array must outlive the view.
AnyView scan_view(const InputArray& array, std::string_view what);
/// The view of scans[i] of a 3-D array (frames, azimuths, bins).
AnyView scan_view_3d(const InputArray& array, std::size_t i, std::string_view what);

/// A 1-D or N-D NumPy array owning `values` (moved, never copied).
template <class T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T>&& values, std::initializer_list<std::size_t> shape) {
  std::size_t cells = 1;
  for (std::size_t n : shape) cells *= n;
  // An array over memory it does not have would read past the vector.
  if (cells != values.size()) throw std::logic_error("bfar: array shape does not match its data");
  auto* owner = new std::vector<T>(std::move(values));
  nb::capsule capsule(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(owner->data(), shape, capsule);
}

template <class T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T>&& values) {
  const std::size_t n = values.size();
  return to_numpy(std::move(values), {n});
}

/// A pose as the tuple (x, y, yaw) every binding returns.
inline nb::tuple pose_tuple(const io::Pose2& p) { return nb::make_tuple(p.x, p.y, p.yaw); }

}  // namespace bfar::python
