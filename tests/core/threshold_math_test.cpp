// Threshold math (threshold_math.hpp) against closed forms, reductions,
// independent numerical integration and high-precision reference values.
// No Monte Carlo here: monte_carlo_test.cpp checks the formulas against the
// detector itself.
#include "bfar/core/threshold_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bfar/core/error.hpp"

namespace bfar {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Estimator make(EstimatorKind kind, int rank = 1, int trim_lo = 0, int trim_hi = 0) {
  Estimator e;
  e.kind = kind;
  e.rank = rank;
  e.trim_lo = trim_lo;
  e.trim_hi = trim_hi;
  return e;
}
const Estimator kCa = make(EstimatorKind::ca);
const Estimator kGo = make(EstimatorKind::go);
const Estimator kSo = make(EstimatorKind::so);

std::string name(const Estimator& e, WindowCells w) {
  static const char* const kNames[] = {"ca", "go", "so", "os", "tm"};
  std::string s = kNames[static_cast<int>(e.kind)];
  if (e.kind == EstimatorKind::os) s += "(" + std::to_string(e.rank) + ")";
  if (e.kind == EstimatorKind::tm)
    s += "(" + std::to_string(e.trim_lo) + "," + std::to_string(e.trim_hi) + ")";
  return s + " cells " + std::to_string(w.left) + "+" + std::to_string(w.right);
}

/// x rounded to `digits` significant digits, as a paper prints it.
double round_sig(double x, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*e", digits - 1, x);
  return std::strtod(text, nullptr);
}

double rel_err(double x, double ref) {
  if (x == ref) return 0.0;  // also both underflowed to 0
  return std::fabs(x - ref) / std::fabs(ref);
}

/// Expects `f` to throw a ConfigError for `field`, named in what().
void expect_config_error(const std::function<void()>& f, const std::string& field,
                         const std::string& also = "") {
  try {
    f();
    ADD_FAILURE() << "no ConfigError for " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find(field + " = "), std::string::npos) << what;
    EXPECT_FALSE(e.reason().empty());
    if (!also.empty()) {
      EXPECT_NE(what.find(also), std::string::npos) << what;
    }
  }
}

// Every estimator on a window of n = w.total() cells: CA, GO, SO, OS at three
// ranks, TM at three trims.
std::vector<Estimator> all_estimators(WindowCells w) {
  const int n = w.total();
  std::vector<Estimator> out = {kCa, kGo, kSo, make(EstimatorKind::os, 1),
                                make(EstimatorKind::os, (3 * n + 3) / 4),
                                make(EstimatorKind::os, n), make(EstimatorKind::tm, 1, 0, 0)};
  if (n >= 3) out.push_back(make(EstimatorKind::tm, 1, n / 8, n / 2));
  if (n >= 2) out.push_back(make(EstimatorKind::tm, 1, 0, n - 1));
  return out;
}

const std::vector<WindowCells> kWindows = {{1, 0},   {0, 1},    {1, 1},     {2, 1},
                                           {3, 3},   {7, 2},    {10, 10},   {20, 20},
                                           {31, 64}, {100, 100}, {512, 511}, {1024, 1024}};

// ---- the paper -----------------------------------------------------------------

TEST(ThresholdMathPaper, PfaUbColumnIsCaSumConventionWithTwentyCells) {
  // §IV: a = [0, 0.1, 0.25, 0.5, 1, 2, 3] -> Pfa_ub = [1, 0.0115, 0.0003, 9.5e-7, 2.9e-10,
  // 9.1e-13] (a = 0.1 has no entry). That column is (1 + a)^-20.
  const WindowCells w{10, 10};
  EXPECT_EQ(pfa_ub(kCa, w, 0.0, Convention::sum), 1.0);
  struct Row {
    double a, printed;
    int digits;
  };
  const Row rows[] = {{0.25, 0.0115, 3}, {0.5, 3.0e-4, 2},  {0.5, 3e-4, 1},
                      {1.0, 9.5e-7, 2},  {2.0, 2.9e-10, 2}, {3.0, 9.1e-13, 2}};
  for (const Row& r : rows) {
    const double p = pfa_ub(kCa, w, r.a, Convention::sum);
    EXPECT_EQ(round_sig(p, r.digits), r.printed) << "a = " << r.a << ": " << p;
    EXPECT_LT(rel_err(p, std::pow(1.0 + r.a, -20.0)), 1e-14) << "a = " << r.a;
  }
  EXPECT_EQ(round_sig(pfa_ub(kCa, w, 0.1, Convention::sum), 3), 0.149);

  // The same numbers from the CLI's reading: train 10 per side, full window.
  DetectorConfig config;
  config.train = 10;
  const Estimator e = estimator_at(config, w);
  EXPECT_EQ(pfa_ub(e, w, 1.0, Convention::sum), pfa_ub(kCa, w, 1.0, Convention::sum));
  // In the mean convention a_mean = 20 a_sum.
  EXPECT_EQ(pfa_ub(kCa, w, 20.0), pfa_ub(kCa, w, 1.0, Convention::sum));

  // The text's reading, N = 20 per side and (1 + a)^-2N, does not give the column.
  EXPECT_NE(round_sig(pfa_ub(kCa, {20, 20}, 0.25, Convention::sum), 3), 0.0115);
  EXPECT_LT(rel_err(pfa_ub(kCa, {20, 20}, 0.25, Convention::sum), std::pow(1.25, -40.0)), 1e-14);
}

