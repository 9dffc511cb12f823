// The scenario generator follows SPEC §4's recipe: conditioned geometric counts, uniform
// locations away from start and goal, chains drawn conditioned on the planted symbols.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "eisp/evaluation/scenario_generator.h"
#include "eisp/input_error.h"
#include "eisp/model/environment.h"

namespace eisp {
namespace {

int count_of(const Scenario& s, const std::string& symbol) {
  int n = 0;
  for (const auto& c : s.cells) n += c.symbol == symbol ? 1 : 0;
  return n;
}

TEST(Generator, CountsFollowTheConditionedGeometric) {
  // Two types with p = 0.5: P(a, nu - a) is proportional to 0.5^(nu+2), uniform over a = 0..nu.
  constexpr int kSeeds = 1000;
  constexpr int kNu = 4;
  std::map<int, int> fossils;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const Scenario s = generate_scenario({6, 6, 23, kNu}, seed);
    ASSERT_EQ(static_cast<int>(s.cells.size()), kNu);
    EXPECT_EQ(count_of(s, "Fossil") + count_of(s, "Biomarker"), kNu);
    ++fossils[count_of(s, "Fossil")];
  }
  // 4 standard deviations of a binomial frequency around 1/5.
  const double sd = std::sqrt(0.2 * 0.8 / kSeeds);
  for (int a = 0; a <= kNu; ++a) EXPECT_NEAR(fossils[a] / double(kSeeds), 0.2, 4 * sd) << "Fossil count " << a;
}

TEST(Generator, DrawTypeCountsWeighsCompositionsByThePmfProduct) {
  // p = (0.3, 0.6), total 2: weights 0.7^a 0.4^b over (2,0), (1,1), (0,2).
  const std::vector<double> p = {0.3, 0.6};
  const double w[3] = {0.4 * 0.4, 0.7 * 0.4, 0.7 * 0.7};  // a = 0, 1, 2
  const double sum = w[0] + w[1] + w[2];
  constexpr int kDraws = 20000;
  int seen[3] = {0, 0, 0};
  Rng rng(42);
  for (int i = 0; i < kDraws; ++i) {
    const auto c = draw_type_counts(p, 2, rng);
    ASSERT_EQ(c[0] + c[1], 2);
    ++seen[c[0]];
  }
  for (int a = 0; a < 3; ++a) {
    const double q = w[a] / sum;
    EXPECT_NEAR(seen[a] / double(kDraws), q, 4 * std::sqrt(q * (1 - q) / kDraws)) << a;
  }
  Rng one(1);
  EXPECT_EQ(draw_type_counts(std::vector<double>{0.5, 0.5, 0.5}, 0, one), (std::vector<int>{0, 0, 0}));
}

TEST(Generator, LocationsAreDistinctUniformAndAvoidStartAndGoal) {
  constexpr int kSeeds = 2000;
  constexpr int kNu = 3;
  std::map<CellId, int> hits;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const Scenario s = generate_scenario({4, 4, 15, kNu}, seed);
    EXPECT_EQ(s.start, s.grid.id(0, 0));
    EXPECT_EQ(s.goal, s.grid.id(3, 2));
    std::set<CellId> cells;
    for (const auto& c : s.cells) {
      const CellId x = s.grid.id(c.cell);
      EXPECT_NE(x, s.start);
      EXPECT_NE(x, s.goal);
      EXPECT_TRUE(cells.insert(x).second);
      ++hits[x];
    }
  }
  // Each of the 14 cells holds a target with probability 3/14.
  EXPECT_EQ(hits.size(), 14u);
  const double q = double(kNu) / 14;
  for (const auto& [x, n] : hits) EXPECT_NEAR(n / double(kSeeds), q, 4 * std::sqrt(q * (1 - q) / kSeeds)) << x;
}

TEST(Generator, ChainsAreDrawnConditionedOnThePlantedSymbols) {
  // P(Sedimentary | Fossil) = 0.5*0.6 / (0.5*0.6 + 0.5*0.1) = 6/7 under the Mars refinement;
  // a non-target cell is never a target and is Flat with probability 0.2 / P(No_Sample).
  int fossils = 0, sedimentary = 0, others = 0, flat = 0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const Scenario s = generate_scenario({5, 5, 20, 4}, seed);
    const Environment env = Environment::realise(s);
    std::set<CellId> planted;
    for (const auto& c : s.cells) {
      const CellId x = s.grid.id(c.cell);
      planted.insert(x);
      EXPECT_EQ(s.refinement.name(env.ground_truth(x)), *c.symbol);
      if (*c.symbol == "Fossil") {
        ++fossils;
        sedimentary += s.refinement.name(env.symbol(x, 1)) == "Sedimentary" ? 1 : 0;
      }
    }
    for (CellId x = 0; x < s.grid.size(); ++x) {
      if (planted.count(x)) continue;
      EXPECT_LT(s.target_index(env.ground_truth(x)), 0);
      ++others;
      flat += s.refinement.name(env.symbol(x, 2)) == "Flat" ? 1 : 0;
    }
  }
  const double q_sed = 6.0 / 7.0;
  EXPECT_NEAR(sedimentary / double(fossils), q_sed, 4 * std::sqrt(q_sed * (1 - q_sed) / fossils));
  const double no_sample = 0.4 * (0.5 * 0.4 + 0.5 * 0.9) + 0.4 * (0.4 * 0.3 + 0.6 * 0.9) + 0.2;
  const double q_flat = 0.2 / no_sample;
  EXPECT_NEAR(flat / double(others), q_flat, 4 * std::sqrt(q_flat * (1 - q_flat) / others));
}

TEST(Generator, SameSeedSameScenarioAndSeedsFitInADouble) {
  const Scenario a = generate_scenario({8, 8, 29, 6}, 123);
  const Scenario b = generate_scenario({8, 8, 29, 6}, 123);
  const Scenario c = generate_scenario({8, 8, 29, 6}, 124);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_EQ(a.cells[i].cell, b.cells[i].cell);
    EXPECT_EQ(a.cells[i].symbol, b.cells[i].symbol);
  }
  EXPECT_EQ(a.environment_seed, b.environment_seed);
  EXPECT_NE(a.environment_seed, c.environment_seed);
  EXPECT_LE(a.environment_seed, kSeedMask);
  EXPECT_EQ(a.planner.seed, std::floor(a.planner.seed));
  EXPECT_LE(a.planner.seed, double(kSeedMask));
  EXPECT_NE(scenario_seed(1, 0, 1), scenario_seed(1, 1, 0));
  EXPECT_LE(scenario_seed(1, 6, 9), kSeedMask);
}

TEST(Generator, RejectsImpossibleCasesNamingTheField) {
  auto field = [](GeneratorCase c) {
    try {
      generate_scenario(c, 1);
    } catch (const InputError& e) {
      return e.path();
    }
    return std::string("none");
  };
  EXPECT_EQ(field({4, 4, 15, 15}), "targets");
  EXPECT_EQ(field({4, 4, 3, 1}), "energy");
  EXPECT_EQ(field({4, 1, 15, 1}), "cols");
  EXPECT_EQ(field({0, 4, 15, 1}), "rows");
  EXPECT_EQ(field({4, 4, 15, 14}), "none");
}

}  // namespace
}  // namespace eisp
