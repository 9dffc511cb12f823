// The F.I. oracle (SPEC §3.6) against brute-force enumeration of walks and against its CBC
// formulation; plan validity, budget, optional servicing and the refusal of too many targets.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <set>

#include "eisp/evaluation/oracle.h"
#include "eisp/evaluation/scenario_generator.h"
#include "eisp/input_error.h"

namespace eisp {
namespace {

struct Instance {
  Scenario scenario;
  Environment environment;
};

// A random world on the Mars refinement: some blocked cells, entering costs 1-3 when `costs`,
// targets anywhere free (start and goal included), E a little above the least energy.
Instance random_instance(std::uint64_t seed, int rows, int cols, int max_targets, int slack, bool costs) {
  Rng rng(seed);
  for (;;) {
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(rows * cols), 0);
    std::vector<int> cost(static_cast<std::size_t>(rows * cols), 1);
    const CellId start = 0;
    const CellId goal = rows * cols - 2;
    for (CellId x = 0; x < rows * cols; ++x) {
      if (x != start && x != goal && rng.below(6) == 0) blocked[static_cast<std::size_t>(x)] = 1;
      if (costs) cost[static_cast<std::size_t>(x)] = 1 + static_cast<int>(rng.below(3));
    }
    Scenario s;
    s.grid = Grid(rows, cols, blocked, cost);
    s.start = start;
    s.goal = goal;
    const int e_goal = s.grid.least_energy_from(start)[static_cast<std::size_t>(goal)];
    if (e_goal < 0) continue;  // redraw the blocks
    s.energy = e_goal + static_cast<int>(rng.below(static_cast<std::uint64_t>(slack + 1)));
    s.refinement = mars_refinement();
    s.targets = mars_targets(s.refinement);
    s.environment_seed = rng.below(1000000);
    const int n = static_cast<int>(rng.below(static_cast<std::uint64_t>(max_targets + 1)));
    std::set<CellId> used;
    for (int i = 0; i < n; ++i) {
      const auto x = static_cast<CellId>(rng.below(static_cast<std::uint64_t>(rows * cols)));
      if (s.grid.blocked(x) || !used.insert(x).second) continue;
      s.cells.push_back({s.grid.cell(x), rng.below(2) ? "Fossil" : "Biomarker", std::nullopt});
    }
    Environment env = Environment::realise(s);
    return {std::move(s), std::move(env)};
  }
}

// Every walk start -> goal (the goal ends it), with every choice of servicing at each arrival.
double brute_force_reward(const Scenario& s, const Environment& env) {
  const auto to_goal = s.grid.least_energy_to(s.goal);
  const auto targets = target_cells(s, env);
  double best = -1;
  std::function<void(CellId, int, unsigned, double)> explore;
  auto arrive = [&](CellId x, int used, unsigned mask, double reward) {
    explore(x, used, mask, reward);
    const auto it = std::find(targets.begin(), targets.end(), x);
    if (it == targets.end()) return;
    const unsigned bit = 1u << (it - targets.begin());
    const auto& t = s.targets[static_cast<std::size_t>(s.target_index(env.ground_truth(x)))];
    if (!(mask & bit) && used + t.service_energy <= s.energy)
      explore(x, used + t.service_energy, mask | bit, reward + t.reward);
  };
  explore = [&](CellId x, int used, unsigned mask, double reward) {
    if (x == s.goal) {
      best = std::max(best, reward);
      return;
    }
    CellId nb[4];
    const int count = s.grid.neighbors(x, nb);
    for (int k = 0; k < count; ++k) {
      const int next = used + s.grid.cost(nb[k]);
      if (to_goal[static_cast<std::size_t>(nb[k])] >= 0 && next + to_goal[static_cast<std::size_t>(nb[k])] <= s.energy)
        arrive(nb[k], next, mask, reward);
    }
  };
  arrive(s.start, 0, 0u, 0.0);
  return best;
}

// The oracle's plan is a real walk that fits into E and earns what it claims.
void expect_valid_plan(const Scenario& s, const Environment& env, const OracleResult& r) {
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_EQ(r.path.back(), s.goal);
  int motion = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_EQ(s.grid.manhattan(r.path[i - 1], r.path[i]), 1);
    EXPECT_TRUE(s.grid.free(r.path[i]));
    EXPECT_NE(r.path[i - 1], s.goal) << "the walk passed through the goal";
    motion += s.grid.cost(r.path[i]);
  }
  EXPECT_EQ(motion, r.motion_energy);
  double reward = 0;
  int service = 0;
  std::set<CellId> done;
  for (const auto& sv : r.serviced) {
    EXPECT_TRUE(done.insert(sv.cell).second) << "serviced twice";
    ASSERT_GE(sv.step, 0);
    ASSERT_LT(sv.step, static_cast<int>(r.path.size()));
    EXPECT_EQ(r.path[static_cast<std::size_t>(sv.step)], sv.cell);
    EXPECT_EQ(s.target_index(env.ground_truth(sv.cell)), sv.target);
    reward += s.targets[static_cast<std::size_t>(sv.target)].reward;
    service += s.targets[static_cast<std::size_t>(sv.target)].service_energy;
  }
  EXPECT_DOUBLE_EQ(reward, r.reward);
  EXPECT_EQ(service, r.service_energy);
  EXPECT_LE(r.energy_used(), s.energy);
  EXPECT_TRUE(r.proven_optimal);
}