TEST(ThresholdMathPaper, PfaAndPdAreEquations16And18) {
  const WindowCells w{10, 10};
  for (double a : {0.0, 0.25, 1.0, 3.0})
    for (double b : {0.0, 5.0, 20.0})
      for (double mu : {1.0, 7.5, 100.0})
        for (double s : {0.0, 0.5, 10.0}) {
          // eq. (16) with the paper's 2 mu being our mean power mu.
          const double pfa_expected = std::pow(1.0 + a, -20.0) * std::exp(-b / mu);
          EXPECT_LT(rel_err(pfa(kCa, w, a, b, mu, Convention::sum), pfa_expected), 1e-13);
          // eq. (18).
          const double pd_expected =
              std::pow(1.0 + a / (1.0 + s), -20.0) * std::exp(-b / (mu * (1.0 + s)));
          EXPECT_LT(rel_err(pd(kCa, w, a, b, mu, s, Convention::sum), pd_expected), 1e-13);
          // docs/architecture.md, *Conventions* in the mean convention.
          const double am = 20.0 * a;
          EXPECT_LT(rel_err(pd(kCa, w, am, b, mu, s),
                            std::pow(1.0 + am / (20.0 * (1.0 + s)), -20.0) *
                                std::exp(-b / (mu * (1.0 + s)))),
                    1e-13);
        }
}

// ---- closed forms and reductions -------------------------------------------------

TEST(ThresholdMath, CaClosedForm) {
  for (int n : {1, 2, 5, 40, 2048})
    for (double a : {0.0, 1e-8, 0.3, 1.0, 7.0, 100.0, 1e6}) {
      const WindowCells w{n / 2, n - n / 2};
      const double expected = std::exp(-n * std::log1p(a / n));
      EXPECT_LT(rel_err(pfa_ub(kCa, w, a), expected), 1e-15) << n << " " << a;
    }
}

TEST(ThresholdMath, ZeroScaleGivesOneForEveryEstimator) {
  for (WindowCells w : kWindows)
    for (const Estimator& e : all_estimators(w)) {
      EXPECT_EQ(pfa_ub(e, w, 0.0), 1.0) << name(e, w);
      EXPECT_EQ(scale_for_pfa_ub(e, w, 1.0), 0.0) << name(e, w);
      EXPECT_DOUBLE_EQ(pfa(e, w, 0.0, 3.0, 2.0), std::exp(-1.5)) << name(e, w);  // eq. (14)
    }
}

TEST(ThresholdMath, TmWithoutTrimIsCa) {
  for (WindowCells w : kWindows)
    for (double a : {0.01, 0.5, 3.0, 40.0, 1e4}) {
      const Estimator tm = make(EstimatorKind::tm, 1, 0, 0);
      EXPECT_LT(rel_err(pfa_ub(tm, w, a), pfa_ub(kCa, w, a)), 1e-13) << name(tm, w) << " " << a;
      EXPECT_EQ(sum_cells(tm, w), sum_cells(kCa, w));
    }
}

TEST(ThresholdMath, TmKeepingOneCellIsOs) {
  for (WindowCells w : kWindows) {
    const int n = w.total();
    for (int k : {1, (n + 1) / 2, (3 * n + 3) / 4, n}) {
      const Estimator os = make(EstimatorKind::os, k);
      const Estimator tm = make(EstimatorKind::tm, 1, k - 1, n - k);
      for (double a : {0.01, 0.5, 3.0, 40.0, 1e4})
        EXPECT_EQ(pfa_ub(tm, w, a), pfa_ub(os, w, a)) << name(tm, w) << " " << a;
      EXPECT_EQ(sum_cells(tm, w), 1.0);
      EXPECT_EQ(sum_cells(os, w), 1.0);
    }
  }
}

TEST(ThresholdMath, OsMatchesRohlingGammaForm) {
  // Rohling 1983: Pfa = n!/((k-1)!(n-k)!) B(n-k+1+a, k)
  //                   = Gamma(n+1) Gamma(n-k+1+a) / (Gamma(n-k+1) Gamma(n+1+a)).
  for (int n : {1, 4, 16, 40, 300})
    for (int k : {1, (n + 1) / 2, (3 * n + 3) / 4, n})
      for (double a : {0.3, 1.0, 4.5, 25.0}) {
        const double dn = n, dk = k;
        const double expected = std::exp(std::lgamma(dn + 1) + std::lgamma(dn - dk + 1 + a) -
                                         std::lgamma(dn - dk + 1) - std::lgamma(dn + 1 + a));
        const WindowCells w{n, 0};
        EXPECT_LT(rel_err(pfa_ub(make(EstimatorKind::os, k), w, a), expected), 1e-11)
            << n << " " << k << " " << a;
      }
}

