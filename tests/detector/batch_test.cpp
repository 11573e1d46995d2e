// BatchDetector (detector/batch_detector.hpp): parity with Detector scan by scan for every
// supported backend and several thread counts, thread-count resolution,
// exceptions that name the failing scan, and no allocation once warm —
// checked with a counting global operator new/delete replaced in this binary
// (which also sees every operator new made by libtbb, as ELF interposition
// routes its calls here). oneTBB takes its task objects from per-thread pools
// fed by tbbmalloc, not operator new, so they are outside this count; under
// gdb, warm batches made no malloc, scalable_malloc or mmap call with 2 real
// threads, and a few pool refills during the first batches with 4 or 8.
#include "bfar/detector/batch_detector.hpp"

#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "../detector/test_scans.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"
#include "compiled_backends.hpp"
#include "../counting_new.hpp"
#include "../scoped_env.hpp"
#include "same_bits.hpp"

namespace bfar {
namespace {

// --- scans and configs -------------------------------------------------------

/// Scan sizes of a mixed batch: long and short rows, one-azimuth scans, an
/// empty scan and a scan with no bins, in an order that is not monotone.
const std::vector<std::pair<std::size_t, std::size_t>> kMixedSizes = {
    {24, 700}, {3, 64}, {1, 5},    {40, 333}, {0, 0},   {7, 1},  {16, 1024},
    {2, 90},   {5, 0},  {33, 257}, {1, 900},  {12, 48}, {9, 611}};

std::vector<ScanU8> mixed_u8(std::uint64_t seed) {
  std::vector<ScanU8> scans;
  for (const auto& [azimuths, bins] : kMixedSizes) {
    ScanU8 s = scans.size() % 2 == 0 ? test::navtech_like(azimuths, bins, seed + scans.size())
                                     : test::random_u8(azimuths, bins, seed + scans.size());
    if (azimuths > 2) s.valid[1] = 0;  // a skipped azimuth
    scans.push_back(std::move(s));
  }
  return scans;
}

std::vector<ScanF32> mixed_f32(std::uint64_t seed) {
  std::vector<ScanF32> scans;
  std::mt19937_64 rng(seed);
  std::exponential_distribution<float> speckle(0.1f);
  for (const auto& [azimuths, bins] : kMixedSizes) {
    ScanF32 s = ScanF32::zeros(azimuths, bins);
    for (std::size_t c = 0; c < s.data.size(); ++c)
      s.data[c] = speckle(rng) + (c % 53 == 0 ? 80.0f : 0.0f);  // noise plus targets
    if (azimuths > 2) s.valid[1] = 0;
    scans.push_back(std::move(s));
  }
  return scans;
}

template <class T>
std::vector<ScanView<T>> views_of(const std::vector<Scan<T>>& scans) {
  std::vector<ScanView<T>> views;
  for (const auto& s : scans) views.push_back(s.view());
  return views;
}

/// The detectors under test: CA and OS BFAR, CFAR in the power domain, k-strongest.
std::vector<DetectorConfig> configs() {
  DetectorConfig ca;
  ca.train = 12;
  ca.guard = 2;
  ca.scale = 1.2;
  ca.offset = 8.0;
  DetectorConfig os = ca;
  os.estimator = EstimatorKind::os;
  DetectorConfig cfar;
  cfar.detector = DetectorKind::cfar;
  cfar.domain = Domain::power;
  cfar.train = 6;
  cfar.scale = 4.0;
  DetectorConfig strongest;
  strongest.detector = DetectorKind::kstrongest;
  strongest.k = 5;
  strongest.z_min = 20.0;
  return {ca, os, cfar, strongest};
}

const OutputRequest kAllOutputs{true, true, true};

using test::same_bits;

/// outs[i] must be exactly what a fresh Detector gives on scans[i].
template <class T>
void expect_matches_detector(const DetectorConfig& config, const std::string& backend,
                             const std::vector<ScanView<T>>& scans,
                             const std::vector<Detections>& outs, const std::string& where) {
  ASSERT_EQ(outs.size(), scans.size()) << where;
  Detector reference(config, backend, kAllOutputs);
  Detections expected;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    reference.detect(scans[i], expected);
    const std::string at = where + ", scan " + std::to_string(i) + ": " + describe(config);
    EXPECT_EQ(outs[i].azimuths, scans[i].azimuths) << at;
    EXPECT_EQ(outs[i].bins, scans[i].bins) << at;
    EXPECT_EQ(outs[i].points, expected.points) << at;
    EXPECT_EQ(outs[i].mask, expected.mask) << at;
    EXPECT_TRUE(same_bits(outs[i].threshold, expected.threshold)) << at;  // NaN where untested
    EXPECT_TRUE(same_bits(outs[i].noise, expected.noise)) << at;
  }
}

/// BFAR_THREADS set (or unset: null) for one scope.
class ThreadsVariable : public test::ScopedEnv {
 public:
  explicit ThreadsVariable(const char* value) : ScopedEnv("BFAR_THREADS", value) {}
};

// --- parity, per backend and thread count -----------------------------------

class BatchParity : public ::testing::TestWithParam<std::tuple<std::string, int>> {
 protected:
  void SetUp() override { test::skip_unless_supported(std::get<0>(GetParam())); }
  const std::string& backend() const { return std::get<0>(GetParam()); }
  int threads() const { return std::get<1>(GetParam()); }

