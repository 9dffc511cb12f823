// The receding horizon (PlanRequest::horizon, docs/design.md "Receding horizon"): bnb's horizon
// optimum equals brute's enumeration of the horizon plans, plans follow the completion rule, a
// horizon as long as any plan is the full problem, and bad values name planner.horizon.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/planning/horizon.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/world/mission.h"
#include "policy_support.h"
#include "test_support.h"

namespace eisp {
namespace {

// J of `cells` by the definition (test_support.h).
double J_of(const test::TinyInstance& t, const std::vector<CellId>& cells) {
  return test::coverage_by_definition(t.grid, t.rewards, t.D, t.lambda, cells);
}

// The completion rule checked from the definition of J, independently of horizon.cpp: after the
// first H moves each move adds the most coverage of any successor (to 1e-9; which of equal ones
// is horizon.cpp's tie rule, checked by the equality with brute).
void expect_completion_rule(const test::TinyInstance& t, const ProductDag& dag, const std::vector<ProductNode>& plan,
                            int H) {
  std::vector<CellId> cells;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (i > static_cast<std::size_t>(H)) {
      const double base = J_of(t, cells);
      std::vector<double> gains;
      std::size_t chosen = 0;
      for (ProductNode w : dag.successors(plan[i - 1])) {
        if (w == plan[i]) chosen = gains.size();
        cells.push_back(dag.cell(w));
        gains.push_back(J_of(t, cells) - base);
        cells.pop_back();
      }
      for (double gain : gains) EXPECT_LE(gain, gains[chosen] + 1e-9) << "move " << i << " is not the greedy one";
    }
    cells.push_back(dag.cell(plan[i]));
  }
}

// A random non-goal node of the DAG reachable from its source (or the source).
ProductNode random_source(std::mt19937& rng, const ProductDag& dag) {
  std::vector<ProductNode> nodes;
  for (ProductNode v : dag.reachable_from(dag.source()))
    if (!dag.is_goal(v)) nodes.push_back(v);
  if (nodes.empty()) return dag.source();
  return nodes[std::uniform_int_distribution<std::size_t>(0, nodes.size() - 1)(rng)];
}

// bnb ("staged": its Lagrangian stage and parallel passes from the start) and a thread count.
struct Variant {
  bool staged;
  int threads;
};

class HorizonContract : public testing::TestWithParam<Variant> {
 protected:
  std::unique_ptr<Planner> bnb_ =
      GetParam().staged ? std::make_unique<BnbPlanner>(BnbPlanner::Settings{0, 0}) : std::make_unique<BnbPlanner>();
  std::unique_ptr<Planner> brute_ = make_planner("brute");
};

TEST_P(HorizonContract, BnbEqualsBruteAndFollowsTheCompletionRule) {
  std::mt19937 rng(23);
  int shorter = 0;  // instances where the horizon optimum is below the full one
  for (int i = 0; i < 160; ++i) {
    const int side = 3 + i % 3;
    const test::BuiltInstance b = test::random_built(rng, side, side, 10);
    const auto& [t, dag] = b;
    const int H = 1 + i % 4;
    SCOPED_TRACE(testing::Message() << "instance " << i << ", H " << H);
    PlanRequest req = b.request(i % 3 == 0 ? random_source(rng, dag) : dag.source());
    req.threads = GetParam().threads;
    req.horizon = H;
    const PlanResult want = brute_->solve(req);
    const PlanResult got = bnb_->solve(req);
    ASSERT_EQ(want.status, PlanStatus::optimal);
    EXPECT_EQ(got.status, PlanStatus::optimal);
    test::expect_valid_plan(req, got);
    test::expect_valid_plan(req, want);
    EXPECT_NEAR(got.objective, want.objective, 1e-9);
    EXPECT_NEAR(J_of(t, got.cells), got.objective, 1e-9);
    // Both plans are horizon plans: their first H moves and the completion.
    const Coverage coverage(t.grid, t.rewards, t.D, t.lambda);
    EXPECT_EQ(horizon_plan(dag, coverage, got.path, H), got.path);
    EXPECT_EQ(horizon_plan(dag, coverage, want.path, H), want.path);
    expect_completion_rule(t, dag, got.path, H);
    // The horizon problem's optimum is a plan of the full one: never above the full optimum.
    req.horizon = 0;
    const double full = bnb_->solve(req).objective;
    EXPECT_LE(got.objective, full + 1e-9);
    shorter += got.objective < full - 1e-9;
  }
  EXPECT_GT(shorter, 10) << "the horizon never mattered: the instances test nothing";
}

TEST_P(HorizonContract, HorizonAsLongAsAnyPlanIsTheFullPlan) {
  std::mt19937 rng(29);
  for (int i = 0; i < 80; ++i) {
    const test::BuiltInstance b = test::random_built(rng, 3 + i % 2, 4, 5);
    const auto& [t, dag] = b;
    SCOPED_TRACE("instance " + std::to_string(i));
    PlanRequest req = b.request(dag.source());
    req.threads = GetParam().threads;
    const PlanResult full = bnb_->solve(req);
    // Every move costs at least 1: no plan has more moves than the source's energy.
    req.horizon = dag.energy(dag.source()) + i % 3;
    const PlanResult horizon = bnb_->solve(req);
    EXPECT_EQ(horizon.status, PlanStatus::optimal);
    EXPECT_NEAR(horizon.objective, full.objective, 1e-9);
    EXPECT_EQ(horizon.path, full.path);
    EXPECT_NEAR(brute_->solve(req).objective, full.objective, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(BnbVariants, HorizonContract,
                         testing::Values(Variant{false, 1}, Variant{false, 2}, Variant{true, 1}, Variant{true, 2}),
                         [](const testing::TestParamInfo<Variant>& info) {
                           std::string name = info.param.staged ? "staged_" : "plain_";
                           name += std::to_string(info.param.threads);
                           name += "_threads";
                           return name;
                         });

// A hand-computed horizon plan: 2 x 3, unit costs, D = 0, start (0, 0), goal (1, 0), energy 5,
// rewards (0, 1) = 1, (0, 2) = 4, (1, 2) = 8, (1, 1) = 2.
TEST(HorizonPlan, CompletionIsTheGreedyWalk) {
  const Grid grid(2, 3, std::vector<std::uint8_t>(6, 0), std::vector<int>(6, 1));
  const std::vector<double> R = {0, 1, 4, 0, 2, 8};
  const ProductDag dag = ProductDag::build(grid, grid.id(0, 0), grid.id(1, 0), 5);
  const Coverage coverage(grid, R, 0, 0.5);
  // The first move to (0, 1); from there the greedy walk takes (0, 2) (4), (1, 2) (8), (1, 1) (2),
  // then the goal: every other successor adds less or cannot reach the goal.
  const ProductNode first = dag.find(grid.id(0, 1), 4);
  const std::vector<ProductNode> plan = horizon_plan(dag, coverage, std::vector<ProductNode>{dag.source(), first}, 1);
  EXPECT_EQ(path_cells(dag, plan), (std::vector<CellId>{grid.id(0, 0), grid.id(0, 1), grid.id(0, 2), grid.id(1, 2),
                                                        grid.id(1, 1), grid.id(1, 0)}));
  EXPECT_DOUBLE_EQ(coverage.objective(path_cells(dag, plan)), 15);
  // A plan of fewer moves than the horizon that ends at the goal is its own horizon plan.
  const std::vector<ProductNode> home = {dag.source(), dag.find(grid.id(1, 0), 4)};
  EXPECT_EQ(horizon_plan(dag, coverage, home, 3), home);
}

TEST(HorizonOption, BadValuesNameTheKey) {
  nlohmann::json doc = scenario_to_json(test::mars());
  doc["planner"]["horizon"] = -1;
  EXPECT_EQ(test::scenario_error(doc), "planner.horizon: -1 is outside [0, 1000000000]");
  doc["planner"]["horizon"] = 2.5;
  EXPECT_EQ(test::scenario_error(doc), "planner.horizon: must be a whole number, got 2.5");
  doc["planner"]["horizon"] = 8;
  const Scenario s = scenario_from_json(doc);
  EXPECT_EQ(s.planner.horizon, 8);
  // Written back only when set, and read again.
  EXPECT_EQ(scenario_to_json(s)["planner"]["horizon"], 8);
  EXPECT_FALSE(scenario_to_json(test::mars())["planner"].contains("horizon"));
}

TEST(HorizonOption, MilpRejectsAHorizon) {
  std::mt19937 rng(3);
  const test::BuiltInstance b = test::random_built(rng, 3, 3, 3);
  PlanRequest req = b.request(b.dag.source());
  req.horizon = 4;
  try {
    make_planner("milp")->solve(req);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "planner.horizon");
  }
}

TEST(HorizonOption, AMilpMissionWithAHorizonIsRefusedBeforeItStarts) {
  // Not at its first step, after the run's header: before the mission starts.
  Scenario s = test::random_world(1);
  s.planner.backend = "milp";
  s.planner.horizon = 4;
  bool started = false;
  MissionOptions options;
  options.on_start = [&](const Mission&) { started = true; };
  try {
    run_mission(s, options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "planner.horizon");
    EXPECT_EQ(std::string(e.what()),
              "planner.horizon: the milp backend plans the full problem only: use bnb or brute, or 0");
  }
  EXPECT_FALSE(started);
  s.planner.backend = "bnb";  // the backends that plan horizons are accepted
  EXPECT_NO_THROW(run_mission(s));
}

// Whole missions with a horizon keep the rules of SPEC §7 and plan horizon plans at every step.
TEST(HorizonMission, MissionsKeepTheRules) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Scenario s = test::random_world(seed);
    s.planner.horizon = 1 + static_cast<double>(seed % 4);
    const MissionTrace trace = run_mission(s);
    test::expect_mission_keeps_the_rules(s, trace);
    for (const StepRecord& step : trace.steps)
      if (step.plan) {
        EXPECT_EQ(step.plan->status, PlanStatus::optimal);
      }
  }
}

}  // namespace
}  // namespace eisp
