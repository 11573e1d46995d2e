// `bfar show` run against the built binary: the picture is an RGB PNG of the
// requested size, its detections are `bfar detect`'s on the same scan and
// detector and are drawn in the detection colour where they lie, --surface
// draws surface points on a sequence, and errors are one line that leave no
// file. The sequence is a short simulated urban drive (`bfar simulate`); the
// real Oxford clip of ../shared is used when it is there.
#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../real_data.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using Result = bfar::test::CliResult;
using bfar::test::slurp;

Result bfar(const std::string& args) { return bfar::test::run_bfar(args); }

// The kstrongest filter of cfear3 with its range gate, as `bfar detect` options.
constexpr const char* kCfear3Detector =
    "--detector kstrongest --k 40 --zmin 60 --min-range 2.5 --max-range 200";

struct Rgb {
  int r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};
constexpr Rgb kDetection{255, 40, 40};  // scan_picture.hpp's defaults
constexpr Rgb kSurface{40, 230, 60};

struct Picture {
  std::size_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0;  // from IHDR
  std::vector<std::uint8_t> rgb;
  Rgb at(std::size_t column, std::size_t row) const {
    const std::uint8_t* p = rgb.data() + (row * width + column) * 3;
    return {p[0], p[1], p[2]};
  }
  std::size_t count(Rgb colour) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
      n += Rgb{rgb[i], rgb[i + 1], rgb[i + 2]} == colour;
    return n;
  }
};

std::uint32_t be32(const std::string& s, std::size_t at) {
  const auto b = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + i])); };
  return (b(0) << 24) | (b(1) << 16) | (b(2) << 8) | b(3);
}

// The IHDR fields, then the pixels through libpng.
Picture read_picture(const fs::path& path) {
  Picture p;
  const std::string bytes = slurp(path);
  EXPECT_GE(bytes.size(), 26u) << path;
  if (bytes.size() < 26 || bytes.substr(1, 3) != "PNG" || bytes.substr(12, 4) != "IHDR") return p;
  p.width = be32(bytes, 16);
  p.height = be32(bytes, 20);
  p.bit_depth = static_cast<unsigned char>(bytes[24]);
  p.colour_type = static_cast<unsigned char>(bytes[25]);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()) == 0) {
    ADD_FAILURE() << path << ": " << image.message;
    return p;
  }
  image.format = PNG_FORMAT_RGB;
  p.rgb.resize(PNG_IMAGE_SIZE(image));
  if (png_image_finish_read(&image, nullptr, p.rgb.data(), 0, nullptr) == 0)
    ADD_FAILURE() << path << ": " << image.message;
  return p;
}

fs::path scratch_root() { return bfar::test::process_scratch("cli-show"); }

std::vector<fs::path> scan_files(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::size_t detect_count(const fs::path& scan, const std::string& options) {
  const Result r = bfar("detect " + scan.string() + " " + options + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? r.json()["detections"].get<std::size_t>() : 0;
}

class CliShow : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(scratch_root());
    fs::create_directories(scratch_root());
    const Result r = bfar("simulate --out " + sequence().string() +
                          " --scenario urban --frames 3 --seed 3 --json");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_root()); }
  static fs::path sequence() { return scratch_root() / "urban-seq"; }
  static fs::path scan(std::size_t i) { return scan_files(sequence() / "radar").at(i); }
  static fs::path out(const std::string& name) { return scratch_root() / name; }
};

