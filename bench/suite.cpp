#include "bfar/bench/suite.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <utility>

#include "bfar/bench/naive_detector.hpp"
#include "bfar/bench/roofline.hpp"
#include "bfar/bench/system_info.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/detector/batch_detector.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/detector/registry.hpp"
#include "bfar/io/any_scan.hpp"

namespace bfar::bench {
namespace {

std::size_t count_mismatches(const std::vector<std::uint8_t>& a,
                             const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

constexpr std::size_t kMiB = std::size_t{1} << 20;

}  // namespace

std::size_t default_pool_bytes() {
  const std::size_t llc = last_level_cache_bytes();
  std::size_t bytes = std::max<std::size_t>(64 * kMiB, llc + llc / 2);
  bytes = std::min<std::size_t>(bytes, std::size_t{4} << 30);
  if (const std::size_t avail = available_memory_bytes(); avail > 0)
    bytes = std::min(bytes, std::max<std::size_t>(16 * kMiB, avail / 4));
  return bytes;
}

namespace {

/// Distinct base scans (consecutive simulated ones); the pool's other scans
/// are their azimuth rotations.
constexpr std::size_t kBaseScans = 8;

}  // namespace

// Not in the anonymous namespace: Suite::State (external linkage) holds it.
namespace detail {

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

}  // namespace detail

using detail::EntryState;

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

  /// Row `a` of pool scan `k`: base scan k mod n (n = 8 simulated ones, or
  /// the recorded ones) rotated by a multiple of 37 azimuths (coprime with
  /// 400), so every pool scan is distinct.
  const std::uint8_t* pool_row(std::size_t k, std::size_t a) {
    if (base.empty()) base = simulated_scans(kBaseScans);
    const std::size_t n = base.size();
    const std::size_t shift = (k / n) * 37 % kAzimuths;
    return base[k % n].row((a + shift) % kAzimuths);
  }

  /// The base scans from the files of `dir`, in name order (eagerly, so
  /// that a bad folder fails before anything runs).
  void load_recorded(const std::string& dir) {
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file()) files.push_back(it->path());
    if (ec) throw ConfigError("input", dir, "cannot list the folder: " + ec.message());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      io::AnyScanFile read = io::read_any_scan(file);
      auto* scan = std::get_if<ScanU8>(&read.scan);
      if (scan == nullptr) throw ConfigError("input", file.string(), "is a float scan; the cases need uint8");
      if (scan->azimuths != kAzimuths || scan->bins != kBins)
        throw ConfigError("input", file.string(),
                          "has " + std::to_string(scan->azimuths) + " x " + std::to_string(scan->bins) +
                              " cells; the cases need " + std::to_string(kAzimuths) + " x " +
                              std::to_string(kBins) + " (Oxford Radar RobotCar)");
      base.push_back(std::move(*scan));
    }
    if (base.empty()) throw ConfigError("input", dir, "holds no scan files");
    recorded = true;
  }
  bool recorded = false;  ///< base holds recorded scans (input_dir)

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
  if (!options.input_dir.empty()) s.load_recorded(options.input_dir);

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
  if (s.recorded) setup.input_source = s.options.input_dir;
  setup.base_scans = s.recorded ? s.base.size() : kBaseScans;
  if (!s.base.empty()) setup.input = scan_stats(s.base.front().view());
  return setup;
}

}  // namespace bfar::bench
