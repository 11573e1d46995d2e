// The Oxford folder writer: layout and content, independence of the thread
// count, refusal of a non-empty folder, --force, and nothing left behind.
#include "bfar/sim/sequence_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/core/error.hpp"
#include "sim_test_support.hpp"

namespace bfar::sim {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Simulator small_sim(std::uint64_t seed = 9, std::size_t frames = 3) {
  SimulatorConfig c;
  c.scenario = Scenario::tunnel;
  c.seed = seed;
  c.frames = frames;
  return Simulator(c);
}

class SequenceWriter : public test::ScratchDir {};

TEST_F(SequenceWriter, WritesTheOxfordLayout) {
  const Simulator sim = small_sim();
  const fs::path out = dir_ / "seq";
  const WriteSummary summary = write_oxford_sequence(sim, out, {1, false});
  EXPECT_EQ(summary.frames, 3u);
  EXPECT_NEAR(summary.duration_s, 0.75, 1e-12);
  EXPECT_NEAR(summary.length_m, sim.path_length_m(), 1e-12);
  EXPECT_GT(summary.seconds, 0.0);
  EXPECT_NEAR(summary.scans_per_s * summary.seconds, 3.0, 1e-9);  // scans over the time taken
  EXPECT_EQ(test::names_in(out),
            (std::vector<std::string>{"gt", "radar", "radar.timestamps", "simulation.txt"}));
  EXPECT_EQ(test::names_in(out / "gt"),
            (std::vector<std::string>{"radar_odometry.csv", "sim_poses.csv"}));
  std::vector<std::string> pngs;
  for (std::size_t i = 0; i < 3; ++i) pngs.push_back(std::to_string(sim.stamp_us(i)) + ".png");
  EXPECT_EQ(test::names_in(out / "radar"), pngs);
  EXPECT_EQ(slurp(out / "radar.timestamps"), oxford_timestamps_text(sim));
  EXPECT_EQ(slurp(out / "gt" / "radar_odometry.csv"), oxford_odometry_csv(sim));
  EXPECT_EQ(slurp(out / "gt" / "sim_poses.csv"), sim_poses_csv(sim));
  // radar.timestamps: "<stamp> 1" per scan.
  std::istringstream ts(slurp(out / "radar.timestamps"));
  std::string line;
  for (std::size_t i = 0; std::getline(ts, line); ++i)
    EXPECT_EQ(line, std::to_string(sim.stamp_us(i)) + " 1");
  // The PNG holds the rendered scan and its metadata.
  const ScanU8 read = io::read_oxford_png(out / "radar" / pngs[1]);
  const ScanU8 rendered = sim.frame(1).scan;
  EXPECT_EQ(read.data, rendered.data);
  EXPECT_EQ(read.timestamps_us, rendered.timestamps_us);
  for (std::size_t j = 0; j < read.azimuths; ++j)
    EXPECT_NEAR(read.angles_rad[j], rendered.angles_rad[j], 1e-12);
  // sim_poses.csv: stamp_us,x,y,yaw of T_world<-scan.
  std::istringstream poses(slurp(out / "gt" / "sim_poses.csv"));
  std::getline(poses, line);
  EXPECT_EQ(line, "stamp_us,x,y,yaw");
  std::getline(poses, line);
  EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(sim.stamp_us(0)));
  // Nothing but the folder in its parent (no temporary siblings left).
  EXPECT_EQ(test::names_in(dir_), (std::vector<std::string>{"seq"}));
}

TEST_F(SequenceWriter, FilesDoNotDependOnTheThreadCount) {
  const Simulator sim = small_sim(4, 4);
  write_oxford_sequence(sim, dir_ / "one", {1, false});
  write_oxford_sequence(sim, dir_ / "two", {2, false});
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "one")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir_ / "one");
    EXPECT_EQ(slurp(e.path()), slurp(dir_ / "two" / rel)) << rel;
  }
}

TEST_F(SequenceWriter, RefusesANonEmptyFolderUnlessForced) {
  const Simulator sim = small_sim();
  const fs::path out = dir_ / "seq";
  fs::create_directories(out);
  io::write_text_atomically(out / "mine.txt", "keep me");
  try {
    write_oxford_sequence(sim, out, {1, false});
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::names_in(out), (std::vector<std::string>{"mine.txt"}));
  EXPECT_EQ(test::names_in(dir_), (std::vector<std::string>{"seq"}));
  // Forced: replaced as a whole, the old content gone, no sibling left.
  write_oxford_sequence(sim, out, {1, true});
  EXPECT_FALSE(fs::exists(out / "mine.txt"));
  EXPECT_TRUE(fs::exists(out / "radar.timestamps"));
  EXPECT_EQ(test::names_in(dir_), (std::vector<std::string>{"seq"}));
  // An existing empty folder is fine without force.
  fs::create_directories(dir_ / "empty");
  write_oxford_sequence(sim, dir_ / "empty", {1, false});
  EXPECT_TRUE(fs::exists(dir_ / "empty" / "gt" / "radar_odometry.csv"));
}

TEST_F(SequenceWriter, FailureLeavesNothingBehind) {
  const Simulator sim = small_sim();
  // The target is a file: refused, untouched.
  io::write_text_atomically(dir_ / "file", "x");
  EXPECT_THROW(write_oxford_sequence(sim, dir_ / "file", {1, true}), IoError);
  EXPECT_EQ(slurp(dir_ / "file"), "x");
  // The parent cannot be created (a file is in the way).
  EXPECT_THROW(write_oxford_sequence(sim, dir_ / "file" / "seq", {1, false}), IoError);
  // A bad thread count fails before anything is created.
  EXPECT_THROW(write_oxford_sequence(sim, dir_ / "seq", {-2, false}), ConfigError);
  EXPECT_EQ(test::names_in(dir_), (std::vector<std::string>{"file"}));
}

}  // namespace
}  // namespace bfar::sim
