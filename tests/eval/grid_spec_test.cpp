// The grid's pure parts: spec validation and the Pfa_ub -> a mappings, the
// CSV row format, the result store (atomic rewrite, reload, bad files) and
// the fingerprint text.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "bfar/eval/grid/row.hpp"
#include "bfar/eval/grid/spec.hpp"
#include "bfar/eval/grid/store.hpp"
#include "bfar/core/error.hpp"
#include "grid_test_support.hpp"

namespace bfar::eval {
namespace {

using test::GridScratchTest;

void expect_config_error(const GridSpec& spec, const std::string& field, const std::string& word) {
  try {
    validate(spec);
    ADD_FAILURE() << "no ConfigError for field " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(GridSpec, BadListsNameTheirField) {
  GridSpec spec = test::small_spec();
  spec.a = {};
  expect_config_error(spec, "a", "empty");
  spec = test::small_spec();
  spec.b = {};
  expect_config_error(spec, "b", "empty");
  spec = test::small_spec();
  spec.a = {1.0, -0.5};
  expect_config_error(spec, "a", "-0.5");
  spec = test::small_spec();
  spec.b = {10.0, -1.0};
  expect_config_error(spec, "b", ">= 0");
  spec = test::small_spec();
  spec.a = {1.0, 1.0};
  expect_config_error(spec, "a", "twice");
  spec = test::small_spec();
  spec.a = {1.0, std::nan("")};
  expect_config_error(spec, "a", "finite");
  spec = test::small_spec();
  spec.pfa_ub = {1e-3};
  expect_config_error(spec, "a", "not both");
  spec.a = {};
  spec.pfa_ub = {1e-3, 0.0};
  expect_config_error(spec, "pfa_ub", "(0, 1]");
  spec.pfa_ub = {1.5};
  expect_config_error(spec, "pfa_ub", "(0, 1]");
  spec = test::small_spec();
  spec.detector.detector = DetectorKind::kstrongest;
  expect_config_error(spec, "detector", "bfar");
  spec = test::small_spec();
  spec.detector.train = 0;
  expect_config_error(spec, "train", "0");
}

TEST(GridSpec, MetricAndConventionNames) {
  EXPECT_EQ(parse_grid_metric("trans"), GridMetric::trans);
  EXPECT_EQ(parse_grid_metric("rot"), GridMetric::rot);
  EXPECT_EQ(parse_grid_metric("ate"), GridMetric::ate);
  try {
    parse_grid_metric("drift", "--metric");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "--metric");
    EXPECT_EQ(e.value(), "drift");
  }
  EXPECT_EQ(parse_pfa_convention("paper"), PfaConvention::paper);
  EXPECT_THROW(parse_pfa_convention("sum"), ConfigError);
}

// The paper's column: a = 1 <-> Pfa_ub = 2^-20 = 9.54e-7 with N = 20 cells,
// read in the sum convention; the exact (mean-convention) reading of the same
// bound is (1 + a/20)^-20 = 2^-20, i.e. a = 20.
TEST(GridSpec, PfaUbMapsToTheScaleOnTheMean) {
  GridSpec spec;
  spec.pfa_ub = {std::ldexp(1.0, -20), 1.0};
  spec.b = {20.0};
  spec.pfa_convention = PfaConvention::paper;
  auto points = grid_points(spec);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].a, 1.0, 1e-12);
  EXPECT_EQ(points[0].b, 20.0);
  EXPECT_EQ(points[0].pfa_ub, std::ldexp(1.0, -20));
  EXPECT_NEAR(points[1].a, 0.0, 1e-12);
  EXPECT_NEAR(pfa_ub_of(spec, 3.0), std::pow(4.0, -20), 1e-24);  // the paper's 9.1e-13
  spec.pfa_convention = PfaConvention::exact;
  points = grid_points(spec);
  EXPECT_NEAR(points[0].a, 20.0, 1e-9);
  EXPECT_NEAR(pfa_ub_of(spec, 20.0), std::ldexp(1.0, -20), 1e-18);
  // A 20-cell-per-side window halves the reading: (1 + a)^-40 = 2^-20 at a = 2^0.5 - 1.
  spec.detector.train = 20;
  spec.pfa_convention = PfaConvention::paper;
  EXPECT_NEAR(grid_points(spec)[0].a, std::sqrt(2.0) - 1.0, 1e-12);
}

TEST(GridSpec, PointsAreAOuterBInnerAndCarryTheDetector) {
  GridSpec spec = test::small_spec();
  spec.a = {1.0, 0.5};
  spec.b = {25.0, 15.0, 5.0};
  const auto points = grid_points(spec);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].a, 1.0);
  EXPECT_EQ(points[0].b, 25.0);
  EXPECT_EQ(points[2].b, 5.0);
  EXPECT_EQ(points[3].a, 0.5);
  EXPECT_FALSE(points[3].pfa_ub);
  const DetectorConfig d = detector_at(spec, points[4]);
  EXPECT_EQ(d.scale, 0.5);
  EXPECT_EQ(d.offset, 15.0);
  EXPECT_EQ(d.train, 10);
  EXPECT_EQ(d.guard, 2);
  EXPECT_EQ(d.domain, Domain::amplitude);
}

