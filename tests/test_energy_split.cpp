// The energy split of Alg. 2 (SPEC §3.1): seeded draws, their distribution, the edge cases.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "eisp/input_error.h"
#include "eisp/planning/energy_split.h"
#include "test_support.h"

namespace eisp {
namespace {

TEST(EnergySplit, MarsWithItsSeed) {
  const Scenario s = test::mars();
  const EnergySplit a = EnergySplit::compute(s);
  EXPECT_EQ(a.E, 22);
  EXPECT_EQ(a.E_goal, 13);
  // Regression pin of the seeded draw (planner.seed 3): alpha = (1 Fossil, 1 Biomarker).
  EXPECT_EQ(a.E_kappa, 5);
  EXPECT_EQ(a.E_eps, 17);
  EXPECT_DOUBLE_EQ(a.N, 2.5);
  // The same seed gives the same split.
  EXPECT_EQ(EnergySplit::compute(s).E_kappa, a.E_kappa);
}

TEST(EnergySplit, DrawsFollowTheConditionedGeometric) {
  // Accepted draws of Alg. 2 have P(aF, aB) proportional to p^2 (1-p)^(aF+aB) on 3 aF + 2 aB < 9.
  Scenario s = test::mars();
  std::map<int, double> want;
  double total = 0;
  for (int f = 0; f < 4; ++f)
    for (int b = 0; b < 5; ++b)
      if (3 * f + 2 * b < 9) {
        const double w = std::pow(0.5, f + b);
        want[3 * f + 2 * b] += w;
        total += w;
      }
  std::map<int, int> got;
  const int n = 40000;
  for (int seed = 0; seed < n; ++seed) {
    s.planner.seed = seed;
    const EnergySplit a = EnergySplit::compute(s);
    ASSERT_LT(a.E_kappa, a.E - a.E_goal);
    ASSERT_EQ(a.E_eps, a.E - a.E_kappa);
    ASSERT_DOUBLE_EQ(a.N, a.E_kappa / 2.0);
    ++got[a.E_kappa];
  }
  for (const auto& [kappa, w] : want) EXPECT_NEAR(got[kappa] / double(n), w / total, 0.01) << "E_kappa " << kappa;
  for (const auto& [kappa, count] : got) EXPECT_TRUE(want.count(kappa)) << "impossible E_kappa " << kappa;
}

TEST(EnergySplit, BudgetEqualToTheLeastEnergyGivesNoServiceEnergy) {
  Scenario s = test::mars();
  s.energy = 13;
  const EnergySplit a = EnergySplit::compute(s);
  EXPECT_EQ(a.E_kappa, 0);
  EXPECT_EQ(a.E_eps, 13);
  EXPECT_EQ(a.N, 0);
}

TEST(EnergySplit, BudgetBelowTheLeastEnergyIsAnInputError) {
  Scenario s = test::mars();
  s.energy = 12;
  try {
    EnergySplit::compute(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "energy: 12 is below the least energy to the goal, 13");
  }
}

TEST(EnergySplit, FixedServiceEnergy) {
  Scenario s = test::mars();
  s.planner.service_energy = 6;
  const EnergySplit a = EnergySplit::compute(s);
  EXPECT_EQ(a.E_kappa, 6);
  EXPECT_EQ(a.E_eps, 16);
  EXPECT_DOUBLE_EQ(a.N, 3.0);
  s.planner.service_energy = 10;  // leaves E_eps = 12 < 13
  EXPECT_THROW(EnergySplit::compute(s), InputError);
}

TEST(EnergySplit, EntryCostsCountInTheLeastEnergy) {
  Scenario s = test::mars();
  std::vector<int> cost(64, 1);
  cost[s.grid.id(0, 1)] = 3;
  cost[s.grid.id(1, 0)] = 3;  // every way out of the start costs 3
  s.grid = Grid(8, 8, {}, cost);
  EXPECT_EQ(EnergySplit::compute(s).E_goal, 15);
}

}  // namespace
}  // namespace eisp