 private:
  // oneTBB's process-wide limit is the core count; raising it to the thread
  // count makes a 4-thread case run 4 threads at once even on a 2-core machine.
  tbb::global_control parallelism_{tbb::global_control::max_allowed_parallelism,
                                   static_cast<std::size_t>(std::get<1>(GetParam()))};
};

TEST_P(BatchParity, Uint8MatchesDetectorScanByScan) {
  const auto scans = mixed_u8(11);
  const auto views = views_of(scans);
  for (const DetectorConfig& config : configs()) {
    BatchDetector batch(config, backend(), kAllOutputs, threads());
    EXPECT_EQ(batch.threads(), threads());
    EXPECT_EQ(batch.backend().name(), backend());
    std::vector<Detections> outs(2);  // fewer than the scans: grows
    batch.detect(std::span(views), outs);
    expect_matches_detector(config, backend(), views, outs, "first batch");
    batch.detect(std::span(views), outs);  // reused outputs give the same results
    expect_matches_detector(config, backend(), views, outs, "second batch");
  }
}

TEST_P(BatchParity, Float32MatchesDetectorScanByScan) {
  const auto scans = mixed_f32(12);
  const auto views = views_of(scans);
  for (const DetectorConfig& config : configs()) {
    BatchDetector batch(config, backend(), kAllOutputs, threads());
    std::vector<Detections> outs(40);  // more than the scans: shrinks
    batch.detect(std::span(views), outs);
    expect_matches_detector(config, backend(), views, outs, "first batch");
  }
}

TEST_P(BatchParity, ReversedAndShorterBatchesReuseTheOutputs) {
  const auto scans = mixed_u8(13);
  auto views = views_of(scans);
  const DetectorConfig config = configs().front();
  BatchDetector batch(config, backend(), kAllOutputs, threads());
  std::vector<Detections> outs;
  batch.detect(std::span(views), outs);
  std::reverse(views.begin(), views.end());  // outs[i] now holds another scan's buffers
  batch.detect(std::span(views), outs);
  expect_matches_detector(config, backend(), views, outs, "reversed");
  views.resize(2);  // fewer scans than threads
  batch.detect(std::span(views), outs);
  expect_matches_detector(config, backend(), views, outs, "two scans");
  views.clear();
  batch.detect(std::span(views), outs);
  EXPECT_TRUE(outs.empty());
}

TEST_P(BatchParity, NoAllocationOnceWarm) {
  const auto scans_u8 = mixed_u8(14);
  const auto scans_f32 = mixed_f32(15);
  const auto views_u8 = views_of(scans_u8);
  const auto views_f32 = views_of(scans_f32);
  for (const DetectorConfig& config : configs()) {
    BatchDetector batch(config, backend(), kAllOutputs, threads());
    std::vector<Detections> outs_u8, outs_f32;
    const long long before = g_news.load();
    batch.detect(std::span(views_u8), outs_u8);
    batch.detect(std::span(views_f32), outs_f32);
    // The counter sees the library's allocations (outputs, scratch): it can fail.
    ASSERT_GT(g_news.load() - before, 0) << describe(config);

    // Once warm, a batch allocates nothing. What else allocates is one-off,
    // whenever it happens: a oneTBB worker that joins the arena late (on a
    // busy machine, any batch) allocates its own state once. So, instead of
    // guessing when warm-up ends, look for kQuiet consecutive batches that
    // allocate and free nothing within kBatches: an allocation per scan or
    // per batch never gives such a run, while fewer than kOneOffs one-off
    // allocations cannot break up kBatches >= (kOneOffs + 1) * kQuiet batches.
    constexpr int kQuiet = 3, kOneOffs = 12, kBatches = (kOneOffs + 1) * kQuiet;
    int quiet = 0, batches = 0;
    long long last_news = 0, last_deletes = 0;
    for (; batches < kBatches && quiet < kQuiet; ++batches) {
      const long long news = g_news.load(), deletes = g_deletes.load();
      batch.detect(std::span(views_u8), outs_u8);
      batch.detect(std::span(views_f32), outs_f32);
      last_news = g_news.load() - news;
      last_deletes = g_deletes.load() - deletes;
      quiet = last_news == 0 && last_deletes == 0 ? quiet + 1 : 0;
    }
    EXPECT_EQ(quiet, kQuiet) << describe(config) << ": no " << kQuiet << " quiet batches in "
                             << batches << "; the last made " << last_news << " allocations and "
                             << last_deletes << " frees";
    expect_matches_detector(config, backend(), views_u8, outs_u8, "warm uint8");
  }
}

INSTANTIATE_TEST_SUITE_P(Compiled, BatchParity,
                         ::testing::Combine(::testing::ValuesIn(test::compiled_backend_names()),
                                            ::testing::Values(1, 2, 4)),
                         [](const ::testing::TestParamInfo<BatchParity::ParamType>& p) {
                           return std::get<0>(p.param) + "_" +
                                  std::to_string(std::get<1>(p.param)) + "threads";
                         });

TEST(BatchDetector, ResultsDoNotDependOnTheThreadCount) {
  const auto scans = mixed_u8(21);
  const auto views = views_of(scans);
  const DetectorConfig config = configs()[1];
  std::vector<Detections> serial;
  BatchDetector(config, kAllOutputs, 1).detect(std::span(views), serial);
  for (int threads : {2, 3, 5, 8, 13, 32}) {
    BatchDetector batch(config, kAllOutputs, threads);
    for (int repeat = 0; repeat < 3; ++repeat) {
      std::vector<Detections> outs;
      batch.detect(std::span(views), outs);
      ASSERT_EQ(outs.size(), serial.size());
      for (std::size_t i = 0; i < outs.size(); ++i) {
        EXPECT_EQ(outs[i].points, serial[i].points) << threads << " threads, scan " << i;
        EXPECT_EQ(outs[i].mask, serial[i].mask) << threads << " threads, scan " << i;
      }
    }
  }
}

TEST(BatchDetector, UsesTheActiveBackendByDefault) {
  const BatchDetector batch(DetectorConfig{}, {}, 2);
  EXPECT_EQ(&batch.backend(), &active_backend());
  EXPECT_EQ(batch.threads(), 2);
}

TEST(BatchDetector, ConstructorErrorsAreDetectors) {
  DetectorConfig bad;
  bad.train = 0;
  EXPECT_THROW(BatchDetector(bad, {}, 2), ConfigError);
  EXPECT_THROW(BatchDetector(DetectorConfig{}, "warp-drive"), BackendError);
  EXPECT_THROW(BatchDetector(DetectorConfig{}, {}, -1), ConfigError);
}

// --- thread count ------------------------------------------------------------

TEST(ThreadCount, ArgumentWinsOverTheVariable) {
  const ThreadsVariable variable("5");
  EXPECT_EQ(resolve_thread_count(3), 3);
  EXPECT_EQ(BatchDetector(DetectorConfig{}, {}, 3).threads(), 3);
}

TEST(ThreadCount, VariableIsUsedWhenNoArgument) {
  const ThreadsVariable variable("5");
  EXPECT_EQ(resolve_thread_count(), 5);
  EXPECT_EQ(resolve_thread_count(0), 5);
  EXPECT_EQ(BatchDetector(DetectorConfig{}).threads(), 5);
}

TEST(ThreadCount, DefaultIsTheCoresThisProcessMayUse) {
  const ThreadsVariable variable(nullptr);
  EXPECT_EQ(resolve_thread_count(), tbb::info::default_concurrency());
  EXPECT_GE(resolve_thread_count(), 1);
  const ThreadsVariable empty("");  // set but empty: as if unset (like BFAR_BACKEND)
  EXPECT_EQ(resolve_thread_count(), tbb::info::default_concurrency());
}

TEST(ThreadCount, BadVariableIsAConfigErrorNamingIt) {
  for (const char* value : {"0", "-2", "abc", "4x", " 4", "+4", "2.5", "1025", "99999999999"}) {
    const ThreadsVariable variable(value);
    try {
      resolve_thread_count();
      ADD_FAILURE() << "BFAR_THREADS=" << value << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "BFAR_THREADS");
      EXPECT_EQ(e.value(), value);
      const std::string what = e.what();
      EXPECT_NE(what.find("BFAR_THREADS"), std::string::npos) << what;
      EXPECT_NE(what.find(value), std::string::npos) << what;
    }
    EXPECT_THROW(BatchDetector(DetectorConfig{}), ConfigError) << value;
    EXPECT_EQ(resolve_thread_count(2), 2) << "an explicit count does not read the variable";
  }
}

