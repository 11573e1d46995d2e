// Helpers shared by the io tests: a scratch directory per test, raw file
// access, and the check that an action fails with an IoError naming a file.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "bfar/core/error.hpp"

namespace bfar::io::test {

namespace fs = std::filesystem;

// A fresh directory per test under $BFAR_TEST_TMP (set by ctest) or the
// system temporary directory; removed again when the test passes.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* root = std::getenv("BFAR_TEST_TMP");
    const fs::path base = root != nullptr && *root != '\0'
                              ? fs::path(root)
                              : fs::temp_directory_path() / "bfar-tests";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = base / (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }

  fs::path file(const std::string& name) const { return dir_ / name; }

  fs::path dir_;
};

inline void write_raw(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

inline std::string read_raw(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  return names;
}

// Runs `action`, expects an IoError naming `path` whose message holds every
// one of `words`.
inline void expect_io_error(const std::function<void()>& action, const fs::path& path,
                            std::initializer_list<std::string_view> words) {
  try {
    action();
    ADD_FAILURE() << "no IoError for " << path;
  } catch (const IoError& error) {
    EXPECT_EQ(error.path(), path.string());
    const std::string what = error.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    for (const auto word : words) EXPECT_NE(what.find(word), std::string::npos) << what;
  }
}

}  // namespace bfar::io::test
