// Threshold math (threshold_math.hpp): Pfa, Pd and the scale for a wanted
// Pfa upper bound, for every estimator.
//
// Equation numbers are those of the paper (/work/shared/paper/bfar-paper.tex,
// §III; counted from the source: eqnarray numbers every row).
//
// 1. Pfa as a moment generating function (paper eqs. (5)-(9), (15), (16)).
//    Under H0 the CUT X is exponential of mean mu and independent of the
//    training cells, and T = aZ + b >= 0, so
//        P(X > T | Z) = exp(-(aZ + b)/mu),
//        Pfa = E[exp(-aZ/mu)] exp(-b/mu) = M(a) exp(-b/mu)               (9), (16)
//    Z is homogeneous of degree 1 in the cells (mean, max/min of means,
//    order statistic, trimmed mean), so Z = mu Z1 with Z1 the same
//    estimator on unit-mean cells, and M(a) = E[exp(-a Z1)] is free of mu:
//    Pfa_ub(a) = M(a) (15). The paper's density exp(-x/(2 lambda))/(2 lambda)
//    has mean 2 mu, hence its exp(-b/(2 mu)); our mu is the mean power.
//    b >= 0 is required: for aZ + b < 0 the CUT exceeds T surely and the
//    product form no longer holds.
// 2. Pd (paper eqs. (17)-(18)). Under H1 (Swerling I) X is exponential of
//    mean mu(1+S): Pd = E[exp(-(a mu Z1 + b)/(mu(1+S)))]
//                     = M(a/(1+S)) exp(-b/(mu(1+S))).
//    With S = 0 this is the same expression as Pfa, evaluated identically.
//
// M(t) = E[exp(-t Z1)] in the mean convention, for n = left + right cells
// (all W below are i.i.d. exp(1)):
//
// CA (paper eqs. (10)-(12); Gandhi & Kassam 1988). Z1 = mean of n cells ~
//    Gamma(n, rate n): M(t) = (1 + t/n)^(-n). The paper's Z is the sum
//    (Gamma(n, 1)), so its (1 + a)^(-2N) is ours with a_mean = n a_sum.
//    Inverse: a = n (P^(-1/n) - 1) = n expm1(-log(P)/n).
//
// GO / SO (Hansen & Sawyers 1980 for GO, Weiss 1982 for SO; Gandhi & Kassam
//    1988). One-sided means Y1 ~ Gamma(m1, rate c1 = m1), Y2 ~ Gamma(m2,
//    rate c2 = m2). With the Poisson form of the Gamma survival function,
//    P(Y2 > y) = sum_{k<m2} exp(-c2 y) (c2 y)^k / k!, term-wise integration gives
//        E[e^{-tY1} 1{Y1<Y2}] = sum_{k=0}^{m2-1} C(m1-1+k, k) c1^m1 c2^k / s^(m1+k),
//    s = c1 + c2 + t. Factor out A = (c1/(c1+t))^m1 = E[e^{-tY1}]: the rest is
//    the negative-binomial CDF P(K <= m2-1), K the failures (prob. r1 = c2/s)
//    before the m1-th success (prob. q1 = (c1+t)/s), i.e. the probability of
//    at least m1 successes in N = m1+m2-1 trials:
//        E[e^{-tY1} 1{Y1<Y2}] = A P(Bin(N, q1) >= m1),
//        E[e^{-tY1} 1{Y1>Y2}] = A - that = A P(Bin(N, r1) >= m2),
//    and symmetrically for Y2 with B = (c2/(c2+t))^m2, q2 = (c2+t)/s,
//    r2 = c1/s. Then
//        M_SO = A P(Bin(N, q1) >= m1) + B P(Bin(N, q2) >= m2),
//        M_GO = A P(Bin(N, r1) >= m2) + B P(Bin(N, r2) >= m1)
//             ( = A + B - M_SO, the textbook form, which cancels
//               catastrophically when M_GO << A, B: not used).
//    Each tail is a finite sum of positive binomial terms, summed in log
//    space around the mode; the terms use Loader's saddle-point form
//    (stirlerr/bd0, Loader 2000, as in R's dbinom), accurate to a few ulp
//    even for N ~ 2047 where lgamma differences lose ~1e-12. Equal halves
//    m1 = m2 = m in the sum convention (T = a_sum) reduce to the classic
//        Pfa_SO = 2 sum_{k<m} C(m-1+k, k) (2+T)^-(m+k),
//        Pfa_GO = 2 (1+T)^-m - Pfa_SO.
//    A side with no cell: Z is the other side's mean (CA over it).
//
// OS(k) (Rohling 1983). Renyi: X_(k) = sum_{i=1}^{k} W_i/(n-i+1), so
//    M(t) = prod_{i=0}^{k-1} (n-i)/(n-i+t). Z is the order statistic itself.
//
// TM(lo, hi) (Gandhi & Kassam 1988). K = n-lo-hi kept cells; by Renyi the
//    kept sum is Z_s = sum_{j=lo+1}^{n-hi} X_(j) = sum_{i=1}^{n-hi} c_i W_i with
//    c_i = K/(n-i+1) for i <= lo+1 and (n-hi-i+1)/(n-i+1) for i >= lo+2, so
//    M(t) = M_sum(t/K) = prod_i (1 + t c_i/K)^(-1). lo = hi = 0 gives CA;
//    lo = k-1, hi = n-k gives OS(k) (the same terms, in the same order).
//
// Inverse. log M is strictly decreasing (d/dt log M = -E_t[Z1] < 0 under the
//    exponentially tilted law) and M(t) -> 0 as t -> inf for every estimator
//    (CA ~ (n/t)^n; OS <= n/(n+t); TM <= 1/(1+t/n), its i = 1 factor; GO <= A;
//    SO <= A + B), so every target in (0, 1] has exactly one finite a in exact
//    arithmetic. In doubles a target below M(DBL_MAX) (CA, n = 1: ~5.6e-309)
//    is out of reach: ConfigError. The search brackets by doubling/halving a
//    and runs Brent's method on log M(e^u) - log P in u = log a.
#include "bfar/core/threshold_math.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar {
namespace {

std::string cells_text(WindowCells cells) {
  return std::to_string(cells.left) + "+" + std::to_string(cells.right);
}

// ---- validation --------------------------------------------------------------

void check_cells(WindowCells cells) {
  if (!(cells.left >= 0 && cells.right >= 0))
    throw ConfigError("cells", cells_text(cells), "training cell counts (left+right) must be >= 0");
  if (!(cells.left <= std::numeric_limits<int>::max() - cells.right))
    throw ConfigError("cells", cells_text(cells), "too many training cells");
  if (!(cells.total() >= 1))
    throw ConfigError("cells", cells_text(cells),
                      "the window has no training cell (left+right must be >= 1)");
}

void check_estimator(const Estimator& e, WindowCells cells) {
  const int n = cells.total();
  switch (e.kind) {
    case EstimatorKind::ca:
    case EstimatorKind::go:
    case EstimatorKind::so:
      return;
    case EstimatorKind::os:
      if (!(e.rank >= 1 && e.rank <= n))
        throw ConfigError(
            "rank", std::to_string(e.rank),
            "OS rank must be in [1, n = " + std::to_string(n) + "] (cells in this window)");
      return;
    case EstimatorKind::tm:
      if (!(e.trim_lo >= 0))
        throw ConfigError("trim_lo", std::to_string(e.trim_lo), "must be >= 0");
      if (!(e.trim_hi >= 0))
        throw ConfigError("trim_hi", std::to_string(e.trim_hi), "must be >= 0");
      if (!(static_cast<long long>(e.trim_lo) + e.trim_hi < n))
        throw ConfigError("trim_hi", std::to_string(e.trim_hi),
                          "trim_lo + trim_hi = " + std::to_string(e.trim_lo) + " + " +
                              std::to_string(e.trim_hi) + " must leave at least one of the n = " +
                              std::to_string(n) + " cells in this window");
      return;
  }
  throw ConfigError("estimator", std::to_string(static_cast<int>(e.kind)), "unknown estimator");
}

void check_convention(Convention convention) {
  if (!(convention == Convention::mean || convention == Convention::sum))
    throw ConfigError("convention", std::to_string(static_cast<int>(convention)),
                      "unknown convention");
}

void check_scale(double a) {
  if (!(std::isfinite(a) && a >= 0.0))
    throw ConfigError("scale", number_text(a), "must be finite and >= 0");
}

void check_offset(double b) {
  if (!(std::isfinite(b) && b >= 0.0))
    throw ConfigError("offset", number_text(b),
                      "must be finite and >= 0 (Pfa = Pfa_ub * exp(-b/mu) assumes a*Z + b >= 0)");
}

void check_noise_power(double mu) {
  if (!(std::isfinite(mu) && mu > 0.0))
    throw ConfigError("noise_power", number_text(mu),
                      "must be finite and > 0 (mean noise power, in power units)");
}

void check_snr(double snr) {
  if (!(std::isfinite(snr) && snr >= 0.0))
    throw ConfigError("snr", number_text(snr), "must be finite and >= 0 (linear, not dB)");
}

void check_target(double target) {
  if (!(target > 0.0 && target <= 1.0))
    throw ConfigError("pfa_ub", number_text(target), "must be in (0, 1]");
}

void check_common(const Estimator& e, WindowCells cells, Convention convention) {
  check_cells(cells);
  check_estimator(e, cells);
  check_convention(convention);
}

// Cells in the sum-convention Z; the arguments are already checked.
double sum_cells_checked(const Estimator& e, WindowCells cells) {
  switch (e.kind) {
    case EstimatorKind::go:
    case EstimatorKind::so:
      if (!(cells.left == cells.right))
        throw ConfigError("convention", "sum",
                          "undefined for " +
                              std::string(e.kind == EstimatorKind::go ? "go" : "so") +
                              " with unequal halves (left+right = " + cells_text(cells) +
                              "): the sum convention's Z is the sum of one side's cells "
                              "(a_mean = a_sum * cells per side); use the mean convention");
      return cells.left;
    case EstimatorKind::tm:
      return cells.total() - e.trim_lo - e.trim_hi;
    case EstimatorKind::os:
      return 1.0;
    case EstimatorKind::ca:
      break;
  }
  return cells.total();
}

// ---- numerics ----------------------------------------------------------------

/// Neumaier-compensated sum.
class Sum {
 public:
  void add(double x) noexcept {
    const double t = sum_ + x;
    comp_ += std::fabs(sum_) >= std::fabs(x) ? (sum_ - t) + x : (x - t) + sum_;
    sum_ = t;
  }
  double value() const noexcept { return sum_ + comp_; }

