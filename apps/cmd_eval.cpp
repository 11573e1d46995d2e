// bfar eval EST GT [EST2 GT2 ...]: evaluates estimated trajectories against
// their ground truth (eval/evaluation.hpp): KITTI drift, ATE, RPE. With
// several pairs the top-level numbers are pooled over all sequences (KITTI
// devkit) and the mean of the per-sequence drifts is printed beside them.
// --plot draws the ground truth and the SE(2)-aligned estimate (one pair).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/eval/evaluation.hpp"
#include "bfar/eval/evaluation_json.hpp"
#include "bfar/eval/plot.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

struct EvalCommand {
  std::vector<std::string> files;  ///< EST GT pairs
  std::string format = "auto";
  int step = 10;
  std::vector<double> lengths{100, 200, 300, 400, 500, 600, 700, 800};
  long long max_dt_us = 0;
  std::string plot;
  bool json = false;
};

/// The option that sets a field of EvaluationConfig.
const FieldOptions kOptions{
    {"step", "--step"}, {"lengths_m", "--lengths"}, {"max_time_difference_us", "--max-dt-us"}};

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string lengths_text(const std::vector<double>& lengths) {
  const std::string last = lengths.size() > 1 ? ".." + number_text(lengths.back()) : "";
  return number_text(lengths.front()) + last + " m";
}

/// "1.234 %   0.456 deg/100 m   (12 segments<detail>)" or why there is no value.
std::string drift_text(const eval::DriftStats& d, double length_m, double shortest,
                       const std::string& detail = "") {
  if (!d.trans_err_pct)
    return "n/a (no segment: the ground truth covers " + fixed(length_m, 1) +
           " m, the shortest segment is " + number_text(shortest) + " m)";
  return fixed(*d.trans_err_pct, 4) + " %   " + fixed(*d.rot_err_deg_per_100m, 4) +
         " deg/100 m   (" + std::to_string(d.segments) + " segments" + detail + ")";
}

void print_sequence(const eval::SequenceEvaluation& s, const EvalCommand& o) {
  std::cout << s.estimate_name << " vs " << s.ground_truth_name << ": " << s.frames
            << " frames matched by " << (s.by_timestamp ? "timestamp" : "index") << ", "
            << fixed(s.length_m, 1) << " m\n";
  std::cout << "  drift  "
            << drift_text(s.drift.overall, s.length_m, o.lengths.front(),
                          " of " + lengths_text(o.lengths) + ", a start every " +
                              std::to_string(o.step) + " frames")
            << "\n";
  std::cout << "  ATE    " << fixed(s.ate.rmse_m, 4) << " m aligned (SE(2) least squares), "
            << fixed(s.ate_unaligned.rmse_m, 4) << " m unaligned\n";
  if (s.rpe) {
    const eval::RpeResult& r = *s.rpe;
    std::cout << "  RPE    " << fixed(r.trans_rmse_m, 4) << " m   " << fixed(r.rot_rmse_deg, 4)
              << " deg per frame (RMSE); per pair: mean " << fixed(r.trans_mean_m, 4) << " m ("
              << (std::isfinite(r.trans_mean_pct) ? fixed(r.trans_mean_pct, 2) : std::string("-"))
              << " % of the motion), worst " << fixed(r.trans_max_m, 4) << " m ("
              << (std::isfinite(r.trans_max_pct) ? fixed(r.trans_max_pct, 2) : std::string("-"))
              << " %), rotation mean " << fixed(r.rot_mean_deg, 4) << " deg, worst "
              << fixed(r.rot_max_deg, 4) << " deg\n";
  } else
    std::cout << "  RPE    n/a (one frame)\n";
}

