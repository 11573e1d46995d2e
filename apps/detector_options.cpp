#include "bfar/apps/detector_options.hpp"

#include <algorithm>
#include <map>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threshold_math.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::cli {

// "cfear1: k-strongest k=12 z_min=60 raw; ...": what each preset detects with.
std::string preset_detectors() {
  std::string out;
  for (const char* name : {"cfear1", "cfear2", "cfear3"}) {
    if (!out.empty()) out += "; ";
    out += std::string(name) + ": " + describe(odometry::preset(name).features.detector);
  }
  return out;
}

void add_detector_options(CLI::App& cmd, DetectorOptions& o, DetectorDefaults defaults) {
  const bool own = defaults == DetectorDefaults::options;
  // Every option but --min-range and --max-range defines a detector: those
  // two only narrow one, so given alone they keep the preset's detector.
  o.defining_flags.clear();
  const auto defines = [&o](CLI::Option* option) {
    o.defining_flags.push_back(option->get_name());
    return option;
  };
  // With a preset, the options' own defaults are not what runs: show none.
  const auto with_default = [own, &defines](CLI::Option* option) {
    if (own) option->capture_default_str();
    return defines(option);
  };
  with_default(cmd.add_option(
      "--detector", o.detector,
      own ? std::string("bfar | cfar | kstrongest | fixed")
          : "bfar | cfar | kstrongest | fixed [default: the preset's detector (" +
                preset_detectors() + "); any detector option replaces it]"));
  with_default(cmd.add_option("--estimator", o.estimator, "Noise estimator: ca | go | so | os | tm"));
  with_default(cmd.add_option("--train", o.train, "Training cells per side"));
  with_default(cmd.add_option("--guard", o.guard, "Guard cells per side"));
  defines(cmd.add_option(
      "--min-train", o.min_train,
      "Fewest training cells (both sides) for a cell to be tested [default: --train]"));
  defines(cmd.add_option("--rank", o.rank,
                         "OS: rank k, 1-based, in the full window [default: 3/4 of 2T]"));
  defines(cmd.add_option("--trim", o.trim, "TM: cells trimmed from below and above (LO HI)"))
      ->expected(2);
  auto* scale = defines(
      cmd.add_option("--scale", o.scale, "Scale a on the mean noise estimate [default: 1]"));
  auto* pfa = defines(cmd.add_option("--pfa-ub", o.pfa_ub,
                                     "Set a from the false-alarm upper bound (the Pfa for cfar)"));
  scale->excludes(pfa);
  with_default(cmd.add_option("--offset", o.offset, "Offset b, in domain units"));
  with_default(cmd.add_option("--domain", o.domain, "raw | amplitude (10^(x/40)) | power (10^(x/20))"));
  with_default(cmd.add_option("--k", o.k, "kstrongest: cells kept per azimuth"));
  with_default(cmd.add_option("--zmin", o.z_min, "kstrongest: smallest value kept"));
  auto* min_range = cmd.add_option(
      "--min-range", o.min_range,
      own ? std::string("Nearest range tested, metres")
          : std::string("Nearest range tested, metres, with a detector option (the preset's "
                        "gate, 2.5-200 m, always applies)"));
  if (own) min_range->capture_default_str();
  cmd.add_option("--max-range", o.max_range,
                 own ? "Farthest range tested, metres [default: all]"
                     : "Farthest range tested, metres, with a detector option");
}

bool detector_options_given(const CLI::App& cmd, const DetectorOptions& options) {
  return std::any_of(options.defining_flags.begin(), options.defining_flags.end(),
                     [&](const std::string& flag) { return cmd.count(flag) > 0; });
}

std::optional<DetectorConfig> custom_detector(const CLI::App& cmd, const DetectorOptions& options) {
  if (!detector_options_given(cmd, options)) return std::nullopt;
  return to_config(options);
}

std::string option_for_field(const std::string& field) {
  if (field.rfind("--", 0) == 0) return field;  // already named as an option (--detector ...)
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
  return with_options(option_for_field, [&] {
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
      c.scale = scale_for_pfa_ub(c, *o.pfa_ub);
    }
    validate(c);
    return c;
  });
}

}  // namespace bfar::cli
