// CostModel: all correspondences of a registration round as ONE Ceres
// residual block on the pose (docs/architecture.md, *Registration*), for the
// residual of one CostKind (config.hpp; the arithmetic in costs.hpp):
//   clear(loss, scale)       build: a new round, the loss applied to each
//                            correspondence;
//   add(source, target, w)   build: correspondence m = size(), which fields
//                            it reads (P2L the target's normal, P2D its
//                            square-root information) being the model's
//                            business;
//   cost(), loss()           solve: the residual block, residual_size() rows
//                            per correspondence in the order added;
//   count_within(x, limit2)  evaluate: correspondences with |r_m(x)|^2 <=
//                            limit2 (inlier counting).
//
// Why one block, and why it is the same problem: with one block per
// correspondence Ceres spent its time on per-block bookkeeping (4.5 ms for
// 3 parameters and about 2500 rows). The block's cost function evaluates
// every correspondence with analytic Jacobians and applies the weighted
// robust loss to each exactly as Ceres applies a LossFunction to a block
// (Ceres' internal/ceres/residual_block.cc and corrector.cc: rho of the squared
// norm, the residual and Jacobian rows corrected with Triggs et al.'s
// equations, "Bundle adjustment - a modern synthesis", §4.3), so the
// residual vector and Jacobian Ceres assembles are, bit for bit, those it
// assembled from one block per correspondence. Ceres defines a block's cost
// as 0.5 rho(|r|^2) of the whole block, which per-correspondence losses are
// not; so the block's LossFunction reports the sum of w_m rho(s_m) that the
// cost function computed in the same Evaluate (Ceres calls the loss right
// after the cost function), with rho' = 1 and rho'' = 0, which makes Ceres'
// own correction the identity (multiplication by sqrt(1) = 1). The cost
// Ceres sees is then 0.5 sum w_m rho(s_m) in the same order as before (0.5
// times a sum equals the sum of halves exactly). Only the gradient Ceres
// accumulates per block is summed in another order; the trust-region step
// does not use it (only the 1e-10 gradient tolerance does).
//
// The losses have rho'' <= 0 (robust_loss.hpp), so the correction is the
// scaling of the rows by sqrt(rho'); a loss with rho'' > 0 would need
// Ceres' curvature term and makes the evaluation fail instead (NaN
// residuals: the solve reports FAILURE).
//
// Contract: no exceptions but std::bad_alloc. Allocation: add() grows the
// buffers to the largest round seen, then none. Threads: not thread-safe
// (the block's Evaluate hands its sum to the loss through the model; Ceres
// runs it with one thread); count_within() is const.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <cstddef>
#include <memory>

#include "bfar/odometry/config.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

class CostModel {
 public:
  /// The largest residual_size() of any kind.
  static constexpr int kMaxResiduals = 2;

  CostModel() = default;
  CostModel(const CostModel&) = delete;
  CostModel& operator=(const CostModel&) = delete;
  virtual ~CostModel() = default;

  virtual int residual_size() const noexcept = 0;
  virtual std::size_t size() const noexcept = 0;
  /// Drops the correspondences; `loss` with `scale` applies to the next ones.
  virtual void clear(LossKind loss, double scale) noexcept = 0;
  /// Appends a correspondence: source in the scan frame, target in the world
  /// frame (as in costs.hpp), residual weight w.
  virtual void add(const SurfacePoint& source, const SurfacePoint& target, double weight) = 0;
  /// The residual block of all correspondences on the pose x (size 3).
  virtual ceres::CostFunction& cost() noexcept = 0;
  ceres::LossFunction& loss() noexcept { return loss_; }
  /// How many correspondences have |r_m(x)|^2 <= limit2 (no loss, no weight).
  virtual std::size_t count_within(const double* x, double limit2) const noexcept = 0;

 protected:
  /// Set by the block's Evaluate: sum_m w_m rho(s_m).
  mutable double rho_sum_ = 0.0;

 private:
  // The block's loss (see the file comment).
  class ReportedLoss final : public ceres::LossFunction {
   public:
    explicit ReportedLoss(const double* sum) noexcept : sum_(sum) {}
    void Evaluate(double /*s*/, double rho[3]) const override {
      rho[0] = *sum_;
      rho[1] = 1.0;
      rho[2] = 0.0;
    }

   private:
    const double* sum_;
  };
  ReportedLoss loss_{&rho_sum_};
};

/// The model of `kind` (P2L, P2P or P2D), with no correspondences.
std::unique_ptr<CostModel> make_cost_model(CostKind kind);

}  // namespace bfar::odometry
