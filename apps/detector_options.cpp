#include "bfar/apps/detector_options.hpp"

#include <algorithm>
#include <map>

#include "bfar/kernels/error.hpp"
#include "bfar/kernels/threshold_math.hpp"

namespace bfar::cli {

void add_detector_options(CLI::App& cmd, DetectorOptions& o) {
  cmd.add_option("--detector", o.detector, "bfar | cfar | kstrongest | fixed")->capture_default_str();
  cmd.add_option("--estimator", o.estimator, "Noise estimator: ca | go | so | os | tm")
      ->capture_default_str();
  cmd.add_option("--train", o.train, "Training cells per side")->capture_default_str();
  cmd.add_option("--guard", o.guard, "Guard cells per side")->capture_default_str();
  cmd.add_option("--min-train", o.min_train,
                 "Fewest training cells (both sides) for a cell to be tested [default: --train]");
  cmd.add_option("--rank", o.rank, "OS: rank k, 1-based, in the full window [default: 3/4 of 2T]");
  cmd.add_option("--trim", o.trim, "TM: cells trimmed from below and above (LO HI)")
      ->expected(2);
  auto* scale = cmd.add_option("--scale", o.scale, "Scale a on the mean noise estimate [default: 1]");
  auto* pfa = cmd.add_option("--pfa-ub", o.pfa_ub,
                             "Set a from the false-alarm upper bound (the Pfa for cfar)");
  scale->excludes(pfa);
  cmd.add_option("--offset", o.offset, "Offset b, in domain units")->capture_default_str();
  cmd.add_option("--domain", o.domain, "raw | amplitude (10^(x/40)) | power (10^(x/20))")
      ->capture_default_str();
  cmd.add_option("--k", o.k, "kstrongest: cells kept per azimuth")->capture_default_str();
  cmd.add_option("--zmin", o.z_min, "kstrongest: smallest value kept")->capture_default_str();
  cmd.add_option("--min-range", o.min_range, "Nearest range tested, metres")->capture_default_str();
  cmd.add_option("--max-range", o.max_range, "Farthest range tested, metres [default: all]");
}

std::string option_for_field(const std::string& field) {
  static const std::map<std::string, std::string> options = {
      {"min_train_cells", "--min-train"}, {"trim_lo", "--trim"},      {"trim_hi", "--trim"},
      {"z_min", "--zmin"},                {"min_range_m", "--min-range"},
      {"max_range_m", "--max-range"},     {"pfa_ub", "--pfa-ub"}};
  const auto it = options.find(field);
  if (it != options.end()) return it->second;
  std::string option = "--" + field;  // noise_power -> --noise-power
  std::replace(option.begin(), option.end(), '_', '-');
  return option;
}

DetectorConfig to_config(const DetectorOptions& o) {
  try {
    DetectorConfig c;
    c.detector = parse_detector(o.detector, "--detector");
    c.estimator = parse_estimator(o.estimator, "--estimator");
    c.domain = parse_domain(o.domain, "--domain");
    c.train = o.train;
    c.guard = o.guard;
    c.min_train_cells = o.min_train;
    c.rank = o.rank;
    if (!o.trim.empty()) {
      c.trim_lo = o.trim[0];
      c.trim_hi = o.trim[1];
    }
    c.scale = o.scale.value_or(1.0);
    c.offset = o.offset;
    c.k = o.k;
    c.z_min = o.z_min;
    c.min_range_m = o.min_range;
    if (o.max_range) c.max_range_m = *o.max_range;
    if (o.pfa_ub && c.uses_estimator()) {
      validate(c);  // the window must be valid before it is used
      const WindowCells full{c.train, c.train};
      c.scale = scale_for_pfa_ub(estimator_at(c, full), full, *o.pfa_ub);
    }
    validate(c);
    return c;
  } catch (const ConfigError& e) {
    const bool cli_name = e.field().rfind("--", 0) == 0;
    throw ConfigError(cli_name ? e.field() : option_for_field(e.field()), e.value(), e.reason());
  }
}

}  // namespace bfar::cli