 private:
  double sum_ = 0.0, comp_ = 0.0;
};

double log_add(double x, double y) noexcept {
  const double hi = std::max(x, y), lo = std::min(x, y);
  if (hi == -std::numeric_limits<double>::infinity()) return hi;
  return hi + std::log1p(std::exp(lo - hi));
}

/// log(n!) - [(n + 1/2) log n - n + log sqrt(2 pi)] for integer n >= 1 (Loader 2000).
double stirlerr(int n) noexcept {
  static constexpr double kSmall[16] = {0.0,
                                        0.08106146679532725822,
                                        0.04134069595540929409,
                                        0.02767792568499833915,
                                        0.02079067210376509311,
                                        0.01664469118982119216,
                                        0.01387612882307074800,
                                        0.01189670994589177010,
                                        0.01041126526197209650,
                                        0.009255462182712732918,
                                        0.008330563433362871256,
                                        0.007573675487951840795,
                                        0.006942840107209529866,
                                        0.006408994188004207068,
                                        0.005951370112758847736,
                                        0.005554733551962801371};
  if (n <= 15) return kSmall[n];
  constexpr double s0 = 1.0 / 12, s1 = 1.0 / 360, s2 = 1.0 / 1260, s3 = 1.0 / 1680, s4 = 1.0 / 1188;
  const double x = n, xx = x * x;
  if (n > 500) return (s0 - s1 / xx) / x;
  if (n > 80) return (s0 - (s1 - s2 / xx) / xx) / x;
  if (n > 35) return (s0 - (s1 - (s2 - s3 / xx) / xx) / xx) / x;
  return (s0 - (s1 - (s2 - (s3 - s4 / xx) / xx) / xx) / xx) / x;
}

/// x log(x/np) + np - x, accurate also for x close to np (Loader 2000).
double bd0(double x, double np) noexcept {
  if (std::fabs(x - np) < 0.1 * (x + np)) {
    double v = (x - np) / (x + np);
    double s = (x - np) * v;
    double ej = 2.0 * x * v;
    v *= v;
    for (int j = 1; j < 1000; ++j) {
      ej *= v;
      const double next = s + ej / (2 * j + 1);
      if (next == s) break;
      s = next;
    }
    return s;
  }
  const double ratio = x / np;
  const double log_ratio = std::isfinite(ratio) ? std::log(ratio) : std::log(x) - std::log(np);
  return x * log_ratio + np - x;
}

/// log P(Bin(n, p) = x) for 0 <= x <= n, n >= 1; p and q = 1 - p both given
/// (each computed to full relative accuracy by the caller).
double log_dbinom(int x, int n, double p, double q) noexcept {
  const double dn = n;
  if (x == 0) return dn * (p < 0.5 ? std::log1p(-p) : std::log(q));
  if (x == n) return dn * (q < 0.5 ? std::log1p(-q) : std::log(p));
  const double dx = x;
  const double lc =
      stirlerr(n) - stirlerr(x) - stirlerr(n - x) - bd0(dx, dn * p) - bd0(dn - dx, dn * q);
  constexpr double kLog2Pi = 1.8378770664093454836;
  return lc - 0.5 * (kLog2Pi + std::log(dx) + std::log1p(-dx / dn));
}

/// log P(Bin(n, p) >= j0) for 1 <= j0 <= n: positive terms summed outwards
/// from the largest one (the pmf is unimodal, mode floor((n+1)p)), until
/// they fall below e^-45 of it.
double log_binom_tail(int n, int j0, double p, double q) noexcept {
  const double mode = std::floor((n + 1.0) * p);
  const int jm = mode >= n ? n : std::max(j0, static_cast<int>(mode));
  const double top = log_dbinom(jm, n, p, q);
  constexpr double kNegligible = -45.0;
  Sum sum;
  sum.add(1.0);
  for (int j = jm + 1; j <= n; ++j) {
    const double d = log_dbinom(j, n, p, q) - top;
    if (d < kNegligible) break;
    sum.add(std::exp(d));
  }
  for (int j = jm - 1; j >= j0; --j) {
    const double d = log_dbinom(j, n, p, q) - top;
    if (d < kNegligible) break;
    sum.add(std::exp(d));
  }
  return top + std::log(sum.value());
}

double log_mgf_ca(int n, double t) noexcept { return -static_cast<double>(n) * std::log1p(t / n); }

double log_mgf_os(int n, int k, double t) noexcept {
  Sum s;
  for (int i = 0; i < k; ++i) s.add(std::log1p(t / (n - i)));
  return -s.value();
}

double log_mgf_tm(int n, int lo, int hi, double t) noexcept {
  const int kept = n - lo - hi;
  Sum s;
  // i <= lo+1: c_i / K = 1/(n-i+1), the OS terms.
  for (int i = 1; i <= lo + 1; ++i) s.add(std::log1p(t / (n - i + 1)));
  for (int i = lo + 2; i <= n - hi; ++i)
    s.add(std::log1p(
        t * (static_cast<double>(n - hi - i + 1) / (static_cast<double>(kept) * (n - i + 1)))));
  return -s.value();
}

double log_mgf_race(bool greatest, int m1, int m2, double t) noexcept {
  const double c1 = m1, c2 = m2, s = c1 + c2 + t;
  const double log_a = log_mgf_ca(m1, t), log_b = log_mgf_ca(m2, t);
  const int n = m1 + m2 - 1;
  const double q1 = (c1 + t) / s, r1 = c2 / s;  // Y1 beats Y2 to the minimum / loses
  const double q2 = (c2 + t) / s, r2 = c1 / s;
  if (greatest)
    return log_add(log_a + log_binom_tail(n, m2, r1, q1), log_b + log_binom_tail(n, m1, r2, q2));
  return log_add(log_a + log_binom_tail(n, m1, q1, r1), log_b + log_binom_tail(n, m2, q2, r2));
}

/// log M(t) = log E[exp(-t Z1)], t >= 0 (mean convention, unit noise); arguments checked.
double log_mgf(const Estimator& e, WindowCells cells, double t) noexcept {
  if (t == 0.0) return 0.0;
  if (std::isinf(t)) return -std::numeric_limits<double>::infinity();  // M -> 0 for all
  const int n = cells.total();
  switch (e.kind) {
    case EstimatorKind::go:
    case EstimatorKind::so:
      if (cells.left == 0 || cells.right == 0) return log_mgf_ca(n, t);
      return log_mgf_race(e.kind == EstimatorKind::go, cells.left, cells.right, t);
    case EstimatorKind::os:
      return log_mgf_os(n, e.rank, t);
    case EstimatorKind::tm:
      return log_mgf_tm(n, e.trim_lo, e.trim_hi, t);
    case EstimatorKind::ca:
      break;
  }
  return log_mgf_ca(n, t);
}

[[noreturn]] void unreachable_target(double target, const std::string& smallest) {
  throw ConfigError("pfa_ub", number_text(target),
                    "below the smallest Pfa_ub a finite scale reaches with this estimator and "
                    "window (" +
                        smallest + ")");
}

/// The t > 0 with log M(t) = log_target < 0, to relative accuracy ~1e-13.
double solve_scale(const Estimator& e, WindowCells cells, double target, double guess) {
  const double log_target = std::log(target);
  const auto f = [&](double t) { return log_mgf(e, cells, t) - log_target; };
  // Bracket [lo, hi] with f(lo) > 0 >= f(hi), hi = 2 lo.
  double lo = guess, hi = guess;
  double f_lo = f(guess), f_hi = f_lo;
  if (f_lo > 0.0) {
    while (f_hi > 0.0) {
      lo = hi;
      f_lo = f_hi;
      hi = 2.0 * lo;
      if (!std::isfinite(hi)) {
        const double largest = std::numeric_limits<double>::max();
        unreachable_target(target, "Pfa_ub(" + number_text(largest) +
                                       ") = " + number_text(std::exp(log_mgf(e, cells, largest))));
      }
      f_hi = f(hi);
    }
  } else {
    while (f_lo <= 0.0) {
      hi = lo;
      f_hi = f_lo;
      lo = 0.5 * hi;
      if (lo < std::numeric_limits<double>::min()) return hi;  // target within rounding of 1
      f_lo = f(lo);
    }
  }
  if (f_hi == 0.0) return hi;

  // Brent's method (zeroin) in u = log t: a relative tolerance in t.
  const auto g = [&](double u) { return f(std::exp(u)); };
  constexpr double kTolerance = 1e-14, kEps = std::numeric_limits<double>::epsilon();
  double a = std::log(lo), b = std::log(hi), c = b;
  double fa = f_lo, fb = f_hi, fc = fb;
  double d = b - a, step = d;
  for (int iteration = 0; iteration < 200; ++iteration) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      d = step = b - a;
    }
    if (std::fabs(fc) < std::fabs(fb)) {
      a = b, b = c, c = a;
      fa = fb, fb = fc, fc = fa;
    }
    const double tol = 2.0 * kEps * std::fabs(b) + 0.5 * kTolerance;
    const double half = 0.5 * (c - b);
    if (std::fabs(half) <= tol || fb == 0.0) break;
    if (std::fabs(step) >= tol && std::fabs(fa) > std::fabs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {  // secant
        p = 2.0 * half * s;
        q = 1.0 - s;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc, r = fb / fc;
        p = s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::fabs(p);
      if (2.0 * p < std::min(3.0 * half * q - std::fabs(tol * q), std::fabs(step * q))) {
        step = d;
        d = p / q;
      } else {
        d = half;
        step = d;
      }
    } else {
      d = half;
      step = d;
    }
    a = b;
    fa = fb;
    b += std::fabs(d) > tol ? d : std::copysign(tol, half);
    fb = g(b);
  }
  return std::exp(b);
}

}  // namespace

