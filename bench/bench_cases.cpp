#include "bfar/bench/bench_cases.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <ostream>
#include <set>
#include <span>
#include <sstream>
#include <thread>
#include <type_traits>
#include <utility>

#include "bfar/detector/batch_detector.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"
#include "bfar/core/window.hpp"

namespace bfar::bench {
namespace {

// ------------------------------------------------------------ generator

/// splitmix64: tiny, fast, and the same sequence everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi).
  std::ptrdiff_t index(std::ptrdiff_t lo, std::ptrdiff_t hi) {
    return lo + static_cast<std::ptrdiff_t>(uniform() * static_cast<double>(hi - lo));
  }
  /// Exp(1): the speckle of a square-law detector.
  double exponential() { return -std::log1p(-uniform()); }

 private:
  std::uint64_t state_;
};

/// Linear power of a level in counts (0.5 dB per count: count = 20 log10 P).
double power_of(double counts) { return std::pow(10.0, counts / 20.0); }

// Model parameters (counts = 0.5 dB), tuned so that the 400 x 3768 scan has
// Oxford's statistics (DESIGN.md §4): see scan_stats().
constexpr double kFloorFar = 2.5;        // noise floor at far range
constexpr double kFloorNear = 26.0;      // ... at zero range
constexpr double kFloorDecayBins = 700;  // e-folding of the floor over range
constexpr double kFloorWobble = 1.5;     // azimuth variation of the floor (+-)
constexpr double kHousing = 70.0;        // near-range housing return, first 50 bins
constexpr double kWalls = 80, kWallLo = 60, kWallHi = 90;  // per reference scan
constexpr double kVegetation = 20, kVegLo = 26, kVegHi = 42;
constexpr double kPoints = 300, kPointLo = 40, kPointHi = 85;

/// Adds power to a cell; azimuth wraps (the scan is a full turn), range does not.
struct PowerMap {
  std::vector<float>& power;
  std::ptrdiff_t azimuths, bins;
  void add(std::ptrdiff_t a, std::ptrdiff_t b, double counts) const {
    if (b < 0 || b >= bins) return;
    a = ((a % azimuths) + azimuths) % azimuths;
    power[static_cast<std::size_t>(a * bins + b)] += static_cast<float>(power_of(counts));
  }
};

std::size_t scaled_count(double per_reference_scan, std::size_t azimuths, std::size_t bins) {
  const double area = static_cast<double>(azimuths * bins) / static_cast<double>(kAzimuths * kBins);
  return static_cast<std::size_t>(std::max(1.0, std::round(per_reference_scan * area)));
}

// --------------------------------------------------------------- helpers

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  const auto last = s.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

std::optional<std::string> read_line(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  return trim(line);
}

/// "48K", "2048K", "300M" -> bytes.
std::size_t parse_size(const std::string& text) {
  std::size_t value = 0, i = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9')
    value = value * 10 + static_cast<std::size_t>(text[i++] - '0');
  if (i < text.size()) {
    switch (text[i]) {
      case 'K':
        value <<= 10;
        break;
      case 'M':
        value <<= 20;
        break;
      case 'G':
        value <<= 30;
        break;
      default:
        break;
    }
  }
  return value;
}

std::size_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib << 10;
  return 0;
}

