#include "bfar/odometry/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bfar/odometry/costs.hpp"
#include "bfar/odometry/robust_loss.hpp"

namespace bfar::odometry {
namespace {

// What each kind reads of the pair (costs.hpp: p, q, and n or U) and its
// residual rows.
struct LineKind {
  static constexpr int kRows = 1;
  struct Term {
    Eigen::Vector2d p, q, n;
  };
  static Term term(const SurfacePoint& source, const SurfacePoint& target) noexcept {
    return {source.mean, target.mean, target.normal};
  }
  static void evaluate(const Term& t, const double* x, const PoseRotation& rot, double* r,
                       double* j) noexcept {
    point_to_line(offset(x, rot, t.p, t.q), t.n, r, j);
  }
};

struct PointKind {
  static constexpr int kRows = 2;
  struct Term {
    Eigen::Vector2d p, q;
  };
  static Term term(const SurfacePoint& source, const SurfacePoint& target) noexcept {
    return {source.mean, target.mean};
  }
  static void evaluate(const Term& t, const double* x, const PoseRotation& rot, double* r,
                       double* j) noexcept {
    point_to_point(offset(x, rot, t.p, t.q), r, j);
  }
};

struct DistributionKind {
  static constexpr int kRows = 2;
  struct Term {
    Eigen::Vector2d p, q;
    Eigen::Matrix2d u;
  };
  static Term term(const SurfacePoint& source, const SurfacePoint& target) noexcept {
    return {source.mean, target.mean, target.sqrt_info};
  }
  static void evaluate(const Term& t, const double* x, const PoseRotation& rot, double* r,
                       double* j) noexcept {
    point_to_distribution(offset(x, rot, t.p, t.q), t.u, r, j);
  }
};

// |r|^2, the sum of squares in row order.
template <int kRows>
double squared(const double* r) noexcept {
  double s = r[0] * r[0];
  if constexpr (kRows == 2) s += r[1] * r[1];
  return s;
}

// Ceres' correction of one block's rows for its loss (corrector.cc;
// Triggs et al. eq. 10-11). The losses here (none, Huber, Cauchy, times
// w >= 0) have rho'' <= 0 everywhere, where Ceres scales the Jacobian and
// then the residual rows by sqrt(rho'), the order and arithmetic below.
// Its curvature branch (rho'' > 0 and s > 0) is not reached by them; a
// loss that reaches it makes the rows NaN rather than be approximated.
// j may be null.
template <int kRows>
void scale_rows(double rho1, double* r, double* j) noexcept {
  const double sqrt_rho1 = std::sqrt(rho1);
  if (j != nullptr) {
    for (int k = 0; k < kRows * 3; ++k) j[k] *= sqrt_rho1;
  }
  for (int k = 0; k < kRows; ++k) r[k] *= sqrt_rho1;
}

template <int kRows>
void correct(double s, const double rho[3], double* r, double* j) noexcept {
  if (s != 0.0 && rho[2] > 0.0) {
    r[0] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  scale_rows<kRows>(rho[1], r, j);
}

// The losses whose rho'' <= 0 is known (for w >= 0), so that their rows can
// be corrected without it (FoldedCostModel::concave_row()); a kind added
// to LossKind is not one until it is listed here.
constexpr bool concave(LossKind kind) noexcept {
  return kind == LossKind::none || kind == LossKind::huber || kind == LossKind::cauchy;
}

template <class Kind>
class FoldedCostModel final : public CostModel {
  static constexpr int kRows = Kind::kRows;
  static_assert(kRows <= kMaxResiduals);

 public:
  int residual_size() const noexcept override { return kRows; }
  std::size_t size() const noexcept override { return terms_.size(); }

  void clear(LossKind loss, double scale) noexcept override {
    loss_kind_ = loss;
    loss_scale_ = scale;
    terms_.clear();
    weights_.clear();
  }

  void add(const SurfacePoint& source, const SurfacePoint& target, double weight) override {
    terms_.push_back(Kind::term(source, target));
    weights_.push_back(weight);
  }

  void evaluate(const double* x, double* f, double* jacobian) const noexcept override {
    const PoseRotation rot(x[2]);
    const std::size_t n = terms_.size() * kRows + 1;  // column stride of the Jacobian
    double rest = 0.0;  // sum_m w rho(s_m) - w rho'(s_m) s_m
    for (std::size_t m = 0; m < terms_.size(); ++m) {
      double* r = f + m * kRows;
      double j[kRows * 3];
      rest += corrected_row(m, x, rot, r, jacobian != nullptr ? j : nullptr);
      if (jacobian == nullptr) continue;
      for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < kRows; ++row) jacobian[c * n + m * kRows + row] = j[row * 3 + c];
      }
    }
    // Rounding can leave the rest a hair below 0 where it is 0 or tiny
    // (residuals in or near the loss's quadratic region); NaN stays NaN.
    f[n - 1] = std::sqrt(std::max(rest, 0.0));
    if (jacobian != nullptr) {
      for (int c = 0; c < 3; ++c) jacobian[c * n + n - 1] = 0.0;
    }
  }

  // The rows of evaluate(), one correspondence at a time, summed into the
  // upper triangle of J^T J, J^T f and |f|^2 in correspondence order; the
  // last row (the rest) adds only to |f|^2: its Jacobian row is zero. The
  // loss is a template argument, so the per-row switch and Huber's
  // curvature division are gone (same rows: concave_row()).
  void normal_equations(const double* x, NormalEquations& out) const noexcept override {
    switch (loss_kind_) {
      case LossKind::huber: return sum_normal_equations<LossKind::huber>(x, out);
      case LossKind::cauchy: return sum_normal_equations<LossKind::cauchy>(x, out);
      case LossKind::none:
      default: return sum_normal_equations<LossKind::none>(x, out);
    }
  }

