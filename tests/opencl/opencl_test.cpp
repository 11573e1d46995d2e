// The OpenCL backend: availability (required in CI), device choice, program
// and buffer reuse, batches against single scans and the scalar oracle,
// float32 against the oracle, and the launch / transfer overheads.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "../detector/test_scans.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"
#include "bfar/opencl/cl_devices.hpp"
#include "bfar/opencl/cl_runtime.hpp"
#include "bfar/opencl/opencl_backend.hpp"

namespace bfar {
namespace {

bool required() {
  const char* v = std::getenv("BFAR_REQUIRE_OPENCL");
  return v != nullptr && std::string(v) == "1";
}

// Skips when no device exists, unless CI demands one (then OpenClRequired fails too).
#define REQUIRE_DEVICE()                                                       \
  do {                                                                         \
    if (!opencl::opencl_backend().supported()) {                               \
      if (required()) FAIL() << opencl::opencl_backend().unsupported_reason(); \
      GTEST_SKIP() << "no OpenCL device";                                      \
    }                                                                          \
  } while (0)

TEST(OpenClRequired, BackendIsCompiledInAndSupportedWhenRequired) {
  bool compiled = false;
  for (const Backend* b : compiled_backends()) compiled = compiled || b->name() == "opencl";
  EXPECT_TRUE(compiled);
  if (!required()) GTEST_SKIP() << "BFAR_REQUIRE_OPENCL is not 1";
  EXPECT_TRUE(opencl::opencl_backend().supported())
      << "BFAR_REQUIRE_OPENCL=1 but: " << opencl::opencl_backend().unsupported_reason();
  EXPECT_EQ(&find_backend("opencl"), &opencl::opencl_backend());
}

TEST(OpenClDevices, ChosenByIndexOrCaseInsensitiveNameSubstring) {
  const auto devices = opencl::list_devices();
  if (devices.empty()) {
    if (required()) FAIL() << "no OpenCL device";
    GTEST_SKIP() << "no OpenCL device";
  }
  const auto& last = devices.back();
  EXPECT_EQ(opencl::choose_device(devices, "").id, devices.front().id);
  EXPECT_EQ(opencl::choose_device(devices, std::to_string(last.index)).id, last.id);
  std::string part = last.name.substr(0, std::min<std::size_t>(last.name.size(), 7));
  for (char& c : part) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  // The first device whose name contains it: the same name as `last` or an earlier one.
  const auto& by_name = opencl::choose_device(devices, part);
  EXPECT_LE(by_name.index, last.index);
  EXPECT_NE(by_name.name.find(last.name.substr(0, part.size())), std::string::npos);
}

TEST(OpenClDevices, AMissingDeviceIsABackendErrorListingWhatExists) {
  const auto devices = opencl::list_devices();
  for (const char* spec : {"no-such-device-xyz", "999"}) {
    try {
      opencl::choose_device(devices, spec);
      FAIL() << spec;
    } catch (const BackendError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("BFAR_OPENCL_DEVICE='") + spec + "'"), std::string::npos)
          << what;
      EXPECT_NE(what.find("OpenCL devices: "), std::string::npos) << what;
      if (!devices.empty()) {
        EXPECT_NE(what.find(devices.front().name), std::string::npos) << what;
      }
    }
  }
}

TEST(OpenClPlatforms, ListEveryDeviceWithItsIndex) {
  const auto platforms = opencl::platforms();
  int next = 0;
  for (const auto& p : platforms)
    for (const auto& d : p.devices) EXPECT_EQ(d.index, next++);
  EXPECT_EQ(static_cast<std::size_t>(next), opencl::list_devices().size());
}

