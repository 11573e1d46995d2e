// The reporter through which bfar::bench::run() takes Google Benchmark's
// results instead of letting it print them. Internal to bfar::bench (not
// installed).
#pragma once

#include <benchmark/benchmark.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bfar::bench {

/// Captures what Google Benchmark reports: the median aggregate of each
/// benchmark, or its single run when there is only one repetition.
class CaptureReporter final : public benchmark::BenchmarkReporter {
 public:
  using Progress = std::function<void(const std::string& name, double ms_per_iteration)>;
  explicit CaptureReporter(Progress progress) : progress_(std::move(progress)) {}

  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override;

  struct Times {
    double real_ms = 0.0, cpu_ms = 0.0;
  };
  /// Median times per iteration in ms; nullopt if the benchmark did not report.
  std::optional<Times> per_iteration(const std::string& name) const;
  const std::vector<std::string>& errors() const noexcept { return errors_; }

 private:
  Progress progress_;
  std::map<std::string, Times> medians_;
  std::map<std::string, std::vector<Times>> single_;
  std::vector<std::string> errors_;
};

}  // namespace bfar::bench
