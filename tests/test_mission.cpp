// Mission invariants of the online loop (Alg. 1) over many random seeds, for every backend.
#include <gtest/gtest.h>

#include <random>

#include "eisp/world/mission.h"
#include "test_support.h"

namespace eisp {
namespace {

Scenario random_scenario(std::uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  Scenario base = test::mars();
  for (;;) {
    Scenario s = base;
    const int rows = 4 + pick(2), cols = 4 + pick(2);
    std::vector<std::uint8_t> blocked(rows * cols, 0);
    std::vector<int> cost(rows * cols, 1);
    for (int x = 0; x < rows * cols; ++x) {
      blocked[x] = pick(10) == 0;
      cost[x] = pick(4) == 0 ? 2 : 1;
    }
    s.start = pick(rows * cols);
    s.goal = pick(rows * cols);
    blocked[s.start] = blocked[s.goal] = 0;
    s.grid = Grid(rows, cols, blocked, cost);
    const int to_goal = s.grid.least_energy_from(s.start)[s.goal];
    if (to_goal < 0) continue;
    s.energy = to_goal + 2 + pick(6);
    s.cells.clear();
    for (int k = 0, n = 1 + pick(4); k < n; ++k) {
      const CellId x = pick(rows * cols);
      bool taken = blocked[x] != 0;
      for (const auto& c : s.cells) taken = taken || s.grid.id(c.cell) == x;
      if (!taken) s.cells.push_back({s.grid.cell(x), pick(2) ? "Fossil" : "Biomarker", std::nullopt});
    }
    s.environment_seed = seed * 7 + 1;
    s.planner.seed = static_cast<double>(seed);
    s.planner.lambda = pick(2) ? 0.5 : 0.8;
    return s;
  }
}

void check_invariants(const Scenario& s, const MissionTrace& trace) {
  const Grid& g = s.grid;
  const Refinement& r = s.refinement;
  ASSERT_FALSE(trace.steps.empty());
  EXPECT_EQ(trace.steps.front().cell, s.start);
  EXPECT_EQ(trace.steps.back().cell, s.goal);
  EXPECT_TRUE(trace.result.reached_goal);
  int motion = trace.allocation.E_eps, service = trace.allocation.E_kappa;
  std::vector<int> serviced(g.size(), 0);
  std::vector<CellId> walk;
  double reward = 0;
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const StepRecord& st = trace.steps[i];
    EXPECT_EQ(st.t, static_cast<int>(i));
    walk.push_back(st.cell);
    // Servicing: exactly when a target is here, new, and affordable.
    const int ti = s.target_index(trace.environment->ground_truth(st.cell));
    const bool should = ti >= 0 && !serviced[st.cell] && s.targets[ti].service_energy <= service;
    EXPECT_EQ(st.serviced.has_value(), should) << "t = " << st.t;
    if (should) {
      service -= s.targets[ti].service_energy;
      reward += s.targets[ti].reward;
      ++serviced[st.cell];
      EXPECT_EQ(st.serviced->symbol, s.targets[ti].symbol);
    }
    EXPECT_EQ(st.service_energy_left, service);
    EXPECT_GE(*st.service_energy_left, 0);
    // SPEC §5: the robot's energies at this cell, before it leaves.
    EXPECT_EQ(st.motion_energy_left, motion);
    EXPECT_EQ(st.energy_left, s.energy - (trace.allocation.E_eps - motion) - (trace.allocation.E_kappa - service));
    EXPECT_EQ(st.energy_left, *st.motion_energy_left + *st.service_energy_left);
    // Motion: one move to a neighbour, paying its entering cost.
    if (i + 1 < trace.steps.size()) {
      const CellId next = trace.steps[i + 1].cell;
      EXPECT_EQ(g.manhattan(st.cell, next), 1);
      EXPECT_TRUE(g.free(next));
      motion -= g.cost(next);
      ASSERT_TRUE(st.plan.has_value());
      EXPECT_EQ(st.plan->cells.front(), st.cell);
      EXPECT_EQ(st.plan->cells[1], next);
      EXPECT_EQ(st.plan->cells.back(), s.goal);
      EXPECT_GE(st.plan->bound, st.plan->objective - 1e-9);
    } else {
      EXPECT_FALSE(st.plan.has_value());
    }
    EXPECT_GE(motion, 0);
    // Knowledge: s_u of every cell for u its least distance to the walk so far.
    for (CellId x = 0; x < g.size(); ++x) {
      if (g.blocked(x)) continue;
      int u = 1 << 20;
      for (CellId w : walk) u = std::min(u, g.manhattan(x, w));
      EXPECT_EQ(st.knowledge[x], u <= r.depth() ? trace.environment->symbol(x, u) : r.root());
    }
  }
  for (int count : serviced) EXPECT_LE(count, 1);
  EXPECT_DOUBLE_EQ(trace.result.service_reward, reward);
  EXPECT_EQ(trace.result.moves, static_cast<int>(trace.steps.size()) - 1);
  EXPECT_EQ(trace.result.motion_energy_used, trace.allocation.E_eps - motion);
  EXPECT_EQ(trace.result.service_energy_used, trace.allocation.E_kappa - service);
}

class MissionInvariants : public ::testing::TestWithParam<std::string> {};

TEST_P(MissionInvariants, FiftySeeds) {
  auto planner = make_planner(GetParam());
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Scenario s = random_scenario(seed);
    check_invariants(s, run_mission(s, *planner));
  }
}

INSTANTIATE_TEST_SUITE_P(AllBackends, MissionInvariants, ::testing::ValuesIn(planner_names()),
                         [](const auto& info) { return info.param; });

TEST(Mission, MarsReachesTheDock) {
  const Scenario s = test::mars();
  auto planner = make_planner("bnb");
  const MissionTrace trace = run_mission(s, *planner);
  EXPECT_EQ(trace.steps.back().cell, s.grid.id(7, 6));
  EXPECT_LE(trace.result.motion_energy_used, trace.allocation.E_eps);
  check_invariants(s, trace);
}

TEST(Mission, StartAtTheGoalEndsAtOnce) {
  Scenario s = test::mars();
  s.start = s.goal;
  auto planner = make_planner("brute");
  const MissionTrace trace = run_mission(s, *planner);
  ASSERT_EQ(trace.steps.size(), 1u);
  EXPECT_EQ(trace.result.moves, 0);
}

}  // namespace
}  // namespace eisp