TEST(ThresholdMath, TmMomentsMatchOrderStatistics) {
  // -d/da log Pfa_ub at 0 is E[Z], the second derivative Var[Z]. Compute both
  // from the order statistics of exp(1): E[X_(j)] = sum_{l<=j} 1/(n-l+1),
  // Cov[X_(i), X_(j)] = sum_{l<=min(i,j)} 1/(n-l+1)^2, independently of the
  // spacing coefficients c_i the implementation uses.
  struct Case {
    int n, lo, hi;
  };
  for (const Case c : {Case{5, 1, 1}, Case{8, 0, 3}, Case{12, 4, 2}, Case{40, 10, 10}}) {
    const int kept = c.n - c.lo - c.hi;
    std::vector<double> mean(static_cast<std::size_t>(c.n) + 1), var(mean.size());
    for (int j = 1; j <= c.n; ++j) {
      const double inv = 1.0 / (c.n - j + 1);
      mean[j] = mean[j - 1] + inv;
      var[j] = var[j - 1] + inv * inv;
    }
    double ez = 0, vz = 0;
    for (int i = c.lo + 1; i <= c.n - c.hi; ++i) {
      ez += mean[i];
      for (int j = c.lo + 1; j <= c.n - c.hi; ++j) vz += var[std::min(i, j)];
    }
    ez /= kept;
    vz /= static_cast<double>(kept) * kept;
    const Estimator tm = make(EstimatorKind::tm, 1, c.lo, c.hi);
    const WindowCells w{c.n, 0};
    // f(h) = -log M(h)/h = E[Z] - Var[Z] h/2 + O(h^2); Richardson on h, 2h.
    const double h = 1e-3;
    const double f1 = -std::log(pfa_ub(tm, w, h)) / h;
    const double f2 = -std::log(pfa_ub(tm, w, 2 * h)) / (2 * h);
    const double f4 = -std::log(pfa_ub(tm, w, 4 * h)) / (4 * h);
    EXPECT_NEAR(2 * f1 - f2, ez, 1e-6 * ez) << c.n << " " << c.lo << " " << c.hi;
    // Var: (f1 - f2) / (h/2) plus an O(h) term removed by Richardson again.
    const double v1 = 2 * (f1 - f2) / h, v2 = 2 * (f2 - f4) / (2 * h);
    EXPECT_NEAR(2 * v1 - v2, vz, 1e-3 * vz) << c.n << " " << c.lo << " " << c.hi;
  }
}

// Hansen–Sawyers (GO) and Weiss (SO), equal halves of m cells, sum convention
// (T = a_sum): Pfa_SO = 2 sum_{k<m} C(m-1+k, k) (2+T)^-(m+k), Pfa_GO = 2(1+T)^-m - Pfa_SO.
long double so_equal_closed_form(int m, long double t) {
  long double sum = 0, binom = 1;  // C(m-1+k, k)
  for (int k = 0; k < m; ++k) {
    if (k > 0) binom = binom * (m - 1 + k) / k;
    sum += binom * std::pow(2.0L + t, -static_cast<long double>(m + k));
  }
  return 2 * sum;
}

TEST(ThresholdMath, GoSoEqualHalvesMatchHansenSawyersWeiss) {
  for (int m : {1, 2, 3, 5, 8, 12})
    for (double t : {0.05, 0.5, 1.0, 3.0}) {
      const long double so = so_equal_closed_form(m, t);
      const long double go = 2 * std::pow(1.0L + t, -static_cast<long double>(m)) - so;
      const WindowCells w{m, m};
      EXPECT_LT(rel_err(pfa_ub(kSo, w, t, Convention::sum), static_cast<double>(so)), 1e-14)
          << m << " " << t;
      EXPECT_LT(rel_err(pfa_ub(kGo, w, t, Convention::sum), static_cast<double>(go)), 1e-12)
          << m << " " << t;
    }
  // m = 1: max/min of two exponentials.
  for (double t : {0.1, 1.0, 10.0, 1e3}) {
    EXPECT_LT(rel_err(pfa_ub(kGo, {1, 1}, t), 2.0 / ((1 + t) * (2 + t))), 1e-14);
    EXPECT_LT(rel_err(pfa_ub(kSo, {1, 1}, t), 2.0 / (2 + t)), 1e-14);
    // m = 2: SO = (2T + 8) / (2 + T)^3.
    EXPECT_LT(rel_err(pfa_ub(kSo, {2, 2}, t, Convention::sum), (2 * t + 8) / std::pow(2 + t, 3)),
              1e-14);
  }
}

