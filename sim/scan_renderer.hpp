// Renders one polar scan of a World seen from a Trajectory (the physics of
// radar_model.hpp).
//
// Pipeline of render(), in order:
//   1. the sensor pose of every azimuth at its own time (motion skew);
//   2. the segments, scatterers and vehicles near the scan (World::query),
//      bucketed by the azimuths whose beams can reach them, and the mirror
//      ghosts of compact scatterers seen through specular walls;
//   3. per azimuth: the noise floor; RadarModel::kSubRays sub-rays across the
//      beam cast against segments and vehicles (the first hit occludes what
//      lies behind) and against the ghost layer; the ground return up to the
//      first hit;
//   4. scatterers inside the main lobe of each azimuth, unless occluded;
//   5. azimuth and range side lobes and double-bounce echoes of strong
//      returns; ADC clipping of azimuths whose strongest return saturates;
//   6. texture, speckle and the sensor's output quantization:
//      v = reported_count(20 log10(mu tau E)) (radar_model.hpp) with tau the
//      Gamma texture and E exponential speckle: by default a range-correlated
//      field E = |h * w|^2 (w white, h the radar's speckle kernel), with
//      speckle_correlation_bins = 0 independent per cell from a 4096-entry
//      quantile table (its top buckets refined exactly); table-free log2.
//
// Output: `out` gets azimuths x bins values, per-azimuth timestamps
// (stamp0_us + round(j * period / azimuths)), angles 2 pi j / azimuths
// (Oxford's encoder counts j * 5600 / azimuths when that divides) and all
// azimuths valid.
//
// Determinism: the result depends only on the world, the trajectory, the
// request and the radar model (the speckle stream is seeded by
// request.noise_seed), never on the thread or on earlier calls.
// Threads: one renderer per thread; the World, Trajectory and RadarModel
// may be shared. Allocation: the first call sizes the buffers (about 8 MB);
// later calls allocate only if a scene holds more objects than any before.
// Errors: InputError if the world is not indexed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "bfar/core/scan.hpp"
#include "bfar/sim/radar_model.hpp"
#include "bfar/sim/random.hpp"
#include "bfar/sim/trajectory.hpp"
#include "bfar/sim/world.hpp"

namespace bfar::sim {

struct ScanRequest {
  double t0_s = 0.0;             ///< trajectory time of azimuth 0 (s)
  std::int64_t stamp0_us = 0;    ///< timestamp of azimuth 0 (us)
  std::uint64_t noise_seed = 0;  ///< seeds the speckle and the per-scan randomness
};

/// What the last render() drew (diagnostics and tests).
struct RenderStats {
  std::size_t segments = 0;      ///< real segments near the scan
  std::size_t scatterers = 0;    ///< scatterers near the scan (incl. vehicle corners)
  std::size_t ghosts = 0;        ///< mirror ghost scatterers
  std::size_t vehicles = 0;      ///< moving vehicles near the scan
  std::size_t strong = 0;        ///< returns strong enough for side lobes
  std::size_t clipped_rows = 0;  ///< azimuths where the ADC clipped
  bool interference = false;     ///< an interference burst was drawn
};

class ScanRenderer {
 public:
  explicit ScanRenderer(std::shared_ptr<const RadarModel> radar);

  void render(const World& world, const Trajectory& trajectory, const ScanRequest& request,
              ScanU8& out);

  const RenderStats& last_stats() const noexcept { return stats_; }
  const RadarModel& radar() const noexcept { return *radar_; }

  struct Beam {
    double x, y, yaw, c, s, t;  ///< sensor position/heading, beam direction, time
  };
  struct SegRef {
    double ax, ay, ex, ey, nx, ny, length, u0;
    const SurfaceModel* surface;
    std::uint64_t key;
    float extra_db;
    bool mirror;
    bool low;  ///< vehicles, rails, low walls: seen over (drawn, do not occlude)
  };
  struct PointRef {
    double x, y, vx, vy;  ///< at the scan's mid time, and velocity
    double power;         ///< received power at 10 m on boresight (linear)
    double reflect;       ///< ghosts: range of the mirror point; -1 otherwise
  };
  struct Strong {
    std::uint32_t row;
    float lo, hi;  ///< bin coordinates of the return
    float power;
  };

