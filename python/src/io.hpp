// bfar.Sequence's C++ side, shared with the odometry's one-call run.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "bfar/io/sequence.hpp"
#include "scan.hpp"

namespace bfar::python {

struct PySequence {
  PySequence(const std::filesystem::path& path, std::optional<std::string> format,
             std::optional<double> resolution);
  PyScan read(std::size_t index) const;
  io::Sequence sequence;
};

}  // namespace bfar::python
