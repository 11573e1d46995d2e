// What every fuzz target of this folder shares (docs/architecture.md,
// "Sanitizers and fuzzing"). A parser of outside input may only throw the
// documented bfar::Error subclasses (core/error.hpp); anything else that
// leaves it (std::bad_alloc, std::length_error, a crash, a sanitizer report,
// a broken invariant of what it returns) is a finding: libFuzzer stops and
// writes the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

#include "bfar/core/error.hpp"
#include "bfar/core/scan.hpp"

namespace bfar::fuzz {

/// Runs `parse`; the documented errors are the parser's answer to bad input.
template <class F>
void expect_only_documented_errors(F&& parse) {
  try {
    parse();
  } catch (const bfar::Error&) {
  }
}

/// A parser returned something that breaks its own contract.
[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz: broken invariant: %s\n", what);
  std::abort();
}

inline void require(bool ok, const char* what) {
  if (!ok) broken(what);
}

/// The invariants of a decoded scan (core/scan.hpp): data and per-azimuth
/// metadata sized for azimuths x bins, positive finite resolution.
template <class T>
void check_scan(const Scan<T>& scan) {
  require(scan.azimuths > 0 && scan.bins > 0, "a decoded scan has no azimuths or no bins");
  require(scan.data.size() == scan.azimuths * scan.bins, "scan.data is not azimuths x bins");
  require(scan.timestamps_us.size() == scan.azimuths, "timestamps_us is not one per azimuth");
  require(scan.angles_rad.size() == scan.azimuths, "angles_rad is not one per azimuth");
  require(scan.valid.size() == scan.azimuths, "valid is not one per azimuth");
  require(scan.resolution_m > 0.0, "resolution is not positive");
}

/// Splits the input into a leading selector byte (which variant of the
/// parser to run) and the rest (the file content). Used as a whole
/// (`input.bytes`): the targets' lambdas could not capture structured
/// bindings of it (C++20 allows it, clang 14 does not).
struct Selected {
  std::uint8_t selector = 0;
  std::span<const std::uint8_t> bytes;
};

inline Selected select(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return {};
  return {data[0], std::span<const std::uint8_t>(data + 1, size - 1)};
}

inline std::string_view as_text(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace bfar::fuzz
