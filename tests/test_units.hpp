// Angle constants of the test suites, defined once: the files of a suite are
// compiled as one unity source (tests/CMakeLists.txt), where two files'
// private constants of one name would clash.
#pragma once

#include <numbers>

namespace bfar::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace bfar::test