std::size_t count_mismatches(const std::vector<std::uint8_t>& a,
                             const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

constexpr std::size_t kMiB = std::size_t{1} << 20;

// ------------------------------------------------------------- the cases

DetectorConfig bfar_config(EstimatorKind estimator, int train) {
  DetectorConfig c;
  c.detector = DetectorKind::bfar;
  c.estimator = estimator;
  c.train = train;
  c.guard = 2;
  c.scale = 1.0;
  c.offset = 20.0;
  c.domain = Domain::raw;
  return c;
}

std::vector<Case> make_cases() {
  std::vector<Case> cases;
  const auto add = [&](std::string name, std::string description, DetectorConfig config,
                       InputType input, std::size_t scans, std::string naive) {
    cases.push_back(
        {std::move(name), std::move(description), config, input, scans, std::move(naive)});
  };
  DetectorConfig os = bfar_config(EstimatorKind::os, 20);
  os.rank = 30;
  add("ca-train20", "uint8, CA, 20 training + 2 guard cells per side, a = 1, b = 20, raw",
      bfar_config(EstimatorKind::ca, 20), InputType::u8, 1, "ca-train20");
  add("ca-train10", "uint8, CA, 10 training + 2 guard cells per side, a = 1, b = 20, raw",
      bfar_config(EstimatorKind::ca, 10), InputType::u8, 1, "ca-train10");
  add("os-train20", "uint8, OS rank 30 of 40, 20 training + 2 guard cells per side, a = 1, b = 20",
      os, InputType::u8, 1, "os-train20");
  add("ca-train20-float32", "the ca-train20 scans as float32", bfar_config(EstimatorKind::ca, 20),
      InputType::f32, 1, "ca-train20-float32");
  add("ca-train20-batch16", "ca-train20, 16 scans per call through BatchDetector",
      bfar_config(EstimatorKind::ca, 20), InputType::u8, 16, "ca-train20");
  return cases;
}

// -------------------------------------------------------------- reporter

/// Captures what Google Benchmark reports: the median aggregate of each
/// benchmark, or its single run when there is only one repetition.
class CaptureReporter final : public benchmark::BenchmarkReporter {
 public:
  using Progress = std::function<void(const std::string& name, double ms_per_iteration)>;
  explicit CaptureReporter(Progress progress) : progress_(std::move(progress)) {}

  bool ReportContext(const Context&) override { return true; }

  void ReportRuns(const std::vector<Run>& runs) override {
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

  struct Times {
    double real_ms = 0.0, cpu_ms = 0.0;
  };
  /// Median times per iteration in ms; nullopt if the benchmark did not report.
  std::optional<Times> per_iteration(const std::string& name) const {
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
  const std::vector<std::string>& errors() const noexcept { return errors_; }

 private:
  Progress progress_;
  std::map<std::string, Times> medians_;
  std::map<std::string, std::vector<Times>> single_;
  std::vector<std::string> errors_;
};

}  // namespace

// ================================================================ inputs

ScanU8 make_navtech_scan(std::uint64_t seed, std::size_t azimuths, std::size_t bins) {
  ScanU8 scan = ScanU8::zeros(azimuths, bins);
  if (azimuths == 0 || bins == 0) return scan;
  Rng rng(seed * 0x2545F4914F6CDD1Dull + 0x1234567u);
  const auto A = static_cast<std::ptrdiff_t>(azimuths);
  const auto B = static_cast<std::ptrdiff_t>(bins);

  // Mean noise power: a floor falling with range times an azimuth wobble.
  std::vector<float> power(azimuths * bins);
  std::vector<double> floor_of_bin(bins);
  for (std::size_t b = 0; b < bins; ++b)
    floor_of_bin[b] = power_of(kFloorFar + (kFloorNear - kFloorFar) *
                                               std::exp(-static_cast<double>(b) / kFloorDecayBins));
  const double phase = rng.range(0.0, 2.0 * std::numbers::pi);
  for (std::size_t a = 0; a < azimuths; ++a) {
    const double wobble =
        power_of(kFloorWobble * std::sin(6.0 * std::numbers::pi * static_cast<double>(a) /
                                             static_cast<double>(azimuths) +
                                         phase));
    float* row = power.data() + a * bins;
    for (std::size_t b = 0; b < bins; ++b) row[b] = static_cast<float>(floor_of_bin[b] * wobble);
  }
  const PowerMap map{power, A, B};

  // Building walls: 3..10 bins thick, a sloped range across 8..60 azimuths,
  // a decaying tail behind (multipath, the inside of the building).
  for (std::size_t w = 0, n = scaled_count(kWalls, azimuths, bins); w < n; ++w) {
    const std::ptrdiff_t a0 = rng.index(0, A);
    const std::ptrdiff_t span = rng.index(8, 60);
    const double r0 =
        rng.range(200.0, 3400.0) * static_cast<double>(B) / static_cast<double>(kBins);
    const double slope = rng.range(-8.0, 8.0);
    const double strength = rng.range(kWallLo, kWallHi);
    const double thickness = rng.range(3.0, 10.0);
    for (std::ptrdiff_t k = 0; k < span; ++k) {
      const auto front = static_cast<std::ptrdiff_t>(r0 + slope * static_cast<double>(k));
      const double s = strength + rng.range(-6.0, 3.0);
      for (std::ptrdiff_t d = -3; d < 60; ++d) {
        const double dd = static_cast<double>(d);
        const double c =
            dd <= thickness ? s - (d < 0 ? -8.0 * dd : 0.0) : s - 10.0 - 0.5 * (dd - thickness);
        map.add(a0 + k, front + d, c);
      }
    }
  }
  // Extended returns (vegetation, parked cars): raised patches.
  for (std::size_t v = 0, n = scaled_count(kVegetation, azimuths, bins); v < n; ++v) {
    const std::ptrdiff_t a0 = rng.index(0, A);
    const std::ptrdiff_t span = rng.index(4, 30);
    const std::ptrdiff_t b0 = rng.index(100, std::max<std::ptrdiff_t>(101, B * 3000 / 3768));
    const std::ptrdiff_t length = rng.index(30, 300);
    const double s = rng.range(kVegLo, kVegHi);
    for (std::ptrdiff_t k = 0; k < span; ++k)
      for (std::ptrdiff_t d = 0; d < length; ++d) map.add(a0 + k, b0 + d, s - rng.range(0.0, 6.0));
  }
  // Point targets (poles, signs), spread over the beam and the range cell.
  for (std::size_t t = 0, n = scaled_count(kPoints, azimuths, bins); t < n; ++t) {
    const std::ptrdiff_t a0 = rng.index(0, A);
    const std::ptrdiff_t b0 = rng.index(std::min<std::ptrdiff_t>(60, B - 1), B);
    const double s = rng.range(kPointLo, kPointHi);
    for (std::ptrdiff_t da = -1; da <= 1; ++da)
      for (std::ptrdiff_t db = -1; db <= 1; ++db)
        map.add(
            a0 + da, b0 + db,
            s - 6.0 * static_cast<double>(std::abs(da)) - 8.0 * static_cast<double>(std::abs(db)));
  }
  // The housing return in the first bins.
  for (std::ptrdiff_t a = 0; a < A; ++a)
    for (std::ptrdiff_t b = 0; b < std::min<std::ptrdiff_t>(50, B); ++b)
      map.add(a, b, kHousing - 0.5 * static_cast<double>(b));

  // Speckle (exponential power) and log compression to counts.
  for (std::size_t i = 0; i < power.size(); ++i) {
    const double p = static_cast<double>(power[i]) * rng.exponential();
    const double counts = p > 0.0 ? std::nearbyint(20.0 * std::log10(p)) : 0.0;
    scan.data[i] = static_cast<std::uint8_t>(std::clamp(counts, 0.0, 255.0));
  }
  return scan;
}

ScanStats scan_stats(const ScanViewU8& scan) {
  ScanStats s;
  std::array<std::size_t, 256> histogram{};
  for (std::size_t a = 0; a < scan.azimuths; ++a)
    for (std::size_t b = 0; b < scan.bins; ++b) ++histogram[scan.row(a)[b]];
  const std::size_t n = scan.azimuths * scan.bins;
  if (n == 0) return s;
  double sum = 0.0, sum2 = 0.0;
  std::size_t seen = 0;
  bool have_p99 = false;
  for (int v = 0; v < 256; ++v) {
    const std::size_t h = histogram[static_cast<std::size_t>(v)];
    const double x = static_cast<double>(v);
    sum += x * static_cast<double>(h);
    sum2 += x * x * static_cast<double>(h);
    seen += h;
    if (!have_p99 && static_cast<double>(seen) >= 0.99 * static_cast<double>(n)) {
      s.p99 = v;
      have_p99 = true;
    }
    if (h > 0) s.max = v;
  }
  const double count = static_cast<double>(n);
  s.mean = sum / count;
  s.stddev = std::sqrt(std::max(0.0, sum2 / count - s.mean * s.mean));
  s.zero_fraction = static_cast<double>(histogram[0]) / count;
  return s;
}

std::size_t last_level_cache_bytes() {
  namespace fs = std::filesystem;
  std::size_t best = 0;
  int best_level = 0;
  std::error_code ec;
  const fs::path root("/sys/devices/system/cpu/cpu0/cache");
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("index", 0) != 0) continue;
    const auto type = read_line(entry.path() / "type");
    const auto level = read_line(entry.path() / "level");
    const auto size = read_line(entry.path() / "size");
    if (!type || !level || !size || *type == "Instruction") continue;
    const int l = std::atoi(level->c_str());
    const std::size_t bytes = parse_size(*size);
    if (l > best_level || (l == best_level && bytes > best)) {
      best_level = l;
      best = bytes;
    }
  }
  return best;
}