// Independent oracle: E[exp(-t Z)] by adaptive Simpson over the density of
// Z = max/min of the one-sided means Y1 ~ Gamma(m1, rate m1), Y2 ~ Gamma(m2, rate m2),
// with the Gamma survival function as its Poisson sum.
double gamma_density(int m, double y) {
  if (m == 1) return std::exp(-y);
  const double dm = m;
  if (y <= 0) return 0.0;
  return std::exp(dm * std::log(dm) + (dm - 1) * std::log(y) - dm * y - std::lgamma(dm));
}
double gamma_survival(int m, double y) {
  double term = std::exp(-m * y), sum = 0;
  for (int k = 0; k < m; ++k) {
    sum += term;
    term *= m * y / (k + 1);
  }
  return sum;
}
double simpson(const std::function<double(double)>& f, double a, double b, double fa, double fm,
               double fb, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth <= 0 || std::fabs(left + right - whole) <= 15 * tol)
    return left + right + (left + right - whole) / 15;
  return simpson(f, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
         simpson(f, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}
double integrate(const std::function<double(double)>& f, double a, double b, double tol) {
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return simpson(f, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), tol, 40);
}
double race_by_integration(bool greatest, int m1, int m2, double t) {
  const auto density = [&](double y) {
    const double s1 = gamma_survival(m1, y), s2 = gamma_survival(m2, y);
    const double f1 = gamma_density(m1, y), f2 = gamma_density(m2, y);
    const double dens = greatest ? f1 * (1 - s2) + f2 * (1 - s1) : f1 * s2 + f2 * s1;
    return std::exp(-t * y) * dens;
  };
  double total = 0;  // panels of width 1 so the tolerance tracks the mass
  for (double y = 0; y < 60; y += 1) total += integrate(density, y, y + 1, 1e-16);
  return total;
}

TEST(ThresholdMath, GoSoUnequalHalvesMatchNumericalIntegration) {
  struct Case {
    int m1, m2;
    double t;
  };
  for (const Case c : {Case{1, 3, 2.0}, Case{2, 5, 4.0}, Case{3, 7, 2.5}, Case{7, 4, 0.7},
                       Case{5, 12, 9.0}}) {
    for (bool greatest : {true, false}) {
      const double expected = race_by_integration(greatest, c.m1, c.m2, c.t);
      const Estimator e = greatest ? kGo : kSo;
      EXPECT_LT(rel_err(pfa_ub(e, {c.m1, c.m2}, c.t), expected), 1e-9)
          << name(e, {c.m1, c.m2}) << " t = " << c.t << " expected " << expected;
    }
  }
}

TEST(ThresholdMath, GoSoMatchHighPrecisionReference) {
  // mpmath, 250 digits: SO by the finite Gamma-race sum, GO = A + B - SO.
  struct Ref {
    int m1, m2;
    double t, go, so;
  };
  const Ref refs[] = {
      {1024, 1024, 35.0, 5.0586671948500604891e-16, 1.757330728679593618e-15},
      {1024, 1024, 20.0, 1.6537843948476537426e-9, 3.3451214934087581866e-9},
      {1024, 1024, 0.5, 6.0125924526429548132e-1, 6.1195011378273224844e-1},
      {1024, 1000, 30.0, 7.3976360538363238805e-14, 2.1549677100138440767e-13},
      {600, 1024, 25.0, 1.0910522379220597976e-11, 3.0895483945830464492e-11},
      {3, 7, 2.5, 7.0417216800902121504e-2, 2.0979589619646464e-1},
      {1, 5, 40.0, 2.1325220899932116477e-6, 2.4405046468157461465e-2},
      {17, 4, 9.0, 2.6554691729190519775e-4, 9.4273245468213273383e-3},
      {1, 1, 1000.0, 1.9940139700618742535e-6, 1.9960079840319361277e-3},
      {1024, 1024, 1e-9, 9.9999999898237122811e-1, 9.9999999901762877289e-1},
  };
  for (const Ref& r : refs) {
    const WindowCells w{r.m1, r.m2};
    EXPECT_LT(rel_err(pfa_ub(kGo, w, r.t), r.go), 2e-14) << name(kGo, w) << " t = " << r.t;
    EXPECT_LT(rel_err(pfa_ub(kSo, w, r.t), r.so), 2e-14) << name(kSo, w) << " t = " << r.t;
    // Mirrored window, same values.
    EXPECT_LT(rel_err(pfa_ub(kGo, {r.m2, r.m1}, r.t), r.go), 2e-14);
    EXPECT_LT(rel_err(pfa_ub(kSo, {r.m2, r.m1}, r.t), r.so), 2e-14);
  }
}

TEST(ThresholdMath, GoPlusSoIsSumOfOneSidedMgfs) {
  // max + min = Y1 + Y2 pointwise in exp(-t.): M_GO + M_SO = A + B.
  for (WindowCells w : {WindowCells{1, 1}, WindowCells{2, 9}, WindowCells{40, 13},
                        WindowCells{700, 1024}})
    for (double t : {0.1, 1.0, 5.0}) {
      const double a = pfa_ub(kCa, {w.left, 0}, t), b = pfa_ub(kCa, {0, w.right}, t);
      EXPECT_LT(rel_err(pfa_ub(kGo, w, t) + pfa_ub(kSo, w, t), a + b), 1e-14);
    }
}

