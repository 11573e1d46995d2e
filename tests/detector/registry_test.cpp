#include <gtest/gtest.h>

#include <string>

#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"

namespace bfar {
namespace {

TEST(Registry, ScalarIsCompiledSupportedAndTheLastCpuBackend) {
  const auto backends = compiled_backends();
  ASSERT_FALSE(backends.empty());
  // Only device backends (opencl), which are used when named, follow scalar.
  std::size_t last_cpu = backends.size() - 1;
  while (last_cpu > 0 && backends[last_cpu]->name() == "opencl") --last_cpu;
  EXPECT_EQ(backends[last_cpu]->name(), "scalar");
  EXPECT_TRUE(scalar_backend().supported());
  EXPECT_EQ(&find_backend("scalar"), &scalar_backend());
}

TEST(Registry, UnknownBackendIsAClearError) {
  try {
    find_backend("cuda");
    FAIL();
  } catch (const BackendError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown backend 'cuda'"), std::string::npos) << what;
    EXPECT_NE(what.find("scalar"), std::string::npos) << what;
  }
}

TEST(Registry, SelectionHonoursAForcedNameAndNeverFallsBack) {
  EXPECT_EQ(&select_backend("scalar"), &scalar_backend());
  const Backend* best = nullptr;
  for (const Backend* b : compiled_backends())
    if (best == nullptr && b->supported()) best = b;
  EXPECT_EQ(&select_backend(""), best);
  try {
    select_backend("avx9000");
    FAIL();
  } catch (const BackendError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("BFAR_BACKEND: unknown backend 'avx9000'", 0), 0u)
        << e.what();
  }
}

TEST(Registry, AutomaticSelectionNeverPicksADeviceBackend) {
  EXPECT_NE(select_backend("").name(), "opencl");
}

TEST(Registry, ActiveBackendIsSupported) {
  EXPECT_TRUE(active_backend().supported());
  EXPECT_EQ(&active_backend(), &active_backend());
}

}  // namespace
}  // namespace bfar
