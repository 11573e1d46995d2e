// CostModel: one registration residual (CostKind, config.hpp; its Ceres
// cost in costs.hpp) as the steps of Registration::align use it
// (registration.hpp), so that no step switches on the kind:
//   residual_size()         rows of r_ij: P2L 1, P2P and P2D 2;
//   cost(m, source, target) build: the Ceres cost of correspondence m, the
//                           model's pooled object m set to that pair (which
//                           fields it reads - P2L the target's normal, P2D
//                           its square-root information - is the model's
//                           business);
//   squared_norm(m, x)      evaluate: |r_m(x)|^2 of that object at pose x
//                           (inlier counting; the loss decides what an
//                           inlier is).
// A faster registration that evaluates all correspondences of a keyframe
// (or all of them) in one residual block needs the same three things per
// correspondence, so it changes the build step, not this interface.
//
// Contract: no exceptions but std::bad_alloc. Allocation: the pool grows to
// the largest correspondence count seen, then none. Pointers returned by
// cost() stay valid for the model's lifetime (the object is reset by the
// next cost() call with the same m). Threads: not thread-safe (the pool);
// squared_norm() is const and may run concurrently with other const calls.
#pragma once

#include <ceres/cost_function.h>

#include <cstddef>
#include <memory>

#include "bfar/odometry/config.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

class CostModel {
 public:
  /// The largest residual_size() of any kind.
  static constexpr int kMaxResiduals = 2;

  virtual ~CostModel() = default;

  virtual int residual_size() const noexcept = 0;
  /// Object m of the pool, set to the pair (source in the scan frame,
  /// target in the world frame, as in costs.hpp).
  virtual ceres::CostFunction* cost(std::size_t m, const SurfacePoint& source,
                                    const SurfacePoint& target) = 0;
  /// |r(x)|^2 of object m as last set by cost(m, ...); m must have been set.
  double squared_norm(std::size_t m, const double* x) const;

 protected:
  virtual const ceres::CostFunction& object(std::size_t m) const noexcept = 0;
};

/// The model of `kind` (P2L, P2P or P2D), with an empty pool.
std::unique_ptr<CostModel> make_cost_model(CostKind kind);

}  // namespace bfar::odometry
