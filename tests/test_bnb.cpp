// The bnb backend (issue 3): its optimum equals brute force and CBC, whole missions agree with
// CBC step by step, and stopped searches return valid plans with admissible bounds.
#include <gtest/gtest.h>

#include <random>

#include "eisp/mission.h"
#include "eisp/planners/bnb_planner.h"
#include "eisp/planners/bnb_runtime_instances.h"
#include "eisp/planners/bnb_seen_table.h"
#include "eisp/planners/brute_force_planner.h"
#include "eisp/planners/milp_planner.h"
#include "eisp/scenario_generator.h"
#include "test_support.h"

namespace eisp {
namespace {

struct Built {
  test::TinyInstance t;
  ProductDag dag;
  PlanRequest request(ProductNode source, double time_limit = 60, std::int64_t node_limit = INT64_MAX) const {
    return PlanRequest{&t.grid, &dag, source, t.rewards, t.D, t.lambda, time_limit, node_limit, {}};
  }
};

Built build(std::mt19937& rng, int rows, int cols, int max_spare) {
  Built b{test::random_instance(rng, rows, cols, max_spare), {}};
  b.dag = ProductDag::build(b.t.grid, b.t.start, b.t.goal, b.t.energy);
  return b;
}

// Some node reachable from the DAG's source (later mission steps plan from inner nodes).
ProductNode some_source(const ProductDag& dag, std::mt19937& rng) {
  const auto reach = dag.reachable_from(dag.source());
  return reach[std::uniform_int_distribution<std::size_t>(0, reach.size() - 1)(rng)];
}

TEST(Bnb, EqualsBruteForceOnRandomTinyInstances) {
  std::mt19937 rng(3);
  BnbPlanner bnb;  // one planner for all: its tables are reused between solves
  BruteForcePlanner brute;
  for (int i = 0; i < 300; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 3 + i % 2, 3 + (i / 2) % 2, 5);
    const ProductNode source = i % 3 == 2 ? some_source(b.dag, rng) : b.dag.source();
    const PlanResult want = brute.solve(b.request(source));
    ASSERT_EQ(want.status, PlanStatus::optimal);
    const PlanResult got = bnb.solve(b.request(source));
    test::expect_valid_plan(b.request(source), got);
    EXPECT_EQ(got.status, PlanStatus::optimal);
    EXPECT_NEAR(got.objective, want.objective, 1e-6);
    EXPECT_NEAR(got.bound, got.objective, 1e-6);
    EXPECT_GT(got.nodes_explored, 0);
  }
}

TEST(Bnb, StoppedSearchesKeepAnAdmissibleBound) {
  // With a node limit the bound must still be >= the true optimum (found by brute force).
  std::mt19937 rng(11);
  BnbPlanner bnb;
  BruteForcePlanner brute;
  int stopped = 0;
  for (int i = 0; i < 200; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 4, 4, 6);
    const double best = brute.solve(b.request(b.dag.source())).objective;
    const PlanResult r = bnb.solve(b.request(b.dag.source(), 60, 1 + i % 7));
    test::expect_valid_plan(b.request(b.dag.source()), r);
    EXPECT_GE(r.bound, best - 1e-9);
    EXPECT_LE(r.objective, best + 1e-9);
    if (r.status == PlanStatus::node_limit)
      ++stopped;
    else
      EXPECT_NEAR(r.objective, best, 1e-6);
  }
  EXPECT_GT(stopped, 20);
}

TEST(Bnb, EqualsCbcOnSmallInstances) {
  std::mt19937 rng(5);
  BnbPlanner bnb;
  MilpPlanner milp;
  for (int i = 0; i < 60; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    Built b = build(rng, 5, 5 + i % 2, 4);
    b.t.D = 2;  // the sensing range of the Mars scenarios
    const ProductNode source = i % 4 == 3 ? some_source(b.dag, rng) : b.dag.source();
    const PlanResult want = milp.solve(b.request(source));
    ASSERT_EQ(want.status, PlanStatus::optimal);
    const PlanResult got = bnb.solve(b.request(source));
    test::expect_valid_plan(b.request(source), got);
    EXPECT_EQ(got.status, PlanStatus::optimal);
    EXPECT_NEAR(got.objective, want.objective, 1e-6);
  }
}

