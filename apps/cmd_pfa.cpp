// bfar pfa: the threshold math of threshold_math.hpp on the command line.
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/apps/detector_options.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threshold_math.hpp"

namespace bfar::cli {
namespace {

struct PfaOptions {
  std::string estimator = "ca";
  int train = 20;
  int guard = 2;
  std::optional<int> rank;
  std::vector<int> trim;
  std::optional<double> scale, pfa_ub, noise_power, snr;
  double offset = 0.0;
  std::string convention = "mean";
  bool json = false;
};

void run_pfa(const PfaOptions& o) {
  DetectorConfig c;
  c.estimator = parse_estimator(o.estimator, "--estimator");
  c.train = o.train;
  c.guard = o.guard;
  c.rank = o.rank;
  if (!o.trim.empty()) {
    c.trim_lo = o.trim[0];
    c.trim_hi = o.trim[1];
  }
  const Convention convention = parse_convention(o.convention, "--convention");
  with_options(option_for_field, [&] { validate(c); });
  const WindowCells cells{c.train, c.train};
  const Estimator est = estimator_at(c, cells);
  with_options(option_for_field, [&] {
    const double a = o.scale ? *o.scale : scale_for_pfa_ub(est, cells, *o.pfa_ub, convention);
    const double ub = pfa_ub(est, cells, a, convention);
    nlohmann::json out{{"estimator", o.estimator}, {"n", cells.total()},
                       {"convention", o.convention}, {"scale", a},
                       {"offset", o.offset},       {"pfa_ub", ub}};
    if (c.estimator == EstimatorKind::os) out["rank"] = est.rank;
    if (c.estimator == EstimatorKind::tm) out["trim"] = {est.trim_lo, est.trim_hi};
    out["scale_mean"] = mean_scale(a, convention, est, cells);
    if (o.noise_power) {
      out["noise_power"] = *o.noise_power;
      out["pfa"] = pfa(est, cells, a, o.offset, *o.noise_power, convention);
      if (o.snr) {
        out["snr"] = *o.snr;
        out["pd"] = pd(est, cells, a, o.offset, *o.noise_power, *o.snr, convention);
      }
    }
    if (o.json) {
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::cout << std::setprecision(6);
    for (const char* key : {"estimator", "n", "convention", "scale", "scale_mean", "offset",
                            "pfa_ub", "noise_power", "pfa", "snr", "pd"})
      if (out.contains(key)) std::cout << std::left << std::setw(12) << key << out[key] << "\n";
  });
}

}  // namespace

void add_pfa_command(CLI::App& app) {
  auto o = std::make_shared<PfaOptions>();
  auto* cmd = app.add_subcommand(
      "pfa", "False-alarm bound, Pfa and Pd of a window; or the scale for a wanted Pfa bound");
  cmd->add_option("--estimator", o->estimator, "ca | go | so | os | tm")->capture_default_str();
  cmd->add_option("--train", o->train, "Training cells per side (n = 2T)")->required();
  cmd->add_option("--guard", o->guard, "Guard cells per side")->capture_default_str();
  cmd->add_option("--rank", o->rank, "OS rank k, 1-based [default: 3/4 of n]");
  cmd->add_option("--trim", o->trim, "TM cells trimmed from below and above (LO HI)")->expected(2);
  auto* scale = cmd->add_option("--scale", o->scale, "Scale a (in --convention)");
  auto* target = cmd->add_option("--pfa-ub", o->pfa_ub, "Wanted Pfa upper bound: solve for a");
  scale->excludes(target);
  auto* group = cmd->add_option_group("threshold");
  group->add_option(scale);
  group->add_option(target);
  group->require_option(1);
  cmd->add_option("--offset", o->offset, "Offset b (power units)")->capture_default_str();
  cmd->add_option("--noise-power", o->noise_power, "Mean noise power mu: also print pfa");
  cmd->add_option("--snr", o->snr, "Swerling-I target SNR (linear): also print pd")
      ->needs("--noise-power");
  cmd->add_option("--convention", o->convention, "mean (Z = mean) | sum (Z = sum, the paper's)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { run_pfa(*o); });
}

}  // namespace bfar::cli