std::size_t default_pool_bytes() {
  const std::size_t llc = last_level_cache_bytes();
  std::size_t bytes = std::max<std::size_t>(64 * kMiB, llc + llc / 2);
  bytes = std::min<std::size_t>(bytes, std::size_t{4} << 30);
  if (const std::size_t avail = available_memory_bytes(); avail > 0)
    bytes = std::min(bytes, std::max<std::size_t>(16 * kMiB, avail / 4));
  return bytes;
}

// ================================================================= cases

std::string_view to_string(InputType input) noexcept {
  return input == InputType::u8 ? "uint8" : "float32";
}

const std::vector<Case>& all_cases() {
  static const std::vector<Case> cases = make_cases();
  return cases;
}

std::string case_names() {
  std::string names;
  for (const Case& c : all_cases()) names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

const Case& find_case(std::string_view name) {
  for (const Case& c : all_cases())
    if (c.name == name) return c;
  throw ConfigError("case", std::string(name), "unknown benchmark case; valid: " + case_names());
}

// ================================================================= peers

NaiveDetector::NaiveDetector(const DetectorConfig& config) : config_(config) {
  validate(config_);
  if (config_.detector != DetectorKind::bfar && config_.detector != DetectorKind::cfar)
    throw ConfigError("detector", std::string(to_string(config_.detector)),
                      "the naive peer implements bfar and cfar only");
  if (config_.estimator != EstimatorKind::ca && config_.estimator != EstimatorKind::os)
    throw ConfigError("estimator", std::string(to_string(config_.estimator)),
                      "the naive peer implements ca and os only");
  if (config_.domain != Domain::raw)
    throw ConfigError("domain", std::string(to_string(config_.domain)),
                      "the naive peer runs in the raw domain only");
}

void NaiveDetector::detect(const ScanViewU8& scan, Detections& out) { run(scan, window_u8_, out); }
void NaiveDetector::detect(const ScanViewF32& scan, Detections& out) {
  check_finite(scan);
  run(scan, window_f32_, out);
}

template <class T>
void NaiveDetector::run(const ScanView<T>& scan, std::vector<T>& window, Detections& out) const {
  validate_view(scan);
  out.reset(scan.azimuths, scan.bins, kBenchRequest);
  const DetectorConfig& c = config_;
  const auto bins = static_cast<std::ptrdiff_t>(scan.bins);
  const std::ptrdiff_t train = c.train, guard = c.guard;
  const int min_cells = std::max(1, c.resolved_min_train_cells());
  const int full = c.full_window_cells(), rank = c.resolved_rank();
  const bool os = c.estimator == EstimatorKind::os;
  const bool offset = c.detector == DetectorKind::bfar;
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    if (!scan.is_valid(a)) continue;
    const T* x = scan.row(a);
    for (std::ptrdiff_t i = 0; i < bins; ++i) {
      const double range = scan.range_of_bin(static_cast<std::size_t>(i));
      if (range < c.min_range_m || range > c.max_range_m) continue;
      // The training cells: [lb, le) left and [rb, re) right of the CUT.
      const std::ptrdiff_t le = std::max<std::ptrdiff_t>(0, i - guard);
      const std::ptrdiff_t lb = std::max<std::ptrdiff_t>(0, le - train);
      const std::ptrdiff_t rb = std::min(bins, i + guard + 1);
      const std::ptrdiff_t re = std::min(bins, i + guard + 1 + train);
      const int n = static_cast<int>((le - lb) + (re - rb));
      if (n < min_cells) continue;
      double z;
      if (os) {
        window.assign(x + lb, x + le);
        window.insert(window.end(), x + rb, x + re);
        const auto kth = window.begin() + (effective_rank(rank, full, n) - 1);
        std::nth_element(window.begin(), kth, window.end());
        z = static_cast<double>(*kth);
      } else if constexpr (std::is_same_v<T, std::uint8_t>) {
        std::uint32_t sum = 0;
        for (std::ptrdiff_t j = lb; j < le; ++j) sum += x[j];
        for (std::ptrdiff_t j = rb; j < re; ++j) sum += x[j];
        z = static_cast<double>(sum) * (1.0 / static_cast<double>(n));
      } else {
        double sum = 0.0;
        for (std::ptrdiff_t j = lb; j < le; ++j) sum += static_cast<double>(x[j]);
        for (std::ptrdiff_t j = rb; j < re; ++j) sum += static_cast<double>(x[j]);
        z = sum / static_cast<double>(n);
      }
      const double threshold = offset ? c.scale * z + c.offset : c.scale * z;
      if (static_cast<double>(x[i]) > threshold) {
        out.points.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(i),
                              static_cast<float>(x[i])});
        out.mask[a * scan.bins + static_cast<std::size_t>(i)] = 1;
      }
    }
  }
}

