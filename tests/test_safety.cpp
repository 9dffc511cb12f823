// Safe anytime planning (SPEC §6, time_limit_s): every backend, stopped by a tiny time limit or a node
// limit on a large world, still returns a valid plan to the goal with a proven bound and says it
// stopped, and a whole mission under such limits reaches the goal without running out of energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "eisp/evaluation/scenario_generator.h"
#include "eisp/io/scenario_io.h"
#include "eisp/planning/coverage.h"
#include "eisp/planning/energy_split.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/world/mission.h"
#include "test_support.h"

namespace eisp {
namespace {

using nlohmann::json;

constexpr double kTinyTimeLimit = 1e-4;

// A side x side world with the Mars refinement and targets, start [0,0], goal [n-1, n-2], a
// fixed service energy and `spare` motion energy beyond the least energy to the goal. `rough`
// adds seeded blocks and entering costs 1-3.
// Single planning steps run on 30x30 with 40 spare; whole missions on 20x20 with 20 spare, so
// that a backend that builds a model per step (milp) finishes a mission in seconds.
Scenario large_world(bool rough, int side = 30, int spare = 40) {
  json doc = scenario_to_json(test::mars());
  doc["grid"] = {{"rows", side}, {"cols", side}, {"blocked", json::array()}, {"cost", nullptr}};
  doc["goal"] = {side - 1, side - 2};
  doc["planner"]["energy_split"] = {{"service_energy", 6}};
  if (rough) {
    std::mt19937 rng(11);
    json cost = json::array();
    for (int r = 0; r < side; ++r) {
      json row = json::array();
      for (int c = 0; c < side; ++c) row.push_back(1 + static_cast<int>(rng() % 3));
      cost.push_back(row);
    }
    doc["grid"]["cost"] = cost;
    // Short walls that leave the grid connected; they avoid the start, the goal and the cells
    // the Mars environment gives.
    for (int r = 5; r < side - 5; r += 6)
      for (int c = 3; c < side - 3; ++c)
        if ((c / 5) % 2 == (r / 6) % 2) doc["grid"]["blocked"].push_back({r, c});
  }
  doc["energy"] = 1;  // replaced below, once E_goal is known
  Grid probe;
  {
    json free_doc = doc;
    free_doc["energy"] = 4 * side * 3;  // enough for any least-energy path here
    probe = scenario_from_json(free_doc).grid;
  }
  const int to_goal = probe.least_energy_from(probe.id(0, 0))[probe.id(side - 1, side - 2)];
  doc["energy"] = to_goal + spare + 6;
  return scenario_from_json(doc);
}

struct Case {
  std::string backend;
  bool rough;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.backend << (c.rough ? " rough" : " open");
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
  return info.param.backend + (info.param.rough ? "_rough" : "_open");
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& name : planner_names())
    for (bool rough : {false, true}) out.push_back({name, rough});
  return out;
}

class Safety : public testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    scenario_ = large_world(GetParam().rough);
    mission_scenario_ = large_world(GetParam().rough, 20, 20);
    scenario_.planner.backend = GetParam().backend;
    planner_ = make_planner(GetParam().backend);
  }
  // The first planning step's request with the given limits; `rewards_` must outlive it.
  PlanRequest first_request(Mission& mission, double time_limit_s, std::int64_t node_limit) {
    mission.arrive();
    rewards_ = mission.rewards();
    PlanRequest request = mission.request(rewards_);
    request.time_limit_s = time_limit_s;
    request.node_limit = node_limit;
    return request;
  }
  // Runs a whole mission on mission_scenario_ and checks every step: the plan, and that the move
  // leaves enough motion energy to reach the goal from the new cell.
  void expect_safe_mission() {
    const Scenario& scenario_ = mission_scenario_;
    const EnergySplit split = EnergySplit::compute(scenario_);
    const auto to_goal = scenario_.grid.least_energy_to(scenario_.goal);
    MissionOptions options;
    options.keep_maps = false;
    const MissionTrace trace = run_mission(scenario_, *planner_, options);
    ASSERT_TRUE(trace.result.reached_goal);
    EXPECT_EQ(trace.steps.back().cell, scenario_.goal);
    for (std::size_t t = 0; t < trace.steps.size(); ++t) {
      const StepRecord& step = trace.steps[t];
      SCOPED_TRACE("step " + std::to_string(t));
      ASSERT_TRUE(step.motion_energy_left.has_value());
      EXPECT_GE(*step.motion_energy_left, 0);
      if (t + 1 < trace.steps.size()) {
        const CellId next = trace.steps[t + 1].cell;
        EXPECT_GE(*step.motion_energy_left - scenario_.grid.cost(next), to_goal[next])
            << "the move left too little energy for the goal";
        ASSERT_TRUE(step.plan.has_value());
        EXPECT_EQ(step.plan->cells.front(), step.cell);
        EXPECT_EQ(step.plan->cells[1], next);
        EXPECT_EQ(step.plan->cells.back(), scenario_.goal);
        EXPECT_GE(step.plan->bound, step.plan->objective - 1e-9);
      }
    }
    EXPECT_EQ(trace.result.motion_energy_used, split.E_eps - *trace.steps.back().motion_energy_left);
    EXPECT_LE(trace.result.motion_energy_used, split.E_eps);
  }

  Scenario scenario_;
  Scenario mission_scenario_;
  std::unique_ptr<Planner> planner_;
  std::vector<double> rewards_;
};