TEST(OpenClReuse, ProgramBuiltOnceAndBuffersKeptAcrossCalls) {
  REQUIRE_DEVICE();
  const ScanU8 scan = test::navtech_like(16, 500, 3);
  DetectorConfig c;
  auto kernel = opencl::make_opencl_kernel(c);
  Detections out;
  const int before = opencl::program_builds();  // other tests may have built it already
  kernel->run(scan.view(), OutputRequest{true, false, false}, out);
  const int built = opencl::program_builds();
  EXPECT_LE(built, before + 1);
  EXPECT_GE(built, 1);
  const long long buffers = opencl::buffer_allocations();
  kernel->run(scan.view(), OutputRequest{true, false, false}, out);
  kernel->run(scan.view(), OutputRequest{true, false, false}, out);
  EXPECT_EQ(opencl::buffer_allocations(), buffers) << "same-size calls must reuse the buffers";
  auto second = opencl::make_opencl_kernel(c);  // another kernel: the cached program
  second->run(scan.view(), OutputRequest{true, false, false}, out);
  EXPECT_EQ(opencl::program_builds(), built);
  EXPECT_GT(kernel->last_profile().kernel_ms, 0.0);
}

std::vector<DetectorConfig> batch_configs() {
  std::vector<DetectorConfig> configs;
  for (auto estimator : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so,
                         EstimatorKind::os, EstimatorKind::tm})
    for (auto domain : {Domain::raw, Domain::power}) {
      DetectorConfig c;
      c.estimator = estimator;
      c.domain = domain;
      c.train = 8;
      c.min_train_cells = 3;
      c.trim_lo = 2;
      c.trim_hi = 3;
      c.scale = domain == Domain::raw ? 1.1 : 2.5;
      c.offset = domain == Domain::raw ? 6.0 : 1.0;
      c.min_range_m = 0.3;
      c.max_range_m = 12.0;
      configs.push_back(c);
    }
  DetectorConfig k;
  k.detector = DetectorKind::kstrongest;
  k.k = 7;
  k.z_min = 20;
  configs.push_back(k);
  DetectorConfig f;
  f.detector = DetectorKind::fixed;
  f.offset = 40;
  configs.push_back(f);
  DetectorConfig cfar;
  cfar.detector = DetectorKind::cfar;
  cfar.scale = 1.3;
  configs.push_back(cfar);
  return configs;
}

std::vector<ScanU8> batch_scans() {
  std::vector<ScanU8> scans;
  scans.push_back(test::navtech_like(12, 400, 1));
  scans.push_back(test::random_u8(3, 5, 2));       // shorter than a window
  scans.push_back(ScanU8::zeros(0, 0));            // empty
  scans.push_back(test::random_u8(7, 333, 4, 0, 3));  // many ties
  scans.push_back(test::navtech_like(5, 1000, 5));
  scans.back().valid[2] = 0;
  return scans;
}

TEST(OpenClBatch, Uint8BatchEqualsSingleScansAndTheOracle) {
  REQUIRE_DEVICE();
  const auto scans = batch_scans();
  std::vector<ScanViewU8> views;
  for (const auto& s : scans) views.push_back(s.view());
  for (const DetectorConfig& c : batch_configs()) {
    auto kernel = opencl::make_opencl_kernel(c);
    Detector oracle(c, scalar_backend(), OutputRequest{true, false, false});
    std::vector<Detections> batch(views.size());
    kernel->run_batch(std::span<const ScanViewU8>(views), OutputRequest{true, false, false},
                      std::span<Detections>(batch));
    for (std::size_t i = 0; i < views.size(); ++i) {
      Detections single, expected;
      kernel->run(views[i], OutputRequest{true, false, false}, single);
      oracle.detect(views[i], expected);
      ASSERT_EQ(batch[i].mask, expected.mask) << describe(c) << " scan " << i;
      ASSERT_EQ(batch[i].points, expected.points) << describe(c) << " scan " << i;
      ASSERT_EQ(single.points, expected.points) << describe(c) << " scan " << i;
    }
  }
}

