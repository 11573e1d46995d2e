// square_root_rows(): four rows on the 3 pose parameters that a
// Gauss-Newton / Levenberg-Marquardt solver cannot tell from the
// correspondences' rows they replace (cost_model.hpp): with H = J^T J,
// g = J^T f and c = |f|^2 of those rows, the four rows f' and their 4 x 3
// Jacobian J' have
//
//   J'^T J' = H,   J'^T f' = g,   |f'|^2 = c,
//
// so every quantity of TinySolver's step (its Jacobi scaling from the column
// norms of J, sqrt(diag(H)); the regularised normal equations; the model's
// and the actual cost change) is the one it computes from the full rows.
// This is the square-root information form of the normal equations: with
// H = R^T R (Cholesky, R upper triangular),
//
//   J' = [R; 0],   f' = [R^-T g; sqrt(c - |R^-T g|^2)],
//
// where |R^-T g|^2 = g^T H^-1 g <= c is the part of the cost the linear model
// can remove (the rest is clamped at 0 against rounding). A singular H (too
// few independent constraints, e.g. every point-to-line normal parallel) has
// no Cholesky factor; then R = D^(1/2) V^T from H = V D V^T, and R^-T g is
// taken on the eigenvalues above the rounding of the largest (g lies in H's
// range). A nearly singular H keeps its Cholesky factor: its pivot along
// the ill-determined direction is of the size of H's rounding, but so is
// g's part along it, so R^-T g there stays of the rounding of |f|. Where
// rounding puts |R^-T g|^2 above c, the excess is taken off R^-T g, so that
// |f'|^2 = c always (J'^T f' then differs from g by as little).
// Rows that are not finite (H, g or c) give rows of NaN, so that the
// solver rejects the pose, as it would on the full rows.
//
// Contract: f has 4 entries, jacobian (when not null) 12, column-major 4 x 3.
// No errors, no allocation.
#pragma once

#include "bfar/odometry/cost_model.hpp"

namespace bfar::odometry {

inline constexpr int kSquareRootRows = 4;

/// f' and J' (column-major, may be null) of the normal equations `ne`.
void square_root_rows(const CostModel::NormalEquations& ne, double* f, double* jacobian) noexcept;

}  // namespace bfar::odometry
