// One contract for every planner backend (STYLE: OMPL's PlannerTest): on random tiny instances
// each backend's optimum equals an independent enumeration of all plans, and plans are valid;
// for 1, 2 and 4 search threads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eisp/planning/planner.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "test_support.h"

namespace eisp {
namespace {

// A backend by name and the threads its requests ask for. "bnb_staged" is bnb with its
// Lagrangian stage and parallel passes from the start (tiny instances are otherwise proven
// before them).
struct Backend {
  std::string name;
  int threads;
};

std::unique_ptr<Planner> make(const Backend& b) {
  if (b.name == "bnb_staged") return std::make_unique<BnbPlanner>(BnbPlanner::Settings{0, 0});
  return make_planner(b.name);
}

std::vector<Backend> backends() {
  std::vector<Backend> out;
  auto names = planner_names();
  names.push_back("bnb_staged");
  for (const auto& name : names)
    for (int threads : {1, 2, 4}) out.push_back({name, threads});
  return out;
}

// Every plan from the source, J by its definition: the reference optimum.
double enumerate_best(const test::TinyInstance& t, const ProductDag& dag, ProductNode v, std::vector<CellId>& cells) {
  cells.push_back(dag.cell(v));
  double best = -1;
  if (dag.is_goal(v)) {
    best = test::coverage_by_definition(t.grid, t.rewards, t.D, t.lambda, cells);
  } else {
    for (ProductNode w : dag.successors(v)) best = std::max(best, enumerate_best(t, dag, w, cells));
  }
  cells.pop_back();
  return best;
}

class PlannerContract : public ::testing::TestWithParam<Backend> {
 protected:
  std::unique_ptr<Planner> planner_ = make(GetParam());
  // `request` with the parameter's thread count.
  PlanRequest with_threads(PlanRequest request) const {
    request.threads = GetParam().threads;
    return request;
  }
};

TEST_P(PlannerContract, OptimumEqualsEnumerationOnTinyInstances) {
  auto& planner = planner_;
  std::mt19937 rng(17);
  for (int i = 0; i < 120; ++i) {
    const int side = 3 + i % 2;
    const test::BuiltInstance b = test::random_built(rng, side, side, 4);
    const auto& [t, dag] = b;
    SCOPED_TRACE("instance " + std::to_string(i));
    const PlanRequest req = with_threads(b.request(dag.source()));
    const PlanResult r = planner->solve(req);
    std::vector<CellId> cells;
    const double want = enumerate_best(t, dag, dag.source(), cells);
    test::expect_valid_plan(req, r);
    EXPECT_EQ(r.status, PlanStatus::optimal);
    EXPECT_TRUE(r.proven_optimal());
    EXPECT_NEAR(r.objective, want, 1e-6);
    EXPECT_NEAR(test::coverage_by_definition(t.grid, t.rewards, t.D, t.lambda, r.cells), r.objective, 1e-9);
    EXPECT_LE(r.bound, r.objective + 1e-6);
  }
}

TEST_P(PlannerContract, PlansFromAnInnerNode) {
  // The request's source need not be the DAG's source: plan from a node one move in.
  auto& planner = planner_;
  std::mt19937 rng(23);
  for (int i = 0; i < 40; ++i) {
    const test::BuiltInstance b = test::random_built(rng, 4, 4, 4);
    const auto& [t, dag] = b;
    if (dag.successors(dag.source()).empty()) continue;
    const ProductNode v = dag.successors(dag.source()).back();
    const PlanRequest req = with_threads(b.request(v));
    const PlanResult r = planner->solve(req);
    std::vector<CellId> cells;
    test::expect_valid_plan(req, r);
    EXPECT_NEAR(r.objective, enumerate_best(t, dag, v, cells), 1e-6);
  }
}

TEST_P(PlannerContract, SourceAtTheGoalIsTheOneNodePlan) {
  const Grid g(2, 2);
  const ProductDag dag = ProductDag::build(g, 0, 0, 3);
  const std::vector<double> R{1, 1, 1, 1};
  const PlanResult r = planner_->solve(with_threads(PlanRequest{&g, &dag, dag.source(), R, 1, 0.5, 10, INT64_MAX, {}}));
  ASSERT_EQ(r.path.size(), 1u);
  EXPECT_NEAR(r.objective, 1 + 0.5 + 0.5, 1e-12);  // the goal and its two neighbours
}

TEST_P(PlannerContract, SourceAtAnInnerGoalNodeIsTheOneNodePlan) {
  // 1x3 corridor, goal at its end reached with energy 2 left: from there the plan is that node.
  const Grid grid(1, 3);
  const ProductDag dag = ProductDag::build(grid, 0, 2, 4);
  const std::vector<double> R{1, 1, 1};
  const ProductNode goal = dag.find(2, 2);
  ASSERT_NE(goal, kNoNode);
  const PlanResult r = planner_->solve(with_threads(PlanRequest{&grid, &dag, goal, R, 1, 0.5, 10, INT64_MAX, {}}));
  EXPECT_EQ(r.path, std::vector<ProductNode>{goal});
  EXPECT_EQ(r.status, PlanStatus::optimal);
  EXPECT_NEAR(r.objective, 1.5, 1e-12);  // cell 2 (weight 1) and cell 1 (0.5)
}

TEST_P(PlannerContract, WarmStartsKeepTheOptimumAndInvalidOnesAreIgnored) {
  // The optimum, a least-energy path and an invalid plan as warm starts: the optimum each time.
  auto& planner = planner_;
  auto brute = make_planner("brute");
  std::mt19937 rng(21);
  for (int i = 0; i < 30; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const test::BuiltInstance b = test::random_built(rng, 4, 4, 4);
    const ProductDag& dag = b.dag;
    const PlanRequest req = with_threads(b.request(dag.source()));
    const PlanResult want = brute->solve(req);
    const std::vector<ProductNode> warm_starts[] = {
        want.path, least_energy_path(dag, dag.source()), {dag.source(), dag.source()}};
    for (const auto& warm : warm_starts) {
      PlanRequest with = req;
      with.warm_start = warm;
      const PlanResult got = planner->solve(with);
      test::expect_valid_plan(with, got);
      EXPECT_EQ(got.status, PlanStatus::optimal);
      EXPECT_NEAR(got.objective, want.objective, 1e-6);
    }
  }
}

TEST_P(PlannerContract, AGapToleranceIsKeptAndAnOptimumClaimedIsTheOptimum) {
  // With a gap tolerance a step may end unproven: then bound >= the optimum and J within the
  // tolerance of the bound; a step still called optimal has the optimum.
  auto& planner = planner_;
  std::mt19937 rng(23);
  int within = 0;
  for (const double tolerance : {0.02, 0.2}) {
    for (int i = 0; i < 40; ++i) {
      SCOPED_TRACE("tolerance " + std::to_string(tolerance) + ", instance " + std::to_string(i));
      const test::BuiltInstance b = test::random_built(rng, 4, 4, 4);
      const auto& [t, dag] = b;
      PlanRequest req = with_threads(b.request(dag.source()));
      req.gap_tolerance = tolerance;
      const PlanResult r = planner->solve(req);
      std::vector<CellId> cells;
      const double want = enumerate_best(t, dag, dag.source(), cells);
      test::expect_valid_plan(req, r);
      ASSERT_TRUE(r.status == PlanStatus::optimal || r.status == PlanStatus::within_gap) << to_string(r.status);
      EXPECT_GE(r.bound, want - 1e-6);
      EXPECT_LE(r.bound - r.objective, tolerance * r.bound + 1e-6);
      EXPECT_GE(r.objective, (1 - tolerance) * want - 1e-6);
      if (r.status == PlanStatus::optimal) {
        EXPECT_NEAR(r.objective, want, 1e-6);
      }
      within += r.status == PlanStatus::within_gap;
    }
  }
  // The enumeration is exact; the others end within the tolerance on some instances.
  if (GetParam().name == "brute")
    EXPECT_EQ(within, 0);
  else
    EXPECT_GT(within, 0);
}

TEST_P(PlannerContract, AGapToleranceOutsideItsRangeIsRefusedByName) {
  std::mt19937 rng(5);
  const test::BuiltInstance b = test::random_built(rng, 3, 3, 3);
  for (const double tolerance : {-0.1, 1.0, std::nan("")}) {
    PlanRequest req = with_threads(b.request(b.dag.source()));
    req.gap_tolerance = tolerance;
    try {
      planner_->solve(req);
      ADD_FAILURE() << "gap tolerance " << tolerance << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.path(), "planner.gap_tolerance");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllBackends, PlannerContract, ::testing::ValuesIn(backends()), [](const auto& info) {
  return info.param.name + "_" + std::to_string(info.param.threads) + "_threads";
});

}  // namespace
}  // namespace eisp