Roofline::Roofline(std::size_t scan_bytes, std::size_t mask_bytes)
    : in_(scan_bytes), mask_(mask_bytes, 0), mask_out_(mask_bytes) {}

void Roofline::run(const void* scan) {
  std::memcpy(in_.data(), scan, in_.size());
  std::memcpy(mask_out_.data(), mask_.data(), mask_.size());
  benchmark::DoNotOptimize(in_.data());
  benchmark::DoNotOptimize(mask_out_.data());
  benchmark::ClobberMemory();
}

// ================================================================= suite

namespace {

/// Distinct base scans; the pool's other scans are their azimuth rotations.
constexpr std::size_t kBaseScans = 8;
constexpr std::uint64_t kSeed = 20240607;

struct EntryState {
  const Case* c = nullptr;
  const Backend* backend = nullptr;
  std::unique_ptr<Detector> detector;
  std::unique_ptr<BatchDetector> batch;
  std::unique_ptr<NaiveDetector> naive;
  std::unique_ptr<Roofline> roofline;
  Detections out;
  std::vector<Detections> outs;
  std::size_t cursor = 0;  ///< next pool scan; persists across repetitions
  bool ready = false;
  double detections = 0.0;
  std::size_t mismatches = 0;
  std::string label;
};

}  // namespace

