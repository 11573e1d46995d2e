// CostModel: all correspondences of a registration round as one robust
// least-squares problem on the pose, in the form Ceres' TinySolver takes
// (docs/architecture.md, *Registration*), for the residual of one CostKind
// (config.hpp; the arithmetic in costs.hpp):
//   clear(loss, scale)       build: a new round, the loss applied to each
//                            correspondence;
//   add(source, target, w)   build: correspondence m = size(), which fields
//                            it reads (P2L the target's normal, P2D its
//                            square-root information) being the model's
//                            business;
//   rows(), evaluate(x,f,J)  solve: the rows f, residual_size() per
//                            correspondence in the order added and one
//                            more, and their column-major rows() x 3
//                            Jacobian (see below);
//   normal_equations(x, ne)  solve: what TinySolver reads of the rows and
//                            their Jacobian, J^T J, J^T f and |f|^2, summed
//                            term by term without storing J (see below);
//   squared_norm(x)          solve: |f|^2 alone, for a trial step;
//   start(x)                 solve: the cost at x and whether every plain
//                            residual is finite (which failure a start
//                            that is not finite was);
//   count_within(x, limit2)  evaluate: correspondences with |r_m(x)|^2 <=
//                            limit2 (inlier counting).
//
// The rows are those Ceres assembles for the textbook problem (one
// residual block and one weighted LossFunction per correspondence), bit for
// bit: each plain residual r_m (costs.hpp) and its Jacobian row scaled by
// sqrt(w_m rho'(s_m)), s_m = |r_m|^2, which is Ceres' correction for a loss
// with rho'' <= 0 (internal/ceres/corrector.cc; Triggs et al., "Bundle
// adjustment - a modern synthesis", §4.3). Ceres then takes 0.5 sum w rho(s)
// as the cost, which those rows alone do not add up to; so one last row
// carries the rest, sqrt(sum_m w_m (rho(s_m) - rho'(s_m) s_m)) (>= 0 for the
// concave losses here), with a Jacobian row of zeros. 0.5 |f|^2 is then
// Ceres' cost, J^T f its gradient and J^T J the Gauss-Newton matrix of
// Ceres' own step: the Levenberg-Marquardt model Ceres builds, handed to a
// solver with no loss functions. (The rows' own derivative would not do:
// in Huber's linear tail sqrt(rho) grows like |r|^(1/2), whose Gauss-
// Newton step overshoots to the far side; the correction exists to avoid
// it.) The losses have rho'' <= 0 (robust_loss.hpp); a loss with rho'' > 0
// would need Ceres' curvature term, and a kind not listed concave does not
// compile into the model (cost_model.cpp).
//
// Why one function over all correspondences: with one Ceres residual block
// per correspondence, Ceres spent its time on per-block bookkeeping (4.5 ms
// for 3 parameters and about 2500 rows); with one block and ceres::Solve, on
// its program, evaluator and dense linear algebra (2.5x the evaluation
// itself). TinySolver solves the 3 x 3 normal equations of one function.
//
// Why the normal equations: TinySolver's Levenberg-Marquardt reads the rows
// only through J^T J, J^T f and |f|^2 (its Jacobi scaling through the
// column norms of J, the square roots of diag(J^T J)); so the solver is
// handed the 4 rows of square_root_rows.hpp that have the same three, and
// solves the same steps from them. The rows-long f and J (2 x 3 numbers a
// correspondence, written and then multiplied by Eigen's general matrix
// product) were close to half of a solve's time (44 % of its profile). evaluate() stays the definition the
// tests hold to Ceres' rows; normal_equations() sums the same corrected rows
// (the same arithmetic per correspondence), only in another order than
// J^T J would be: equal to rounding, not bit for bit.
//
// Contract: no exceptions but std::bad_alloc. Allocation: add() grows the
// buffers to the largest round seen, then none. Threads: evaluate(),
// start() and count_within() are const and touch nothing shared.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <memory>

#include "bfar/odometry/config.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

class CostModel {
 public:
  /// The largest residual_size() of any kind.
  static constexpr int kMaxResiduals = 2;

  /// What start() finds at a pose.
  struct Start {
    double cost = 0.0;            ///< 0.5 sum_m w_m rho(|r_m|^2)
    bool residuals_finite = true; ///< every plain residual r_m is finite
  };

  /// J^T J, J^T f and |f|^2 of the rows at a pose (normal_equations()).
  struct NormalEquations {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtf = Eigen::Vector3d::Zero();
    double f2 = 0.0;
  };

  CostModel() = default;
  CostModel(const CostModel&) = delete;
  CostModel& operator=(const CostModel&) = delete;
  virtual ~CostModel() = default;

  virtual int residual_size() const noexcept = 0;
  virtual std::size_t size() const noexcept = 0;
  /// size() * residual_size() + 1: the length of f.
  int rows() const noexcept { return static_cast<int>(size()) * residual_size() + 1; }
  /// Drops the correspondences; `loss` with `scale` applies to the next ones.
  virtual void clear(LossKind loss, double scale) noexcept = 0;
  /// Appends a correspondence: source in the scan frame, target in the world
  /// frame (as in costs.hpp), residual weight w.
  virtual void add(const SurfacePoint& source, const SurfacePoint& target, double weight) = 0;
  /// The rows f (rows()) on the pose x (size 3) and, when jacobian is not
  /// null, their Jacobian as Ceres corrects it, column-major (rows() x 3).
  virtual void evaluate(const double* x, double* f, double* jacobian) const noexcept = 0;
  /// The rows' J^T J, J^T f and |f|^2 on the pose x, without the rows.
  virtual void normal_equations(const double* x, NormalEquations& out) const noexcept = 0;
  /// The rows' |f|^2 on the pose x (normal_equations()' f2, same bits).
  virtual double squared_norm(const double* x) const noexcept = 0;
  virtual Start start(const double* x) const noexcept = 0;
  /// How many correspondences have |r_m(x)|^2 <= limit2 (no loss, no weight).
  virtual std::size_t count_within(const double* x, double limit2) const noexcept = 0;
};

/// The model of `kind` (P2L, P2P or P2D), with no correspondences.
std::unique_ptr<CostModel> make_cost_model(CostKind kind);

}  // namespace bfar::odometry