TEST_P(Safety, TinyTimeLimitReturnsAValidPlanWithABound) {
  Mission mission(scenario_);
  const PlanRequest request = first_request(mission, kTinyTimeLimit, INT64_MAX);
  const PlanResult plan = planner_->solve(request);
  test::expect_valid_plan(request, plan);
  // 900 cells with 40 spare energy cannot be solved to optimality in 0.1 ms.
  EXPECT_TRUE(plan.status == PlanStatus::time_limit || plan.status == PlanStatus::fallback) << to_string(plan.status);
  EXPECT_FALSE(plan.proven_optimal());
  // The first move is taken safely.
  mission.advance(plan);
  EXPECT_GE(mission.motion_energy_left(), scenario_.grid.least_energy_to(scenario_.goal)[mission.cell()]);
}

TEST_P(Safety, NodeLimitReturnsAValidPlanWithABound) {
  for (std::int64_t limit : {1, 2, 50}) {
    SCOPED_TRACE("node limit " + std::to_string(limit));
    Mission mission(scenario_);
    // The time limit only keeps a backend that ignores node limits from taking long.
    const PlanRequest request = first_request(mission, 0.5, limit);
    const PlanResult plan = planner_->solve(request);
    test::expect_valid_plan(request, plan);
    // milp counts branch-and-bound nodes and may meet the time limit instead; none can prove
    // optimality here within 50 nodes.
    EXPECT_FALSE(plan.proven_optimal()) << to_string(plan.status);
  }
}

TEST_P(Safety, WholeMissionUnderATinyTimeLimitReachesTheGoal) {
  mission_scenario_.planner.time_limit_s = kTinyTimeLimit;
  expect_safe_mission();
}

TEST_P(Safety, WholeMissionUnderANodeLimitOfOneReachesTheGoal) {
  mission_scenario_.planner.node_limit = 1;
  mission_scenario_.planner.time_limit_s = 0.05;  // for backends whose node count starts after their setup
  expect_safe_mission();
}

INSTANTIATE_TEST_SUITE_P(EveryBackend, Safety, testing::ValuesIn(cases()), case_name);

// The time limit holds at any size (SPEC §6, time_limit_s): on a generated 100x100 world with
// ~150 spare moves (whose bound tables alone take longer than the smallest limit), every
// backend and thread count returns within 10% + 5 ms
// of the limit by the step's own clock (a property of the step, not a speed: what a step builds
// counts against its limit), and every move it makes keeps the goal reachable.
struct LimitCase {
  std::string backend;
  int threads;
  int horizon = 0;  // PlanRequest::horizon (docs/design.md, "Receding horizon")
};

class TimeLimitHolds : public testing::TestWithParam<LimitCase> {};