TEST(Bnb, EqualsCbcOnThePaperTableFirstSteps) {
  BnbPlanner bnb;
  MilpPlanner milp;
  for (const RuntimeCase& c : paper_table_cases()) {
    if (c.n > 5) continue;  // CBC takes seconds beyond 5x5
    SCOPED_TRACE(c.label());
    const auto step = first_step(c);
    const PlanResult want = milp.solve(step->request(60));
    const PlanResult got = bnb.solve(step->request(60));
    test::expect_valid_plan(step->request(60), got);
    EXPECT_EQ(got.status, PlanStatus::optimal);
    EXPECT_NEAR(got.objective, want.objective, 1e-6);
  }
}

TEST(Bnb, WholeMissionsAgreeWithCbcAtEveryStep) {
  const GeneratorCase cases[] = {{4, 4, 15, 3}, {5, 5, 17, 3}, {5, 5, 15, 2}, {4, 4, 13, 2}};
  BnbPlanner bnb;
  MilpPlanner milp;
  int steps = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const Scenario scenario = generate_scenario(cases[seed % 4], static_cast<std::uint64_t>(seed));
    Mission mission(scenario);
    for (int t = 0;; ++t) {
      mission.arrive();
      if (mission.at_goal()) break;
      SCOPED_TRACE("seed " + std::to_string(seed) + " step " + std::to_string(t));
      const auto rewards = mission.rewards();
      const PlanRequest req = mission.request(rewards);
      const PlanResult got = bnb.solve(req);
      const PlanResult want = milp.solve(req);
      test::expect_valid_plan(req, got);
      ASSERT_EQ(got.status, PlanStatus::optimal);
      ASSERT_EQ(want.status, PlanStatus::optimal);
      EXPECT_NEAR(got.objective, want.objective, 1e-6);
      mission.advance(got);
      ++steps;
    }
    EXPECT_TRUE(mission.at_goal());
  }
  EXPECT_GT(steps, 100);
}

TEST(Bnb, TinyTimeLimitOnALargeInstanceReturnsAValidPlan) {
  const auto step = first_step({32, 61 + 40});  // 32x32, spare energy 40
  BnbPlanner bnb;
  const PlanRequest req = step->request(1e-4);
  const PlanResult r = bnb.solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_EQ(r.status, PlanStatus::time_limit);
  EXPECT_FALSE(r.proven_optimal());
  EXPECT_GE(r.bound, r.objective);
  EXPECT_GT(r.bound, r.objective);  // far from proven in 0.1 ms
}

TEST(Bnb, NodeLimitStopsTheSearch) {
  const auto step = first_step({10, 17 + 20});
  BnbPlanner bnb;
  PlanRequest req = step->request(60);
  req.node_limit = 100;
  const PlanResult r = bnb.solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_EQ(r.status, PlanStatus::node_limit);
  EXPECT_LE(r.nodes_explored, 101);
  EXPECT_GE(r.bound, r.objective);
}

