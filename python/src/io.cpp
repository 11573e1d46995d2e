// Data: bfar.read_scan (io/any_scan.hpp, every supported format) and
// bfar.Sequence (io/sequence.hpp), scans decoded without the GIL and handed
// over as arrays that own them.
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bfar/io/any_scan.hpp"
#include "bfar/io/sequence.hpp"
#include "io.hpp"
#include "scan.hpp"

namespace bfar::python {
namespace {

// (n, 3) float64 x, y, yaw; NaN rows where a pose is missing.
nb::object pose_table(const io::Sequence& seq, bool relative) {
  std::vector<double> table(seq.size() * 3, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const auto& pose = relative ? seq.relative_pose(i) : seq.absolute_pose(i);
    if (!pose) continue;
    table[3 * i] = pose->x;
    table[3 * i + 1] = pose->y;
    table[3 * i + 2] = pose->yaw;
  }
  return nb::cast(to_numpy(std::move(table), {seq.size(), 3}));
}

PyScan read_file(const std::filesystem::path& path, const std::string& format,
                 std::optional<double> resolution) {
  io::AnyScanOptions options;
  options.format = io::parse_any_scan_format(format);
  options.resolution_m = resolution;
  io::AnyScanFile file = [&] {
    nb::gil_scoped_release release;
    return io::read_any_scan(path, options);
  }();
  PyScan scan = std::visit([](auto& s) { return to_python(std::move(s)); }, file.scan);
  scan.format = io::to_string(file.format);
  scan.preset = file.preset;
  return scan;
}

}  // namespace

PySequence::PySequence(const std::filesystem::path& path, std::optional<std::string> format,
                       std::optional<double> resolution)
    : sequence([&] {
        io::SequenceOptions options;
        if (format) options.format = io::parse_dataset_format(*format);
        options.resolution_m = resolution;
        nb::gil_scoped_release release;
        return io::Sequence::open(path, options);
      }()) {}

PyScan PySequence::read(std::size_t index) const {
  io::SequenceScan s = [&] {
    nb::gil_scoped_release release;
    return sequence.read(index);
  }();
  PyScan scan = to_python(std::move(s.scan));
  scan.format = io::to_string(sequence.format());
  scan.preset = sequence.preset().name;
  scan.stamp_us = s.stamp_us;
  scan.index = s.index;
  return scan;
}

void bind_io(nb::module_& m) {
  bind_scan(m);
  m.def("read_scan", &read_file, nb::arg("path"), nb::kw_only(), nb::arg("format") = "auto",
        nb::arg("resolution") = nb::none(),
        "Reads one scan file: format auto | oxford | boreas | mulran | radiate | npy (auto "
        "decides from the content and the folder). resolution overrides the preset's metres "
        "per bin. Returns a bfar.Scan. Raises IoError / FileNotFound naming the file.");

  nb::class_<PySequence>(m, "Sequence",
                         "A dataset sequence folder (Oxford, Boreas, MulRan, RADIATE): len(), "
                         "seq[i] and iteration decode one scan at a time (bfar.Scan with "
                         "stamp_us and index). Ground truth as arrays: relative_poses "
                         "(T_{i-1<-i}) and absolute_poses (T_{ref<-i}), (n, 3) x, y, yaw with "
                         "NaN rows where there is none.")
      .def(nb::init<const std::filesystem::path&, std::optional<std::string>, std::optional<double>>(),
           nb::arg("path"), nb::kw_only(), nb::arg("format") = nb::none(),
           nb::arg("resolution") = nb::none())
      .def("__len__", [](const PySequence& s) { return s.sequence.size(); })
      .def("__getitem__",
           [](const PySequence& s, long long i) {
             const auto n = static_cast<long long>(s.sequence.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw nb::index_error("scan index out of range");
             return s.read(static_cast<std::size_t>(i));
           })
      .def_prop_ro("format", [](const PySequence& s) { return std::string(io::to_string(s.sequence.format())); })
      .def_prop_ro("preset", [](const PySequence& s) { return s.sequence.preset().name; })
      .def_prop_ro("root", [](const PySequence& s) { return s.sequence.root(); })
      .def_prop_ro("stamps_us", [](const PySequence& s) {
        const auto stamps = s.sequence.stamps_us();
        return nb::cast(to_numpy(std::vector<std::int64_t>(stamps.begin(), stamps.end())));
      }, "int64 stamp of every scan, µs.")
      .def_prop_ro("duration_s", [](const PySequence& s) { return s.sequence.duration_s(); })
      .def_prop_ro("has_ground_truth", [](const PySequence& s) { return s.sequence.has_ground_truth(); })
      .def_prop_ro("relative_poses", [](const PySequence& s) { return pose_table(s.sequence, true); })
      .def_prop_ro("absolute_poses", [](const PySequence& s) { return pose_table(s.sequence, false); })
      .def_prop_ro("problems", [](const PySequence& s) { return s.sequence.problems(); })
      .def("__repr__", [](const PySequence& s) {
        return "bfar.Sequence(" + s.sequence.root().string() + ", " +
               std::to_string(s.sequence.size()) + " scans, " + io::to_string(s.sequence.format()) + ")";
      });
}

}  // namespace bfar::python
