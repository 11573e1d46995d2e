#include "bfar/bench/capture_reporter.hpp"

#include <algorithm>

namespace bfar::bench {

void CaptureReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& run : runs) {
    const std::string& name = run.run_name.function_name;
    if (run.error_occurred) {
      errors_.push_back(name + ": " + run.error_message);
      continue;
    }
    const double to_ms = 1e3 / benchmark::GetTimeUnitMultiplier(run.time_unit);
    const Times t{run.GetAdjustedRealTime() * to_ms, run.GetAdjustedCPUTime() * to_ms};
    if (run.run_type == Run::RT_Aggregate) {
      if (run.aggregate_name != "median") continue;
      medians_[name] = t;
      if (progress_) progress_(name, t.real_ms);
    } else {
      single_[name].push_back(t);
      if (progress_ && run.repetitions <= 1) progress_(name, t.real_ms);
    }
  }
}

std::optional<CaptureReporter::Times> CaptureReporter::per_iteration(
    const std::string& name) const {
  if (const auto m = medians_.find(name); m != medians_.end()) return m->second;
  const auto s = single_.find(name);
  if (s == single_.end() || s->second.empty()) return std::nullopt;
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  std::vector<double> real, cpu;
  for (const Times& t : s->second) {
    real.push_back(t.real_ms);
    cpu.push_back(t.cpu_ms);
  }
  return Times{median(real), median(cpu)};
}

}  // namespace bfar::bench
