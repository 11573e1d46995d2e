// WeightedLoss: a robust loss times a residual weight, w * rho(s), as one
// ceres::LossFunction whose kind, scale and weight can be changed; and
// weighted_rho(), its arithmetic, which the registration applies per
// correspondence in its one function over all correspondences
// (cost_model.hpp).
//
// With s = |r|^2 and a = scale (Huber/Cauchy, a about 0.1, as CFEAR uses):
//   none    rho = s
//   huber   rho = s                      for s <= a^2
//               = 2 a sqrt(s) - a^2      otherwise       (ceres::HuberLoss)
//   cauchy  rho = a^2 log(1 + s / a^2)                   (ceres::CauchyLoss)
// and Evaluate() returns (w rho, w rho', w rho''). The weight scales the
// residual's contribution without moving the loss's knee, like
// ceres::ScaledLoss.
//
// Contract: scale > 0 and weight >= 0 are the caller's to ensure (the
// config is validated). No allocation. Evaluate() is const and thread-safe;
// weighted_rho() is pure.
#pragma once

#include <ceres/loss_function.h>

#include <cmath>

#include "bfar/odometry/config.hpp"

namespace bfar::odometry {

/// (w rho(s), w rho'(s), w rho''(s)) of the loss kKind with scale a =
/// `scale`: the one definition WeightedLoss and the registration's function
/// over all correspondences (cost_model.hpp) both evaluate. Without
/// kCurvature, rho[2] is left alone (the registration, whose losses are all
/// concave, needs only rho and rho': the curvature costs Huber a division).
/// Inline: it runs once per correspondence and evaluation.
template <LossKind kKind, bool kCurvature = true>
inline void weighted_rho_of(double scale, double weight, double s, double rho[3]) noexcept {
  if constexpr (kKind == LossKind::huber) {
    const double b = scale * scale;
    if (s > b) {
      const double r = std::sqrt(s);
      rho[0] = 2.0 * scale * r - b;
      rho[1] = scale / r;
      if constexpr (kCurvature) rho[2] = -rho[1] / (2.0 * s);
    } else {
      rho[0] = s;
      rho[1] = 1.0;
      if constexpr (kCurvature) rho[2] = 0.0;
    }
  } else if constexpr (kKind == LossKind::cauchy) {
    const double b = scale * scale;
    const double c = 1.0 / b;
    const double sum = 1.0 + s * c;
    const double inv = 1.0 / sum;
    rho[0] = b * std::log(sum);
    rho[1] = inv;
    if constexpr (kCurvature) rho[2] = -c * inv * inv;
  } else {
    rho[0] = s;
    rho[1] = 1.0;
    if constexpr (kCurvature) rho[2] = 0.0;
  }
  rho[0] *= weight;
  rho[1] *= weight;
  if constexpr (kCurvature) rho[2] *= weight;
}

/// weighted_rho_of() for the kind known at run time.
inline void weighted_rho(LossKind kind, double scale, double weight, double s,
                         double rho[3]) noexcept {
  switch (kind) {
    case LossKind::huber: weighted_rho_of<LossKind::huber>(scale, weight, s, rho); return;
    case LossKind::cauchy: weighted_rho_of<LossKind::cauchy>(scale, weight, s, rho); return;
    case LossKind::none:
    default: weighted_rho_of<LossKind::none>(scale, weight, s, rho); return;
  }
}

class WeightedLoss final : public ceres::LossFunction {
 public:
  WeightedLoss() = default;
  WeightedLoss(LossKind kind, double scale, double weight) noexcept { set(kind, scale, weight); }
  void set(LossKind kind, double scale, double weight) noexcept {
    kind_ = kind;
    scale_ = scale;
    weight_ = weight;
  }
  void Evaluate(double s, double rho[3]) const override {
    weighted_rho(kind_, scale_, weight_, s, rho);
  }

 private:
  LossKind kind_ = LossKind::none;
  double scale_ = 1.0;
  double weight_ = 1.0;
};

}  // namespace bfar::odometry
