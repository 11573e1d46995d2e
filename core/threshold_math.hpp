// Threshold math: false-alarm and detection probabilities of every estimator,
// and the scale that gives a wanted false-alarm upper bound.
//
// Model (docs/architecture.md, *Conventions*; paper §III): in the power domain, noise cells are
// i.i.d. exponential of mean power mu (square-law detector); the CUT is independent of the training
// cells. For any estimator Z,
//   Pfa(a, b, mu) = P(X > aZ + b) = E[exp(-(aZ + b)/mu)] = Pfa_ub(a) * exp(-b/mu),
//   Pfa_ub(a)     = M(a) = E[exp(-a Z/mu)]   (the paper's eq. (9) with b = 0),
// and for a Swerling-I target of average SNR S (CUT mean mu(1+S)),
//   Pd(a, b, mu, S) = Pfa_ub(a/(1+S)) * exp(-b/(mu(1+S))).
// The paper's mu is the per-quadrature variance, so its exp(-b/(2mu)) is the
// same expression as exp(-b/mu) here.
//
// Closed forms of M for n = n_left + n_right training cells (mean convention):
//   CA  (1 + a/n)^(-n)
//   GO/SO  Gamma-race sums for one-sided means of m1, m2 cells
//          (Hansen–Sawyers, Weiss; unequal halves of truncated windows too)
//   OS(k)  prod_{i=0}^{k-1} (n-i) / (n-i+a)                       (Rohling)
//   TM(lo, hi)  prod_i (1 + a c_i / K)^(-1) over the exponential spacings
//          with K = n-lo-hi kept cells                         (Gandhi–Kassam)
//
// Conventions. The detector's Z is a *mean* (Convention::mean). The paper
// writes Z as the *sum* of the cells (Convention::sum): a_mean = a_sum * s,
// with s the number of cells in the sum (sum_cells()): n for CA, the cells of
// one side for GO/SO (equal halves only), n-lo-hi for TM, 1 for OS.
//
// The paper's Pfa_ub column. Its text says N = 20 is half the window and
// writes Pfa_ub = (1+a)^(-2N), but the column it prints for
// a = 0, 0.25, 0.5, 1, 2, 3 — 1, 0.0115, 0.0003, 9.5e-7, 2.9e-10, 9.1e-13 —
// is (1+a)^(-20): the sum convention with n = 20 training cells in all
// (10 per side), i.e. pfa_ub(CA, {10, 10}, a, Convention::sum), or
// `bfar pfa --estimator ca --train 10 --guard 2 --scale A --convention sum`.
// (The listed a = 0.1 has no entry: 1.1^-20 = 0.149.)
//
// All functions are pure, thread-safe and throw ConfigError on invalid
// arguments (negative scale or offset, non-positive noise power, rank or
// trims that do not fit the window, pfa_ub outside (0, 1]).
#pragma once

#include <string_view>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/window.hpp"

namespace bfar {

enum class Convention { mean, sum };
std::string_view to_string(Convention convention) noexcept;
Convention parse_convention(std::string_view text, std::string_view field = "convention");

/// An estimator as applied in one window: rank and trims are those of the
/// window itself (already rescaled for truncation).
struct Estimator {
  EstimatorKind kind = EstimatorKind::ca;
  int rank = 1;     ///< OS, 1-based, <= n
  int trim_lo = 0;  ///< TM
  int trim_hi = 0;  ///< TM
};

/// The estimator the kernels use for a CUT whose window has `cells`
/// (applies effective_rank / effective_trim to the config's full-window values).
Estimator estimator_at(const DetectorConfig& config, WindowCells cells);

/// Number of cells in the sum-convention Z (see above).
double sum_cells(const Estimator& estimator, WindowCells cells);

/// a in the mean convention from a in `convention`.
double mean_scale(double a, Convention convention, const Estimator& estimator, WindowCells cells);
/// a in `convention` from a in the mean convention.
double convention_scale(double a_mean, Convention convention, const Estimator& estimator,
                        WindowCells cells);

/// Pfa upper bound (b = 0, or mu -> infinity): E[exp(-a Z / mu)].
double pfa_ub(const Estimator& estimator, WindowCells cells, double a,
              Convention convention = Convention::mean);
/// Pfa = pfa_ub(a) * exp(-b / noise_power); b and noise_power in power units.
double pfa(const Estimator& estimator, WindowCells cells, double a, double b, double noise_power,
           Convention convention = Convention::mean);
/// Pd of a Swerling-I target of average SNR `snr` (linear, not dB).
double pd(const Estimator& estimator, WindowCells cells, double a, double b, double noise_power,
          double snr, Convention convention = Convention::mean);
/// The a >= 0 with pfa_ub(a) == target (target in (0, 1]); closed form for
/// CA, a monotone root search (relative accuracy 1e-12) otherwise.
double scale_for_pfa_ub(const Estimator& estimator, WindowCells cells, double target,
                        Convention convention = Convention::mean);

/// scale_for_pfa_ub for `config`'s estimator over its full window (train
/// cells on both sides). Throws ConfigError for an invalid window or target.
double scale_for_pfa_ub(const DetectorConfig& config, double target,
                        Convention convention = Convention::mean);

/// CA-CFAR with `train` + `guard` cells per side in `domain`, its scale a set
/// so that Pfa_ub = pfa (validated).
DetectorConfig ca_cfar(double pfa, int train = 20, int guard = 2, Domain domain = Domain::power);

}  // namespace bfar