TEST(OpenClBatch, Float32BatchMatchesTheOracleWithinTheTolerance) {
  REQUIRE_DEVICE();
  const auto base = batch_scans();
  std::vector<ScanF32> scans;
  for (std::size_t s = 0; s < base.size(); ++s) {
    ScanF32 f = ScanF32::zeros(base[s].azimuths, base[s].bins);
    f.valid = base[s].valid;
    for (std::size_t i = 0; i < f.data.size(); ++i)
      f.data[i] = static_cast<float>(base[s].data[i]) + 0.25f * static_cast<float>(i % 3);
    scans.push_back(std::move(f));
  }
  std::vector<ScanViewF32> views;
  for (const auto& s : scans) views.push_back(s.view());
  std::size_t differing = 0, cells = 0;
  for (const DetectorConfig& c : batch_configs()) {
    auto kernel = opencl::make_opencl_kernel(c);
    Detector oracle(c, scalar_backend(), OutputRequest{true, true, false});
    std::vector<Detections> batch(views.size());
    kernel->run_batch(std::span<const ScanViewF32>(views), OutputRequest{true, false, false},
                      std::span<Detections>(batch));
    // With fp64 the launch is profiled; without it the host reference ran.
    if (kernel->float_on_device()) {
      EXPECT_GT(kernel->last_profile().kernel_ms, 0.0);
    }
    for (std::size_t s = 0; s < views.size(); ++s) {
      Detections expected;
      oracle.detect(views[s], expected);
      ASSERT_EQ(batch[s].mask.size(), expected.mask.size());
      for (std::size_t i = 0; i < expected.mask.size(); ++i) {
        ++cells;
        if (batch[s].mask[i] == expected.mask[i]) continue;
        ++differing;
        const double v = to_domain(scans[s].data[i], c.domain);
        const double t = expected.threshold[i];
        ASSERT_LE(std::abs(v - t), 1e-9 * std::max(std::abs(t), 1e-30)) << describe(c);
      }
    }
  }
  // The device sums in the reference order, in double, without contraction.
  EXPECT_EQ(differing, 0u) << differing << " of " << cells;
  if (required()) {
    // CI's PoCL has cl_khr_fp64: the float path must really run there.
    EXPECT_TRUE(opencl::make_opencl_kernel(DetectorConfig{})->float_on_device());
  }
}

TEST(OpenClBatch, MapsComeFromTheReferenceAndMatchTheOracle) {
  REQUIRE_DEVICE();
  const ScanU8 scan = test::navtech_like(6, 700, 9);
  DetectorConfig c;
  c.estimator = EstimatorKind::tm;
  c.trim_hi = 4;
  const OutputRequest all{true, true, true};
  Detector oracle(c, scalar_backend(), all), device(c, opencl::opencl_backend(), all);
  Detections expected, actual;
  oracle.detect(scan.view(), expected);
  device.detect(scan.view(), actual);
  EXPECT_EQ(actual.mask, expected.mask);
  EXPECT_EQ(actual.points, expected.points);
  // Sizes first: memcmp over the expected length alone would read past a shorter map.
  ASSERT_EQ(actual.threshold.size(), expected.threshold.size());
  ASSERT_EQ(actual.noise.size(), expected.noise.size());
  ASSERT_FALSE(expected.threshold.empty());
  EXPECT_EQ(0, std::memcmp(actual.threshold.data(), expected.threshold.data(),
                           expected.threshold.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(actual.noise.data(), expected.noise.data(),
                           expected.noise.size() * sizeof(float)));
}

// The tile kernels (os_u8_tiles, detect_f64_tiles) at every tile position:
// rows shorter than a tile, one tile, a tile and one cell, with and without
// a range gate, and windows around the uint8 OS vector's limit (2 * train
// <= 255: uchar counts) and beyond it (the scalar cells alone).
TEST(OpenClTiles, EveryTilePositionAndWideWindowsMatchTheOracle) {
  REQUIRE_DEVICE();
  std::vector<ScanU8> scans;
  for (std::size_t bins : {1, 15, 16, 17, 47, 300, 700}) scans.push_back(test::navtech_like(3, bins, bins));
  scans.push_back(test::random_u8(2, 600, 8, 0, 3));  // many ties
  std::size_t configs = 0;
  for (int train : {1, 5, 20, 127, 128, 200})
    for (auto estimator : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so,
                           EstimatorKind::os})
      for (bool gated : {false, true}) {
        DetectorConfig c;
        c.estimator = estimator;
        c.train = train;
        c.guard = train % 3;
        c.rank = std::max(1, (3 * train) / 2);
        c.min_train_cells = std::max(1, train / 2);
        c.scale = 1.05;
        c.offset = 3.0;
        if (gated) {
          c.min_range_m = 0.2;
          c.max_range_m = 15.0;
        }
        ++configs;
        auto kernel = opencl::make_opencl_kernel(c);
        Detector oracle(c, scalar_backend(), OutputRequest{true, false, false});
        for (const ScanU8& u : scans) {
          Detections expected, actual;
          oracle.detect(u.view(), expected);
          kernel->run(u.view(), OutputRequest{true, false, false}, actual);
          ASSERT_EQ(actual.mask, expected.mask) << describe(c) << " bins " << u.bins;
          // The same cells as float32 (exact small integers plus a quarter):
          // the float path sums in the reference order, so no cell may differ.
          ScanF32 f = ScanF32::zeros(u.azimuths, u.bins);
          for (std::size_t i = 0; i < f.data.size(); ++i)
            f.data[i] = static_cast<float>(u.data[i]) + 0.25f * static_cast<float>(i % 4);
          oracle.detect(f.view(), expected);
          kernel->run(f.view(), OutputRequest{true, false, false}, actual);
          ASSERT_EQ(actual.mask, expected.mask) << "float32 " << describe(c) << " bins " << u.bins;
        }
      }
  EXPECT_EQ(configs, 48u);
}