struct Suite::State {
  BenchOptions options;
  std::size_t pool_bytes = 0;
  std::size_t max_batch = 1;
  std::vector<ScanU8> base;
  std::vector<ScanU8> u8;
  std::vector<ScanF32> f32;
  std::vector<ScanViewU8> views_u8;  ///< pool views, the first max_batch - 1 repeated at the end
  std::vector<ScanViewF32> views_f32;
  std::map<std::string, Detections> reference;  ///< naive result on pool scan 0, per case
  std::vector<std::unique_ptr<EntryState>> entries;

  std::size_t pool_scans(std::size_t scan_bytes) const {
    const std::size_t n = (pool_bytes + scan_bytes - 1) / scan_bytes;
    return std::max<std::size_t>({n, 2 * max_batch, 2});
  }

  /// Row `a` of pool scan `k`: base scan k mod 8 rotated by a multiple of 37
  /// azimuths (coprime with 400), so every pool scan is distinct.
  const std::uint8_t* pool_row(std::size_t k, std::size_t a) {
    while (base.size() < std::min(kBaseScans, k + 1))
      base.push_back(make_navtech_scan(kSeed + base.size()));
    const std::size_t shift = (k / kBaseScans) * 37 % kAzimuths;
    return base[k % kBaseScans].row((a + shift) % kAzimuths);
  }

