#include "bfar/odometry/cost_model.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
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

// The losses whose rho'' <= 0 is known (for w >= 0), where Ceres' correction
// of a block's rows (corrector.cc; Triggs et al. eq. 10-11) scales the
// Jacobian and then the residual rows by sqrt(rho'): its curvature branch
// (rho'' > 0 and s > 0) is never reached, so rho'' is not computed. A kind
// added to LossKind does not compile into the model (corrected_row()) until
// it is listed here, rather than be approximated.
constexpr bool concave(LossKind kind) noexcept {
  return kind == LossKind::none || kind == LossKind::huber || kind == LossKind::cauchy;
}

// That scaling, in Ceres' order and arithmetic; j may be null.
template <int kRows>
void scale_rows(double rho1, double* r, double* j) noexcept {
  const double sqrt_rho1 = std::sqrt(rho1);
  if (j != nullptr) {
    for (int k = 0; k < kRows * 3; ++k) j[k] *= sqrt_rho1;
  }
  for (int k = 0; k < kRows; ++k) r[k] *= sqrt_rho1;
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
    with_loss([&](auto loss) { fill_rows<decltype(loss)::value>(x, f, jacobian); });
  }

  // The rows of evaluate(), one correspondence at a time, summed into the
  // upper triangle of J^T J, J^T f and |f|^2 in correspondence order; the
  // last row (the rest) adds only to |f|^2: its Jacobian row is zero.
  void normal_equations(const double* x, NormalEquations& out) const noexcept override {
    with_loss([&](auto loss) { sum_normal_equations<decltype(loss)::value>(x, out); });
  }

  double squared_norm(const double* x) const noexcept override {
    return with_loss([&](auto loss) { return sum_squared_norm<decltype(loss)::value>(x); });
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
  // f(std::integral_constant<LossKind, kind>) for this model's loss: the
  // loss is a template argument of the loops, so the per-row switch and
  // Huber's curvature division stay out of them.
  template <class F>
  decltype(auto) with_loss(F&& f) const noexcept {
    switch (loss_kind_) {
      case LossKind::huber: return f(std::integral_constant<LossKind, LossKind::huber>{});
      case LossKind::cauchy: return f(std::integral_constant<LossKind, LossKind::cauchy>{});
      case LossKind::none:
      default: return f(std::integral_constant<LossKind, LossKind::none>{});
    }
  }

  template <LossKind kLoss>
  void fill_rows(const double* x, double* f, double* jacobian) const noexcept {
    const PoseRotation rot(x[2]);
    const std::size_t n = terms_.size() * kRows + 1;  // column stride of the Jacobian
    double rest = 0.0;  // sum_m w rho(s_m) - w rho'(s_m) s_m
    for (std::size_t m = 0; m < terms_.size(); ++m) {
      double* r = f + m * kRows;
      double j[kRows * 3];
      rest += corrected_row<kLoss>(m, x, rot, r, jacobian != nullptr ? j : nullptr);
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

  template <LossKind kLoss>
  void sum_normal_equations(const double* x, NormalEquations& out) const noexcept {
    const PoseRotation rot(x[2]);
    double h00 = 0.0, h01 = 0.0, h02 = 0.0, h11 = 0.0, h12 = 0.0, h22 = 0.0;
    double g0 = 0.0, g1 = 0.0, g2 = 0.0, f2 = 0.0, rest = 0.0;
    for (std::size_t m = 0; m < terms_.size(); ++m) {
      double r[kRows];
      double j[kRows * 3];
      rest += corrected_row<kLoss>(m, x, rot, r, j);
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
      rest += corrected_row<kLoss>(m, x, rot, r, nullptr);
      for (int row = 0; row < kRows; ++row) f2 += r[row] * r[row];
    }
    return f2 + std::max(rest, 0.0);
  }

  // Correspondence m's rows r and Jacobian rows j (may be null) at x, as
  // Ceres corrects them for the loss; returns its share of the last row's
  // rest, w rho(s) - w rho'(s) s.
  template <LossKind kLoss>
  double corrected_row(std::size_t m, const double* x, const PoseRotation& rot, double* r,
                       double* j) const noexcept {
    static_assert(concave(kLoss));
    Kind::evaluate(terms_[m], x, rot, r, j);
    const double s = squared<kRows>(r);
    double rho[3];
    weighted_rho_of<kLoss, false>(loss_scale_, weights_[m], s, rho);
    scale_rows<kRows>(rho[1], r, j);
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