std::string_view to_string(Convention convention) noexcept {
  switch (convention) {
    case Convention::mean:
      return "mean";
    case Convention::sum:
      return "sum";
  }
  return "?";
}

Convention parse_convention(std::string_view text, std::string_view field) {
  if (text == "mean") return Convention::mean;
  if (text == "sum") return Convention::sum;
  throw ConfigError(std::string(field), std::string(text), "expected one of mean|sum");
}

Estimator estimator_at(const DetectorConfig& config, WindowCells cells) {
  check_cells(cells);
  if (!(config.train >= 1 && config.train <= kMaxTrainPerSide))
    throw ConfigError("train", std::to_string(config.train),
                      "must be in [1, " + std::to_string(kMaxTrainPerSide) + "] (cells per side)");
  if (!(cells.left <= config.train && cells.right <= config.train))
    throw ConfigError(
        "cells", cells_text(cells),
        "a window has at most train = " + std::to_string(config.train) + " cells per side");
  const int n_full = config.full_window_cells();
  const int n_eff = cells.total();
  Estimator e;
  e.kind = config.estimator;
  switch (config.estimator) {
    case EstimatorKind::ca:
    case EstimatorKind::go:
    case EstimatorKind::so:
      return e;
    case EstimatorKind::os: {
      const int rank = config.resolved_rank();
      if (!(rank >= 1 && rank <= n_full))
        throw ConfigError("rank", std::to_string(rank),
                          "must be in [1, 2*train = " + std::to_string(n_full) + "]");
      e.rank = effective_rank(rank, n_full, n_eff);
      return e;
    }
    case EstimatorKind::tm:
      if (!(config.trim_lo >= 0))
        throw ConfigError("trim_lo", std::to_string(config.trim_lo), "must be >= 0");
      if (!(config.trim_hi >= 0))
        throw ConfigError("trim_hi", std::to_string(config.trim_hi), "must be >= 0");
      if (!(config.trim_lo + config.trim_hi < n_full))
        throw ConfigError("trim_hi", std::to_string(config.trim_hi),
                          "trim_lo + trim_hi must leave at least one of the 2*train = " +
                              std::to_string(n_full) + " cells");
      e.trim_lo = effective_trim(config.trim_lo, n_full, n_eff);
      e.trim_hi = effective_trim(config.trim_hi, n_full, n_eff);
      return e;
  }
  throw ConfigError("estimator", std::to_string(static_cast<int>(config.estimator)),
                    "unknown estimator");
}