GridRow sample_row() {
  GridRow r;
  r.a = 0.1;  // not exact in binary: the text must still read back to the same double
  r.b = 20;
  r.pfa_ub = 1.0 / 3.0;
  r.sequence = "urban-seed1";
  r.fingerprint = "0123456789abcdef";
  r.trans_err_pct = 2.0 / 3.0;
  r.rot_err_deg_per_100m = std::nullopt;
  r.ate_m = 1e-7;
  r.ate_unaligned_m = 12.5;
  r.frames = 24;
  r.degenerate = 1;
  r.detections_per_scan = 1234.5;
  r.hz = 31.25;
  r.wall_s = 0.75;
  return r;
}

TEST(GridRow, RoundTripsExactly) {
  const GridRow r = sample_row();
  const std::string line = format_grid_row(r);
  EXPECT_EQ(line,
            "0.1,20,0.3333333333333333,urban-seed1,0123456789abcdef,0.6666666666666666,,1e-07,"
            "12.5,24,1,1234.5,31.25,0.75");
  const GridRow back = parse_grid_row(line, "grid.csv", 2);
  EXPECT_TRUE(back.same_result(r));
  EXPECT_EQ(back.pfa_ub, r.pfa_ub);
  EXPECT_EQ(back.hz, r.hz);
  EXPECT_FALSE(back.rot_err_deg_per_100m);
}

TEST(GridRow, MalformedLinesNameLineAndColumn) {
  const std::string good = format_grid_row(sample_row());
  const auto expect_error = [](const std::string& line, const std::string& word) {
    try {
      parse_grid_row(line, "out/grid.csv", 7);
      ADD_FAILURE() << line;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), "out/grid.csv");
      EXPECT_NE(std::string(e.what()).find("line 7"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_error("1,2,3", "3 columns");
  expect_error("x" + good, "column a");
  std::string bad_frames = good;
  bad_frames.replace(bad_frames.find(",24,"), 4, ",2.5,");
  expect_error(bad_frames, "column frames");
  std::string no_b = good;
  no_b.replace(0, 7, "0.1,,");  // "0.1,20," -> "0.1,,"
  expect_error(no_b, "column b");
}

class GridStoreTest : public GridScratchTest {};

TEST_F(GridStoreTest, PutRewritesTheFileAndReloads) {
  const auto path = dir_ / "grid.csv";
  GridRow r1 = sample_row(), r2 = sample_row();
  r2.b = 30;
  {
    GridStore store(path);
    EXPECT_EQ(store.size(), 0u);
    EXPECT_FALSE(std::filesystem::exists(path));  // nothing written before a put
    store.put(r1);
    EXPECT_EQ(test::lines_of(test::read_text(path)).size(), 2u);
    store.put(r2);
    r1.ate_m = 2.0;
    store.put(r1);  // replaces the row of its key
  }
  const auto lines = test::lines_of(test::read_text(path));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], kGridCsvHeader);
  GridStore again(path);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again.find(r1)->ate_m, 2.0);
  EXPECT_TRUE(again.find(r2)->same_result(r2));
  GridRow other = r1;
  other.sequence = "other";
  EXPECT_FALSE(again.find(other));
  // No temporary file is left beside it.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1u);
  again.clear();
  EXPECT_EQ(test::lines_of(test::read_text(path)).size(), 1u);
}

TEST_F(GridStoreTest, BadFilesAreIoErrorsNamingTheFile) {
  const auto path = dir_ / "grid.csv";
  const auto expect_error = [&](const std::string& content, const std::string& word) {
    {
      std::ofstream out(path, std::ios::binary);
      out << content;
    }
    try {
      GridStore store(path);
      ADD_FAILURE() << content;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), path.string());
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  const std::string header = std::string(kGridCsvHeader) + "\n";
  const std::string row = format_grid_row(sample_row()) + "\n";
  expect_error("a,b\n" + row, "header");
  expect_error("", "empty");
  expect_error(header + row + row, "second row");
  expect_error(header + row + "1,2\n", "line 3");
}

TEST_F(GridStoreTest, UnwritableFolderLeavesTheStoreUnchanged) {
  GridStore store(dir_ / "missing" / "grid.csv");
  EXPECT_THROW(store.put(sample_row()), IoError);
  EXPECT_EQ(store.size(), 0u);
}

}  // namespace
}  // namespace bfar::eval