 private:
  struct ActiveVehicle {
    const MovingVehicle* vehicle;
    const Route* lane;
    std::uint64_t key;
    double lo, width;  ///< azimuth interval (radians, mid frame), width >= 2 pi: all
  };
  struct Hit {
    double t = 0, u = 0, cos_incidence = 1;
    const SegRef* seg = nullptr;
  };
  struct Cast {
    Hit wall;  ///< first occluding hit (seg null: none within range)
    Hit low;   ///< first low hit in front of it (seg null: none)
  };

  void setup_beams(const Trajectory& trajectory, const ScanRequest& request, ScanU8& out);
  void gather(const World& world);
  void bucket(const std::vector<SegRef>& segs, std::vector<std::uint32_t>& start,
              std::vector<std::uint32_t>& items);
  void add_ghost_points();
  void draw_floor(std::uint64_t seed);
  void draw_row_surfaces(const World& world, std::size_t j);
  void draw_points();
  void draw_strong();
  void clip_rows();
  void sample(std::uint64_t seed, ScanU8& out);
  void add_texture(Xoshiro256pp& rng, float* counts);
  void correlated_speckle(Xoshiro256pp& rng, float* speckle);
  void independent_speckle(Xoshiro256pp& rng, const float* counts, std::uint8_t* v);

  Cast cast(const Beam& beam, double dx, double dy, const std::vector<SegRef>& segs,
            const std::vector<std::uint32_t>& start, const std::vector<std::uint32_t>& items,
            std::size_t j, const std::vector<SegRef>* extra) const;
  double surface_power(const Hit& hit, double gain) const;
  void deposit_point(std::size_t row, double bin, double power, bool primary);
  void deposit_extent(std::size_t row, double lo, double hi, double power, bool primary);
  void add_to_row(std::size_t row, double lo, double hi, double power);
  bool in_interval(double angle, double lo, double width) const noexcept;

  std::shared_ptr<const RadarModel> radar_;
  std::size_t azimuths_ = 0, bins_ = 0;
  double max_range_ = 0, step_ = 0, span_ = 0, period_ = 0;
  double strong_min_ = 0, saturation_ = 0, far_floor_ = 0;

  std::vector<float> mu_;            ///< mean power, azimuths x bins
  std::vector<float> hit_;           ///< first-hit range per azimuth and sub-ray
  std::vector<float> row_peak_;      ///< strongest primary return per azimuth
  std::vector<float> row_peak_bin_;  ///< and its bin
  std::vector<float> ground_law_;    ///< per bin: (r/10)^-exponent * illumination
  GroundModel ground_cached_{};
  bool ground_ready_ = false;
  std::vector<Beam> beams_;
  Beam mid_{};
  double sub_c_[RadarModel::kSubRays]{}, sub_s_[RadarModel::kSubRays]{};  ///< sub-ray rotations
  double move_ = 0, yaw_span_ = 0;

  std::vector<std::uint32_t> seg_ids_, pt_ids_;
  std::vector<SegRef> segs_, ghost_segs_, row_vehicle_segs_;
  std::vector<std::uint32_t> seg_start_, seg_items_, ghost_start_, ghost_items_;
  std::vector<std::pair<long, long>> rows_of_;  ///< bucketing scratch: row interval per segment
  std::vector<std::uint32_t> cursor_;           ///< bucketing scratch: fill position per row
  std::vector<ActiveVehicle> vehicles_;
  std::vector<PointRef> points_;
  std::vector<std::uint32_t> ghost_sources_;  ///< indices into points_
  std::vector<Strong> strong_;
  std::vector<std::uint16_t> index_;
  std::vector<float> counts_;         ///< sampling scratch: mean power of a row in counts
  std::vector<std::uint32_t> tails_;  ///< sampling scratch: cells in the speckle tail
  std::vector<float> speckle_;        ///< correlated speckle of a row, counts
  std::vector<float> field_re_, field_im_;  ///< white field of a row (bins + kernel taps)
  std::vector<float> sum_im_;  ///< imaginary part of the field filtered by the speckle kernel (bins)
  std::vector<std::uint8_t> clipped_;
  RenderStats stats_;
  std::uint64_t noise_seed_key_ = 0;  ///< the current scan's seed (vegetation flicker)
};

}  // namespace bfar::sim
