#include "bfar/sim/sequence_writer.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <system_error>

#include "bfar/core/threads.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/core/error.hpp"

namespace bfar::sim {
namespace {

namespace fs = std::filesystem;

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.12g", v);
  return buffer;
}

fs::path sibling(const fs::path& dir, const char* what) {
  static std::atomic<unsigned> counter{0};
  return dir.parent_path() / ("." + dir.filename().string() + "." + what + "." +
                              std::to_string(static_cast<long long>(::getpid())) + "." +
                              std::to_string(counter.fetch_add(1)));
}

void remove_quietly(const fs::path& path) noexcept {
  std::error_code ignored;
  fs::remove_all(path, ignored);
}

// The directory to write into, made absent-or-empty-or-forced.
void check_target(const fs::path& dir, bool force) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) throw IoError(dir.string(), "exists and is not a directory");
  if (!force && !fs::is_empty(dir, ec))
    throw IoError(dir.string(), "exists and is not empty (force replaces it)");
  if (ec) throw IoError(dir.string(), "cannot read: " + ec.message());
}

std::string info_text(const Simulator& sim) {
  const SimulatorConfig& c = sim.config();
  const RadarConfig& r = sim.radar().config();
  std::string s;
  s += "scenario = " + std::string(scenario_name(c.scenario)) + "\n";
  s += "seed = " + std::to_string(c.seed) + "\n";
  s += "frames = " + std::to_string(sim.frames()) + "\n";
  s += "speed_mps = " + number(sim.speed_mps()) + "\n";
  s += "length_m = " + number(sim.path_length_m()) + "\n";
  s += "first_stamp_us = " + std::to_string(sim.first_azimuth_stamp_us(0)) + "\n";
  s += "azimuths = " + std::to_string(r.azimuths) + "\n";
  s += "bins = " + std::to_string(r.bins) + "\n";
  s += "resolution_m = " + number(r.resolution_m) + "\n";
  s += "rotation_hz = " + number(r.rotation_hz) + "\n";
  s += "stamp = first azimuth (as Oxford); poses and radar_odometry.csv source_timestamp = "
       "the sweep's middle\n";
  s += "frame = vehicle: x forward, y left, z up; angle = encoder counter-clockwise\n";
  return s;
}

}  // namespace

std::string oxford_timestamps_text(const Simulator& sim) {
  std::string s;
  for (std::size_t i = 0; i < sim.frames(); ++i) s += std::to_string(sim.stamp_us(i)) + " 1\n";
  return s;
}

std::string oxford_odometry_csv(const Simulator& sim) {
  std::string s =
      "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
      "destination_radar_timestamp\n";
  for (std::size_t i = 1; i < sim.frames(); ++i) {
    // As Oxford's: the pose instants are the sweep middles, the radar
    // timestamps the scans' stamps (first azimuths).
    const std::string src = std::to_string(sim.reference_stamp_us(i));
    const std::string dst = std::to_string(sim.reference_stamp_us(i - 1));
    const std::string src_radar = std::to_string(sim.stamp_us(i));
    const std::string dst_radar = std::to_string(sim.stamp_us(i - 1));
    const io::Pose2 d = sim.relative_pose(i);  // T_{i-1<-i}
    s += src + "," + dst + "," + number(d.x) + "," + number(d.y) + ",0,0,0," + number(d.yaw) + "," +
         src_radar + "," + dst_radar + "\n";
  }
  return s;
}

std::string sim_poses_csv(const Simulator& sim) {
  std::string s = "stamp_us,x,y,yaw\n";
  for (std::size_t i = 0; i < sim.frames(); ++i) {
    const io::Pose2 p = sim.pose(i);
    s += std::to_string(sim.stamp_us(i)) + "," + number(p.x) + "," + number(p.y) + "," +
         number(p.yaw) + "\n";
  }
  return s;
}

WriteSummary write_oxford_sequence(const Simulator& sim, const fs::path& target,
                                   const WriteOptions& options) {
  const int threads = resolve_thread_count(options.threads);
  const fs::path dir = fs::absolute(target).lexically_normal();
  const fs::path name = dir.filename().empty() ? dir.parent_path() : dir;
  check_target(name, options.force);

  std::error_code ec;
  fs::create_directories(name.parent_path(), ec);
  if (ec) throw IoError(name.parent_path().string(), "cannot create: " + ec.message());
  const fs::path temp = sibling(name, "tmp");
  const auto start = std::chrono::steady_clock::now();
  try {
    fs::create_directories(temp / "radar");
    fs::create_directories(temp / "gt");
    tbb::enumerable_thread_specific<std::optional<ScanRenderer>> renderers;
    tbb::enumerable_thread_specific<ScanU8> scans;
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, sim.frames(), [&](std::size_t i) {
        std::optional<ScanRenderer>& renderer = renderers.local();
        if (!renderer) renderer.emplace(sim.make_renderer());
        ScanU8& scan = scans.local();
        sim.render(i, *renderer, scan);
        io::write_oxford_png(temp / "radar" / (std::to_string(sim.stamp_us(i)) + ".png"), scan);
      });
    });
    io::write_text_atomically(temp / "radar.timestamps", oxford_timestamps_text(sim));
    io::write_text_atomically(temp / "gt" / "radar_odometry.csv", oxford_odometry_csv(sim));
    io::write_text_atomically(temp / "gt" / "sim_poses.csv", sim_poses_csv(sim));
    io::write_text_atomically(temp / "simulation.txt", info_text(sim));

    // Into place. rename(2) replaces an absent or empty directory; a forced
    // non-empty one is moved aside first and removed once the new one is in.
    std::optional<fs::path> old;
    if (fs::exists(fs::symlink_status(name)) && !fs::is_empty(name)) {
      old = sibling(name, "old");
      fs::rename(name, *old);
    }
    fs::rename(temp, name, ec);
    if (ec) {
      if (old) fs::rename(*old, name);
      throw IoError(name.string(), "cannot rename the finished folder into place: " + ec.message());
    }
    if (old) remove_quietly(*old);
  } catch (const fs::filesystem_error& e) {
    remove_quietly(temp);
    throw IoError(name.string(), e.code().message() + " (" + e.path1().string() + ")");
  } catch (...) {
    remove_quietly(temp);
    throw;
  }
  WriteSummary summary;
  summary.frames = sim.frames();
  summary.length_m = sim.path_length_m();
  summary.duration_s = sim.duration_s();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.scans_per_s =
      summary.seconds > 0.0 ? static_cast<double>(summary.frames) / summary.seconds : 0.0;
  summary.threads = threads;
  return summary;
}

}  // namespace bfar::sim