  void ensure_u8() {
    if (!u8.empty()) return;
    const std::size_t n = pool_scans(kAzimuths * kBins);
    u8.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      ScanU8 s = ScanU8::zeros(kAzimuths, kBins);
      for (std::size_t a = 0; a < kAzimuths; ++a) std::memcpy(s.row(a), pool_row(k, a), kBins);
      u8.push_back(std::move(s));
    }
    for (std::size_t k = 0; k < n + max_batch - 1; ++k) views_u8.push_back(u8[k % n].view());
  }

  void ensure_f32() {
    if (!f32.empty()) return;
    const std::size_t n = pool_scans(kAzimuths * kBins * sizeof(float));
    f32.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      ScanF32 s = ScanF32::zeros(kAzimuths, kBins);
      for (std::size_t a = 0; a < kAzimuths; ++a) {
        const std::uint8_t* src = pool_row(k, a);
        float* dst = s.row(a);
        for (std::size_t b = 0; b < kBins; ++b) dst[b] = static_cast<float>(src[b]);
      }
      f32.push_back(std::move(s));
    }
    for (std::size_t k = 0; k < n + max_batch - 1; ++k) views_f32.push_back(f32[k % n].view());
  }

  /// The naive detections of case `name` on the first scan of its input pool.
  const Detections& reference_of(const std::string& name) {
    if (const auto it = reference.find(name); it != reference.end()) return it->second;
    const Case& c = find_case(name);
    NaiveDetector naive(c.config);
    Detections d;
    if (c.input == InputType::u8) {
      ensure_u8();
      naive.detect(views_u8[0], d);
    } else {
      ensure_f32();
      naive.detect(views_f32[0], d);
    }
    return reference.emplace(name, std::move(d)).first->second;
  }

  void prepare(const Info& info, EntryState& e) {
    if (e.ready) return;
    const bool u8_input = info.input == InputType::u8;
    if (u8_input)
      ensure_u8();
    else
      ensure_f32();
    switch (info.kind) {
      case Kind::roofline: {
        const std::size_t scan_bytes = info.cells_per_scan * (u8_input ? 1 : sizeof(float));
        e.roofline = std::make_unique<Roofline>(scan_bytes, info.cells_per_scan);
        break;
      }
      case Kind::naive: {
        e.naive = std::make_unique<NaiveDetector>(e.c->config);
        e.detections = static_cast<double>(reference_of(e.c->name).count());
        break;
      }
      case Kind::backend: {
        const Detections& ref = reference_of(e.c->naive_case);
        if (info.scans_per_iteration > 1) {
          e.batch =
              std::make_unique<BatchDetector>(e.c->config, *e.backend, kBenchRequest, info.threads);
          if (u8_input)
            e.batch->detect(std::span(views_u8.data(), info.scans_per_iteration), e.outs);
          else
            e.batch->detect(std::span(views_f32.data(), info.scans_per_iteration), e.outs);
          e.detections = static_cast<double>(e.outs[0].count());
          e.mismatches = count_mismatches(e.outs[0].mask, ref.mask);
        } else {
          e.detector = std::make_unique<Detector>(e.c->config, *e.backend, kBenchRequest);
          if (u8_input)
            e.detector->detect(views_u8[0], e.out);
          else
            e.detector->detect(views_f32[0], e.out);
          e.detections = static_cast<double>(e.out.count());
          e.mismatches = count_mismatches(e.out.mask, ref.mask);
        }
        break;
      }
    }
    e.ready = true;
  }

  template <class T>
  void loop(benchmark::State& state, const Info& info, EntryState& e,
            const std::vector<ScanView<T>>& views, std::size_t n) {
    const std::size_t step = info.scans_per_iteration;
    switch (info.kind) {
      case Kind::roofline:
        for (auto _ : state) {
          e.roofline->run(views[e.cursor].data);
          e.cursor = (e.cursor + 1) % n;
        }
        break;
      case Kind::naive:
        for (auto _ : state) {
          e.naive->detect(views[e.cursor], e.out);
          e.cursor = (e.cursor + 1) % n;
        }
        break;
      case Kind::backend:
        if (step > 1) {
          for (auto _ : state) {
            e.batch->detect(std::span(views.data() + e.cursor, step), e.outs);
            e.cursor = (e.cursor + step) % n;
          }
        } else {
          for (auto _ : state) {
            e.detector->detect(views[e.cursor], e.out);
            e.cursor = (e.cursor + 1) % n;
          }
        }
        break;
    }
  }

  void run_entry(benchmark::State& state, const Info& info, EntryState& e) {
    prepare(info, e);
    if (info.input == InputType::u8)
      loop(state, info, e, views_u8, u8.size());
    else
      loop(state, info, e, views_f32, f32.size());
    const auto iterations = static_cast<double>(state.iterations());
    const double scans = iterations * static_cast<double>(info.scans_per_iteration);
    const double bytes_per_cell = info.input == InputType::u8 ? 2.0 : 1.0 + sizeof(float);
    state.counters["cells/s"] = benchmark::Counter(scans * static_cast<double>(info.cells_per_scan),
                                                   benchmark::Counter::kIsRate);
    state.counters["scans/s"] = benchmark::Counter(scans, benchmark::Counter::kIsRate);
    if (info.kind != Kind::roofline) state.counters["detections/scan"] = e.detections;
    state.SetBytesProcessed(static_cast<std::int64_t>(
        scans * static_cast<double>(info.cells_per_scan) * bytes_per_cell));
    state.SetLabel(e.label);
  }
};

