#include "bfar/eval/rpe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "bfar/eval/trajectory.hpp"
#include "bfar/core/error.hpp"

namespace bfar::eval {

std::optional<RpeResult> rpe(std::span<const io::Pose2> estimate,
                             std::span<const io::Pose2> ground_truth, std::size_t delta) {
  if (delta == 0) throw ConfigError("delta", "0", "must be at least 1 frame");
  check_paired(estimate, ground_truth, "rpe");
  if (estimate.size() <= delta) return std::nullopt;

  RpeResult out;
  out.delta = delta;
  out.pairs = estimate.size() - delta;
  out.trans_m.reserve(out.pairs);
  out.rot_deg.reserve(out.pairs);
  out.motion_m.reserve(out.pairs);
  double t = 0, t2 = 0, r = 0, r2 = 0, pct = 0;
  std::size_t moved = 0;
  for (std::size_t i = delta; i < estimate.size(); ++i) {
    const io::Pose2 truth = io::between(ground_truth[i - delta], ground_truth[i]);
    const io::Pose2 e = io::between(estimate[i - delta], estimate[i]).inverse() * truth;
    const double te = e.translation_norm();
    const double re = std::abs(io::wrap_angle(e.yaw)) * 180.0 / std::numbers::pi;
    out.trans_m.push_back(te);
    out.rot_deg.push_back(re);
    out.motion_m.push_back(truth.translation_norm());
    t += te, t2 += te * te, r += re, r2 += re * re;
    out.trans_max_m = std::max(out.trans_max_m, te);
    out.rot_max_deg = std::max(out.rot_max_deg, re);
    if (out.motion_m.back() >= RpeResult::kMinMotionM) {
      const double p = 100.0 * te / out.motion_m.back();
      pct += p;
      out.trans_max_pct = std::max(out.trans_max_pct, p);
      ++moved;
    }
  }
  out.trans_mean_pct = moved > 0 ? pct / static_cast<double>(moved) : std::nan("");
  if (moved == 0) out.trans_max_pct = std::nan("");
  const double n = static_cast<double>(out.pairs);
  out.trans_mean_m = t / n;
  out.trans_rmse_m = std::sqrt(t2 / n);
  out.rot_mean_deg = r / n;
  out.rot_rmse_deg = std::sqrt(r2 / n);
  return out;
}

}  // namespace bfar::eval
