#include "bfar/io/rigid3.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bfar::io {
namespace {

using Mat = std::array<double, 9>;
using Vec = std::array<double, 3>;

Mat multiply(const Mat& a, const Mat& b) noexcept {
  Mat c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
  return c;
}

Mat transpose(const Mat& a) noexcept {
  return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]};
}

Vec mat_vec(const Mat& a, const Vec& v) noexcept {
  return {a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
          a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}

// Rodrigues: exp of the rotation vector w.
Mat exp_so3(const Vec& w) noexcept {
  const double theta = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const Mat k{0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0};
  const Mat k2 = multiply(k, k);
  // sin(θ)/θ and (1 - cos θ)/θ² with their series near 0.
  const double a = theta < 1e-8 ? 1.0 - theta * theta / 6.0 : std::sin(theta) / theta;
  const double b = theta < 1e-8 ? 0.5 - theta * theta / 24.0 : (1.0 - std::cos(theta)) / (theta * theta);
  Mat r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) r[i] += a * k[i] + b * k2[i];
  return r;
}

// The rotation vector of R (inverse of exp_so3), stable near 0 and near pi.
Vec log_so3(const Mat& r) noexcept {
  const double cos_theta = std::clamp((r[0] + r[4] + r[8] - 1.0) * 0.5, -1.0, 1.0);
  const double theta = std::acos(cos_theta);
  const Vec skew{(r[7] - r[5]) * 0.5, (r[2] - r[6]) * 0.5, (r[3] - r[1]) * 0.5};  // sin θ · axis
  if (theta < 1e-6) return skew;  // θ·axis ≈ sin θ·axis
  if (std::numbers::pi - theta > 1e-4) {
    const double scale = theta / std::sin(theta);
    return {skew[0] * scale, skew[1] * scale, skew[2] * scale};
  }
  // Near pi: axis from the symmetric part, (R + I)/2 = a a^T (+ O(π - θ)).
  Vec axis{std::sqrt(std::max(0.0, (r[0] + 1.0) * 0.5)), std::sqrt(std::max(0.0, (r[4] + 1.0) * 0.5)),
           std::sqrt(std::max(0.0, (r[8] + 1.0) * 0.5))};
  const int big = axis[0] >= axis[1] && axis[0] >= axis[2] ? 0 : (axis[1] >= axis[2] ? 1 : 2);
  for (int j = 0; j < 3; ++j)
    if (j != big) axis[j] = (r[big * 3 + j] + r[j * 3 + big]) * 0.25 / axis[big];
  // Orient the axis like the (tiny) skew part so interpolation turns the short way.
  const double dot = axis[0] * skew[0] + axis[1] * skew[1] + axis[2] * skew[2];
  const double sign = dot < 0.0 ? -1.0 : 1.0;
  const double norm = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  return {sign * theta * axis[0] / norm, sign * theta * axis[1] / norm, sign * theta * axis[2] / norm};
}

}  // namespace

Rigid3 Rigid3::operator*(const Rigid3& b) const noexcept {
  Rigid3 c;
  c.R = multiply(R, b.R);
  const Vec bt = mat_vec(R, b.t);
  c.t = {bt[0] + t[0], bt[1] + t[1], bt[2] + t[2]};
  return c;
}

Rigid3 Rigid3::inverse() const noexcept {
  Rigid3 inv;
  inv.R = transpose(R);
  const Vec rt = mat_vec(inv.R, t);
  inv.t = {-rt[0], -rt[1], -rt[2]};
  return inv;
}

Pose2 project_to_se2(const Rigid3& pose) noexcept {
  return {pose.t[0], pose.t[1], wrap_angle(std::atan2(pose.R[3], pose.R[0]))};
}

Rigid3 lift_to_se3(const Pose2& pose, double z) noexcept {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  Rigid3 out;
  out.R = {c, -s, 0, s, c, 0, 0, 0, 1};
  out.t = {pose.x, pose.y, z};
  return out;
}

Rigid3 from_boreas_pose(double x, double y, double z, double roll, double pitch,
                        double heading) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double ch = std::cos(heading), sh = std::sin(heading);
  const Mat c1{1, 0, 0, 0, cr, sr, 0, -sr, cr};
  const Mat c2{cp, 0, -sp, 0, 1, 0, sp, 0, cp};
  const Mat c3{ch, sh, 0, -sh, ch, 0, 0, 0, 1};
  Rigid3 out;
  out.R = multiply(multiply(c1, c2), c3);
  out.t = {x, y, z};
  return out;
}

double rotation_angle(const Rigid3& pose) noexcept {
  const Vec w = log_so3(pose.R);
  return std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

double orthonormality_error(const Rigid3& pose) noexcept {
  const Mat rrt = multiply(pose.R, transpose(pose.R));
  double worst = 0.0;
  for (int i = 0; i < 9; ++i)
    worst = std::max(worst, std::abs(rrt[i] - ((i % 4 == 0) ? 1.0 : 0.0)));
  return worst;
}

Rigid3 interpolate(const Rigid3& a, const Rigid3& b, double alpha) noexcept {
  const Vec w = log_so3(multiply(transpose(a.R), b.R));
  Rigid3 out;
  out.R = multiply(a.R, exp_so3({alpha * w[0], alpha * w[1], alpha * w[2]}));
  for (int i = 0; i < 3; ++i) out.t[i] = a.t[i] + alpha * (b.t[i] - a.t[i]);
  return out;
}

}  // namespace bfar::io