TEST(ThresholdMath, GoSoWithOneEmptySideAreCaOfTheOther) {
  // What holds: with one side empty GO == SO == CA over the other side. With
  // one cell on each side they differ (GO < CA < SO).
  for (int m : {1, 2, 20, 1024})
    for (double t : {0.2, 2.0, 30.0}) {
      const double ca = pfa_ub(kCa, {m, 0}, t);
      EXPECT_EQ(pfa_ub(kGo, {m, 0}, t), ca);
      EXPECT_EQ(pfa_ub(kSo, {0, m}, t), ca);
      EXPECT_EQ(pfa_ub(kCa, {0, m}, t), ca);
      EXPECT_EQ(scale_for_pfa_ub(kGo, {0, m}, 1e-6), scale_for_pfa_ub(kCa, {0, m}, 1e-6));
    }
  EXPECT_LT(pfa_ub(kGo, {1, 1}, 2.0), pfa_ub(kCa, {1, 1}, 2.0));
  EXPECT_LT(pfa_ub(kCa, {1, 1}, 2.0), pfa_ub(kSo, {1, 1}, 2.0));
}

// ---- orderings and monotonicity ----------------------------------------------------

TEST(ThresholdMath, GoBelowCaBelowSoForTheSameScale) {
  // SO <= CA <= GO pointwise in Z (CA is a weighted average of the one-sided
  // means), so for the same a: Pfa_GO <= Pfa_CA <= Pfa_SO, and for the same
  // target the scales order a_GO <= a_CA <= a_SO.
  for (WindowCells w : {WindowCells{1, 1}, WindowCells{3, 8}, WindowCells{10, 10},
                        WindowCells{200, 57}, WindowCells{1024, 1024}}) {
    for (double a : {0.1, 1.0, 5.0, 30.0}) {
      const double go = pfa_ub(kGo, w, a), ca = pfa_ub(kCa, w, a), so = pfa_ub(kSo, w, a);
      EXPECT_LT(go, ca) << name(kCa, w) << " a = " << a;
      EXPECT_LT(ca, so) << name(kCa, w) << " a = " << a;
    }
    for (double target : {1e-2, 1e-6, 1e-12}) {
      const double go = scale_for_pfa_ub(kGo, w, target), ca = scale_for_pfa_ub(kCa, w, target),
                   so = scale_for_pfa_ub(kSo, w, target);
      EXPECT_LT(go, ca);
      EXPECT_LT(ca, so);
    }
  }
}

TEST(ThresholdMath, PfaUbStrictlyDecreasesInScale) {
  for (WindowCells w : kWindows)
    for (const Estimator& e : all_estimators(w)) {
      double previous = pfa_ub(e, w, 0.0);
      for (double a = 0.01; a < 1e5; a *= 1.7) {
        const double p = pfa_ub(e, w, a);
        if (p == 0.0) break;  // underflow for big windows
        EXPECT_LT(p, previous) << name(e, w) << " a = " << a;
        previous = p;
      }
    }
}

TEST(ThresholdMath, PfaUbTendsToZero) {
  // Every estimator's M(t) -> 0, so every target in (0, 1] has a finite scale.
  for (WindowCells w : kWindows)
    for (const Estimator& e : all_estimators(w)) {
      EXPECT_LT(pfa_ub(e, w, 1e300), 1e-290) << name(e, w);
      const double a = scale_for_pfa_ub(e, w, 1e-300);
      ASSERT_TRUE(std::isfinite(a)) << name(e, w);
      // Pfa_ub ~ a^-k for big a (k = OS rank, ...): the target is met to
      // k times the 1e-12 relative accuracy of a.
      EXPECT_LT(rel_err(pfa_ub(e, w, a), 1e-300), 1e-9) << name(e, w);
      EXPECT_GT(pfa_ub(e, w, a * (1 - 1e-12)), 1e-300) << name(e, w);
      EXPECT_LT(pfa_ub(e, w, a * (1 + 1e-12)), 1e-300) << name(e, w);
    }
}

// ---- the inverse ---------------------------------------------------------------------

TEST(ThresholdMath, ScaleForPfaUbRoundTripsEveryEstimator) {
  for (WindowCells w : kWindows)
    for (const Estimator& e : all_estimators(w))
      for (double target = 1e-1; target >= 1e-12; target /= 10) {
        const double a = scale_for_pfa_ub(e, w, target);
        ASSERT_TRUE(std::isfinite(a) && a > 0) << name(e, w) << " " << target;
        EXPECT_LT(rel_err(pfa_ub(e, w, a), target), 1e-12) << name(e, w) << " " << target;
        // Relative accuracy 1e-12 in a: the target lies between Pfa_ub(a (1 -+ 1e-12)).
        EXPECT_GT(pfa_ub(e, w, a * (1 - 1e-12)), target) << name(e, w) << " " << target;
        EXPECT_LT(pfa_ub(e, w, a * (1 + 1e-12)), target) << name(e, w) << " " << target;
      }
}

TEST(ThresholdMath, ScaleForPfaUbCaClosedForm) {
  for (int n : {1, 2, 20, 40, 2048})
    for (double target : {0.5, 1e-3, 1e-9, 1e-15}) {
      const double expected = n * (std::pow(target, -1.0 / n) - 1.0);
      EXPECT_LT(rel_err(scale_for_pfa_ub(kCa, {n, 0}, target), expected), 1e-12);
    }
  // The paper's grid backwards: a_sum = 1 for Pfa_ub = 2^-20.
  EXPECT_LT(rel_err(scale_for_pfa_ub(kCa, {10, 10}, std::ldexp(1.0, -20), Convention::sum), 1.0),
            1e-14);
}

