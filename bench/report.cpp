#include "bfar/bench/report.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <ostream>
#include <utility>

#include "bfar/bench/capture_reporter.hpp"
#include "bfar/core/error.hpp"

namespace bfar::bench {

Report run(const BenchOptions& options) {
  Suite suite(options);
  const auto& infos = suite.entries();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < infos.size(); ++i) index[infos[i].name] = i;

  CaptureReporter::Progress progress;
  if (options.progress != nullptr)
    progress = [&](const std::string& name, double ms) {
      const auto it = index.find(name);
      const double per_scan =
          it == index.end() ? ms : ms / static_cast<double>(infos[it->second].scans_per_iteration);
      char line[160];
      std::snprintf(line, sizeof line, "  %-36s %10.4f ms/scan\n", name.c_str(), per_scan);
      *options.progress << line << std::flush;
    };
  CaptureReporter reporter(progress);

  // Google Benchmark's registry is process-wide: start empty, end empty.
  struct Clear {
    Clear() { benchmark::ClearRegisteredBenchmarks(); }
    ~Clear() { benchmark::ClearRegisteredBenchmarks(); }
  } clear;
  suite.register_benchmarks();
  benchmark::RunSpecifiedBenchmarks(&reporter, ".");
  if (!reporter.errors().empty()) throw Error("benchmark failed: " + reporter.errors().front());

  const auto times_per_scan = [&](std::size_t i) {
    auto t = reporter.per_iteration(infos[i].name);
    if (!t) throw Error("benchmark " + infos[i].name + " did not report a time");
    const auto scans = static_cast<double>(infos[i].scans_per_iteration);
    t->real_ms /= scans;
    t->cpu_ms /= scans;
    return *t;
  };
  const auto gcells = [&](std::size_t i, double ms) {
    return static_cast<double>(infos[i].cells_per_scan) / (ms * 1e-3) / 1e9;
  };

  Report report;
  report.machine = describe_machine();
  std::map<std::string, double> naive_ms;   // by case
  std::map<InputType, double> roofline_ms;  // by input
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const Suite::Info& info = infos[i];
    if (info.kind == Suite::Kind::backend) continue;
    const auto t = times_per_scan(i);
    const double ms = t.real_ms;
    Peer p{info.kind == Suite::Kind::naive ? "naive" : "roofline",
           info.case_name,
           info.input,
           ms,
           gcells(i, ms),
           info.kind == Suite::Kind::naive ? suite.detections_per_scan(i) : 0.0,
           t.cpu_ms};
    if (t.cpu_ms > 0.0) report.contention = std::max(report.contention, ms / t.cpu_ms);
    if (info.kind == Suite::Kind::naive)
      naive_ms[info.case_name] = ms;
    else
      roofline_ms[info.input] = ms;
    report.peers.push_back(std::move(p));
  }
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const Suite::Info& info = infos[i];
    if (info.kind != Suite::Kind::backend) continue;
    const Case& c = find_case(info.case_name);
    Result r;
    r.case_name = info.case_name;
    r.backend = info.backend;
    r.threads = info.threads;
    const auto t = times_per_scan(i);
    r.ms_per_scan = t.real_ms;
    r.cpu_ms_per_scan = t.cpu_ms;
    if (r.threads == 1 && t.cpu_ms > 0.0)
      report.contention = std::max(report.contention, r.ms_per_scan / t.cpu_ms);
    r.gcells_per_s = gcells(i, r.ms_per_scan);
    r.roofline_ratio = r.ms_per_scan / roofline_ms.at(info.input);
    r.speedup_vs_naive = naive_ms.at(c.naive_case) / r.ms_per_scan;
    r.detections_per_scan = suite.detections_per_scan(i);
    r.mismatches_vs_naive = suite.mismatches_vs_naive(i);
    report.results.push_back(std::move(r));
  }
  report.setup = suite.setup();
  return report;
}

}  // namespace bfar::bench