Suite::Suite(const BenchOptions& options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = options;
  if (options.repetitions < 0)
    throw ConfigError("repetitions", std::to_string(options.repetitions), "must be >= 0");
  if (!(options.min_time_s >= 0.0) || !(options.warmup_s >= 0.0))
    throw ConfigError("min_time", std::to_string(options.min_time_s), "must be >= 0");
  s.pool_bytes = options.pool_bytes > 0 ? options.pool_bytes : default_pool_bytes();

  // Cases, in the order of all_cases().
  std::set<std::string> wanted;
  for (const std::string& name : options.cases) wanted.insert(find_case(name).name);
  std::vector<const Case*> cases;
  for (const Case& c : all_cases())
    if (wanted.empty() || wanted.count(c.name) > 0) cases.push_back(&c);

  // Backends, in registry order (best first).
  std::set<const Backend*> named;
  for (const std::string& name : options.backends) named.insert(&find_backend(name));
  std::vector<const Backend*> backends;
  for (const Backend* b : compiled_backends())
    if (named.empty() ? b->supported() : named.count(b) > 0) backends.push_back(b);

  // Batch thread counts, resolved, deduplicated, ascending.
  std::set<int> threads;
  if (options.batch_threads.empty()) {
    threads = {1, resolve_thread_count(0)};
  } else {
    for (int t : options.batch_threads) threads.insert(resolve_thread_count(t));
  }

  const auto add = [&](Info info, const Case* c, const Backend* b) {
    auto e = std::make_unique<EntryState>();
    e->c = c;
    e->backend = b;
    if (c != nullptr) {
      std::ostringstream label;
      label << describe(c->config) << ", " << to_string(info.input) << " " << kAzimuths << "x"
            << kBins;
      if (info.scans_per_iteration > 1)
        label << ", " << info.scans_per_iteration << " scans/iteration, " << info.threads
              << (info.threads == 1 ? " thread" : " threads");
      e->label = label.str();
    } else {
      e->label = "memcpy of the scan in and of the mask out";
    }
    s.max_batch = std::max(s.max_batch, info.scans_per_iteration);
    infos_.push_back(std::move(info));
    s.entries.push_back(std::move(e));
  };

  bool need_u8 = false, need_f32 = false;
  for (const Case* c : cases) (c->input == InputType::u8 ? need_u8 : need_f32) = true;
  if (need_u8)
    add({"roofline/uint8", Kind::roofline, "", "roofline", InputType::u8}, nullptr, nullptr);
  if (need_f32)
    add({"roofline/float32", Kind::roofline, "", "roofline", InputType::f32}, nullptr, nullptr);

  std::set<std::string> naive_cases;
  for (const Case* c : cases) naive_cases.insert(c->naive_case);
  for (const Case& c : all_cases()) {
    const bool selected = std::find(cases.begin(), cases.end(), &c) != cases.end();
    if (selected) {
      for (const Backend* b : backends) {
        const std::string base = c.name + "/" + std::string(b->name());
        if (c.scans_per_iteration > 1) {
          for (int t : threads)
            add({base + "/threads:" + std::to_string(t), Kind::backend, c.name,
                 std::string(b->name()), c.input, t, c.scans_per_iteration},
                &c, b);
        } else {
          add({base, Kind::backend, c.name, std::string(b->name()), c.input}, &c, b);
        }
      }
    }
    if (naive_cases.count(c.name) > 0)
      add({c.name + "/naive", Kind::naive, c.name, "naive", c.input}, &c, nullptr);
  }
}

