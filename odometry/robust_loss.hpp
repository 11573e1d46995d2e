// WeightedLoss: a robust loss times a residual weight, w * rho(s), as one
// ceres::LossFunction whose kind, scale and weight can be changed (so a
// registration keeps a pool of them instead of allocating one per residual).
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
// config is validated). No allocation. Evaluate() is const and thread-safe.
#pragma once

#include <ceres/loss_function.h>

#include "bfar/odometry/config.hpp"

namespace bfar::odometry {

class WeightedLoss final : public ceres::LossFunction {
 public:
  WeightedLoss() = default;
  WeightedLoss(LossKind kind, double scale, double weight) noexcept { set(kind, scale, weight); }
  void set(LossKind kind, double scale, double weight) noexcept {
    kind_ = kind;
    scale_ = scale;
    weight_ = weight;
  }
  void Evaluate(double s, double rho[3]) const override;

 private:
  LossKind kind_ = LossKind::none;
  double scale_ = 1.0;
  double weight_ = 1.0;
};

}  // namespace bfar::odometry
