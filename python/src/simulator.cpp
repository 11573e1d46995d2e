// bfar.simulate: the simulator's scans and ground truth in memory (one
// (frames, azimuths, bins) uint8 array, rendered in parallel without the
// GIL) or written to a folder as an Oxford-format sequence.
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <filesystem>
#include <optional>
#include <thread>
#include <vector>

#include "arrays.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/sim/sequence_writer.hpp"
#include "bfar/sim/simulator.hpp"

namespace bfar::python {
namespace {

// Frames [0, n) split into `threads` contiguous runs, one renderer each; the
// output does not depend on the split (every scan is a pure function of i).
std::vector<std::uint8_t> render_all(const sim::Simulator& s, int threads) {
  const std::size_t n = s.frames(), cells = s.radar().config().azimuths * s.radar().config().bins;
  std::vector<std::uint8_t> scans(n * cells);
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads), n);
  std::vector<std::exception_ptr> errors(workers);
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w) {
    pool.emplace_back([&, w] {
      try {
        sim::ScanRenderer renderer = s.make_renderer();
        ScanU8 scan;
        for (std::size_t i = n * w / workers; i < n * (w + 1) / workers; ++i) {
          s.render(i, renderer, scan);
          std::memcpy(scans.data() + i * cells, scan.data.data(), cells);
        }
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return scans;
}

nb::object simulate(const std::string& scenario, std::size_t frames, std::uint64_t seed,
                    std::optional<double> length_m, std::optional<double> speed_mps,
                    std::optional<std::int64_t> first_stamp_us,
                    std::optional<std::filesystem::path> out, int threads, bool force) {
  sim::SimulatorConfig config;
  config.scenario = sim::parse_scenario(scenario);
  config.seed = seed;
  config.frames = frames;
  config.length_m = length_m;
  config.speed_mps = speed_mps;
  config.first_stamp_us = first_stamp_us;
  nb::dict d;
  if (out) {
    sim::WriteSummary summary;
    {
      nb::gil_scoped_release release;
      const sim::Simulator s(config);
      summary = sim::write_oxford_sequence(s, *out, {threads, force});
    }
    d["path"] = *out;
    d["frames"] = summary.frames;
    d["length_m"] = summary.length_m;
    d["duration_s"] = summary.duration_s;
    d["seconds"] = summary.seconds;
    d["scans_per_s"] = summary.scans_per_s;
    d["threads"] = summary.threads;
    return record(d);
  }
  std::optional<sim::Simulator> s;
  std::vector<std::uint8_t> scans;
  std::vector<double> poses;
  std::vector<std::int64_t> stamps, references;
  {
    nb::gil_scoped_release release;
    s.emplace(config);
    scans = render_all(*s, resolve_thread_count(threads));
    for (std::size_t i = 0; i < s->frames(); ++i) {
      const io::Pose2 p = s->pose(i);
      poses.insert(poses.end(), {p.x, p.y, p.yaw});
      stamps.push_back(s->stamp_us(i));
      references.push_back(s->reference_stamp_us(i));
    }
  }
  const auto& radar = s->radar().config();
  d["scans"] = nb::cast(to_numpy(std::move(scans), {s->frames(), radar.azimuths, radar.bins}));
  d["poses"] = nb::cast(to_numpy(std::move(poses), {s->frames(), 3}));
  d["stamps_us"] = nb::cast(to_numpy(std::move(stamps)));
  d["reference_us"] = nb::cast(to_numpy(std::move(references)));
  d["resolution_m"] = radar.resolution_m;
  d["length_m"] = s->path_length_m();
  d["duration_s"] = s->duration_s();
  return record(d);
}

}  // namespace

void bind_simulator(nb::module_& m) {
  m.def("simulate", &simulate, nb::arg("scenario") = "urban", nb::kw_only(),
        nb::arg("frames") = 100, nb::arg("seed") = 1, nb::arg("length_m") = nb::none(),
        nb::arg("speed_mps") = nb::none(), nb::arg("first_stamp_us") = nb::none(),
        nb::arg("out") = nb::none(), nb::arg("threads") = 0, nb::arg("force") = false,
        "Simulates a drive (sim/simulator.hpp): scenario urban | highway | open | tunnel. "
        "Without `out`: a record with scans (frames, azimuths, bins) uint8, poses (frames, 3) "
        "T_{world<-scan} at the sweep's middle, stamps_us (first azimuth), reference_us, "
        "resolution_m, length_m, duration_s. With `out`: writes an Oxford-format sequence "
        "there (force replaces a non-empty folder) and returns its summary. threads: 0 = "
        "BFAR_THREADS or all cores. Releases the GIL.");
}

}  // namespace bfar::python
