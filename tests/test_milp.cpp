// The MILP backend on CBC: exact optimum against brute force on random tiny instances, the
// model size on a hand-counted instance, limits, warm starts, silence and thread independence.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "eisp/planning/coverage.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/planning/planners/brute_force_planner.h"
#include "eisp/planning/planners/milp_planner.h"
#include "test_support.h"

namespace eisp {
namespace {

struct Instance {
  Grid grid;
  ProductDag dag;
  std::vector<double> rewards;
  int D = 0;
  double lambda = 0.5;
  PlanRequest request(ProductNode source, double time_limit = 60, std::int64_t node_limit = INT64_MAX) const {
    return PlanRequest{&grid, &dag, source, rewards, D, lambda, time_limit, node_limit, {}};
  }
};

double random_reward(std::mt19937& rng) {
  switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
    case 0:
      return -1;
    case 1:
      return 0;
    case 2:
      return 0.1;
    default:
      return std::uniform_real_distribution<double>(0.5, 8)(rng);
  }
}

// A random grid with blocks and costs in which goal is reachable from start.
Grid random_grid(std::mt19937& rng, int n, CellId start, CellId goal) {
  for (;;) {
    std::vector<std::uint8_t> blocked(n * n, 0);
    std::vector<int> cost(n * n);
    for (int x = 0; x < n * n; ++x) {
      blocked[x] = x != start && x != goal && std::bernoulli_distribution(0.2)(rng);
      cost[x] = std::uniform_int_distribution<int>(1, 3)(rng);
    }
    Grid grid(n, n, blocked, cost);
    if (grid.least_energy_from(start)[goal] >= 0) return grid;
  }
}

Instance random_instance(std::mt19937& rng) {
  const int n = std::uniform_int_distribution<int>(3, 4)(rng);
  std::uniform_int_distribution<CellId> any_cell(0, n * n - 1);
  const CellId start = any_cell(rng);
  CellId goal = any_cell(rng);
  while (goal == start) goal = any_cell(rng);
  Instance in;
  in.grid = random_grid(rng, n, start, goal);
  const int least = in.grid.least_energy_from(start)[goal];
  in.dag = ProductDag::build(in.grid, start, goal, least + std::uniform_int_distribution<int>(0, 4)(rng));
  for (int x = 0; x < n * n; ++x) in.rewards.push_back(random_reward(rng));
  in.D = std::uniform_int_distribution<int>(0, 2)(rng);
  in.lambda = std::bernoulli_distribution(0.5)(rng) ? 0.5 : 0.7;
  return in;
}

TEST(Milp, MatchesBruteForceOnRandomTinyInstances) {
  std::mt19937 rng(20231);
  MilpPlanner milp;
  BruteForcePlanner brute;
  for (int trial = 0; trial < 120; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Instance in = random_instance(rng);
    // Every third instance plans from an inner node, as later mission steps do.
    ProductNode source = in.dag.source();
    if (trial % 3 == 2) {
      const auto reach = in.dag.reachable_from(source);
      source = reach[std::uniform_int_distribution<std::size_t>(0, reach.size() - 1)(rng)];
    }
    test::expect_same_optimum(brute, milp, in.request(source));
  }
}

// 1x3 corridor, start [0,0], goal [0,2], energy 4, D = 1, all rewards 1.
Instance corridor() {
  Instance in;
  in.grid = Grid(1, 3);
  in.dag = ProductDag::build(in.grid, 0, 2, 4);
  in.rewards = {1, 1, 1};
  in.D = 1;
  return in;
}

TEST(Milp, ModelSizeOnHandCountedCorridor) {
  const Instance in = corridor();
  // Nodes (0,4) (1,3) (0,2) (2,2) (1,1) (2,0); (0,0) cannot reach the goal.
  ASSERT_EQ(in.dag.node_count(), 6);
  ASSERT_EQ(in.dag.edge_count(), 5);
  MilpPlanner milp;
  const PlanResult r = milp.solve(in.request(in.dag.source()));
  EXPECT_EQ(r.binaries, 5 + 2);                   // edges + two goal nodes to t
  EXPECT_EQ(r.continuous, 3 + (2 + 3 + 2));       // y per cell + o_{c,v} with |c-v| <= 1
  EXPECT_EQ(r.constraints, (6 + 1) + 3 + 7 + 3);  // flow + y + o <= y + sum_v o <= 1
  EXPECT_EQ(r.status, PlanStatus::optimal);
  EXPECT_NEAR(r.objective, 3.0, 1e-9);
  EXPECT_NEAR(r.bound, 3.0, 1e-6);
  EXPECT_EQ(r.cells.back(), 2);
}

// The model and CBC run in a child process (docs/design.md 30): its CPU time is reported, which
// the caller's process clock does not see, and is no more than the step's wall time (CBC runs on
// one thread) and above zero.
TEST(Milp, AStepReportsTheCpuTimeOfItsChildProcess) {
  const Instance in = corridor();
  MilpPlanner milp;
  const PlanResult r = milp.solve(in.request(in.dag.source()));
  ASSERT_EQ(r.status, PlanStatus::optimal);
  EXPECT_GT(r.child_cpu_ms, 0);
  EXPECT_LE(r.child_cpu_ms, r.solve_ms);
}

TEST(Milp, SourceAtGoalNeedsNoSolver) {
  const Instance in = corridor();
  const ProductNode goal_node = in.dag.find(2, 2);
  ASSERT_NE(goal_node, kNoNode);
  MilpPlanner milp;
  const PlanResult r = milp.solve(in.request(goal_node));
  EXPECT_EQ(r.path, std::vector<ProductNode>{goal_node});
  EXPECT_EQ(r.status, PlanStatus::optimal);
  EXPECT_NEAR(r.objective, 1.5, 1e-12);  // from the goal: cell 2 (weight 1) and cell 1 (0.5)
  EXPECT_DOUBLE_EQ(r.bound, r.objective);
  EXPECT_EQ(r.binaries, 0);
  EXPECT_EQ(r.child_cpu_ms, 0);  // no child
}

Instance larger_instance(int n, int slack, unsigned seed) {
  std::mt19937 rng(seed);
  Instance in;
  in.grid = Grid(n, n);
  const CellId goal = in.grid.id(n - 1, n - 2);
  in.dag = ProductDag::build(in.grid, 0, goal, in.grid.least_energy_from(0)[goal] + slack);
  for (int x = 0; x < n * n; ++x) in.rewards.push_back(std::uniform_real_distribution<double>(0.1, 8)(rng));
  in.D = 2;
  return in;
}

TEST(Milp, TimeLimitReturnsAValidPathAndAnHonestBound) {
  const Instance in = larger_instance(10, 16, 5);
  MilpPlanner milp;
  const PlanRequest req = in.request(in.dag.source(), 0.05);
  const PlanResult r = milp.solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_GE(r.bound, r.objective);
  if (r.status != PlanStatus::optimal) {
    EXPECT_FALSE(r.proven_optimal());
  }
  EXPECT_NEAR(r.objective, Coverage(in.grid, in.rewards, in.D, in.lambda).objective(r.cells), 1e-12);
}

TEST(Milp, AGapToleranceGivesAnHonestBoundAndNeverClaimsOptimality) {
  // CBC may end within the tolerance with the incumbent as its reported bound: the bound given
  // is then at least J / (1 - tolerance), and the step is never called optimal.
  const Instance in = larger_instance(6, 6, 7);
  BnbPlanner bnb;  // (equal to CBC and brute force: tests/test_bnb.cpp, the contract suite)
  MilpPlanner milp;
  const PlanResult exact = bnb.solve(in.request(in.dag.source(), 60));
  ASSERT_EQ(exact.status, PlanStatus::optimal);
  const double want = exact.objective;
  PlanRequest req = in.request(in.dag.source(), 60);
  req.gap_tolerance = 0.05;
  const PlanResult r = milp.solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_EQ(r.status, PlanStatus::within_gap);
  EXPECT_GE(r.bound, want - 1e-6);
  EXPECT_GE(r.bound, r.objective / 0.95 - 1e-9);
  EXPECT_GE(r.objective, 0.95 * want - 1e-6);
}

TEST(Milp, NoTimeAtAllFallsBackOrKeepsTheWarmStart) {
  const Instance in = larger_instance(6, 4, 4);
  MilpPlanner milp;
  const PlanResult cold = milp.solve(in.request(in.dag.source(), 0));
  EXPECT_EQ(cold.status, PlanStatus::fallback);
  EXPECT_EQ(cold.path, least_energy_path(in.dag, in.dag.source()));
  EXPECT_GE(cold.bound, cold.objective);

  // A warm start other than the least-energy path: the first path found by always going first.
  std::vector<ProductNode> warm{in.dag.source()};
  while (!in.dag.is_goal(warm.back())) warm.push_back(in.dag.successors(warm.back()).back());
  PlanRequest req = in.request(in.dag.source(), 0);
  req.warm_start = warm;
  const PlanResult r = milp.solve(req);
  EXPECT_EQ(r.status, PlanStatus::time_limit);
  EXPECT_EQ(r.path, warm);
  EXPECT_GE(r.bound, r.objective);
}

TEST(Milp, NodeLimitStopsTheSearch) {
  const Instance in = larger_instance(5, 4, 9);
  MilpPlanner milp;
  const PlanRequest req = in.request(in.dag.source(), 60, 1);
  const PlanResult r = milp.solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_GE(r.bound, r.objective);
  EXPECT_NE(r.status, PlanStatus::time_limit);
}

TEST(Milp, PrintsNothing) {
  const Instance in = larger_instance(4, 4, 3);
  MilpPlanner milp;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const PlanResult r = milp.solve(in.request(in.dag.source()));
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  EXPECT_EQ(r.status, PlanStatus::optimal);
}

TEST(Milp, ParallelSolvesAreIndependent) {
  const Instance a = larger_instance(4, 4, 11), b = larger_instance(4, 6, 12);
  const PlanResult ra = MilpPlanner().solve(a.request(a.dag.source()));
  const PlanResult rb = MilpPlanner().solve(b.request(b.dag.source()));
  PlanResult pa, pb;
  std::thread ta([&] { pa = MilpPlanner().solve(a.request(a.dag.source())); });
  std::thread tb([&] { pb = MilpPlanner().solve(b.request(b.dag.source())); });
  ta.join();
  tb.join();
  EXPECT_NEAR(pa.objective, ra.objective, 1e-6);
  EXPECT_NEAR(pb.objective, rb.objective, 1e-6);
  EXPECT_EQ(pa.status, PlanStatus::optimal);
  EXPECT_EQ(pb.status, PlanStatus::optimal);
}

// A 2x2 world, start 0 and goal 3 with 2 moves to spare, rewards only where the robot stands
// (D = 0): J of 0-1-3 is 5, of 0-2-3 1, of 0-1-0-2-3 6 (the trivial bound).
Instance square() {
  Instance in;
  in.grid = Grid(2, 2);
  in.dag = ProductDag::build(in.grid, 0, 3, 4);
  in.rewards = {0, 5, 1, 0};
  in.D = 0;
  return in;
}

// The product nodes of the walk through `cells` from the source.
std::vector<ProductNode> walk(const ProductDag& dag, std::initializer_list<CellId> cells) {
  std::vector<ProductNode> path{dag.source()};
  for (auto c = cells.begin() + 1; c != cells.end(); ++c) {
    ProductNode next = kNoNode;
    for (ProductNode w : dag.successors(path.back()))
      if (dag.cell(w) == *c) next = w;
    EXPECT_NE(next, kNoNode) << "no move into cell " << *c;
    path.push_back(next);
  }
  return path;
}

// What a step makes of its child's messages (docs/design.md 30), for a child killed before its
// outcome and one that finished: CBC does not overrun its limit on demand, so the messages are
// made here as the child makes them.
TEST(MilpChild, AKilledChildLeavesItsLastValidPlanAndItsLeastBound) {
  const Instance in = square();
  const PlanRequest request = in.request(in.dag.source());
  const Coverage coverage(in.grid, in.rewards, in.D, in.lambda);
  ASSERT_NEAR(coverage.trivial_bound(), 6.0, 1e-12);
  const auto low = walk(in.dag, {0, 2, 3}), mid = walk(in.dag, {0, 1, 3});
  const std::vector<ProductNode> not_a_plan{in.dag.source(), in.dag.source()};
  ChildResult killed;
  killed.messages = {milp_child::size_message(7, 11, 13), milp_child::progress_message(5.9, low),
                     milp_child::progress_message(5.5, mid), milp_child::progress_message(5.2, not_a_plan),
                     milp_child::progress_message(5.4, {})};
  const PlanResult r = milp_child::result_of(request, coverage, killed);
  EXPECT_EQ(r.path, mid);  // the last plan sent that is a plan of the DAG
  EXPECT_EQ(r.status, PlanStatus::time_limit);
  EXPECT_NEAR(r.objective, 5.0, 1e-12);
  EXPECT_NEAR(r.bound, 5.2, 1e-12);  // the least bound sent (each is CBC's, whatever its plan)
  EXPECT_EQ(r.binaries, 7);
  EXPECT_EQ(r.continuous, 11);
  EXPECT_EQ(r.constraints, 13);
  EXPECT_EQ(r.nodes_explored, 0);
  // No bound below the trivial one is lost, and none above it is kept.
  killed.messages = {milp_child::progress_message(9.0, low)};
  EXPECT_NEAR(milp_child::result_of(request, coverage, killed).bound, 6.0, 1e-12);
}

TEST(MilpChild, AFinishedChildsOutcomeIsTheResult) {
  const Instance in = square();
  const PlanRequest request = in.request(in.dag.source());
  const Coverage coverage(in.grid, in.rewards, in.D, in.lambda);
  const auto best = walk(in.dag, {0, 1, 0, 2, 3});
  ChildResult done;
  done.finished = true;
  done.messages = {milp_child::size_message(1, 2, 3), milp_child::progress_message(6.0, walk(in.dag, {0, 1, 3})),
                   milp_child::outcome_message(PlanStatus::optimal, 6.0, 12, best)};
  const PlanResult r = milp_child::result_of(request, coverage, done);
  EXPECT_EQ(r.path, best);
  EXPECT_EQ(r.status, PlanStatus::optimal);
  EXPECT_NEAR(r.objective, 6.0, 1e-12);
  EXPECT_NEAR(r.bound, 6.0, 1e-12);
  EXPECT_EQ(r.nodes_explored, 12);
}

TEST(MilpChild, WithoutAPlanTheWarmStartOrALeastEnergyPath) {
  const Instance in = square();
  PlanRequest request = in.request(in.dag.source());
  const Coverage coverage(in.grid, in.rewards, in.D, in.lambda);
  ChildResult killed;  // killed before it sent anything, or no child (no time for the model)
  PlanResult r = milp_child::result_of(request, coverage, killed);
  EXPECT_EQ(r.status, PlanStatus::fallback);
  EXPECT_EQ(r.path, least_energy_path(in.dag, in.dag.source()));
  EXPECT_NEAR(r.bound, 6.0, 1e-12);
  const auto warm = walk(in.dag, {0, 1, 0, 2, 3});
  request.warm_start = warm;
  killed.messages = {milp_child::progress_message(6.0, {})};
  r = milp_child::result_of(request, coverage, killed);
  EXPECT_EQ(r.status, PlanStatus::time_limit);
  EXPECT_EQ(r.path, warm);
  EXPECT_NEAR(r.objective, 6.0, 1e-12);
}

}  // namespace
}  // namespace eisp