double sum_cells(const Estimator& estimator, WindowCells cells) {
  check_cells(cells);
  check_estimator(estimator, cells);
  return sum_cells_checked(estimator, cells);
}

double mean_scale(double a, Convention convention, const Estimator& estimator, WindowCells cells) {
  check_scale(a);
  check_common(estimator, cells, convention);
  return convention == Convention::sum ? a * sum_cells_checked(estimator, cells) : a;
}

double convention_scale(double a_mean, Convention convention, const Estimator& estimator,
                        WindowCells cells) {
  check_scale(a_mean);
  check_common(estimator, cells, convention);
  return convention == Convention::sum ? a_mean / sum_cells_checked(estimator, cells) : a_mean;
}

double pfa_ub(const Estimator& estimator, WindowCells cells, double a, Convention convention) {
  const double a_mean = mean_scale(a, convention, estimator, cells);
  return std::exp(log_mgf(estimator, cells, a_mean));
}

namespace {

// log of M(a/(1+S)) exp(-b/(mu(1+S))): Pfa at S = 0 (eq. (16)), Pd otherwise (eq. (18)).
double log_exceedance(const Estimator& e, WindowCells cells, double a, double b, double mu,
                      double snr, Convention convention) {
  const double a_mean = mean_scale(a, convention, e, cells);
  check_offset(b);
  check_noise_power(mu);
  check_snr(snr);
  const double gain = 1.0 + snr;
  return log_mgf(e, cells, a_mean / gain) - b / (mu * gain);
}

}  // namespace

