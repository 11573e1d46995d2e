#include "bfar/eval/ate.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bfar/eval/trajectory.hpp"
#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

void check(std::span<const io::Pose2> estimate, std::span<const io::Pose2> ground_truth,
           const char* what) {
  check_paired(estimate, ground_truth, what);
  if (estimate.empty()) throw InputError(std::string(what) + ": no poses");
}

}  // namespace

io::Pose2 align_se2(std::span<const io::Pose2> estimate, std::span<const io::Pose2> ground_truth) {
  check(estimate, ground_truth, "align_se2");
  const double n = static_cast<double>(estimate.size());
  double ex = 0, ey = 0, gx = 0, gy = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    ex += estimate[i].x;
    ey += estimate[i].y;
    gx += ground_truth[i].x;
    gy += ground_truth[i].y;
  }
  ex /= n, ey /= n, gx /= n, gy /= n;
  // The 2-D Kabsch solution: maximise Σ g_i · R e_i = cos θ · Σ e·g + sin θ · Σ e×g.
  double dot = 0, cross = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const double ax = estimate[i].x - ex, ay = estimate[i].y - ey;
    const double bx = ground_truth[i].x - gx, by = ground_truth[i].y - gy;
    dot += ax * bx + ay * by;
    cross += ax * by - ay * bx;
  }
  const double theta = std::atan2(cross, dot);
  const double c = std::cos(theta), s = std::sin(theta);
  return {gx - (c * ex - s * ey), gy - (s * ex + c * ey), io::wrap_angle(theta)};
}

AteResult ate_with_alignment(std::span<const io::Pose2> estimate,
                             std::span<const io::Pose2> ground_truth, const io::Pose2& alignment) {
  check(estimate, ground_truth, "ate");
  AteResult out;
  out.frames = estimate.size();
  out.alignment = alignment;
  out.errors_m.reserve(estimate.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    double qx = 0, qy = 0;
    alignment.apply(estimate[i].x, estimate[i].y, qx, qy);
    const double e = std::hypot(qx - ground_truth[i].x, qy - ground_truth[i].y);
    out.errors_m.push_back(e);
    sum += e;
    sum2 += e * e;
    out.max_m = std::max(out.max_m, e);
  }
  const double n = static_cast<double>(out.frames);
  out.mean_m = sum / n;
  out.rmse_m = std::sqrt(sum2 / n);
  return out;
}

AteResult ate_aligned(std::span<const io::Pose2> estimate,
                      std::span<const io::Pose2> ground_truth) {
  return ate_with_alignment(estimate, ground_truth, align_se2(estimate, ground_truth));
}

AteResult ate_unaligned(std::span<const io::Pose2> estimate,
                        std::span<const io::Pose2> ground_truth) {
  check(estimate, ground_truth, "ate_unaligned");
  // A · P_est,0 = P_gt,0: both trajectories start at the same pose.
  return ate_with_alignment(estimate, ground_truth,
                            ground_truth.front() * estimate.front().inverse());
}

}  // namespace bfar::eval