  double squared_norm(const double* x) const noexcept override {
    switch (loss_kind_) {
      case LossKind::huber: return sum_squared_norm<LossKind::huber>(x);
      case LossKind::cauchy: return sum_squared_norm<LossKind::cauchy>(x);
      case LossKind::none:
      default: return sum_squared_norm<LossKind::none>(x);
    }
  }

  Start start(const double* x) const noexcept override {
    const PoseRotation rot(x[2]);
    Start out;
    double sum = 0.0;
    for (std::size_t m = 0; m < terms_.size(); ++m) {
      double r[kRows];
      Kind::evaluate(terms_[m], x, rot, r, nullptr);
      const double s = squared<kRows>(r);
      out.residuals_finite = out.residuals_finite && std::isfinite(s);
      double rho[3];
      weighted_rho(loss_kind_, loss_scale_, weights_[m], s, rho);
      sum += rho[0];
    }
    out.cost = 0.5 * sum;
    return out;
  }

  std::size_t count_within(const double* x, double limit2) const noexcept override {
    const PoseRotation rot(x[2]);
    std::size_t n = 0;
    for (const auto& term : terms_) {
      double r[kRows];
      Kind::evaluate(term, x, rot, r, nullptr);
      if (squared<kRows>(r) <= limit2) ++n;
    }
    return n;
  }

 private:
  template <LossKind kLoss>
  void sum_normal_equations(const double* x, NormalEquations& out) const noexcept {
    const PoseRotation rot(x[2]);
    double h00 = 0.0, h01 = 0.0, h02 = 0.0, h11 = 0.0, h12 = 0.0, h22 = 0.0;
    double g0 = 0.0, g1 = 0.0, g2 = 0.0, f2 = 0.0, rest = 0.0;
    for (std::size_t m = 0; m < terms_.size(); ++m) {
      double r[kRows];
      double j[kRows * 3];
      rest += concave_row<kLoss>(m, x, rot, r, j);
      for (int row = 0; row < kRows; ++row) {
        const double* jr = j + 3 * row;
        h00 += jr[0] * jr[0];
        h01 += jr[0] * jr[1];
        h02 += jr[0] * jr[2];
        h11 += jr[1] * jr[1];
        h12 += jr[1] * jr[2];
        h22 += jr[2] * jr[2];
        g0 += jr[0] * r[row];
        g1 += jr[1] * r[row];
        g2 += jr[2] * r[row];
        f2 += r[row] * r[row];
      }
    }
    out.jtj << h00, h01, h02, h01, h11, h12, h02, h12, h22;
    out.jtf << g0, g1, g2;
    out.f2 = f2 + std::max(rest, 0.0);  // NaN stays NaN (std::max keeps its first)
  }

  template <LossKind kLoss>
  double sum_squared_norm(const double* x) const noexcept {
    const PoseRotation rot(x[2]);
    double f2 = 0.0, rest = 0.0;
    for (std::size_t m = 0; m < terms_.size(); ++m) {
      double r[kRows];
      rest += concave_row<kLoss>(m, x, rot, r, nullptr);
      for (int row = 0; row < kRows; ++row) f2 += r[row] * r[row];
    }
    return f2 + std::max(rest, 0.0);
  }

  // corrected_row() for a loss known to be concave: the same rho, rho' and
  // scaling, without rho'' (never > 0 for it).
  template <LossKind kLoss>
  double concave_row(std::size_t m, const double* x, const PoseRotation& rot, double* r,
                     double* j) const noexcept {
    static_assert(concave(kLoss));
    Kind::evaluate(terms_[m], x, rot, r, j);
    const double s = squared<kRows>(r);
    double rho[3];
    weighted_rho_of<kLoss, false>(loss_scale_, weights_[m], s, rho);
    scale_rows<kRows>(rho[1], r, j);
    return rho[0] - rho[1] * s;
  }

  // Correspondence m's rows r and Jacobian rows j (may be null) at x, as
  // Ceres corrects them for the loss; returns its share of the last row's
  // rest, w rho(s) - w rho'(s) s.
  double corrected_row(std::size_t m, const double* x, const PoseRotation& rot, double* r,
                       double* j) const noexcept {
    Kind::evaluate(terms_[m], x, rot, r, j);
    const double s = squared<kRows>(r);
    double rho[3];
    weighted_rho(loss_kind_, loss_scale_, weights_[m], s, rho);
    correct<kRows>(s, rho, r, j);
    return rho[0] - rho[1] * s;
  }

  LossKind loss_kind_ = LossKind::none;
  double loss_scale_ = 1.0;
  std::vector<typename Kind::Term> terms_;
  std::vector<double> weights_;
};

}  // namespace

std::unique_ptr<CostModel> make_cost_model(CostKind kind) {
  switch (kind) {
    case CostKind::p2l: return std::make_unique<FoldedCostModel<LineKind>>();
    case CostKind::p2p: return std::make_unique<FoldedCostModel<PointKind>>();
    case CostKind::p2d: return std::make_unique<FoldedCostModel<DistributionKind>>();
  }
  return std::make_unique<FoldedCostModel<PointKind>>();
}

}  // namespace bfar::odometry
