// The route annealing of bnb's late stage (route_anneal.h): what it returns is a plan of the DAG
// with its exact J, never below the plan it started from nor above the brute-force optimum, and
// it finds a detour that a hill climb from the least-energy path needs.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "eisp/planning/coverage.h"
#include "eisp/planning/planners/brute_force_planner.h"
#include "eisp/planning/planners/route_anneal.h"
#include "test_support.h"

namespace eisp {
namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point in_ms(double ms) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms));
}

TEST(RouteAnneal, EveryPlanIsAPlanOfTheDagWithItsJBetweenTheStartAndTheOptimum) {
  std::mt19937 rng(20261222);
  BruteForcePlanner brute;
  int improved = 0;
  for (int k = 0; k < 150; ++k) {
    const test::BuiltInstance b = test::random_built(rng, 3 + k % 3, 3 + k % 4, 8);
    const PlanRequest request = b.request(b.dag.source());
    const Coverage coverage(b.t.grid, b.t.rewards, b.t.D, b.t.lambda);
    const std::vector<ProductNode> start = least_energy_path(b.dag, request.source);
    const double J0 = coverage.objective(path_cells(b.dag, start));
    const AnnealResult r = anneal_route(request, coverage, start, in_ms(2), static_cast<std::uint64_t>(k));
    SCOPED_TRACE("instance " + std::to_string(k));
    test::expect_plan_of_dag(b.dag, request.source, r.path);
    const double J = test::coverage_by_definition(b.t.grid, b.t.rewards, b.t.D, b.t.lambda, path_cells(b.dag, r.path));
    EXPECT_NEAR(r.objective, J, 1e-9);
    EXPECT_GE(r.objective, J0 - 1e-12);
    EXPECT_LE(r.objective, brute.solve(request).objective + 1e-9);
    improved += r.objective > J0 + 1e-9;
  }
  EXPECT_GT(improved, 0);  // (the least-energy path is not the best plan of every instance)
}

TEST(RouteAnneal, FindsTheDetourOverTheRewardOffTheShortestPath) {
  // 3x3, start [0,0], goal [0,2], 4 energy (2 spare moves), D = 0: only the cell [1,1] has a
  // reward (10). The least-energy path [0,0] [0,1] [0,2] sees nothing; the best plans step on
  // [1,1]: J = 10, e.g. S E E N (a pair of opposite moves put in around the path) or E S E N.
  const Grid grid(3, 3);
  std::vector<double> rewards(9, 0.0);
  rewards[4] = 10;
  const ProductDag dag = ProductDag::build(grid, 0, 2, 4);
  const PlanRequest request{&grid, &dag, dag.source(), rewards, 0, 0.5, 1, INT64_MAX, {}};
  const Coverage coverage(grid, rewards, 0, 0.5);
  const std::vector<ProductNode> start = least_energy_path(dag, request.source);
  ASSERT_EQ(start.size(), 3u);
  const AnnealResult r = anneal_route(request, coverage, start, in_ms(50), 1);
  test::expect_plan_of_dag(dag, request.source, r.path);
  EXPECT_DOUBLE_EQ(r.objective, 10.0);
  const auto cells = path_cells(dag, r.path);
  EXPECT_NE(std::find(cells.begin(), cells.end(), 4), cells.end());
  EXPECT_GT(r.evaluations, 0);
}

TEST(RouteAnneal, APassedDeadlineReturnsTheStart) {
  const Grid grid(1, 3);
  const std::vector<double> rewards = {1, 2, 3};
  const ProductDag dag = ProductDag::build(grid, 0, 2, 4);
  const PlanRequest request{&grid, &dag, dag.source(), rewards, 1, 0.5, 1, INT64_MAX, {}};
  const Coverage coverage(grid, rewards, 1, 0.5);
  const std::vector<ProductNode> start = least_energy_path(dag, request.source);
  const AnnealResult late = anneal_route(request, coverage, start, Clock::now() - std::chrono::seconds(1), 7);
  EXPECT_EQ(late.path, start);
  EXPECT_EQ(late.evaluations, 0);
  EXPECT_DOUBLE_EQ(late.objective, coverage.objective(path_cells(dag, start)));
}

}  // namespace
}  // namespace eisp
