#include "bfar/odometry/surface_points.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace bfar::odometry {

namespace {

// Upper-triangular U with U^T U = omega (omega symmetric positive definite):
//   U = [u11 u12; 0 u22], u11 = sqrt(o11), u12 = o12 / u11,
//   u22 = sqrt(o22 - u12^2).
bool upper_cholesky(const Eigen::Matrix2d& omega, Eigen::Matrix2d& u) noexcept {
  const double o11 = omega(0, 0);
  if (!(o11 > 0.0)) return false;
  const double u11 = std::sqrt(o11);
  const double u12 = omega(0, 1) / u11;
  const double rest = omega(1, 1) - u12 * u12;
  if (!(rest > 0.0)) return false;
  u << u11, u12, 0.0, std::sqrt(rest);
  return std::isfinite(u(0, 1)) && std::isfinite(u(1, 1));
}

Eigen::Matrix2d rotation(double yaw) noexcept {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

bool make_surface_point(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance, int count,
                        const Eigen::Vector2d& sensor, double max_condition_number,
                        SurfacePoint& out) noexcept {
  if (!mean.allFinite() || !covariance.allFinite()) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  eigen.computeDirect(covariance);
  const double lambda_min = eigen.eigenvalues()(0);
  const double lambda_max = eigen.eigenvalues()(1);
  if (!(lambda_max > 0.0) || !(lambda_min > 0.0) ||
      lambda_max > max_condition_number * lambda_min) {
    return false;
  }
  Eigen::Vector2d normal = eigen.eigenvectors().col(0);
  if (normal.dot(sensor - mean) < 0.0) normal = -normal;
  // Omega = V diag(1 / lambda) V^T, exact for the decomposition above.
  const Eigen::Matrix2d& v = eigen.eigenvectors();
  const Eigen::Matrix2d omega =
      v * Eigen::Vector2d(1.0 / lambda_min, 1.0 / lambda_max).asDiagonal() * v.transpose();
  Eigen::Matrix2d u;
  if (!upper_cholesky(omega, u)) return false;
  out.mean = mean;
  out.normal = normal.normalized();
  out.covariance = covariance;
  out.sqrt_info = u;
  out.planarity = 1.0 - lambda_min / lambda_max;
  out.count = count;
  return true;
}

SurfacePoint transformed(const SurfacePoint& p, const io::Pose2& pose) noexcept {
  const Eigen::Matrix2d r = rotation(pose.yaw);
  SurfacePoint q = p;
  q.mean = r * p.mean + Eigen::Vector2d(pose.x, pose.y);
  q.normal = r * p.normal;
  q.covariance = r * p.covariance * r.transpose();
  // Omega' = R Omega R^T with Omega = U^T U; refactor so sqrt_info stays upper.
  const Eigen::Matrix2d omega = r * (p.sqrt_info.transpose() * p.sqrt_info) * r.transpose();
  if (!upper_cholesky(omega, q.sqrt_info)) q.sqrt_info = p.sqrt_info * r.transpose();
  return q;
}

void SurfaceExtractor::extract(std::span<const RadarPoint> points, const SurfaceSettings& settings,
                               std::vector<SurfacePoint>& out) {
  out.clear();
  const double side = settings.grid_resolution_m / settings.resample_factor;
  grid_.build(points.size(), side, [&](std::size_t i, double& x, double& y) {
    x = points[i].x;
    y = points[i].y;
  });
  // The points in the grid's cell order, with their weights: each cell's
  // run is contiguous and in input order, the order the sums below always
  // took (through the indices, a random read per point and visit).
  const std::span<const std::uint32_t> order = grid_.indices();
  packed_.resize(order.size());
  const bool weighted = settings.intensity_weighting;
  for (std::size_t u = 0; u < order.size(); ++u) {
    const RadarPoint& p = points[order[u]];
    packed_[u] = {p.x, p.y, weighted ? static_cast<double>(p.intensity) : 1.0};
  }
  const double r2 = settings.grid_resolution_m * settings.grid_resolution_m;
  // A disc of radius r = f * side reaches ceil(f) cells away.
  const auto reach = static_cast<std::int32_t>(std::ceil(settings.resample_factor - 1e-9));
  const Eigen::Vector2d sensor = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < grid_.cells(); ++k) {
    const std::size_t first = grid_.cell_begin(k), last = grid_.cell_begin(k + 1);
    double cx = 0.0, cy = 0.0;
    for (std::size_t u = first; u < last; ++u) {
      cx += packed_[u].x;
      cy += packed_[u].y;
    }
    cx /= static_cast<double>(last - first);
    cy /= static_cast<double>(last - first);
    // Weighted sums about the centroid (shifted for numerical stability).
    // (A weight of 0 for the points outside the disc, instead of the branch,
    // was no faster: every point then lengthens the sums' dependency chains.)
    double w_sum = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    int count = 0;
    const CellCoord centre = grid_.coord(cx, cy);
    for (std::int32_t dy = -reach; dy <= reach; ++dy) {
      for (std::int32_t dx = -reach; dx <= reach; ++dx) {
        const std::int32_t cell = grid_.cell_number(centre.ix + dx, centre.iy + dy);
        if (cell < 0) continue;
        const auto c = static_cast<std::size_t>(cell);
        for (std::size_t u = grid_.cell_begin(c), end = grid_.cell_begin(c + 1); u < end; ++u) {
          const Weighted& p = packed_[u];
          const double ex = p.x - cx, ey = p.y - cy;
          if (ex * ex + ey * ey > r2) continue;
          const double w = p.w;
          ++count;
          w_sum += w;
          sx += w * ex;
          sy += w * ey;
          sxx += w * ex * ex;
          sxy += w * ex * ey;
          syy += w * ey * ey;
        }
      }
    }
    if (count < settings.min_points_per_cell || !(w_sum > 0.0)) continue;
    const double mx = sx / w_sum, my = sy / w_sum;
    Eigen::Matrix2d covariance;
    covariance << sxx / w_sum - mx * mx, sxy / w_sum - mx * my, sxy / w_sum - mx * my,
        syy / w_sum - my * my;
    SurfacePoint sp;
    if (make_surface_point(Eigen::Vector2d(cx + mx, cy + my), covariance, count, sensor,
                           settings.max_condition_number, sp)) {
      out.push_back(sp);
    }
  }
}

}  // namespace bfar::odometry