TEST(ThreadCount, BadArgumentIsAConfigError) {
  const ThreadsVariable variable(nullptr);
  for (int threads : {-1, kMaxThreads + 1}) {
    try {
      resolve_thread_count(threads);
      ADD_FAILURE() << threads << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "threads");
      EXPECT_EQ(e.value(), std::to_string(threads));
    }
  }
  EXPECT_EQ(resolve_thread_count(kMaxThreads), kMaxThreads);
}

// --- exceptions ------------------------------------------------------------

/// What Detector says about `scan`, which must fail.
template <class T>
std::string detector_error(const ScanView<T>& scan) {
  Detector detector(DetectorConfig{}, kAllOutputs);
  Detections out;
  try {
    detector.detect(scan, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BatchErrors, NonFiniteCellNamesTheScan) {
  auto scans = mixed_f32(31);
  scans[6].at(5, 17) = std::numeric_limits<float>::quiet_NaN();
  const auto views = views_of(scans);
  const std::string expected = "scan 6: " + detector_error(views[6]);
  for (int threads : {1, 2, 4}) {
    BatchDetector batch(DetectorConfig{}, kAllOutputs, threads);
    std::vector<Detections> outs;
    try {
      batch.detect(std::span(views), outs);
      ADD_FAILURE() << threads << " threads: no exception";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), expected) << threads << " threads";
    }
  }
}

