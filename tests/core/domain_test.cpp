#include <gtest/gtest.h>

#include <cmath>

#include "bfar/core/domain.hpp"

namespace bfar {
namespace {

TEST(Domain, RawIsTheIdentity) {
  const DomainTable& t = domain_table(Domain::raw);
  for (int x = 0; x < 256; ++x) {
    EXPECT_EQ(t.fixed[x], static_cast<std::uint64_t>(x));
    EXPECT_EQ(t.value[x], x);
  }
}

class DomainTables : public ::testing::TestWithParam<Domain> {};

TEST_P(DomainTables, FixedPointIsExactMonotoneAndClose) {
  const DomainTable& t = domain_table(GetParam());
  for (int x = 0; x < 256; ++x) {
    EXPECT_EQ(t.value[x], std::ldexp(static_cast<double>(t.fixed[x]), -t.frac_bits));
    const double exact = to_domain(x, GetParam());
    EXPECT_LE(std::abs(t.value[x] - exact), exact * std::ldexp(1.0, -t.frac_bits)) << "x = " << x;
    if (x > 0) {
      EXPECT_GT(t.fixed[x], t.fixed[x - 1]);
    }
  }
}

TEST_P(DomainTables, LargestWindowSumFitsIn64Bits) {
  const DomainTable& t = domain_table(GetParam());
  const double max_sum = static_cast<double>(t.fixed[255]) * 2.0 * kMaxTrainPerSide;
  EXPECT_LT(max_sum, std::ldexp(1.0, 64));
}

INSTANTIATE_TEST_SUITE_P(All, DomainTables,
                         ::testing::Values(Domain::raw, Domain::amplitude, Domain::power),
                         [](const ::testing::TestParamInfo<Domain>& p) {
                           return std::string(to_string(p.param));
                         });

TEST(Domain, NavtechCountsAreHalfDecibels) {
  EXPECT_DOUBLE_EQ(to_domain(20.0, Domain::power), 10.0);     // 10 dB
  EXPECT_DOUBLE_EQ(to_domain(40.0, Domain::amplitude), 10.0);  // 20 dB of power
  EXPECT_DOUBLE_EQ(domain_table(Domain::power).value[20], 10.0);
}

}  // namespace
}  // namespace bfar
