// bfar info PATH [--verify] [--skip-bad] [--json]: what a dataset sequence
// folder holds (format, scans, geometry, ground-truth coverage) and every
// problem found in it. --verify decodes every scan (on a read-ahead thread)
// and fails naming each bad file; --skip-bad turns those into warnings.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bfar/apps/commands.hpp"
#include "bfar/apps/sequence_options.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/io/sequence_report.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

struct InfoCommand {
  std::string path;
  std::string format = "auto";
  std::optional<double> resolution;
  bool verify = false;
  bool skip_bad = false;
  bool json = false;
};

nlohmann::json to_json(const io::SequenceReport& r) {
  nlohmann::json j{{"path", r.path.string()},
                   {"format", io::to_string(r.format)},
                   {"preset", r.preset},
                   {"scans", r.scans},
                   {"azimuths", r.azimuths},
                   {"bins", r.bins},
                   {"resolution_m", r.resolution_m},
                   {"range_offset_m", r.range_offset_m},
                   {"blind_range_m", r.blind_range_m},
                   {"duration_s", r.duration_s},
                   {"stamp", io::to_string(r.stamp_instant)},
                   {"ground_truth", r.has_ground_truth},
                   {"gt_pairs_matched", r.gt_pairs_matched},
                   {"gps", r.has_gps},
                   {"verified", r.verified},
                   {"problems", r.problems},
                   {"bad_scans", nlohmann::json::array()}};
  if (r.verified) j["scans_decoded"] = r.scans_decoded;
  for (const io::SkippedScan& bad : r.bad_scans)
    j["bad_scans"].push_back({{"index", bad.index}, {"path", bad.path.string()}, {"problem", bad.reason}});
  return j;
}

void print_text(const io::SequenceReport& r) {
  std::cout << r.path.string() << ": " << io::to_string(r.format) << " sequence (preset " << r.preset
            << ")\n"
            << "  scans         " << r.scans << " over " << r.duration_s << " s, " << r.azimuths
            << " azimuths x " << r.bins << " bins, " << r.resolution_m << " m/bin";
  if (r.range_offset_m != 0.0) std::cout << " (range offset " << r.range_offset_m << " m)";
  std::cout << "\n  stamps        " << io::to_string(r.stamp_instant)
            << " (poses refer to each sweep's middle)";
  std::cout << "\n  ground truth  ";
  if (r.has_ground_truth)
    std::cout << r.gt_pairs_matched << " of " << (r.scans > 0 ? r.scans - 1 : 0)
              << " consecutive scan pairs matched\n";
  else
    std::cout << "none\n";
  if (r.has_gps) std::cout << "  gps           gps/ present\n";
  if (r.verified)
    std::cout << "  verified      " << r.scans_decoded << " of " << r.scans << " scans decoded\n";
  std::cout << "  problems      " << r.problems.size() << "\n";
  for (const std::string& p : r.problems) std::cout << "    - " << p << "\n";
}

void describe_sequence(const InfoCommand& o) {
  const io::Sequence sequence = open_sequence(o.path, sequence_options(o.format, o.resolution));
  io::ReportOptions report_options;
  report_options.verify = o.verify;
  const io::SequenceReport report = io::make_report(sequence, report_options);
  if (o.json)
    std::cout << to_json(report).dump(2) << "\n";
  else
    print_text(report);
  if (report.bad_scans.empty()) return;
  if (o.skip_bad) {
    for (const io::SkippedScan& bad : report.bad_scans)
      std::cerr << "bfar: warning: skipped " << bad.reason << "\n";
    return;
  }
  std::string message = "--verify: " + std::to_string(report.bad_scans.size()) + " of " +
                        std::to_string(report.scans) + " scans cannot be decoded: ";
  for (std::size_t i = 0; i < report.bad_scans.size(); ++i)
    message += (i > 0 ? "; " : "") + report.bad_scans[i].reason;
  throw InputError(message);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto o = std::make_shared<InfoCommand>();
  auto* cmd = app.add_subcommand(
      "info", "Describe a dataset sequence folder (Oxford, Boreas, MulRan, RADIATE) and its problems");
  cmd->add_option("PATH", o->path, "Sequence folder (its root or its radar scan folder)")->required();
  cmd->add_option("--format", o->format, "auto | oxford | boreas | mulran | radiate")
      ->capture_default_str();
  cmd->add_option("--resolution", o->resolution, "Metres per range bin [default: the preset's]");
  cmd->add_flag("--verify", o->verify, "Decode every scan; fail naming each bad file");
  cmd->add_flag("--skip-bad", o->skip_bad, "With --verify: warn about bad scans instead of failing");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o] { describe_sequence(*o); });
}

}  // namespace bfar::cli