TEST(BatchErrors, TheLowestFailingScanIsReportedWhateverTheThreads) {
  auto scans = mixed_f32(32);
  scans[12].at(0, 0) = std::numeric_limits<float>::infinity();
  scans[9].at(3, 100) = std::numeric_limits<float>::quiet_NaN();
  scans[3].at(2, 2) = -std::numeric_limits<float>::infinity();
  const auto views = views_of(scans);
  const std::string expected = "scan 3: " + detector_error(views[3]);
  for (int threads : {1, 2, 3, 4, 8}) {
    BatchDetector batch(DetectorConfig{}, kAllOutputs, threads);
    std::vector<Detections> outs;
    for (int repeat = 0; repeat < 5; ++repeat) {
      try {
        batch.detect(std::span(views), outs);
        ADD_FAILURE() << "no exception";
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), expected) << threads << " threads";
      }
    }
  }
}

TEST(BatchErrors, InconsistentViewNamesTheScanAndTheBatchStaysUsable) {
  const auto scans = mixed_u8(33);
  auto views = views_of(scans);
  const ScanViewU8 good = views[7];
  views[7].stride = views[7].bins - 1;  // rows overlap: invalid
  const std::string expected = "scan 7: " + detector_error(views[7]);
  EXPECT_NE(expected.find("stride"), std::string::npos) << expected;
  BatchDetector batch(configs().front(), kAllOutputs, 2);
  std::vector<Detections> outs;
  try {
    batch.detect(std::span(views), outs);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
  views[7] = good;
  batch.detect(std::span(views), outs);
  expect_matches_detector(configs().front(), std::string(active_backend().name()), views, outs,
                          "after a failed batch");
}

// --- the counting allocator itself -----------------------------------------

// The replaced functions are called directly: a compiler may elide the
// allocation of a new-expression paired with its delete ([expr.new]; clang
// does at -O1), never an explicit call. Both counters are read before any
// EXPECT, whose failure message allocates.
TEST(CountingAllocator, CountsEveryForm) {
  const long long news = g_news.load(), deletes = g_deletes.load();
  ::operator delete(::operator new(sizeof(int)));
  ::operator delete[](::operator new[](3 * sizeof(double)));
  constexpr std::align_val_t wide{64};
  ::operator delete(::operator new(64, wide), wide);
  ::operator delete[](::operator new[](128, wide), wide);
  ::operator delete(::operator new(10, std::nothrow), std::nothrow);
  ::operator delete(::operator new(16, wide, std::nothrow), wide, std::nothrow);
  ::operator delete(::operator new(sizeof(long)), sizeof(long));
  const long long new_count = g_news.load() - news, delete_count = g_deletes.load() - deletes;
  EXPECT_EQ(new_count, 7);
  EXPECT_EQ(delete_count, 7);
}

}  // namespace
}  // namespace bfar
