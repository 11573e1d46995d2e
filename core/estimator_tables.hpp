// The tables every backend builds from a DetectorConfig before it runs: the
// estimator of each window size, and the uint8 lookup tables that turn a
// detection test into an integer comparison. The scalar oracle, the SIMD
// driver and the OpenCL host code all take them from here, so the three
// cannot drift apart and every backend stays bit-identical to the oracle.
// Built with the reference arithmetic of reference_rows.hpp (threshold_of,
// count_below, mean_factor). Internal to bfar (not installed).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/threshold_math.hpp"

namespace bfar::reference {

/// The estimator of a CUT with n training cells, indexed by n = 0 ..
/// full_window_cells() (at 0 only the kind: no cell is tested without
/// training cells). OS ranks and TM trims depend on n only, not on which side
/// holds the cells. Empty when the detector uses no estimator.
std::vector<Estimator> estimators_by_cells(const DetectorConfig& config);

/// limit[x] for a mean over m cells: the number of exact window sums U (of
/// domain fixed-point values, U in [0, fixed[255] * m]) with
/// threshold_of(U * c_m) < value[x]. T is nondecreasing in U, so a cell of
/// value x is a detection exactly when U < limit[x].
std::array<std::uint64_t, 256> mean_limits(const DetectorConfig& config, const DomainTable& table,
                                           int m);

/// The same table, searched from another window size's: `near` holds
/// mean_limits(config, table, near_m), scaled by m / near_m as the guess of
/// each entry. Equal to mean_limits(config, table, m), in about a twelfth of
/// its time (the OpenCL host's tables of every window size).
std::array<std::uint64_t, 256> mean_limits_near(const DetectorConfig& config, const DomainTable& table,
                                                int m, const std::array<std::uint64_t, 256>& near,
                                                int near_m);

/// OS: q[x] = max{y : threshold_of(value[y]) < value[x]}, or -1 when there is
/// none. T(value[y]) is nondecreasing in y, so a cell of value x is a
/// detection exactly when the rank-th smallest window cell is <= q[x].
std::array<int, 256> rank_levels(const DetectorConfig& config, const DomainTable& table);

/// The smallest x from which every value is above `level` (value[x] > level),
/// 256 when value[255] is not: the fixed detector's test x >= it for T = b.
int first_level_above(const DomainTable& table, double level);
/// As first_level_above, with value[x] >= level: k-strongest's z_min.
int first_level_at_least(const DomainTable& table, double level);

}  // namespace bfar::reference