TEST(Oracle, EqualsBruteForceOnTinyInstances) {
  int with_service = 0, skipped_some = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto [s, env] = random_instance(seed, seed % 2 ? 3 : 2, seed % 3 ? 3 : 4, 5, 8, seed % 4 == 0);
    const OracleResult r = solve_full_information(s, env);
    expect_valid_plan(s, env, r);
    EXPECT_NEAR(r.reward, brute_force_reward(s, env), 1e-9) << "seed " << seed;
    with_service += r.serviced.empty() ? 0 : 1;
    skipped_some += static_cast<int>(r.serviced.size()) < r.targets_present ? 1 : 0;
  }
  // The instances exercise both servicing and skipping.
  EXPECT_GT(with_service, 40);
  EXPECT_GT(skipped_some, 40);
}

TEST(Oracle, EqualsCbcFormulationOnSmallInstances) {
  for (std::uint64_t seed = 1000; seed < 1030; ++seed) {
    const int n = seed % 2 ? 4 : 5;
    const auto [s, env] = random_instance(seed, n, n, 6, 8, seed % 3 == 0);
    const OracleResult r = solve_full_information(s, env);
    expect_valid_plan(s, env, r);
    EXPECT_NEAR(r.reward, solve_full_information_milp(s, env), 1e-6) << "seed " << seed;
  }
}

TEST(Oracle, GeneratedScenariosStayWithinBudget) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Scenario s = generate_scenario({6, 6, 23, 4}, seed);
    const Environment env = Environment::realise(s);
    const OracleResult r = solve_full_information(s, env);
    expect_valid_plan(s, env, r);
    EXPECT_EQ(r.targets_present, 4);
    EXPECT_LE(static_cast<int>(r.serviced.size()), 4);
  }
}

// 1 x 4 corridor start [0,0], goal [0,2] with a Fossil (e 3) on the way: E = 2 passes it by.
Instance corridor(int energy) {
  Scenario s;
  s.grid = Grid(1, 4);
  s.start = 0;
  s.goal = 2;
  s.energy = energy;
  s.refinement = mars_refinement();
  s.targets = mars_targets(s.refinement);
  s.cells = {{{0, 1}, "Fossil", std::nullopt}, {{0, 3}, "Biomarker", std::nullopt}};
  Environment env = Environment::realise(s);
  return {std::move(s), std::move(env)};
}

TEST(Oracle, SkipsATargetItCannotAfford) {
  const auto [s, env] = corridor(4);
  const OracleResult r = solve_full_information(s, env);
  EXPECT_EQ(r.targets_present, 2);
  EXPECT_TRUE(r.serviced.empty());
  EXPECT_EQ(r.reward, 0);
  EXPECT_EQ(r.path, (std::vector<CellId>{0, 1, 2}));
}

TEST(Oracle, ServicesOnTheWayAndNeverPassesThroughTheGoal) {
  // E = 5 pays for the Fossil; the Biomarker behind the goal could only be reached through it.
  const auto [s, env] = corridor(9);
  const OracleResult r = solve_full_information(s, env);
  ASSERT_EQ(r.serviced.size(), 1u);
  EXPECT_EQ(r.serviced[0].cell, 1);
  EXPECT_EQ(r.reward, 8);
  EXPECT_EQ(r.energy_used(), 5);
}

TEST(Oracle, ServicesATargetOnTheGoal) {
  auto [s, env] = corridor(5);
  s.cells = {{{0, 2}, "Biomarker", std::nullopt}};
  env = Environment::realise(s);
  const OracleResult r = solve_full_information(s, env);
  ASSERT_EQ(r.serviced.size(), 1u);
  EXPECT_EQ(r.serviced[0].cell, 2);
  EXPECT_EQ(r.serviced[0].step, 2);
  EXPECT_EQ(r.reward, 6);
}

TEST(Oracle, RefusesTooManyTargetsAndUnreachableBudgets) {
  Scenario s = generate_scenario({6, 6, 60, 25}, 3);
  const Environment env = Environment::realise(s);
  try {
    solve_full_information(s, env);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "environment");
    EXPECT_NE(std::string(e.what()).find("at most 20"), std::string::npos);
  }
  s.energy = 5;
  EXPECT_THROW(solve_full_information(s, env), InputError);
}

}  // namespace
}  // namespace eisp
