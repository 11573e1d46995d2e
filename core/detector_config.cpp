#include "bfar/core/detector_config.hpp"

#include <cmath>
#include <sstream>

#include "bfar/core/error.hpp"

namespace bfar {
namespace {

template <class Enum, std::size_t N>
Enum parse_enum(std::string_view text, std::string_view field, const Enum (&values)[N]) {
  std::string expected;
  for (Enum value : values) {
    if (text == to_string(value)) return value;
    if (!expected.empty()) expected += '|';
    expected += to_string(value);
  }
  throw ConfigError(std::string(field), std::string(text), "expected one of " + expected);
}

void require(bool ok, const char* field, const std::string& value, const std::string& reason) {
  if (!ok) throw ConfigError(field, value, reason);
}

}  // namespace

std::string_view to_string(DetectorKind kind) noexcept {
  switch (kind) {
    case DetectorKind::bfar: return "bfar";
    case DetectorKind::cfar: return "cfar";
    case DetectorKind::kstrongest: return "kstrongest";
    case DetectorKind::fixed: return "fixed";
  }
  return "?";
}

std::string_view to_string(EstimatorKind kind) noexcept {
  switch (kind) {
    case EstimatorKind::ca: return "ca";
    case EstimatorKind::go: return "go";
    case EstimatorKind::so: return "so";
    case EstimatorKind::os: return "os";
    case EstimatorKind::tm: return "tm";
  }
  return "?";
}

std::string_view to_string(Domain domain) noexcept {
  switch (domain) {
    case Domain::raw: return "raw";
    case Domain::amplitude: return "amplitude";
    case Domain::power: return "power";
  }
  return "?";
}

DetectorKind parse_detector(std::string_view text, std::string_view field) {
  static constexpr DetectorKind kAll[] = {DetectorKind::bfar, DetectorKind::cfar,
                                          DetectorKind::kstrongest, DetectorKind::fixed};
  return parse_enum(text, field, kAll);
}

EstimatorKind parse_estimator(std::string_view text, std::string_view field) {
  static constexpr EstimatorKind kAll[] = {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so,
                                           EstimatorKind::os, EstimatorKind::tm};
  return parse_enum(text, field, kAll);
}

Domain parse_domain(std::string_view text, std::string_view field) {
  static constexpr Domain kAll[] = {Domain::raw, Domain::amplitude, Domain::power};
  return parse_enum(text, field, kAll);
}

void validate(const DetectorConfig& c) {
  const auto finite = [](double v) { return std::isfinite(v); };
  require(!std::isnan(c.min_range_m) && c.min_range_m >= 0.0, "min_range_m", number_text(c.min_range_m),
          "must be >= 0");
  require(!std::isnan(c.max_range_m) && c.max_range_m > c.min_range_m, "max_range_m",
          number_text(c.max_range_m), "must be greater than min_range_m = " + number_text(c.min_range_m));
  switch (c.detector) {
    case DetectorKind::kstrongest:
      require(c.k >= 1, "k", std::to_string(c.k), "must be >= 1");
      require(finite(c.z_min), "z_min", number_text(c.z_min), "must be finite");
      return;
    case DetectorKind::fixed:
      require(finite(c.offset), "offset", number_text(c.offset), "must be finite");
      return;
    case DetectorKind::bfar:
    case DetectorKind::cfar:
      break;
  }
  require(c.train >= 1 && c.train <= kMaxTrainPerSide, "train", std::to_string(c.train),
          "must be in [1, " + std::to_string(kMaxTrainPerSide) + "] (cells per side)");
  require(c.guard >= 0, "guard", std::to_string(c.guard), "must be >= 0 (cells per side)");
  const int n = c.full_window_cells();
  const int min_cells = c.resolved_min_train_cells();
  require(min_cells >= 1 && min_cells <= n, "min_train_cells", std::to_string(min_cells),
          "must be in [1, 2*train = " + std::to_string(n) + "]");
  require(finite(c.scale) && c.scale >= 0.0, "scale", number_text(c.scale), "must be finite and >= 0");
  require(finite(c.offset), "offset", number_text(c.offset), "must be finite");
  if (c.detector == DetectorKind::cfar)
    require(c.offset == 0.0, "offset", number_text(c.offset),
            "CA-CFAR has no offset (b = 0); use detector bfar for T = a*Z + b");
  if (c.estimator == EstimatorKind::os) {
    const int rank = c.resolved_rank();
    require(rank >= 1 && rank <= n, "rank", std::to_string(rank),
            "must be in [1, 2*train = " + std::to_string(n) + "]");
  }
  if (c.estimator == EstimatorKind::tm) {
    require(c.trim_lo >= 0, "trim_lo", std::to_string(c.trim_lo), "must be >= 0");
    require(c.trim_hi >= 0, "trim_hi", std::to_string(c.trim_hi), "must be >= 0");
    // Not trim_lo + trim_hi < n: that sum overflows int for --trim 2147483647 1
    // (UBSan, fuzz/fuzz_detector_options.cpp).
    require(c.trim_hi < n - c.trim_lo, "trim_hi", std::to_string(c.trim_hi),
            "trim_lo + trim_hi must leave at least one of the 2*train = " + std::to_string(n) +
                " cells");
  }
}

std::string describe(const DetectorConfig& c) {
  std::ostringstream out;
  out << to_string(c.detector);
  if (c.uses_estimator()) {
    out << ' ' << to_string(c.estimator);
    if (c.estimator == EstimatorKind::os) out << '(' << c.resolved_rank() << ')';
    if (c.estimator == EstimatorKind::tm) out << '(' << c.trim_lo << ',' << c.trim_hi << ')';
    out << " train=" << c.train << " guard=" << c.guard << " a=" << c.scale;
    if (c.detector == DetectorKind::bfar) out << " b=" << c.offset;
  } else if (c.detector == DetectorKind::fixed) {
    out << " b=" << c.offset;
  } else {
    out << " k=" << c.k << " z_min=" << c.z_min;
  }
  out << ' ' << to_string(c.domain);
  return out.str();
}

}  // namespace bfar
