// The matplotlib plots: each kind produces a real figure (PNG signature,
// non-trivial size; PDF and SVG by extension), and every failure - bad data,
// a missing directory, no usable python, a failing script - throws an error
// naming the target and leaves nothing behind.
#include "bfar/eval/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "../io/io_test_support.hpp"
#include "bfar/eval/plot_process.hpp"
#include "bfar/core/error.hpp"
#include "eval_test_support.hpp"

namespace bfar::eval {
namespace {

namespace fs = std::filesystem;
using io::test::entries;
using io::test::expect_io_error;
using io::test::read_raw;

class Plots : public io::test::ScratchDirTest {
 protected:
  void TearDown() override {
    ::unsetenv("BFAR_PYTHON");
    ScratchDirTest::TearDown();
  }
};

void expect_png(const fs::path& path) {
  const std::string bytes = read_raw(path);
  ASSERT_GT(bytes.size(), 10'000u) << path;  // a rendered figure, not an empty canvas
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(Plots, Trajectories) {
  const auto gt = test::circle(200, 30.0, 200);
  const auto est = test::transformed({0.5, -0.3, 0.02}, test::circle(200, 31.0, 200));
  PlotLabels labels;
  labels.title = "circle: ground truth and estimate";
  plot_trajectories(file("traj.png"),
                    {trajectory_series("ground truth", gt, "black"),
                     trajectory_series("estimate", est, "", true)},
                    labels);
  expect_png(file("traj.png"));
  EXPECT_EQ(entries(dir_).size(), 1u);  // no temporary file left
}

TEST_F(Plots, HeatmapOnALogAxisWithAMissingCellAndPdfSvg) {
  const std::vector<double> pfa = {1e-6, 1e-5, 1e-4, 1e-3, 1e-2};
  const std::vector<double> b = {0, 5, 10, 20};
  std::vector<double> z;
  for (std::size_t iy = 0; iy < b.size(); ++iy)
    for (std::size_t ix = 0; ix < pfa.size(); ++ix)
      z.push_back(1.0 + std::pow(std::log10(pfa[ix]) + 4, 2) * 0.1 + std::abs(b[iy] - 10) * 0.05);
  z[3] = std::nan("");  // not evaluated
  HeatmapOptions options;
  options.labels = {"translation drift over the grid", "Pfa_ub", "b"};
  options.colorbar_label = "drift [%]";
  options.log_x = true;
  plot_heatmap(file("grid.png"), pfa, b, z, options);
  expect_png(file("grid.png"));
  plot_heatmap(file("grid.pdf"), pfa, b, z, options);
  EXPECT_EQ(read_raw(file("grid.pdf")).substr(0, 5), "%PDF-");
  plot_lines(file("lines.svg"), pfa, {{"k = 12", {3, 2, 1.5, 1.7, 2.5}}, {"bfar", {2, 1.4, 1.2, 1.3, 2}}},
             {"drift against Pfa_ub", "Pfa_ub", "drift [%]"}, true);
  EXPECT_NE(read_raw(file("lines.svg")).find("<svg"), std::string::npos);
  plot_lines(file("lines.png"), b, {{"a", {1, 2, 3, 4}}}, {"", "b", "y"});
  expect_png(file("lines.png"));
  EXPECT_EQ(entries(dir_).size(), 4u);
}

TEST_F(Plots, BadDataIsRejectedBeforePythonRuns) {
  const std::vector<double> x = {1, 2, 3}, y = {1, 2};
  HeatmapOptions options;
  EXPECT_THROW(plot_heatmap(file("h.png"), x, y, std::vector<double>(5, 1.0), options), InputError);
  EXPECT_THROW(plot_heatmap(file("h.png"), std::vector<double>{1, 1, 2}, y,
                            std::vector<double>(6, 1.0), options),
               InputError);
  options.log_x = true;
  EXPECT_THROW(plot_heatmap(file("h.png"), std::vector<double>{0, 1, 2}, y,
                            std::vector<double>(6, 1.0), options),
               InputError);
  PlotSeries bad{"bad", {0, 1}, {0}, "", false, false};
  EXPECT_THROW(plot_trajectories(file("t.png"), {bad}), InputError);
  EXPECT_THROW(plot_trajectories(file("t.png"), {}), InputError);
  PlotSeries nan{"nan", {0, std::nan("")}, {0, 1}, "", false, false};
  EXPECT_THROW(plot_trajectories(file("t.png"), {nan}), InputError);
  EXPECT_THROW(plot_lines(file("l.png"), x, {{"short", {1, 2}}}, {}), InputError);
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(Plots, FailuresNameTheTargetAndLeaveNothing) {
  const std::vector<PlotSeries> series = {trajectory_series("a", test::straight_line(10))};
  // A directory that does not exist, and one that is a file.
  expect_io_error([&] { plot_trajectories(dir_ / "missing" / "t.png", series); },
                  dir_ / "missing" / "t.png", {"does not exist"});
  io::test::write_raw(file("plain"), "x");
  expect_io_error([&] { plot_trajectories(file("plain") / "t.png", series); },
                  file("plain") / "t.png", {"is not a directory"});
  expect_io_error([&] { plot_trajectories(file("t.jpg"), series); }, file("t.jpg"),
                  {"unsupported plot format '.jpg'"});
  // An existing figure survives every failure below unchanged.
  io::test::write_raw(file("t.png"), "old");
  ::setenv("BFAR_PYTHON", "/no/such/python3", 1);
  expect_io_error([&] { plot_trajectories(file("t.png"), series); }, file("t.png"),
                  {"no python3 with matplotlib", "/no/such/python3", "BFAR_PYTHON"});
  // An interpreter that runs but fails: its exit status is reported.
  ::setenv("BFAR_PYTHON", "false", 1);
  expect_io_error([&] { plot_trajectories(file("t.png"), series); }, file("t.png"),
                  {"plot script failed", "exit status 1"});
  // A failing script: the last line of its stderr is in the message (an
  // unknown colour makes matplotlib raise).
  ::unsetenv("BFAR_PYTHON");
  std::vector<PlotSeries> bad_colour = series;
  bad_colour[0].color = "not-a-colour";
  expect_io_error([&] { plot_trajectories(file("t.png"), bad_colour); }, file("t.png"),
                  {"plot script failed", "not-a-colour"});
  EXPECT_EQ(read_raw(file("t.png")), "old");
  EXPECT_EQ(entries(dir_).size(), 2u);  // plain, t.png
}

TEST(PlotCandidates, ForcedInterpreterIsTheOnlyOne) {
  ::setenv("BFAR_PYTHON", "/opt/py/bin/python3", 1);
  EXPECT_EQ(detail::python_candidates(), std::vector<std::string>{"/opt/py/bin/python3"});
  ::unsetenv("BFAR_PYTHON");
  const auto candidates = detail::python_candidates();
  ASSERT_FALSE(candidates.empty());
  EXPECT_NE(std::find(candidates.begin(), candidates.end(), "python3"), candidates.end());
}

}  // namespace
}  // namespace bfar::eval