double pfa(const Estimator& estimator, WindowCells cells, double a, double b, double noise_power,
           Convention convention) {
  return std::exp(log_exceedance(estimator, cells, a, b, noise_power, 0.0, convention));
}

double pd(const Estimator& estimator, WindowCells cells, double a, double b, double noise_power,
          double snr, Convention convention) {
  return std::exp(log_exceedance(estimator, cells, a, b, noise_power, snr, convention));
}

double scale_for_pfa_ub(const Estimator& estimator, WindowCells cells, double target,
                        Convention convention) {
  check_common(estimator, cells, convention);
  check_target(target);
  const double cells_in_sum =
      convention == Convention::sum ? sum_cells_checked(estimator, cells) : 1.0;
  if (target == 1.0) return 0.0;
  const int n = cells.total();
  const bool ca = estimator.kind == EstimatorKind::ca ||
                  ((estimator.kind == EstimatorKind::go || estimator.kind == EstimatorKind::so) &&
                   (cells.left == 0 || cells.right == 0));
  // CA closed form (also the search's first guess).
  const double a_ca = n * std::expm1(-std::log(target) / n);
  double a_mean;
  if (ca) {
    if (!std::isfinite(a_ca))
      unreachable_target(
          target, "Pfa_ub(" + number_text(std::numeric_limits<double>::max()) +
                      ") = " + number_text(std::exp(log_mgf_ca(n, std::numeric_limits<double>::max()))));
    a_mean = a_ca;
  } else {
    const double guess = std::isfinite(a_ca) && a_ca > 0.0 ? a_ca : 1.0;
    a_mean = solve_scale(estimator, cells, target, guess);
  }
  return a_mean / cells_in_sum;
}

double scale_for_pfa_ub(const DetectorConfig& config, double target, Convention convention) {
  const WindowCells full{config.train, config.train};
  return scale_for_pfa_ub(estimator_at(config, full), full, target, convention);
}

DetectorConfig ca_cfar(double pfa, int train, int guard, Domain domain) {
  DetectorConfig c;
  c.detector = DetectorKind::cfar;
  c.estimator = EstimatorKind::ca;
  c.train = train;
  c.guard = guard;
  c.domain = domain;
  c.scale = scale_for_pfa_ub(c, pfa);
  validate(c);
  return c;
}

}  // namespace bfar