TEST(ThresholdMath, ScaleForPfaUbNearOne) {
  for (WindowCells w : {WindowCells{1, 0}, WindowCells{4, 4}, WindowCells{100, 30}})
    for (const Estimator& e : all_estimators(w))
      for (double target : {0.999, 1 - 1e-6}) {
        const double a = scale_for_pfa_ub(e, w, target);
        EXPECT_GT(a, 0.0);
        EXPECT_LT(rel_err(pfa_ub(e, w, a), target), 1e-14) << name(e, w) << " " << target;
      }
}

// ---- Pfa, Pd ----------------------------------------------------------------------

TEST(ThresholdMath, PfaIsPfaUbTimesOffsetFactor) {
  for (WindowCells w : {WindowCells{1, 0}, WindowCells{5, 7}, WindowCells{20, 20}})
    for (const Estimator& e : all_estimators(w))
      for (double a : {0.0, 0.5, 4.0})
        for (double b : {0.0, 1.0, 30.0})
          for (double mu : {0.5, 10.0, 1e6}) {
            const double ub = pfa_ub(e, w, a), p = pfa(e, w, a, b, mu);
            EXPECT_LE(p, ub) << name(e, w);
            EXPECT_LT(rel_err(p, ub * std::exp(-b / mu)), 1e-13) << name(e, w);
            if (b == 0.0) {
              EXPECT_EQ(p, ub);
            }
          }
  // mu -> infinity: Pfa -> Pfa_ub.
  EXPECT_LT(rel_err(pfa(kCa, {10, 10}, 20.0, 20.0, 1e12), pfa_ub(kCa, {10, 10}, 20.0)), 1e-10);
}

TEST(ThresholdMath, PdAboveOrEqualPfa) {
  for (WindowCells w : {WindowCells{1, 0}, WindowCells{5, 7}, WindowCells{20, 20}})
    for (const Estimator& e : all_estimators(w))
      for (double a : {0.0, 0.5, 4.0})
        for (double b : {0.0, 2.0, 30.0}) {
          const double p = pfa(e, w, a, b, 3.0);
          EXPECT_EQ(pd(e, w, a, b, 3.0, 0.0), p) << name(e, w);
          double previous = p;
          for (double s : {0.1, 1.0, 10.0, 1000.0}) {
            const double d = pd(e, w, a, b, 3.0, s);
            if (a > 0 || b > 0) {
              EXPECT_GT(d, previous) << name(e, w) << " snr " << s;
            } else {
              EXPECT_EQ(d, 1.0);
            }
            // Pd = Pfa_ub(a/(1+S)) exp(-b/(mu(1+S))).
            EXPECT_LT(rel_err(d, pfa_ub(e, w, a / (1 + s)) * std::exp(-b / (3.0 * (1 + s)))),
                      1e-13);
            previous = d;
          }
        }
}

// ---- conventions ------------------------------------------------------------------

TEST(ThresholdMath, ConventionNamesRoundTrip) {
  EXPECT_EQ(to_string(Convention::mean), "mean");
  EXPECT_EQ(to_string(Convention::sum), "sum");
  EXPECT_EQ(parse_convention("mean"), Convention::mean);
  EXPECT_EQ(parse_convention("sum"), Convention::sum);
  expect_config_error([] { parse_convention("Sum"); }, "convention", "mean|sum");
  expect_config_error([] { parse_convention(""); }, "convention");
  expect_config_error([] { parse_convention("avg", "--convention"); }, "--convention", "avg");
}

TEST(ThresholdMath, SumCellsPerEstimator) {
  EXPECT_EQ(sum_cells(kCa, {10, 10}), 20.0);
  EXPECT_EQ(sum_cells(kCa, {3, 0}), 3.0);
  EXPECT_EQ(sum_cells(kGo, {10, 10}), 10.0);
  EXPECT_EQ(sum_cells(kSo, {7, 7}), 7.0);
  EXPECT_EQ(sum_cells(make(EstimatorKind::os, 30), {20, 20}), 1.0);
  EXPECT_EQ(sum_cells(make(EstimatorKind::tm, 1, 4, 6), {20, 20}), 30.0);
  expect_config_error([] { sum_cells(kGo, {10, 9}); }, "convention", "unequal");
  expect_config_error([] { sum_cells(kSo, {0, 9}); }, "convention", "unequal");
}