TEST_F(CliShow, WritesAnRgbPictureOfTheRequestedSize) {
  const fs::path png = out("size.png");
  const Result r = bfar("show " + scan(0).string() + " --out " + png.string() + " --size 300 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["out"], png.string());
  EXPECT_EQ(j["format"], "oxford");
  EXPECT_EQ(j["size"], 300);
  EXPECT_DOUBLE_EQ(j["range_m"].get<double>(), 80.0);
  EXPECT_GT(j["detections"].get<int>(), 0);
  EXPECT_TRUE(j["surface_points"].is_null());
  EXPECT_TRUE(j["scan"].is_null());  // a single file
  const Picture p = read_picture(png);
  EXPECT_EQ(p.width, 300u);
  EXPECT_EQ(p.height, 300u);
  EXPECT_EQ(p.bit_depth, 8);
  EXPECT_EQ(p.colour_type, 2);  // RGB
  EXPECT_GT(p.count(kDetection), 0u);

  // Text summary: one line; --range beyond the scan is clamped to it.
  const Result text = bfar("show " + scan(0).string() + " --out " + png.string() +
                           " --size 64 --range 1000 --json");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NEAR(text.json()["range_m"].get<double>(), 3768 * 0.0438, 1e-9);
  const Result line = bfar("show " + scan(0).string() + " --out " + png.string());
  ASSERT_EQ(line.status, 0) << line.err;
  EXPECT_EQ(bfar::test::count_lines(line.out), 1u) << line.out;
  EXPECT_NE(line.out.find("detections"), std::string::npos) << line.out;
  EXPECT_EQ(read_picture(png).width, 1000u);  // the default size
}

TEST_F(CliShow, DetectionsAreThoseOfBfarDetect) {
  // The preset's detector (cfear3's k-strongest within 2.5-200 m).
  Result r = bfar("show " + scan(1).string() + " --out " + out("a.png").string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.json()["detections"].get<std::size_t>(), detect_count(scan(1), kCfear3Detector));
  // The same scan through its sequence folder.
  r = bfar("show " + sequence().string() + " --scan 1 --out " + out("b.png").string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.json()["detections"].get<std::size_t>(), detect_count(scan(1), kCfear3Detector));
  EXPECT_EQ(r.json()["scan"], 1);
  EXPECT_EQ(r.json()["stamp_us"].get<std::int64_t>(), std::stoll(scan(1).stem().string()));
  // Detector options replace the preset's, as in `bfar odometry`.
  const std::string bfar_options =
      "--detector bfar --train 10 --guard 2 --scale 1 --offset 20 --domain amplitude "
      "--min-range 2.5 --max-range 200";
  r = bfar("show " + scan(1).string() + " --out " + out("c.png").string() + " " + bfar_options +
           " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t bfar_count = r.json()["detections"].get<std::size_t>();
  EXPECT_EQ(bfar_count, detect_count(scan(1), bfar_options));
  EXPECT_NE(bfar_count, detect_count(scan(1), kCfear3Detector));
}

TEST_F(CliShow, DetectionsAreDrawnWhereTheyLie) {
  const fs::path csv = out("points.csv");
  const Result d = bfar("detect " + scan(0).string() + " " + kCfear3Detector + " --out-points " +
                        csv.string());
  ASSERT_EQ(d.status, 0) << d.err;
  constexpr double kSize = 400, kRange = 60;
  const fs::path png = out("where.png");
  const Result r = bfar("show " + scan(0).string() + " --out " + png.string() + " --size 400 --range 60");
  ASSERT_EQ(r.status, 0) << r.err;
  const Picture p = read_picture(png);
  ASSERT_EQ(p.width, 400u);

  // x forward = up, y left = left: column floor(S/2 - y s), row floor(S/2 - x s).
  std::istringstream lines(slurp(csv));
  std::string line;
  std::getline(lines, line);  // header
  std::size_t checked = 0;
  const double s = kSize / (2 * kRange);
  while (std::getline(lines, line)) {
    double range = 0, angle = 0;
    char comma = 0;
    std::istringstream fields(line);
    std::string azimuth, bin, value;
    std::getline(fields, azimuth, ',');
    std::getline(fields, bin, ',');
    std::getline(fields, value, ',');
    fields >> range >> comma >> angle;
    const double column = std::floor(kSize / 2 - range * std::sin(angle) * s);
    const double row = std::floor(kSize / 2 - range * std::cos(angle) * s);
    if (column < 0 || row < 0 || column >= kSize || row >= kSize) continue;
    if (std::hypot(column - kSize / 2, row - kSize / 2) < 20) continue;  // the sensor's marker
    const Rgb colour = p.at(static_cast<std::size_t>(column), static_cast<std::size_t>(row));
    EXPECT_EQ(colour, kDetection) << "detection at " << range << " m, " << angle << " rad: pixel ("
                                  << column << ", " << row << ")";
    ++checked;
  }
  EXPECT_GT(checked, 100u);
  // Detections are sparse: most of the picture is the scan itself.
  EXPECT_LT(p.count(kDetection), p.width * p.height / 4);
}

TEST_F(CliShow, SurfaceDrawsSurfacePointsOfASequence) {
  const fs::path png = out("surface.png");
  const Result r = bfar("show " + sequence().string() + " --scan 2 --surface --size 500 --out " +
                        png.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["scan"], 2);
  EXPECT_EQ(j["stamp_us"].get<std::int64_t>(), std::stoll(scan(2).stem().string()));
  EXPECT_GT(j["surface_points"].get<int>(), 10);
  EXPECT_EQ(j["detections"].get<std::size_t>(), detect_count(scan(2), kCfear3Detector));
  const Picture p = read_picture(png);
  EXPECT_EQ(p.width, 500u);
  EXPECT_GT(p.count(kSurface), 0u);
  const Result text = bfar("show " + sequence().string() + " --scan 2 --surface --out " + png.string());
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("surface points"), std::string::npos) << text.out;
  // --resample 2: the odometry's sampling grid of side r / 2, so more of them.
  const Result denser = bfar("show " + sequence().string() + " --scan 2 --surface --resample 2 --out " +
                             png.string() + " --json");
  ASSERT_EQ(denser.status, 0) << denser.err;
  EXPECT_GT(denser.json()["surface_points"].get<int>(), 2 * j["surface_points"].get<int>());
}

TEST_F(CliShow, ErrorsAreOneLineNamingTheOptionAndLeaveNoFile) {
  const std::string file = scan(0).string(), seq = sequence().string();
  const fs::path missing = scratch_root() / "no-such-scan.png";
  const struct {
    std::string args, expected;
  } cases[] = {
      {file + " --size 0", "--size"},
      {file + " --size 100000", "--size"},
      {file + " --size -3", "--size"},
      {file + " --range -5", "--range"},
      {file + " --range 0", "--range"},
      {seq + " --scan 99", "--scan"},
      {seq + " --scan -1", "--scan"},
      {file + " --surface", "--surface"},
      {file + " --scan 1", "--scan"},
      {missing.string(), missing.string()},
      {file + " --train 0", "--train"},
      {file + " --preset cfear9", "--preset"},
      {seq + " --surface --resample 20", "--resample"},
      {seq + " --format npy", "--format"},
      {file + " --format radar", "--format"},
  };
  for (const auto& c : cases) {
    const fs::path png = out("error.png");
    const Result r = bfar("show " + c.args + " --out " + png.string());
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_EQ(r.err_lines(), 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(png)) << c.args;
  }
  // The CFEAR options keep their own name (not "----resample").
  const Result resample =
      bfar("show " + seq + " --surface --resample 20 --out " + out("error.png").string());
  EXPECT_EQ(resample.err.rfind("bfar: --resample = 20:", 0), 0u) << resample.err;
  // An output folder that does not exist: the error names the file.
  const fs::path nowhere = scratch_root() / "no-such-folder" / "x.png";
  const Result r = bfar("show " + file + " --out " + nowhere.string());
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find(nowhere.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(nowhere.parent_path()));
}

// The real Oxford clip (../shared, not part of the repository).
TEST(CliShowReal, OxfordClipScanTwoWithSurfacePoints) {
  const fs::path clip = bfar::test::real_clip(bfar::test::kOxfordClip);
  BFAR_SKIP_WITHOUT_CLIP(clip);
  const fs::path dir = scratch_root();
  fs::create_directories(dir);
  const fs::path png = dir / "oxford-real.png";
  const Result r = bfar("show " + clip.string() + " --scan 2 --surface --size 600 --out " +
                        png.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = r.json();
  const fs::path scan2 = scan_files(clip / "radar").at(2);
  EXPECT_EQ(j["format"], "oxford");
  EXPECT_EQ(j["stamp_us"].get<std::int64_t>(), std::stoll(scan2.stem().string()));
  EXPECT_EQ(j["detections"].get<std::size_t>(), detect_count(scan2, kCfear3Detector));
  // k = 40 per azimuth over 400 azimuths, most of them reaching z_min on a street.
  EXPECT_GT(j["detections"].get<int>(), 4000);
  EXPECT_GT(j["surface_points"].get<int>(), 100);
  const Picture p = read_picture(png);
  EXPECT_EQ(p.width, 600u);
  EXPECT_GT(p.count(kDetection), 500u);
  EXPECT_GT(p.count(kSurface), 50u);
  fs::remove_all(dir);
}

}  // namespace