TEST_P(TimeLimitHolds, EveryStepEndsWithinTheSlackAndMovesSafely) {
  const Scenario scenario = generate_scenario({100, 100, 350, 6}, 3);
  auto planner = make_planner(GetParam().backend);
  const auto to_goal = scenario.grid.least_energy_to(scenario.goal);
  Mission mission(scenario);
  int steps = 0, checked = 0;
  // The last step has a long limit, within which bnb builds its tables whatever the host takes,
  // and milp builds its model and then has CBC stopped (it loads the model and sets up its
  // heuristics for longer than that on this world, without looking at the clock).
  constexpr double kLong = 2.0;
  std::vector<double> limits{0.1, 0.05, 0.2, 0.05, 0.1, 0.05};
  if (GetParam().backend != "brute") limits.push_back(kLong);
  for (double limit : limits) {
    mission.arrive();
    if (steps == 0) {
      // A new planner first allocates its tables for this world (a one-off, ~10-30 ms here);
      // the property is about the steps of a running mission, so warm it up once.
      const auto rewards = mission.rewards();
      PlanRequest warm = mission.request(rewards);
      warm.time_limit_s = 0.2;
      warm.threads = GetParam().threads;
      warm.horizon = GetParam().horizon;
      planner->solve(warm);
    }
    ASSERT_FALSE(mission.at_goal());
    SCOPED_TRACE("step " + std::to_string(steps) + ", limit " + std::to_string(limit));
    const auto rewards = mission.rewards();
    PlanRequest request = mission.request(rewards);
    request.time_limit_s = limit;
    request.threads = GetParam().threads;
    request.horizon = GetParam().horizon;
    const test::HostSteal steal;
    const PlanResult plan = planner->solve(request);
    const double host = steal.ms();
    test::expect_valid_plan(request, plan);
    EXPECT_LE(plan.solve_ms, 1.1 * 1000 * limit + 5 + host)
        << to_string(plan.status) << ", host took " << host << " ms";
    // bnb returns the incumbent its search ended with (when its tables were built in time).
    if (const auto* bnb = dynamic_cast<const BnbPlanner*>(planner.get())) {
      if (std::isfinite(bnb->search_best())) {
        EXPECT_NEAR(plan.objective, bnb->search_best(), 1e-9 * std::max(1.0, plan.objective));
        ++checked;
      } else {
        EXPECT_LT(limit, kLong) << "no bound tables within " << limit << " s";
      }
    }
    if (GetParam().backend == "milp" && limit == kLong) {
      EXPECT_GT(plan.binaries, 0) << "no model within " << limit << " s";
      ++checked;
    }
    mission.advance(plan);
    EXPECT_GE(mission.motion_energy_left(), to_goal[mission.cell()]);
    ++steps;
  }
  // Not vacuous: milp built its model on the last step, and bnb built its tables in time on it at least (and on all 7
  // on the 2-core VM when its host takes nothing; with 45% of the CPU time stolen, a 100x100 DP took 120-350 ms on two
  // threads against 16 ms, and the short steps ended before their tables).
  if (GetParam().backend != "brute") {
    EXPECT_GE(checked, 1);
  }
}

std::vector<LimitCase> limit_cases() {
  std::vector<LimitCase> out;
  for (const auto& name : planner_names())
    for (int threads : {1, 2}) out.push_back({name, threads});
  // With a horizon (milp has none): a completion per leaf, and brute's enumeration of them.
  for (const std::string name : {"bnb", "brute"})
    for (int horizon : {8, 16}) out.push_back({name, 1 + horizon / 16, horizon});
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryBackendAndThreadCount, TimeLimitHolds, testing::ValuesIn(limit_cases()),
                         [](const testing::TestParamInfo<LimitCase>& info) {
                           return info.param.backend + "_" + std::to_string(info.param.threads) + "_threads" +
                                  (info.param.horizon ? "_horizon_" + std::to_string(info.param.horizon) : "");
                         });

// Without any time to search, the brute-force backend falls back to a least-energy path.
TEST(SafetyFallback, BruteWithNodeLimitOneFallsBackToALeastEnergyPath) {
  const Scenario s = large_world(false);
  Mission mission(s);
  mission.arrive();
  const auto rewards = mission.rewards();
  PlanRequest request = mission.request(rewards);
  request.node_limit = 1;
  const PlanResult plan = make_planner("brute")->solve(request);
  EXPECT_EQ(plan.status, PlanStatus::fallback);
  test::expect_valid_plan(request, plan);
  // A least-energy path: its motion energy is E_goal.
  EXPECT_EQ(mission.dag().energy(plan.path.front()) - mission.dag().energy(plan.path.back()),
            s.grid.least_energy_to(s.goal)[s.start]);
}

}  // namespace
}  // namespace eisp