TEST(ThresholdMath, MeanAndSumConventionsAgree) {
  for (WindowCells w : {WindowCells{1, 1}, WindowCells{10, 10}, WindowCells{64, 64}})
    for (const Estimator& e : all_estimators(w)) {
      const double s = sum_cells(e, w);
      for (double a : {0.0, 0.25, 3.0}) {
        EXPECT_EQ(mean_scale(a, Convention::mean, e, w), a);
        EXPECT_EQ(convention_scale(a, Convention::mean, e, w), a);
        EXPECT_EQ(mean_scale(a, Convention::sum, e, w), a * s);
        EXPECT_EQ(convention_scale(a * s, Convention::sum, e, w), a);
        EXPECT_EQ(pfa_ub(e, w, a, Convention::sum), pfa_ub(e, w, a * s)) << name(e, w);
        EXPECT_EQ(pfa(e, w, a, 2.0, 3.0, Convention::sum), pfa(e, w, a * s, 2.0, 3.0));
        EXPECT_EQ(pd(e, w, a, 2.0, 3.0, 4.0, Convention::sum), pd(e, w, a * s, 2.0, 3.0, 4.0));
      }
      const double a_mean = scale_for_pfa_ub(e, w, 1e-6);
      EXPECT_LT(rel_err(scale_for_pfa_ub(e, w, 1e-6, Convention::sum), a_mean / s), 1e-15);
    }
  // GO/SO on unequal halves: mean convention fine, sum convention undefined.
  EXPECT_NO_THROW(pfa_ub(kGo, {3, 5}, 1.0));
  expect_config_error([] { pfa_ub(kGo, {3, 5}, 1.0, Convention::sum); }, "convention");
  expect_config_error([] { scale_for_pfa_ub(kSo, {5, 3}, 1e-3, Convention::sum); }, "convention");
  expect_config_error([] { mean_scale(1.0, Convention::sum, kSo, {5, 0}); }, "convention");
  expect_config_error([] { convention_scale(1.0, Convention::sum, kGo, {1, 2}); }, "convention");
}

// ---- estimator_at --------------------------------------------------------------

TEST(ThresholdMath, EstimatorAtRescalesRankAndTrims) {
  DetectorConfig c;  // train 20: n_full = 40, rank 30
  c.estimator = EstimatorKind::os;
  EXPECT_EQ(estimator_at(c, {20, 20}).rank, 30);
  EXPECT_EQ(estimator_at(c, {20, 5}).rank, 19);  // round(30 * 25 / 40 = 18.75)
  EXPECT_EQ(estimator_at(c, {0, 20}).rank, 15);
  EXPECT_EQ(estimator_at(c, {1, 0}).rank, 1);
  for (int left = 0; left <= 20; ++left)
    for (int right = 0; right <= 20; ++right) {
      if (left + right == 0) continue;
      const WindowCells w{left, right};
      const Estimator e = estimator_at(c, w);
      EXPECT_EQ(e.kind, EstimatorKind::os);
      EXPECT_EQ(e.rank, effective_rank(30, 40, left + right));
      EXPECT_GT(pfa_ub(e, w, 1.0), 0.0);  // always a valid estimator of the window
    }
  c.rank = 40;
  EXPECT_EQ(estimator_at(c, {20, 20}).rank, 40);
  EXPECT_EQ(estimator_at(c, {3, 0}).rank, 3);

  c = {};
  c.estimator = EstimatorKind::tm;
  c.trim_lo = 4;
  c.trim_hi = 8;
  Estimator e = estimator_at(c, {20, 20});
  EXPECT_EQ(e.kind, EstimatorKind::tm);
  EXPECT_EQ(e.trim_lo, 4);
  EXPECT_EQ(e.trim_hi, 8);
  e = estimator_at(c, {20, 5});  // floor(4 * 25/40), floor(8 * 25/40)
  EXPECT_EQ(e.trim_lo, 2);
  EXPECT_EQ(e.trim_hi, 5);
  c.trim_lo = 0;
  c.trim_hi = 39;
  for (int n = 1; n <= 40; ++n) {
    const WindowCells w{std::min(n, 20), n - std::min(n, 20)};
    e = estimator_at(c, w);
    EXPECT_LT(e.trim_lo + e.trim_hi, n);
    EXPECT_GT(pfa_ub(e, w, 1.0), 0.0);
  }

  for (EstimatorKind k : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so}) {
    c = {};
    c.estimator = k;
    EXPECT_EQ(estimator_at(c, {20, 3}).kind, k);
  }
}

// ---- validation --------------------------------------------------------------------

