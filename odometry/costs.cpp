#include "bfar/odometry/costs.hpp"

namespace bfar::odometry {

namespace {

double* jacobian_of(double** jacobians) noexcept {
  return jacobians != nullptr ? jacobians[0] : nullptr;
}

}  // namespace

bool PointToLineCost::Evaluate(double const* const* parameters, double* residuals,
                               double** jacobians) const {
  const double* x = parameters[0];
  point_to_line(offset(x, PoseRotation(x[2]), p_, q_), n_, residuals, jacobian_of(jacobians));
  return true;
}

bool PointToPointCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const double* x = parameters[0];
  point_to_point(offset(x, PoseRotation(x[2]), p_, q_), residuals, jacobian_of(jacobians));
  return true;
}

bool PointToDistributionCost::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const double* x = parameters[0];
  point_to_distribution(offset(x, PoseRotation(x[2]), p_, q_), u_, residuals,
                        jacobian_of(jacobians));
  return true;
}

}  // namespace bfar::odometry
