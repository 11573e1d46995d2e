#include "bfar/eval/grid/fingerprint.hpp"

#include <cstdint>
#include <sstream>

#include "bfar/core/error.hpp"
#include "bfar/core/fnv1a.hpp"

namespace bfar::eval {
namespace {

// key=value lines; numbers in the shortest round-trip text so that two
// configs differing in the last bit of a double get different texts.
class Lines {
 public:
  void add(std::string_view key, std::string_view value) {
    out_ << key << '=' << value << '\n';
  }
  // Without it a string literal would pick the bool overload.
  void add(std::string_view key, const char* value) { add(key, std::string_view(value)); }
  void add(std::string_view key, double value) { add(key, number_text(value)); }
  void add(std::string_view key, int value) { add(key, std::to_string(value)); }
  void add(std::string_view key, std::size_t value) { add(key, std::to_string(value)); }
  void add(std::string_view key, std::int64_t value) { add(key, std::to_string(value)); }
  void add(std::string_view key, bool value) { add(key, std::string_view(value ? "1" : "0")); }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void add_detector(Lines& l, const DetectorConfig& d) {
  l.add("detector.kind", to_string(d.detector));
  l.add("detector.estimator", to_string(d.estimator));
  l.add("detector.train", d.train);
  l.add("detector.guard", d.guard);
  l.add("detector.min_train_cells", d.resolved_min_train_cells());
  l.add("detector.rank", d.resolved_rank());
  l.add("detector.trim_lo", d.trim_lo);
  l.add("detector.trim_hi", d.trim_hi);
  l.add("detector.domain", to_string(d.domain));
  l.add("detector.min_range_m", d.min_range_m);
  l.add("detector.max_range_m", d.max_range_m);
  l.add("detector.k", d.k);
  l.add("detector.z_min", d.z_min);
}

void add_odometry(Lines& l, const odometry::OdometryConfig& c) {
  l.add("odometry.min_range_m", c.features.min_range_m);
  l.add("odometry.max_range_m", c.features.max_range_m);
  l.add("odometry.reverse_sweep", c.features.reverse_sweep);
  l.add("odometry.motion_compensation", c.features.motion_compensation);
  l.add("odometry.grid_resolution_m", c.surface.grid_resolution_m);
  l.add("odometry.resample_factor", c.surface.resample_factor);
  // Only when keyframes get points of their own: a factor of 0 or f runs as
  // the grids stored before the field existed did, and keeps their fingerprint.
  if (odometry::keyframes_resampled(c.surface))
    l.add("odometry.keyframe_resample_factor", c.surface.keyframe_resample_factor);
  l.add("odometry.min_points_per_cell", c.surface.min_points_per_cell);
  l.add("odometry.intensity_weighting", c.surface.intensity_weighting);
  l.add("odometry.max_condition_number", c.surface.max_condition_number);
  l.add("odometry.cost", odometry::to_string(c.registration.cost));
  l.add("odometry.loss", odometry::to_string(c.registration.loss));
  l.add("odometry.loss_scale", c.registration.loss_scale);
  l.add("odometry.weighting", odometry::to_string(c.registration.weighting));
  l.add("odometry.association_distance_m", c.registration.association_distance_m);
  l.add("odometry.coarse_association_factor", c.registration.coarse_association_factor);
  l.add("odometry.normal_angle_gate_deg", c.registration.normal_angle_gate_deg);
  l.add("odometry.max_rounds", c.registration.max_rounds);
  l.add("odometry.max_iterations", c.registration.max_iterations);
  l.add("odometry.solver_function_tolerance", c.registration.solver_function_tolerance);
  l.add("odometry.round_tolerance_m", c.registration.round_tolerance_m);
  l.add("odometry.round_tolerance_rad", c.registration.round_tolerance_rad);
  l.add("odometry.min_surface_points", c.registration.min_surface_points);
  l.add("odometry.min_correspondences", c.registration.min_correspondences);
  l.add("odometry.window_size", c.keyframes.window_size);
  l.add("odometry.keyframe_distance_m", c.keyframes.keyframe_distance_m);
  l.add("odometry.keyframe_angle_deg", c.keyframes.keyframe_angle_deg);
}

void add_evaluation(Lines& l, const EvaluationConfig& e) {
  std::string lengths;
  for (double v : e.drift.lengths_m) lengths += (lengths.empty() ? "" : ",") + number_text(v);
  l.add("evaluation.lengths_m", lengths);
  l.add("evaluation.step", e.drift.step);
  l.add("evaluation.max_time_difference_us", e.association.max_time_difference_us);
  l.add("evaluation.rpe_delta", e.rpe_delta);
}

void add_sequence(Lines& l, const io::Sequence& s, std::size_t end) {
  const auto& p = s.preset();
  l.add("sequence.name", s.root().filename().string());
  l.add("sequence.format", io::to_string(s.format()));
  l.add("sequence.preset", p.name);
  l.add("sequence.resolution_m", p.resolution_m);
  l.add("sequence.range_offset_m", p.range_offset_m);
  l.add("sequence.sweep", p.sweep == io::SweepDirection::encoder ? "encoder" : "negated");
  l.add("sequence.azimuths", p.azimuths);
  l.add("sequence.bins", p.bins);
  l.add("sequence.scans", end);
  if (end > 0) {
    l.add("sequence.first_stamp_us", s.stamp_us(0));
    l.add("sequence.last_stamp_us", s.stamp_us(end - 1));
  }
  l.add("sequence.gt_pairs", s.gt_pairs_matched());
}

}  // namespace

std::string fingerprint_text(const odometry::OdometryConfig& odometry,
                             const DetectorConfig& detector, const EvaluationConfig& evaluation,
                             const io::Sequence& sequence, std::size_t end) {
  Lines l;
  l.add("version", kGridFingerprintVersion);
  add_detector(l, detector);
  add_odometry(l, odometry);
  add_evaluation(l, evaluation);
  add_sequence(l, sequence, end);
  return l.str();
}

std::string fingerprint_of(std::string_view text) {
  Fnv1a h;
  h.add(text);
  return h.hex();
}

}  // namespace bfar::eval
