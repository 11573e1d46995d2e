// Oriented surface points (CFEAR §III-C; docs/architecture.md, *Data flow*).
//
// The points are sampled on a grid of side r / f: for every occupied cell,
// its centroid c. All points within radius r of c form the neighbourhood;
// with at least `min_points_per_cell` of them, the weighted mean and
// covariance
//   mu = sum w_k p_k / W,   Sigma = sum w_k (p_k - mu)(p_k - mu)^T / W,
//   W = sum w_k,  w_k = intensity (intensity_weighting) or 1,
// define one surface point. Its normal is the eigenvector of Sigma's smaller
// eigenvalue, oriented towards the sensor (n . (o - mu) >= 0, o the scan
// origin) so that the two faces of a thin wall do not match. A
// neighbourhood is rejected as ill-conditioned when lambda_max <= 0,
// lambda_max / lambda_min > max_condition_number, its weights sum to <= 0
// or anything is non-finite.
//
// Each surface point carries what the costs need: the square-root
// information sqrt_info = U, the UPPER Cholesky factor of the information
// Omega = Sigma^-1 = U^T U, so that |U d|^2 = d^T Omega d (the Mahalanobis
// distance). (The lower factor L of Omega = L L^T gives |L d|^2 =
// d^T L^T L d, which is not d^T Omega d for an anisotropic Sigma — the bug
// of the public CFEAR code.) Planarity P = 1 - lambda_min / lambda_max.
//
// Contract: deterministic (cells in the order of their first point, sums
// in point order). No errors: points are finite by construction upstream.
// Allocation: none once the extractor and `out` have seen as many points.
// Threads: a SurfaceExtractor is not thread-safe; transformed() is pure.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "bfar/io/pose2.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/features.hpp"
#include "bfar/odometry/spatial_hash.hpp"

namespace bfar::odometry {

struct SurfacePoint {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  ///< unit, towards the sensor
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d sqrt_info = Eigen::Matrix2d::Identity();  ///< upper U, U^T U = Sigma^-1
  double planarity = 0.0;  ///< 1 - lambda_min / lambda_max, in [0, 1)
  int count = 0;           ///< points in the neighbourhood
};

/// Builds the surface point of the given covariance statistics (helper
/// shared with the transform): eigen-decomposition, normal towards
/// `sensor`, information factor. Returns false when ill-conditioned.
bool make_surface_point(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance, int count,
                        const Eigen::Vector2d& sensor, double max_condition_number,
                        SurfacePoint& out) noexcept;

/// `p` moved by `pose` (T_{A<-B}, p in B): mean R mu + t, normal R n,
/// covariance R Sigma R^T, and a fresh upper factor of R Omega R^T.
SurfacePoint transformed(const SurfacePoint& p, const io::Pose2& pose) noexcept;

class SurfaceExtractor {
 public:
  /// Surface points of `points` (scan frame, sensor at the origin) into `out`.
  void extract(std::span<const RadarPoint> points, const SurfaceSettings& settings,
               std::vector<SurfacePoint>& out);

 private:
  struct Weighted {
    double x, y, w;
  };
  SpatialHash grid_;
  std::vector<Weighted> packed_;  // the points in grid_'s cell order
};

}  // namespace bfar::odometry