TEST(Bnb, WarmStartsKeepTheOptimumAndInvalidOnesAreIgnored) {
  std::mt19937 rng(21);
  BnbPlanner bnb;
  BruteForcePlanner brute;
  for (int i = 0; i < 30; ++i) {
    const Built b = build(rng, 4, 4, 4);
    const PlanResult want = brute.solve(b.request(b.dag.source()));
    const std::vector<ProductNode> good = want.path;
    const std::vector<ProductNode> bad{b.dag.source(), b.dag.source()};
    for (const auto* warm : {&good, &bad}) {
      PlanRequest req = b.request(b.dag.source());
      req.warm_start = *warm;
      const PlanResult got = bnb.solve(req);
      test::expect_valid_plan(req, got);
      EXPECT_EQ(got.status, PlanStatus::optimal);
      EXPECT_NEAR(got.objective, want.objective, 1e-6);
    }
    // The optimum as warm start and no nodes at all: it is returned, unproven.
    PlanRequest req = b.request(b.dag.source(), 60, 0);
    req.warm_start = good;
    const PlanResult kept = bnb.solve(req);
    EXPECT_NEAR(kept.objective, want.objective, 1e-9);
    EXPECT_EQ(kept.status, PlanStatus::node_limit);
  }
}

TEST(Bnb, SourceAtTheGoalIsTheWholePlan) {
  Grid grid(1, 3);
  const ProductDag dag = ProductDag::build(grid, 0, 2, 4);
  const std::vector<double> R{1, 1, 1};
  const ProductNode goal = dag.find(2, 2);
  ASSERT_NE(goal, kNoNode);
  const PlanResult r = BnbPlanner().solve(PlanRequest{&grid, &dag, goal, R, 1, 0.5, 10, INT64_MAX, {}});
  EXPECT_EQ(r.path, std::vector<ProductNode>{goal});
  EXPECT_EQ(r.status, PlanStatus::optimal);
  EXPECT_NEAR(r.objective, 1.5, 1e-12);
}

TEST(BnbSeenTable, KeysAreExactAndGenerationsForget) {
  // Colliding hashes with different sets or cells must not count as finished.
  BnbSeenTable table;
  table.reset(130);  // three words per set
  std::vector<std::uint64_t> a(table.words(), 0), b(table.words(), 0);
  a[2] = 1;
  b[2] = 2;
  table.insert(42, 7, a.data(), 5);
  EXPECT_TRUE(table.finished(42, 7, a.data(), 5));
  EXPECT_TRUE(table.finished(42, 7, a.data(), 3));
  EXPECT_FALSE(table.finished(42, 7, a.data(), 6));  // more energy: not dominated
  EXPECT_FALSE(table.finished(42, 7, b.data(), 5));  // same key, another set
  EXPECT_FALSE(table.finished(42, 8, a.data(), 5));  // same key, another cell
  table.insert(42, 7, a.data(), 2);                  // a weaker entry does not replace it
  EXPECT_TRUE(table.finished(42, 7, a.data(), 5));
  // Growing keeps the entries.
  for (std::uint64_t k = 1000; k < 5000; ++k) table.insert(k * 0x9e3779b97f4a7c15ull, 1, b.data(), 1);
  EXPECT_TRUE(table.finished(1000 * 0x9e3779b97f4a7c15ull, 1, b.data(), 1));
  table.next_generation();
  EXPECT_FALSE(table.finished(1000 * 0x9e3779b97f4a7c15ull, 1, b.data(), 1));
  EXPECT_FALSE(table.finished(42, 7, a.data(), 5));
}

TEST(Bnb, EqualsBruteForceWithMoreSpareEnergy) {
  // Larger spare energy: several aspiration passes and many repeated states.
  std::mt19937 rng(17);
  BnbPlanner bnb;
  BruteForcePlanner brute;
  for (int i = 0; i < 40; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 4, 4, 8);
    const PlanResult want = brute.solve(b.request(b.dag.source()));
    const PlanResult got = bnb.solve(b.request(b.dag.source()));
    test::expect_valid_plan(b.request(b.dag.source()), got);
    EXPECT_EQ(got.status, PlanStatus::optimal);
    EXPECT_NEAR(got.objective, want.objective, 1e-6);
  }
}

TEST(Bnb, IsTheDefaultBackend) {
  EXPECT_EQ(make_planner("bnb")->name(), "bnb");
}

}  // namespace
}  // namespace eisp