// An OpenCL program that does not build: the error names the device, the
// options and the compiler's log (here reached with a broken source and an
// unknown option through build_program, the seam program() uses).
TEST(OpenClBuild, AFailedBuildNamesTheDeviceOptionsAndBuildLog) {
  REQUIRE_DEVICE();
  const opencl::Runtime& rt = opencl::runtime();
  // The error of a build that must fail.
  const auto failure = [&rt](const char* source, const std::string& options) {
    try {
      cl_program p = opencl::build_program(rt, source, false, options);
      clReleaseProgram(p);
    } catch (const BackendError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "built: options '" << options << "'";
    return std::string();
  };
  const std::string source_error = failure(
      "kernel void broken(global int* p) { p[0] = bfar_undeclared_name; }\n", "");
  EXPECT_NE(source_error.find("'" + rt.device.name + "'"), std::string::npos) << source_error;
  EXPECT_NE(source_error.find("-D BFAR_FP64=0"), std::string::npos) << source_error;
  EXPECT_NE(source_error.find("build log:"), std::string::npos) << source_error;
  EXPECT_NE(source_error.find("bfar_undeclared_name"), std::string::npos)
      << "no compiler log: " << source_error;
  const std::string option_error = failure(opencl::kProgramSource, "-bfar-no-such-option");
  EXPECT_NE(option_error.find("'" + rt.device.name + "'"), std::string::npos) << option_error;
  EXPECT_NE(option_error.find("-bfar-no-such-option"), std::string::npos) << option_error;
}

// The program as a device without cl_khr_fp64 gets it (BFAR_FP64=0) compiles
// and holds the uint8 kernels only.
TEST(OpenClNoFp64, TheProgramWithoutFp64HasTheUint8KernelsOnly) {
  REQUIRE_DEVICE();
  const cl_program p = opencl::program(false);
  for (const char* name : {"detect_u8", "os_u8_tiles", "detect_f64", "detect_f64_tiles"}) {
    cl_int status = CL_SUCCESS;
    cl_kernel k = clCreateKernel(p, name, &status);
    const bool needs_fp64 = std::string(name).find("f64") != std::string::npos;
    EXPECT_EQ(status == CL_SUCCESS, !needs_fp64) << name << ": status " << status;
    if (k != nullptr) clReleaseKernel(k);
  }
}

// The no-fp64 host path: float32 scans go to the scalar reference (so they
// equal the oracle exactly) and uint8 scans stay on the device, bit-identical,
// without the double-precision interior of detect_u8.
TEST(OpenClNoFp64, FloatOnTheHostAndUint8OnTheDeviceBothExact) {
  REQUIRE_DEVICE();
  const auto u8 = batch_scans();
  std::vector<ScanF32> f32;
  for (const ScanU8& s : u8) {
    ScanF32 f = ScanF32::zeros(s.azimuths, s.bins);
    f.valid = s.valid;
    for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = 0.5f * static_cast<float>(s.data[i]) + 0.1f;
    f32.push_back(std::move(f));
  }
  for (const DetectorConfig& c : batch_configs()) {
    auto kernel = opencl::make_opencl_kernel(c, false);
    EXPECT_FALSE(kernel->float_on_device());
    Detector oracle(c, scalar_backend(), OutputRequest{true, false, false});
    for (std::size_t s = 0; s < u8.size(); ++s) {
      Detections expected, actual;
      oracle.detect(u8[s].view(), expected);
      kernel->run(u8[s].view(), OutputRequest{true, false, false}, actual);
      ASSERT_EQ(actual.mask, expected.mask) << describe(c) << " scan " << s;
      ASSERT_EQ(actual.points, expected.points) << describe(c) << " scan " << s;
      oracle.detect(f32[s].view(), expected);
      kernel->run(f32[s].view(), OutputRequest{true, false, false}, actual);
      ASSERT_EQ(actual.mask, expected.mask) << "float32 " << describe(c) << " scan " << s;
      ASSERT_EQ(actual.points, expected.points) << "float32 " << describe(c) << " scan " << s;
    }
  }
  // With fp64 allowed, the same device runs float32 itself (CI's PoCL has it).
  if (opencl::runtime().fp64) {
    EXPECT_TRUE(opencl::make_opencl_kernel(DetectorConfig{})->float_on_device());
  }
}

// Not a pass/fail check: prints the launch and transfer overheads seen by
// profiling events (1-azimuth scan vs a full Oxford scan vs a batch of 16).
TEST(OpenClOverhead, ReportLaunchAndTransferTimes) {
  REQUIRE_DEVICE();
  DetectorConfig c;  // bfar bench's ca-train20: a = 1, b = 20
  c.offset = 20.0;
  auto kernel = opencl::make_opencl_kernel(c);
  const ScanU8 full = test::navtech_like(400, 3768, 1);
  const ScanU8 one = test::navtech_like(1, 3768, 2);
  std::vector<ScanViewU8> batch(16, full.view());
  std::vector<Detections> outs(16);
  Detections out;
  const auto measure = [&](const char* what, auto&& call) {
    call();  // warm
    opencl::Profile sum;
    const int reps = 5;
    for (int r = 0; r < reps; ++r) {
      call();
      const auto& p = kernel->last_profile();
      sum.upload_ms += p.upload_ms / reps;
      sum.kernel_ms += p.kernel_ms / reps;
      sum.download_ms += p.download_ms / reps;
      sum.wall_ms += p.wall_ms / reps;
    }
    std::printf("[opencl %s] %-22s upload %8.3f ms  kernel %8.3f ms  download %8.3f ms  wall %8.3f ms\n",
                kernel->device_name().c_str(), what, sum.upload_ms, sum.kernel_ms, sum.download_ms,
                sum.wall_ms);
    EXPECT_GT(sum.wall_ms, 0.0);
  };
  measure("1 azimuth x 3768", [&] { kernel->run(one.view(), {}, out); });
  measure("400 x 3768", [&] { kernel->run(full.view(), {}, out); });
  measure("batch 16 x 400 x 3768", [&] {
    kernel->run_batch(std::span<const ScanViewU8>(batch), {}, std::span<Detections>(outs));
  });
}

}  // namespace
}  // namespace bfar
