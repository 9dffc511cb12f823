// Fixtures of the policy tests: random worlds with blocked cells, entering costs, any D, tight
// and loose budgets; and a check of a whole mission trace against the rules of SPEC §7.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "eisp/io/scenario_io.h"
#include "eisp/world/mission.h"

namespace eisp::test {

// A refinement of depth D over the level-0 symbols Fossil, Biomarker and No_Sample: two symbols
// per level, each with one or two children on the level below.
inline nlohmann::json random_refinement(int D, std::mt19937& rng) {
  auto coin = [&] { return std::uniform_int_distribution<int>(0, 1)(rng) == 1; };
  auto name = [](int level, int k) {
    return level == 0 ? std::string(k == 0   ? "Fossil"
                                    : k == 1 ? "Biomarker"
                                             : "No_Sample")
                      : std::string("S").append(std::to_string(level)).append("_").append(std::to_string(k));
  };
  nlohmann::json levels = nlohmann::json::object();
  const int width = 2;
  nlohmann::json root = nlohmann::json::object();
  if (D == 0) {
    root = {{"Fossil", 0.2}, {"Biomarker", 0.2}, {"No_Sample", 0.6}};
    return {{"root", root}, {"levels", levels}};
  }
  root = {{name(D, 0), 0.5}, {name(D, 1), 0.5}};
  for (int d = D; d >= 1; --d) {
    nlohmann::json level = nlohmann::json::object();
    for (int k = 0; k < width; ++k) {
      // Child k always (so every symbol below has a parent), and one more at random.
      nlohmann::json children = nlohmann::json::object();
      const int first = d == 1 ? (k == 0 ? 0 : 1) : k;
      const int second = d == 1 ? 2 : 1 - k;
      if (coin()) {
        children[name(d - 1, first)] = 0.6;
        children[name(d - 1, second)] = 0.4;
      } else {
        children[name(d - 1, first)] = 1.0;
      }
      level[name(d, k)] = children;
    }
    // The last level-0 symbol needs a parent when no coin put it under one.
    if (d == 1) level[name(1, 1)] = {{"Biomarker", 0.5}, {"No_Sample", 0.5}};
    levels[std::to_string(d)] = level;
  }
  return {{"root", root}, {"levels", levels}};
}

// A random world: 3..6 x 3..6, ~10% blocked, costs 1..3 on some cells, D in 0..3, a budget from
// just enough to reach the goal to ~12 spare, a few targets placed by symbol.
inline Scenario random_world(std::uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed * 2654435761u + 17));
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  for (;;) {
    const int rows = 3 + pick(4), cols = 3 + pick(4);
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(rows * cols), 0);
    std::vector<int> cost(static_cast<std::size_t>(rows * cols), 1);
    for (int x = 0; x < rows * cols; ++x) {
      blocked[x] = pick(10) == 0;
      cost[x] = pick(5) == 0 ? 2 + pick(2) : 1;
    }
    const int start = pick(rows * cols), goal = pick(rows * cols);
    blocked[start] = blocked[goal] = 0;
    const Grid grid(rows, cols, blocked, cost);
    const int to_goal = grid.least_energy_from(start)[goal];
    if (to_goal < 0) continue;
    nlohmann::json blocked_cells = nlohmann::json::array(), cost_rows = nlohmann::json::array();
    for (int r = 0; r < rows; ++r) {
      nlohmann::json row = nlohmann::json::array();
      for (int c = 0; c < cols; ++c) {
        if (blocked[r * cols + c]) blocked_cells.push_back({r, c});
        row.push_back(cost[r * cols + c]);
      }
      cost_rows.push_back(row);
    }
    const int D = pick(4);
    nlohmann::json cells = nlohmann::json::array();
    for (int k = 0, n = 1 + pick(4); k < n; ++k) {
      const int x = pick(rows * cols);
      bool taken = blocked[x] != 0;
      for (const auto& c : cells) taken = taken || (c["cell"][0] == x / cols && c["cell"][1] == x % cols);
      if (!taken) cells.push_back({{"cell", {x / cols, x % cols}}, {"symbol", pick(2) ? "Fossil" : "Biomarker"}});
    }
    const bool tight = pick(3) == 0;
    nlohmann::json doc = {
        {"grid", {{"rows", rows}, {"cols", cols}, {"blocked", blocked_cells}, {"cost", cost_rows}}},
        {"start", {start / cols, start % cols}},
        {"goal", {goal / cols, goal % cols}},
        {"energy", std::max(1, to_goal + (tight ? pick(3) : 3 + pick(10)))},
        {"refinement", random_refinement(D, rng)},
        {"targets",
         {{"Fossil", {{"reward", 8}, {"service_energy", 3}}}, {"Biomarker", {{"reward", 6}, {"service_energy", 2}}}}},
        {"environment", {{"seed", seed * 7 + 1}, {"cells", cells}}},
        // Fewer samples and simulations than the defaults keep the sampling policies' contract
        // tests quick (the rules hold whatever the count).
        {"planner", {{"seed", seed}, {"lambda", pick(2) ? 0.5 : 0.8}, {"samples", 16}, {"simulations", 200}}}};
    return scenario_from_json(doc);
  }
}