TEST(ThresholdMath, RejectsInvalidArguments) {
  const WindowCells w{10, 10};
  for (double bad : {-1.0, -1e-300, kNaN, kInf, -kInf}) {
    expect_config_error([&] { pfa_ub(kCa, w, bad); }, "scale");
    expect_config_error([&] { pfa(kGo, w, bad, 0.0, 1.0); }, "scale");
    expect_config_error([&] { pd(kSo, w, bad, 0.0, 1.0, 1.0); }, "scale");
    expect_config_error([&] { mean_scale(bad, Convention::sum, kCa, w); }, "scale");
    expect_config_error([&] { convention_scale(bad, Convention::sum, kCa, w); }, "scale");
    expect_config_error([&] { pfa(kCa, w, 1.0, bad, 1.0); }, "offset");
    expect_config_error([&] { pd(kCa, w, 1.0, bad, 1.0, 1.0); }, "offset");
    expect_config_error([&] { pd(kCa, w, 1.0, 0.0, 1.0, bad); }, "snr");
  }
  for (double bad : {0.0, -1.0, kNaN, kInf}) {
    expect_config_error([&] { pfa(kCa, w, 1.0, 1.0, bad); }, "noise_power");
    expect_config_error([&] { pd(kCa, w, 1.0, 1.0, bad, 1.0); }, "noise_power");
  }
  for (double bad : {0.0, -1e-3, 1.0 + 1e-15, 2.0, kNaN, kInf})
    for (const Estimator& e : all_estimators(w))
      expect_config_error([&] { scale_for_pfa_ub(e, w, bad); }, "pfa_ub", "(0, 1]");

  // Targets no finite scale reaches in doubles: Pfa_ub(DBL_MAX) ~ 5.6e-309 for one cell.
  const double tiny = std::numeric_limits<double>::denorm_min();
  expect_config_error([&] { scale_for_pfa_ub(kCa, {1, 0}, tiny); }, "pfa_ub", "finite scale");
  expect_config_error([&] { scale_for_pfa_ub(make(EstimatorKind::os, 1), {0, 1}, tiny); },
                      "pfa_ub", "finite scale");
  expect_config_error([&] { scale_for_pfa_ub(kSo, {1, 1}, tiny); }, "pfa_ub", "finite scale");

  // Windows.
  for (WindowCells bad : {WindowCells{0, 0}, WindowCells{-1, 3}, WindowCells{3, -1}}) {
    expect_config_error([&] { pfa_ub(kCa, bad, 1.0); }, "cells");
    expect_config_error([&] { pfa(kGo, bad, 1.0, 0.0, 1.0); }, "cells");
    expect_config_error([&] { pd(kSo, bad, 1.0, 0.0, 1.0, 0.0); }, "cells");
    expect_config_error([&] { scale_for_pfa_ub(kCa, bad, 0.5); }, "cells");
    expect_config_error([&] { sum_cells(kCa, bad); }, "cells");
    expect_config_error([&] { mean_scale(1.0, Convention::mean, kCa, bad); }, "cells");
    expect_config_error([&] { estimator_at(DetectorConfig{}, bad); }, "cells");
  }

  // OS rank and TM trims against the window they are applied to.
  for (int rank : {0, -1, 21})
    expect_config_error([&] { pfa_ub(make(EstimatorKind::os, rank), w, 1.0); }, "rank");
  expect_config_error([&] { scale_for_pfa_ub(make(EstimatorKind::os, 2), {1, 0}, 0.5); }, "rank");
  expect_config_error([&] { pfa_ub(make(EstimatorKind::tm, 1, -1, 0), w, 1.0); }, "trim_lo");
  expect_config_error([&] { pfa_ub(make(EstimatorKind::tm, 1, 0, -2), w, 1.0); }, "trim_hi");
  expect_config_error([&] { pfa_ub(make(EstimatorKind::tm, 1, 10, 10), w, 1.0); }, "trim_hi",
                      "trim_lo + trim_hi");
  expect_config_error([&] { sum_cells(make(EstimatorKind::tm, 1, 0, 1), {1, 0}); }, "trim_hi");
  // Rank and trims are ignored where they do not apply.
  EXPECT_NO_THROW(pfa_ub(make(EstimatorKind::ca, 99, -5, 77), w, 1.0));

  expect_config_error([&] { pfa_ub(make(static_cast<EstimatorKind>(42)), w, 1.0); }, "estimator");
  expect_config_error([&] { pfa_ub(kCa, w, 1.0, static_cast<Convention>(7)); }, "convention");

  // estimator_at against the config's full window.
  DetectorConfig c;
  expect_config_error([&] { estimator_at(c, {21, 0}); }, "cells", "train = 20");
  c.train = 0;
  expect_config_error([&] { estimator_at(c, {1, 0}); }, "train");
  c = {};
  c.estimator = EstimatorKind::os;
  for (int rank : {0, 41}) {
    c.rank = rank;
    expect_config_error([&] { estimator_at(c, {20, 20}); }, "rank");
  }
  c = {};
  c.estimator = EstimatorKind::tm;
  c.trim_lo = -1;
  expect_config_error([&] { estimator_at(c, {20, 20}); }, "trim_lo");
  c.trim_lo = 20;
  c.trim_hi = 20;
  expect_config_error([&] { estimator_at(c, {20, 20}); }, "trim_hi");
  c.estimator = static_cast<EstimatorKind>(9);
  expect_config_error([&] { estimator_at(c, {20, 20}); }, "estimator");
}

TEST(ThresholdMath, ErrorMessagesNameTheValue) {
  try {
    pfa(kCa, {10, 10}, 1.0, -2.5, 1.0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("offset = -2.5: ", 0), 0u) << e.what();
  }
  try {
    pfa_ub(kCa, {10, 10}, kNaN);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.value(), "nan") << e.what();
  }
  try {
    pfa_ub(kCa, {0, 0}, 1.0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.value(), "0+0") << e.what();
  }
}

}  // namespace
}  // namespace bfar
