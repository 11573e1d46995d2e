// bfar bench: the detector benchmarks of bfar/bench/bench.hpp (docs/architecture.md,
// *Performance*), run
// through Google Benchmark, every figure a ratio to the naive per-cell loop
// and to the memory roofline measured in the same run.
//
//   bfar bench [--backend X[,Y]] [--case NAME[,NAME]] [--threads N[,M]] [--json]
//
// Default: every supported backend, every case; the batch case with 1 thread
// and with all threads. --json prints one JSON object on stdout and nothing
// else; progress lines go to stderr (--quiet silences them).
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bfar/apps/commands.hpp"
#include "bfar/bench/bench.hpp"

namespace bfar::cli {
namespace {

struct BenchCliOptions {
  bench::BenchOptions bench;
  double pool_mib = 0.0;
  bool json = false;
  bool quiet = false;
};

/// "48 KiB", "2 MiB", "300 MiB".
std::string size_text(std::size_t bytes) {
  char text[32];
  if (bytes < (std::size_t{1} << 20))
    std::snprintf(text, sizeof text, "%.0f KiB", static_cast<double>(bytes) / 1024.0);
  else
    std::snprintf(text, sizeof text, "%.0f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

nlohmann::json to_json(const bench::Machine& m) {
  nlohmann::json caches = nlohmann::json::array();
  for (const auto& c : m.caches)
    caches.push_back(
        {{"level", c.level}, {"type", c.type}, {"bytes", c.bytes}, {"shared_by", c.shared_by}});
  return {{"cpu", m.cpu_model},
          {"logical_cpus", m.logical_cpus},
          {"physical_cores", m.physical_cores},
          {"threads_available", m.threads_available},
          {"mhz", m.mhz},
          {"cpu_scaling", m.cpu_scaling},
          {"caches", caches},
          {"compiled_backends", m.compiled_backends},
          {"supported_backends", m.supported_backends},
          {"compiler", m.compiler},
          {"build", m.build},
          {"date_utc", m.date_utc}};
}

nlohmann::json to_json(const bench::Setup& s) {
  return {{"repetitions", s.repetitions},
          {"aggregate", s.aggregate},
          {"min_time_s", s.min_time_s},
          {"time", "real (wall clock), per scan"},
          {"scan", {{"azimuths", s.azimuths}, {"bins", s.bins}}},
          {"input", s.input_source},
          {"base_scans", s.base_scans},
          {"input_stats",
           {{"mean", s.input.mean},
            {"stddev", s.input.stddev},
            {"zero_fraction", s.input.zero_fraction},
            {"p99", s.input.p99},
            {"max", s.input.max}}},
          {"pool_bytes", s.pool_bytes},
          {"pool_scans_uint8", s.pool_scans_u8},
          {"pool_scans_float32", s.pool_scans_f32},
          {"llc_bytes", s.llc_bytes},
          {"outputs", "detection list + byte mask"}};
}

nlohmann::json to_json(const bench::Report& report) {
  nlohmann::json results = nlohmann::json::array();
  for (const auto& r : report.results)
    results.push_back({{"case", r.case_name},
                       {"backend", r.backend},
                       {"threads", r.threads},
                       {"ms_per_scan", r.ms_per_scan},
                       {"gcells_per_s", r.gcells_per_s},
                       {"roofline_ratio", r.roofline_ratio},
                       {"speedup_vs_naive", r.speedup_vs_naive},
                       {"detections_per_scan", r.detections_per_scan},
                       {"mismatches_vs_naive", r.mismatches_vs_naive},
                       {"cpu_ms_per_scan", r.cpu_ms_per_scan}});
  nlohmann::json peers = nlohmann::json::array();
  for (const auto& p : report.peers) {
    nlohmann::json j{{"peer", p.peer},
                     {"input", std::string(bench::to_string(p.input))},
                     {"ms_per_scan", p.ms_per_scan},
                     {"gcells_per_s", p.gcells_per_s},
                     {"cpu_ms_per_scan", p.cpu_ms_per_scan}};
    if (p.peer == "naive") {
      j["case"] = p.case_name;
      j["detections_per_scan"] = p.detections_per_scan;
    }
    peers.push_back(std::move(j));
  }
  nlohmann::json setup = to_json(report.setup);
  setup["contention"] = report.contention;
  return {{"machine", to_json(report.machine)},
          {"setup", setup},
          {"results", results},
          {"peers", peers}};
}

void print_table(const bench::Report& report, std::ostream& out) {
  const bench::Machine& m = report.machine;
  const bench::Setup& s = report.setup;
  std::string caches;
  for (const auto& c : m.caches)
    if (c.type != "Instruction")
      caches += " L" + std::to_string(c.level) + " " + size_text(c.bytes);
  out << "bfar bench: " << m.cpu_model << ", " << m.logical_cpus << " logical CPUs ("
      << m.threads_available << " usable), caches" << caches << "\n"
      << "  " << m.compiler << "; " << m.build << "; " << m.date_utc << "\n"
      << "  scans " << s.azimuths << " x " << s.bins << ", "
      << (s.input_source == "simulated"
              ? "simulated (urban sequence, seed " + std::to_string(bench::kInputSeed) + ")"
              : "recorded in " + s.input_source)
      << ", " << s.base_scans << " distinct (mean " << std::fixed
      << std::setprecision(1) << s.input.mean << ", " << 100.0 * s.input.zero_fraction
      << " % zeros, p99 " << s.input.p99 << std::defaultfloat << "), rotated pools of "
      << s.pool_scans_u8 << " uint8 / " << s.pool_scans_f32 << " float32 scans ("
      << size_text(s.pool_bytes) << " each, LLC " << size_text(s.llc_bytes) << ")\n"
      << "  median of " << s.repetitions << " repetitions of >= " << s.min_time_s
      << " s, wall-clock time per scan\n\n";
  char line[200];
  std::snprintf(line, sizeof line, "%-20s %-9s %7s %10s %9s %10s %8s %11s\n", "case", "backend",
                "threads", "ms/scan", "Gcells/s", "x roofline", "x naive", "detections");
  out << line;
  bool mismatched = false;
  for (const auto& r : report.results) {
    std::snprintf(line, sizeof line, "%-20s %-9s %7d %10.3f %9.3f %10.1f %8.2f %11.0f%s\n",
                  r.case_name.c_str(), r.backend.c_str(), r.threads, r.ms_per_scan, r.gcells_per_s,
                  r.roofline_ratio, r.speedup_vs_naive, r.detections_per_scan,
                  r.mismatches_vs_naive > 0 ? " *" : "");
    out << line;
    mismatched = mismatched || r.mismatches_vs_naive > 0;
  }
  out << "\npeers (same run, same inputs, same flags)\n";
  for (const auto& p : report.peers) {
    const std::string name = p.peer == "naive"
                                 ? "naive " + p.case_name
                                 : "roofline " + std::string(bench::to_string(p.input));
    std::snprintf(line, sizeof line, "  %-30s %10.3f ms/scan %9.3f Gcells/s\n", name.c_str(),
                  p.ms_per_scan, p.gcells_per_s);
    out << line;
  }
  out << "\nx roofline: ms/scan over the memcpy of the scan in and the mask out (1 = memory-bound;"
      << "\n            batch rows compare with the single-thread copy); x naive: the per-cell"
      << "\n            window loop's single-thread ms/scan over ms/scan (higher is better).\n";
  if (report.contention > 1.2) {
    std::snprintf(line, sizeof line,
                  "\nWARNING: the machine was busy: wall-clock times exceed CPU times by up to "
                  "%.1fx; rerun on an idle machine for figures to quote.\n",
                  report.contention);
    out << line;
  }
  if (mismatched)
    out << "* the mask differs from the naive peer's on the first pool scan "
           "(float32: cells within tolerance of the threshold are allowed to)\n";
}

void run_bench(BenchCliOptions& o) {
  if (o.pool_mib > 0.0) o.bench.pool_bytes = static_cast<std::size_t>(o.pool_mib * 1024.0 * 1024.0);
  if (!o.quiet) o.bench.progress = &std::cerr;
  const bench::Report report = bench::run(o.bench);
  if (o.json) {
    std::cout << to_json(report).dump(2) << "\n";
    return;
  }
  print_table(report, std::cout);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchCliOptions>();
  auto* cmd = app.add_subcommand(
      "bench", "Benchmark the detector backends against the naive loop and the memory roofline");
  cmd->add_option("--backend", o->bench.backends,
                  "Backends to run, comma-separated [default: every supported one]")
      ->delimiter(',');
  cmd->add_option("--case", o->bench.cases,
                  "Cases to run, comma-separated [default: all]: " + bench::case_names())
      ->delimiter(',');
  cmd->add_option("--threads", o->bench.batch_threads,
                  "Thread counts of the batch case, comma-separated; 0 = BFAR_THREADS or all "
                  "cores [default: 1 and all]")
      ->delimiter(',')
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--repetitions", o->bench.repetitions, "Repetitions; the median is reported")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--min-time", o->bench.min_time_s, "Minimum seconds per repetition")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 60.0));
  cmd->add_option("--pool-mib", o->pool_mib,
                  "MiB of rotated input scans per input type [default: max(64, 1.5 x LLC)]")
      ->check(CLI::Range(1.0, 65536.0));
  cmd->add_option("--input", o->bench.input_dir,
                  "Folder of recorded uint8 400 x 3768 scans (e.g. an Oxford radar/ folder) to "
                  "run on instead of the simulated ones")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--json", o->json, "Print JSON on stdout, nothing else");
  cmd->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace bfar::cli