// The rules of SPEC §7 and the energy fields of SPEC §5, recomputed from the trace's moves and
// services: every move a free N/E/S/W neighbour paying its entering cost, the goal reachable after
// every move and service, services only of new targets on their cell with energy to spare,
// energies at each cell as the moves and services so far say.
inline void expect_mission_keeps_the_rules(const Scenario& s, const MissionTrace& trace) {
  const Grid& g = s.grid;
  const auto to_goal = g.least_energy_to(s.goal);
  ASSERT_FALSE(trace.steps.empty());
  EXPECT_EQ(trace.steps.front().cell, s.start);
  EXPECT_EQ(trace.steps.back().cell, s.goal);
  EXPECT_TRUE(trace.result.reached_goal);
  ASSERT_TRUE(trace.environment.has_value());
  int motion = 0, service = 0;
  double reward = 0;
  std::vector<int> serviced(static_cast<std::size_t>(g.size()), 0);
  for (std::size_t i = 0; i < trace.steps.size(); ++i) {
    const StepRecord& st = trace.steps[i];
    SCOPED_TRACE("t = " + std::to_string(st.t));
    EXPECT_EQ(st.t, static_cast<int>(i));
    if (i > 0) {
      const CellId from = trace.steps[i - 1].cell;
      EXPECT_EQ(g.manhattan(from, st.cell), 1);
      EXPECT_TRUE(g.free(st.cell));
      motion += g.cost(st.cell);
    }
    if (st.serviced) {
      const int ti = s.target_index(trace.environment->ground_truth(st.cell));
      ASSERT_GE(ti, 0) << "serviced a cell that holds no target";
      EXPECT_EQ(st.serviced->symbol, s.targets[ti].symbol);
      EXPECT_EQ(serviced[st.cell]++, 0) << "serviced twice";
      service += s.targets[ti].service_energy;
      reward += s.targets[ti].reward;
    }
    // SPEC §5: at this cell, after arriving and servicing here.
    EXPECT_EQ(st.energy_left, s.energy - motion - service);
    EXPECT_GE(st.energy_left, to_goal[st.cell]) << "the goal is out of reach";
    if (trace.pooled) {
      EXPECT_FALSE(st.motion_energy_left.has_value());
      EXPECT_FALSE(st.service_energy_left.has_value());
    } else {
      ASSERT_TRUE(st.motion_energy_left && st.service_energy_left);
      EXPECT_EQ(*st.motion_energy_left, trace.allocation.E_eps - motion);
      EXPECT_EQ(*st.service_energy_left, trace.allocation.E_kappa - service);
      EXPECT_GE(*st.motion_energy_left, to_goal[st.cell]);
      EXPECT_GE(*st.service_energy_left, 0);
      EXPECT_EQ(st.energy_left, *st.motion_energy_left + *st.service_energy_left);
    }
    if (st.plan) {
      EXPECT_GE(st.plan->bound, st.plan->objective - 1e-9);
    }
    if (!st.intended.empty()) {
      EXPECT_EQ(st.intended.front(), st.cell);
      EXPECT_EQ(st.intended.back(), s.goal);
      if (i + 1 < trace.steps.size()) {
        EXPECT_EQ(st.intended[1], trace.steps[i + 1].cell);
      }
    }
  }
  EXPECT_DOUBLE_EQ(trace.result.service_reward, reward);
  EXPECT_EQ(trace.result.motion_energy_used, motion);
  EXPECT_EQ(trace.result.service_energy_used, service);
  EXPECT_EQ(trace.result.moves, static_cast<int>(trace.steps.size()) - 1);
}

}  // namespace eisp::test