void run_eval(const EvalCommand& o) {
  if (o.files.size() % 2 != 0)
    throw CLI::ValidationError("EST GT: files come in pairs (estimate, ground truth); got " +
                               std::to_string(o.files.size()));
  if (!o.plot.empty() && o.files.size() != 2)
    throw CLI::ValidationError("--plot needs a single EST GT pair");
  eval::EvaluationConfig config;
  config.drift.step = o.step;
  config.drift.lengths_m = o.lengths;
  config.association.max_time_difference_us = o.max_dt_us;
  std::optional<eval::TrajectoryFormat> format;
  with_options(kOptions, [&] {
    eval::validate(config);
    if (o.format != "auto") format = eval::parse_trajectory_format(o.format, "--format");
  });

  std::vector<eval::SequenceEvaluation> sequences;
  for (std::size_t k = 0; k < o.files.size(); k += 2)
    sequences.push_back(eval::evaluate_files(o.files[k], o.files[k + 1], format, config));

  if (!o.plot.empty()) {
    // Re-read (cheap) to draw the poses: the estimate mapped by the ATE alignment.
    const auto read = [&](const std::string& path) {
      return eval::read_trajectory(path, format ? *format : eval::detect_trajectory_format(path));
    };
    const eval::Trajectory est = read(o.files[0]), gt = read(o.files[1]);
    std::vector<io::Pose2> aligned;
    aligned.reserve(est.size());
    for (const io::Pose2& p : est.poses) aligned.push_back(sequences[0].ate.alignment * p);
    eval::PlotLabels labels;
    labels.title = "ATE " + fixed(sequences[0].ate.rmse_m, 3) + " m, drift " +
                   (sequences[0].drift.overall.trans_err_pct
                        ? fixed(*sequences[0].drift.overall.trans_err_pct, 2) + " %"
                        : std::string("n/a"));
    eval::plot_trajectories(o.plot,
                            {eval::trajectory_series("ground truth", gt.poses, "black"),
                             eval::trajectory_series("estimate (aligned)", aligned)},
                            labels);
  }

  if (sequences.size() == 1) {
    if (o.json) {
      nlohmann::json j = eval::to_json(sequences[0]);
      j["step"] = o.step;
      j["lengths_m"] = o.lengths;
      std::cout << j.dump(2) << "\n";
    } else {
      print_sequence(sequences[0], o);
    }
    return;
  }
  const eval::CombinedEvaluation combined = eval::combine_sequences(sequences);
  if (o.json) {
    nlohmann::json j = eval::to_json(combined, sequences);
    j["step"] = o.step;
    j["lengths_m"] = o.lengths;
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (const auto& s : sequences) print_sequence(s, o);
  std::cout << combined.sequences << " sequences, " << combined.frames << " frames, "
            << fixed(combined.length_m, 1) << " m (segments " << lengths_text(o.lengths)
            << ", a start every " << o.step << " frames)\n";
  std::cout << "  drift, pooled (KITTI devkit)  "
            << drift_text(combined.drift.pooled, combined.length_m, o.lengths.front()) << "\n";
  std::cout << "  drift, mean of sequences      "
            << drift_text(combined.drift.mean_of_sequences, combined.length_m, o.lengths.front())
            << "\n";
  std::cout << "  ATE    " << fixed(combined.ate_m, 4) << " m aligned, "
            << fixed(combined.ate_unaligned_m, 4) << " m unaligned (RMSE over all frames)\n";
  if (combined.rpe_trans_rmse_m)
    std::cout << "  RPE    " << fixed(*combined.rpe_trans_rmse_m, 4) << " m   "
              << fixed(*combined.rpe_rot_rmse_deg, 4) << " deg per frame (RMSE)\n";
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto o = std::make_shared<EvalCommand>();
  auto* cmd = app.add_subcommand(
      "eval", "Evaluate estimated trajectories against ground truth: KITTI drift, ATE, RPE");
  cmd->add_option("EST GT", o->files,
                  "Estimate and ground-truth files, in pairs (several pairs: pooled results)")
      ->required();
  cmd->add_option("--format", o->format,
                  "auto (by the number count of the first line) | kitti | tum | boreas")
      ->capture_default_str();
  cmd->add_option("--step", o->step, "Frames between KITTI segment starts")->capture_default_str();
  cmd->add_option("--lengths", o->lengths, "KITTI segment lengths, metres (e.g. 10,20,40)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--max-dt-us", o->max_dt_us,
                  "Timestamped files: largest time difference of a matched pair, us")
      ->capture_default_str();
  cmd->add_option("--plot", o->plot, "Write a top-view plot (.png, .pdf or .svg)");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { run_eval(*o); });
}

}  // namespace bfar::cli