Suite::~Suite() = default;

void Suite::register_benchmarks() {
  const BenchOptions& o = state_->options;
  for (std::size_t i = 0; i < infos_.size(); ++i) {
    auto* b = benchmark::RegisterBenchmark(infos_[i].name.c_str(), [this, i](benchmark::State& st) {
      state_->run_entry(st, infos_[i], *state_->entries[i]);
    });
    b->UseRealTime()->Unit(benchmark::kMillisecond);
    if (o.repetitions > 0) b->Repetitions(o.repetitions)->ReportAggregatesOnly(true);
    if (o.min_time_s > 0.0) b->MinTime(o.min_time_s);
    if (o.warmup_s > 0.0) b->MinWarmUpTime(o.warmup_s);
  }
}

double Suite::detections_per_scan(std::size_t index) const {
  return state_->entries.at(index)->detections;
}

std::size_t Suite::mismatches_vs_naive(std::size_t index) const {
  return state_->entries.at(index)->mismatches;
}

Setup Suite::setup() const {
  const State& s = *state_;
  Setup setup;
  setup.repetitions = s.options.repetitions;
  setup.min_time_s = s.options.min_time_s;
  setup.pool_bytes = s.pool_bytes;
  setup.pool_scans_u8 = s.u8.size();
  setup.pool_scans_f32 = s.f32.size();
  setup.llc_bytes = last_level_cache_bytes();
  if (!s.base.empty()) setup.input = scan_stats(s.base.front().view());
  return setup;
}

// =============================================================== machine

Machine describe_machine() {
  Machine m;
  {
    std::ifstream in("/proc/cpuinfo");
    std::string line, physical;
    std::set<std::pair<std::string, std::string>> cores;
    while (std::getline(in, line)) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = trim(line.substr(0, colon)), value = trim(line.substr(colon + 1));
      if (key == "model name" && m.cpu_model.empty()) m.cpu_model = value;
      if (key == "physical id") physical = value;
      if (key == "core id") cores.insert({physical, value});
    }
    m.physical_cores = static_cast<int>(cores.size());
  }
  const benchmark::CPUInfo& cpu = benchmark::CPUInfo::Get();
  m.logical_cpus =
      cpu.num_cpus > 0 ? cpu.num_cpus : static_cast<int>(std::thread::hardware_concurrency());
  m.mhz = cpu.cycles_per_second / 1e6;
  m.cpu_scaling = cpu.scaling == benchmark::CPUInfo::ENABLED;
  for (const auto& c : cpu.caches)
    m.caches.push_back({c.level, c.type, static_cast<std::size_t>(c.size), c.num_sharing});
  try {
    m.threads_available = resolve_thread_count(0);
  } catch (const Error&) {
    m.threads_available = 0;  // a bad BFAR_THREADS is reported where it is used
  }
  for (const Backend* b : compiled_backends()) {
    m.compiled_backends.emplace_back(b->name());
    if (b->supported()) m.supported_backends.emplace_back(b->name());
  }
#if defined(__clang__)
  m.compiler = std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
  m.compiler = std::string("GCC ") + __VERSION__;
#else
  m.compiler = "unknown";
#endif
  std::string build;
#ifdef BFAR_BENCH_BUILD
  build = BFAR_BENCH_BUILD;
#else
  build = "flags not recorded (CMake passes them as BFAR_BENCH_BUILD)";
#endif
#ifdef __OPTIMIZE__
  build += "; optimized";
#else
  build += "; NOT optimized";
#endif
#ifdef NDEBUG
  build += ", NDEBUG";
#endif
  m.build = build;
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  m.date_utc = date;
  return m;
}

// =================================================================== run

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
