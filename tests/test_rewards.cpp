// The four reward cases of SPEC §3.3 on a small hand-made state, and the coverage objective J.
#include <gtest/gtest.h>

#include <random>

#include "eisp/model/environment.h"
#include "eisp/model/tracking_model.h"
#include "eisp/planning/coverage.h"
#include "eisp/planning/rewards.h"
#include "eisp/world/sensor.h"
#include "test_support.h"

namespace eisp {
namespace {

TEST(Rewards, FourCasesByHand) {
  Scenario s = test::mars();
  s.grid = Grid(4, 4);
  s.start = 0;
  s.goal = s.grid.id(3, 3);
  s.energy = 10;
  s.planner.service_energy = 4;  // N = 4 / min(3, 2) = 2
  s.cells = {
      {{1, 1}, std::nullopt, std::vector<std::string>{"Rock", "Sedimentary", "Fossil"}},
      {{0, 3}, std::nullopt, std::vector<std::string>{"Flat", "No_Sample", "No_Sample"}},
      {{2, 1}, std::nullopt, std::vector<std::string>{"Soil", "Organic_Soil", "Biomarker"}},
  };
  const Environment env = Environment::realise(s);
  TrackingModel tm(s.grid, s.refinement);
  std::vector<std::uint8_t> visited(16, 0);
  for (CellId x : {s.grid.id(0, 0), s.grid.id(0, 1)}) {
    tm.apply(SimulatedSensor(s.grid, s.refinement, env).observe(x));
    visited[x] = 1;
  }
  const RewardModel model(s, 2.0);
  const auto R = model.compute(tm, visited);
  auto at = [&](int r, int c) { return R[s.grid.id(r, c)]; };
  // Observed and visited: -1.
  EXPECT_EQ(at(0, 0), -1.0);
  EXPECT_EQ(at(0, 1), -1.0);
  // Observed, not visited, a target below: sum_l P(l | m) r(l).
  EXPECT_NEAR(at(1, 1), 0.6 * 8, 1e-12);   // Sedimentary, seen from distance 1
  EXPECT_NEAR(at(2, 1), 0.34 * 6, 1e-12);  // Soil, seen from distance 2
  // Observed, not visited, no target below: r_eps.
  EXPECT_NEAR(at(0, 3), 0.1, 1e-12);  // Flat
  // Unobserved: N * sum r / (|X \ Obs| * |L|) = 2 * 14 / (7 * 2); 9 of 16 cells are observed.
  EXPECT_EQ(tm.unobserved_count(), 7);
  for (auto [r, c] : {std::pair{1, 3}, {2, 2}, {2, 3}, {3, 0}, {3, 1}, {3, 2}, {3, 3}})
    EXPECT_NEAR(at(r, c), 2.0, 1e-12);
}

TEST(Rewards, UnobservedRewardWithNoServiceEnergyIsZero) {
  Scenario s = test::mars();
  s.planner.service_energy = 0;
  const RewardModel model(s, 0.0);
  EXPECT_EQ(model.unobserved_reward(60), 0.0);
  EXPECT_NEAR(RewardModel(s, 2.5).unobserved_reward(50), 2.5 * 14 / (50.0 * 2), 1e-12);
}

CellId random_free_cell(const Grid& grid, std::mt19937& rng) {
  CellId x;
  do x = static_cast<CellId>(rng() % grid.size());
  while (grid.blocked(x));
  return x;
}

// f(instance, its coverage, rng, i) on `count` random instances of 2x2 to 6x6 grids (blocked
// cells, D up to 3), drawn from `rng`.
template <class F>
void on_random_coverages(std::mt19937& rng, int count, F&& f) {
  for (int i = 0; i < count; ++i) {
    const test::TinyInstance t = test::random_instance(rng, 2 + i % 5, 2 + (i / 5) % 5, 3);
    const Coverage cov(t.grid, t.rewards, t.D, t.lambda);
    f(t, cov, i);
  }
}

TEST(Coverage, MatchesTheDefinitionOnRandomPaths) {
  std::mt19937 rng(99);
  on_random_coverages(rng, 300, [&](const test::TinyInstance& t, const Coverage& cov, int) {
    std::vector<CellId> visited;
    const int n = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < n; ++k) visited.push_back(random_free_cell(t.grid, rng));
    EXPECT_NEAR(cov.objective(visited), test::coverage_by_definition(t.grid, t.rewards, t.D, t.lambda, visited), 1e-9);
  });
}

TEST(CoverageCount, FollowsTheObjectiveOfItsCellsThroughAddsAndRemovals) {
  // Random walks of adds and removals (repeats included) on random grids: after every change the
  // running J equals Coverage::objective of the multiset, and the definition's.
  std::mt19937 rng(20261222);
  on_random_coverages(rng, 200, [&](const test::TinyInstance& t, const Coverage& cov, int i) {
    std::vector<CellId> cells;
    CoverageCount count(cov);
    for (int k = 0; k < 40; ++k) {
      if (!cells.empty() && rng() % 3 == 0) {
        const std::size_t at = rng() % cells.size();
        count.remove(cells[at]);
        cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(at));
      } else {
        cells.push_back(random_free_cell(t.grid, rng));
        count.add(cells.back());
      }
      ASSERT_NEAR(count.objective(), cov.objective(cells), 1e-9) << "instance " << i << ", change " << k;
    }
    EXPECT_NEAR(count.objective(), test::coverage_by_definition(t.grid, t.rewards, t.D, t.lambda, cells), 1e-9);
    const CoverageCount fresh(cov, cells);
    EXPECT_NEAR(fresh.objective(), count.objective(), 1e-9);
  });
}

TEST(CoverageCount, HandComputedReplace) {
  // The corridor below: {0, 1} has J 4; 1 replaced by 3 ({0, 3}): cell 3 at 8, cell 2 seen from
  // 3 at 0.5 x 4, cell 1 from 0 at 0.5 x 2: 11; back: 4 again. Removing the last cell: 0.
  const Grid g(1, 4);
  const std::vector<double> R{-1, 2, 4, 8};
  const Coverage cov(g, R, 1, 0.5);
  const std::vector<CellId> start{0, 1}, one{1}, three{3};
  CoverageCount count(cov, start);
  EXPECT_DOUBLE_EQ(count.objective(), 4.0);
  count.replace(one, three);
  EXPECT_DOUBLE_EQ(count.objective(), 8 + 2 + 1);
  count.replace(three, one);
  EXPECT_DOUBLE_EQ(count.objective(), 4.0);
  count.remove(1);
  count.remove(0);
  EXPECT_DOUBLE_EQ(count.objective(), 0.0);
}

TEST(Coverage, HandComputedCorridor) {
  // 1x4 corridor, R = (-1, 2, 4, 8), D = 1, lambda = 0.5, visiting cells 0 and 1:
  // cell 1 seen from itself: 2; cell 2 from cell 1 at distance 1: 0.5 * 4; cell 3 unseen; cell 0 negative.
  const Grid g(1, 4);
  const std::vector<double> R{-1, 2, 4, 8};
  const Coverage cov(g, R, 1, 0.5);
  EXPECT_DOUBLE_EQ(cov.objective(std::vector<CellId>{0, 1}), 2 + 2);
  EXPECT_DOUBLE_EQ(cov.objective(std::vector<CellId>{0, 1, 2, 1}), 2 + 4 + 0.5 * 8);  // cell 3 seen from cell 2
}

}  // namespace
}  // namespace eisp
