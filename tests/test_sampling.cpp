// The sampling baselines of SPEC §7: belief sampling against P(l | m) (chi-square) and the DAG,
// the mid-mission F.I. against brute force over (cell, energy, services) states and against the
// Held-Karp oracle, hindsight on the true world against F.I., pomcp's search, the time limit per
// step, and the new options.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "eisp/evaluation/oracle.h"
#include "eisp/evaluation/scenario_generator.h"
#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/policies/belief.h"
#include "eisp/policies/full_information.h"
#include "eisp/policies/hindsight_policy.h"
#include "eisp/policies/pomcp_policy.h"
#include "eisp/world/mission.h"
#include "eisp/world/sensor.h"
#include "policy_support.h"
#include "test_support.h"

namespace eisp {
namespace {

using nlohmann::json;

// The chi-square statistic of `counts` against probabilities `p` (cells with p = 0 must be empty;
// they add infinity otherwise) and its degrees of freedom.
std::pair<double, int> chi_square(const std::vector<int>& counts, const std::vector<double>& p) {
  double n = 0, stat = 0;
  int df = -1;
  for (int c : counts) n += c;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (p[i] <= 0) {
      if (counts[i] > 0) stat = std::numeric_limits<double>::infinity();
      continue;
    }
    const double expected = n * p[i];
    stat += (counts[i] - expected) * (counts[i] - expected) / expected;
    ++df;
  }
  return {stat, df};
}

// The 0.9995 quantile of chi-square with df degrees of freedom (Wilson-Hilferty; df >= 1).
double chi_square_bound(int df) {
  const double z = 3.29, a = 2.0 / (9.0 * df);
  return df * std::pow(1 - a + z * std::sqrt(a), 3);
}

TEST(BeliefSampler, LevelZeroFrequenciesMatchTheRefinementGivenTheKnowledge) {
  const Refinement r = mars_refinement();
  const BeliefSampler sampler(r);
  const int draws = 20000;
  for (SymbolId m = 0; m < r.size(); ++m) {
    SCOPED_TRACE(m == r.root() ? std::string("root") : r.name(m) + " (level " + std::to_string(r.level(m)) + ")");
    Rng rng = sample_rng(5, 3, static_cast<std::uint64_t>(m));
    std::vector<int> counts(r.ground_symbols().size(), 0);
    for (int i = 0; i < draws; ++i) ++counts[static_cast<std::size_t>(r.ground_index(sampler.draw_chain(m, rng)[0]))];
    const auto& p = r.ground_distribution(m);
    const auto [stat, df] = chi_square(counts, p);
    if (df == 0) {
      // One possible symbol (a level-0 node, No_Sample below Flat): every draw is it.
      EXPECT_EQ(stat, 0.0);
      continue;
    }
    EXPECT_LT(stat, chi_square_bound(df)) << "df " << df;
    // The same counts against the prior P(l | root) where it differs: the test has power.
    if (m != r.root() && std::abs(p[0] - r.ground_distribution(r.root())[0]) > 0.05) {
      EXPECT_GT(chi_square(counts, r.ground_distribution(r.root())).first, chi_square_bound(df));
    }
  }
}

TEST(BeliefSampler, AncestorsFollowTheirPosterior) {
  // Given s_0 = No_Sample, P(s_1 = p) is proportional to P(s_1 = p) P(No_Sample | p) in the Mars
  // prior: Sedimentary 0.2 * 0.4, Igneous 0.2 * 0.9, Organic_Soil 0.16 * 0.3, Dry_Soil 0.24 * 0.9,
  // No_Sample 0.2 * 1 (sum 0.724).
  const Refinement r = mars_refinement();
  const BeliefSampler sampler(r);
  const std::vector<std::string> names = {"Sedimentary", "Igneous", "Organic_Soil", "Dry_Soil", "No_Sample"};
  const std::vector<double> p = {0.08 / 0.724, 0.18 / 0.724, 0.048 / 0.724, 0.216 / 0.724, 0.2 / 0.724};
  std::vector<int> counts(names.size(), 0);
  Rng rng(17);
  const SymbolId none = *r.find(0, "No_Sample");
  for (int i = 0; i < 20000; ++i) {
    const auto chain = sampler.draw_chain(none, rng);
    ASSERT_EQ(chain[0], none);
    for (std::size_t k = 0; k < names.size(); ++k)
      if (r.name(chain[1]) == names[k]) ++counts[k];
  }
  const auto [stat, df] = chi_square(counts, p);
  EXPECT_EQ(df, 4);
  EXPECT_LT(stat, chi_square_bound(df));
}

// A mission's knowledge after a few steps of the eisp policy on a generated 8x8 world.
TrackingModel knowledge_after(const Scenario& s, int steps) {
  Mission mission(s);
  for (int i = 0; i < steps && !mission.at_goal(); ++i) take_step(mission, false);
  return mission.knowledge();
}

TEST(BeliefSampler, WholeWorldsAgreeWithTheKnowledgeAndTheDag) {
  const Scenario s = generate_scenario({8, 8, 29, 6}, 4);
  const TrackingModel knowledge = knowledge_after(s, 6);
  const Refinement& r = s.refinement;
  const BeliefSampler sampler(r);
  int observed = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    Rng rng = sample_rng(9, 6, k);
    const Environment world = sampler.draw(s.grid, knowledge, rng);
    for (CellId x = 0; x < s.grid.size(); ++x) {
      const auto& chain = world.chain(x);
      ASSERT_EQ(chain.size(), static_cast<std::size_t>(r.depth() + 1));
      // A path of the DAG through m(x).
      SymbolId parent = r.root();
      for (int d = r.depth(); d >= 0; --d) {
        bool child = false;
        for (const auto& [c, p] : r.node(parent).children) child = child || c == chain[static_cast<std::size_t>(d)];
        ASSERT_TRUE(child) << "cell " << x << " level " << d;
        parent = chain[static_cast<std::size_t>(d)];
      }
      if (knowledge.observed(x)) {
        EXPECT_EQ(chain[static_cast<std::size_t>(knowledge.level(x))], knowledge.knowledge(x));
        observed += knowledge.level(x) == 0;
      }
    }
    // Seen from anywhere, the drawn world never contradicts the knowledge.
    SimulatedSensor sensor(s.grid, r, world);
    for (CellId x = 0; x < s.grid.size(); x += 7)
      if (s.grid.free(x)) {
        EXPECT_NO_THROW(knowledge.check(sensor.observe(x)));
      }
  }
  EXPECT_GE(observed, 200 * 5);  // the cells visited so far (level 0) kept their symbol in every draw
  // The same (seed, t, k) draws the same world; another k another one.
  Rng a = sample_rng(9, 6, 3), b = sample_rng(9, 6, 3), c = sample_rng(9, 6, 4);
  const auto wa = sampler.draw(s.grid, knowledge, a), wb = sampler.draw(s.grid, knowledge, b),
             wc = sampler.draw(s.grid, knowledge, c);
  int same = 0, differ = 0;
  for (CellId x = 0; x < s.grid.size(); ++x) {
    same += wa.chain(x) == wb.chain(x);
    differ += wa.chain(x) != wc.chain(x);
  }
  EXPECT_EQ(same, s.grid.size());
  EXPECT_GT(differ, 5);
}

// ---- Mid-mission F.I. ----

struct TinyWorld {
  Grid grid;
  CellId goal = kNoCell;
  CellId from = kNoCell;
  int energy = 0;
  std::vector<FiTarget> targets;  // at most one per cell
};

// The most service reward of an arrival at `from` with `energy` left, by search over every
// (cell, energy, services so far) state of the grid: at an arrival, service the target there or
// not, then move (the goal ends the walk). -infinity when the goal cannot be reached.
double brute_force(const TinyWorld& w) {
  std::vector<int> at(static_cast<std::size_t>(w.grid.size()), -1);
  for (std::size_t i = 0; i < w.targets.size(); ++i)
    at[static_cast<std::size_t>(w.targets[i].cell)] = static_cast<int>(i);
  // Moves after which the goal is out of reach lead nowhere (Grid's own Dijkstra says which).
  const auto to_goal = w.grid.least_energy_to(w.goal);
  std::map<std::tuple<CellId, int, std::uint64_t>, double> memo;
  const double none = -std::numeric_limits<double>::infinity();
  std::function<double(CellId, int, std::uint64_t)> arrive;
  auto leave = [&](CellId x, int energy, std::uint64_t mask) {
    if (x == w.goal) return 0.0;
    double best = none;
    CellId nb[4];
    for (int k = 0, n = w.grid.neighbors(x, nb); k < n; ++k)
      if (energy - w.grid.cost(nb[k]) >= to_goal[static_cast<std::size_t>(nb[k])])
        best = std::max(best, arrive(nb[k], energy - w.grid.cost(nb[k]), mask));
    return best;
  };
  arrive = [&](CellId x, int energy, std::uint64_t mask) {
    const auto key = std::make_tuple(x, energy, mask);
    if (const auto it = memo.find(key); it != memo.end()) return it->second;
    double best = leave(x, energy, mask);
    const int i = at[static_cast<std::size_t>(x)];
    if (i >= 0 && !(mask >> i & 1) && w.targets[static_cast<std::size_t>(i)].service_energy <= energy) {
      const double after = leave(x, energy - w.targets[static_cast<std::size_t>(i)].service_energy, mask | (1ull << i));
      if (after > none) best = std::max(best, w.targets[static_cast<std::size_t>(i)].reward + after);
    }
    return memo[key] = best;
  };
  return arrive(w.from, w.energy, 0);
}

TinyWorld random_tiny_world(std::uint64_t seed) {
  Rng rng(seed);
  auto pick = [&](int n) { return static_cast<int>(rng.below(static_cast<std::uint64_t>(n))); };
  for (;;) {
    const int rows = 2 + pick(3), cols = 2 + pick(3), n = rows * cols;
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(n), 0);
    std::vector<int> cost(static_cast<std::size_t>(n), 1);
    for (int x = 0; x < n; ++x) {
      blocked[static_cast<std::size_t>(x)] = pick(7) == 0;
      cost[static_cast<std::size_t>(x)] = pick(3) == 0 ? 2 + pick(2) : 1;
    }
    TinyWorld w;
    w.goal = pick(n);
    w.from = pick(n);
    if (w.from == w.goal) continue;
    blocked[static_cast<std::size_t>(w.goal)] = blocked[static_cast<std::size_t>(w.from)] = 0;
    w.grid = Grid(rows, cols, blocked, cost);
    const int d = w.grid.least_energy_from(w.from)[static_cast<std::size_t>(w.goal)];
    if (d < 0) continue;
    w.energy = d - 1 + pick(10);  // sometimes one short of the goal
    for (CellId x = 0; x < n; ++x)
      if (w.grid.free(x) && pick(2) == 0)  // the robot's cell and the goal included
        w.targets.push_back({x, 1 + pick(8) + (pick(2) ? 0.5 : 0.0), 1 + pick(3)});
    return w;
  }
}

// The plan's walk is a walk of the grid to the goal that services its targets within the energy.
void expect_valid_plan(const TinyWorld& w, const FiPlan& plan) {
  const GoalAvoidingDistances dist(w.grid, w.goal);
  const auto walk = plan_walk(dist, w.from, w.targets, plan);
  ASSERT_EQ(walk.front(), w.from);
  ASSERT_EQ(walk.back(), w.goal);
  int motion = 0, service = 0;
  double reward = 0;
  for (std::size_t i = 1; i < walk.size(); ++i) {
    EXPECT_EQ(w.grid.manhattan(walk[i - 1], walk[i]), 1);
    EXPECT_TRUE(w.grid.free(walk[i]));
    if (i + 1 < walk.size()) {
      EXPECT_NE(walk[i], w.goal) << "passes through the goal";
    }
    motion += w.grid.cost(walk[i]);
  }
  std::set<int> seen;
  for (int i : plan.order) {
    EXPECT_TRUE(seen.insert(i).second) << "serviced twice";
    service += w.targets[static_cast<std::size_t>(i)].service_energy;
    reward += w.targets[static_cast<std::size_t>(i)].reward;
  }
  EXPECT_EQ(motion + service, plan.energy_used);
  EXPECT_LE(plan.energy_used, w.energy);
  EXPECT_DOUBLE_EQ(reward, plan.reward);
}

TEST(MidMissionFullInformation, EqualsBruteForceOnTinyWorlds) {
  int infeasible = 0, with_reward = 0, here = 0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const TinyWorld w = random_tiny_world(seed);
    const GoalAvoidingDistances dist(w.grid, w.goal);
    const FiPlan plan = solve_full_information_from(dist, w.from, w.energy, w.targets);
    const double expected = brute_force(w);
    ASSERT_TRUE(plan.proven_optimal);
    if (std::isinf(expected)) {
      EXPECT_FALSE(plan.feasible);
      ++infeasible;
      continue;
    }
    ASSERT_TRUE(plan.feasible);
    EXPECT_NEAR(plan.reward, expected, 1e-9);
    expect_valid_plan(w, plan);
    with_reward += plan.reward > 0;
    for (int i : plan.order) here += w.targets[static_cast<std::size_t>(i)].cell == w.from;
  }
  // The worlds cover the cases: out of energy, services, servicing on the robot's own cell.
  EXPECT_GT(infeasible, 10);
  EXPECT_GT(with_reward, 200);
  EXPECT_GT(here, 20);
}

// Worlds of the Mars refinement as a scenario and its environment, for the Held-Karp oracle.
struct MarsWorld {
  Scenario scenario;
  Environment environment;
};

MarsWorld mars_world(int rows, int cols, CellId goal, int energy, const std::vector<CellId>& fossils,
                     const std::vector<CellId>& biomarkers) {
  MarsWorld w;
  Scenario& s = w.scenario;
  s.grid = Grid(rows, cols);
  s.start = 0;
  s.goal = goal;
  s.energy = energy;
  s.refinement = mars_refinement();
  s.targets = mars_targets(s.refinement);
  for (CellId x : fossils) s.cells.push_back({s.grid.cell(x), "Fossil", std::nullopt});
  for (CellId x : biomarkers) s.cells.push_back({s.grid.cell(x), "Biomarker", std::nullopt});
  w.environment = Environment::realise(s);
  return w;
}

TEST(MidMissionFullInformation, CopesWithMoreTargetsThanHeldKarp) {
  // 5x5, every cell but the start and the goal a target (23), 8 to spare: more than 20 targets
  // are within reach, which the Held-Karp oracle refuses.
  std::vector<CellId> fossils, biomarkers;
  for (CellId x = 1; x < 25; ++x)
    if (x != 23) (x % 3 == 0 ? fossils : biomarkers).push_back(x);
  const MarsWorld w = mars_world(5, 5, 23, 7 + 8, fossils, biomarkers);
  EXPECT_THROW(solve_full_information(w.scenario, w.environment), InputError);
  TinyWorld tiny{w.scenario.grid, 23, 0, w.scenario.energy,
                 remaining_targets(w.scenario, ground_truths(w.environment))};
  ASSERT_EQ(tiny.targets.size(), 23u);
  const GoalAvoidingDistances dist(tiny.grid, tiny.goal);
  const FiPlan plan = solve_full_information_from(dist, 0, tiny.energy, tiny.targets);
  EXPECT_NEAR(plan.reward, brute_force(tiny), 1e-9);
  // By hand: no energy unit earns more than a Biomarker's 6 / 2, so 8 spare earn at most 24, and
  // four Biomarkers on one monotone walk (cells 1, 2, 7, 8: [0,1] [0,2] [1,2] [1,3]) earn it.
  EXPECT_DOUBLE_EQ(plan.reward, 24);
  expect_valid_plan(tiny, plan);
}

TEST(MidMissionFullInformation, EqualsTheHeldKarpOracleFromTheStart) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    const Scenario s = test::random_world(seed);
    const Environment env = Environment::realise(s);
    const GoalAvoidingDistances dist(s.grid, s.goal);
    const auto targets = remaining_targets(s, ground_truths(env));
    const FiPlan plan = solve_full_information_from(dist, s.start, s.energy, targets);
    const OracleResult fi = solve_full_information(s, env);
    EXPECT_NEAR(plan.reward, fi.reward, 1e-9) << "seed " << seed;
    compared += fi.reward > 0;
  }
  EXPECT_GT(compared, 40);
}

TEST(MidMissionFullInformation, StopsAtTheDeadlineWithAValidPlan) {
  std::vector<CellId> fossils, biomarkers;
  for (CellId x = 1; x < 64; ++x)
    if (x != 62) (x % 2 ? fossils : biomarkers).push_back(x);
  const MarsWorld w = mars_world(8, 8, 62, 13 + 30, fossils, biomarkers);
  const GoalAvoidingDistances dist(w.scenario.grid, 62);
  const auto targets = remaining_targets(w.scenario, ground_truths(w.environment));
  const FiPlan plan =
      solve_full_information_from(dist, 0, w.scenario.energy, targets, std::chrono::steady_clock::now());
  EXPECT_FALSE(plan.proven_optimal);
  EXPECT_TRUE(plan.feasible);
  EXPECT_LE(plan.energy_used, w.scenario.energy);
}

// ---- hindsight ----

// A hindsight policy whose one sample is the true world.
std::unique_ptr<HindsightPolicy> hindsight_on_truth(Scenario& s, const Environment& env) {
  s.planner.samples = 1;
  const std::vector<SymbolId> truth = ground_truths(env);
  return std::make_unique<HindsightPolicy>(s, [truth](const World&, int) { return truth; });
}

TEST(Hindsight, OnTheTrueWorldActsLikeFullInformationFromEachState) {
  int rewarded = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Scenario s = test::random_world(seed);
    const Environment env = Environment::realise(s);
    Mission mission(s, &env, hindsight_on_truth(s, env));
    const auto& policy = dynamic_cast<const HindsightPolicy&>(mission.policy());
    const GoalAvoidingDistances dist(s.grid, s.goal);
    const std::vector<SymbolId> truth = ground_truths(env);
    for (;;) {  // the start may be the goal: one arrival at least
      const CellId cell = mission.cell();
      const int energy = mission.energy_left();
      const auto targets = remaining_targets(s, truth, mission.world().serviced());
      if (take_step(mission, false).cell == s.goal) break;  // the mission ends at its arrival there
      // Its best action is worth what F.I. from the arrival state is worth.
      const auto& ev = policy.last_evaluation();
      ASSERT_EQ(ev.samples, 1);
      const double best = *std::max_element(ev.value.begin(), ev.value.end());
      EXPECT_NEAR(best, solve_full_information_from(dist, cell, energy, targets).reward, 1e-9);
    }
    // So the mission collects what F.I. from the start plans.
    EXPECT_NEAR(mission.summary().service_reward, solve_full_information(s, env).reward, 1e-9);
    rewarded += mission.summary().service_reward > 0;
  }
  EXPECT_GT(rewarded, 15);
}

// A generated 5x5 world whose policy has time_per_step_s 0.25 and `key` = `value`. (A limit of
// a few ms would test the machine's scheduler, not the policy: on the shared 2-core machine a
// runnable thread can wait 15-30 ms for the cores.)
Scenario generated(std::uint64_t seed, const std::string& policy, const std::string& key, double value) {
  Scenario s = generate_scenario({5, 5, 17, 3}, seed);
  s.planner.policy = policy;
  s.planner.time_per_step_s = 0.25;
  json planner = scenario_to_json(s)["planner"];
  planner[key] = value;
  json doc = scenario_to_json(s);
  doc["planner"] = planner;
  return scenario_from_json(doc);
}

// time_per_step_s bounds every step's decision (with 10% and 5 ms of slack for the work after
// the clock is last read, and what the VM's host took meanwhile), and the limit did cut the work
// short.
template <class P, class AtLimit>
void expect_time_per_step_held(const Scenario& s, AtLimit at_limit) {
  const Environment env = Environment::realise(s);
  Mission mission(s, &env, std::make_unique<P>(s));
  const double limit_ms = 1000 * s.planner.time_per_step_s;
  int cut = 0, steps = 0;
  while (!mission.at_goal()) {
    const test::HostSteal steal;
    const StepRecord step = take_step(mission, false);
    const double host = steal.ms();
    EXPECT_LE(step.decide_ms, 1.1 * limit_ms + 5 + host) << "t = " << step.t << ", host took " << host << " ms";
    cut += at_limit(dynamic_cast<const P&>(mission.policy()));
    ++steps;
  }
  EXPECT_GE(steps, 7);
  EXPECT_GT(cut, steps / 2);
}

TEST(Hindsight, TimeLimitHoldsOnEveryStep) {
  expect_time_per_step_held<HindsightPolicy>(generated(3, "hindsight", "samples", 1e6),
                                             [](const HindsightPolicy& p) { return p.last_evaluation().at_limit; });
}

// ---- pomcp ----

TEST(Pomcp, TimeLimitHoldsOnEveryStep) {
  expect_time_per_step_held<PomcpPolicy>(generated(3, "pomcp", "simulations", 1e9),
                                         [](const PomcpPolicy& p) { return p.last_search().at_limit(); });
}

TEST(Pomcp, RunsItsSimulationsThroughTheRoot) {
  Scenario s = generate_scenario({8, 8, 29, 6}, 5);
  s.planner.simulations = 300;
  s.planner.time_per_step_s = 100;  // the count binds
  const Environment env = Environment::realise(s);
  Mission mission(s, &env, std::make_unique<PomcpPolicy>(s));
  const auto& policy = dynamic_cast<const PomcpPolicy&>(mission.policy());
  while (!mission.at_goal()) {
    take_step(mission, false);
    if (mission.at_goal()) break;
    const PomcpSearch& search = policy.last_search();
    EXPECT_EQ(search.simulations_run(), 300);
    int visits = 0;
    for (const auto& a : search.root_actions()) visits += a.visits;
    EXPECT_EQ(visits, 300);  // each simulation takes one root action
  }
}

// A corridor 1 x 5, start in the middle [0,2], goal [0,4], E = 8. From the start [0,1] is seen
// at distance 1 as Fossil_Rock, a Fossil for sure; every other cell is Plain (no target). West
// to it, service, and back east to the goal is 1 + 3 + 3 = 7 <= 8 energy, worth 8; going east
// first leaves 7, too little to come back for it. So pomcp goes west first and services it.
TEST(Pomcp, GoesForATargetItKnowsOf) {
  json doc = {{"grid", {{"rows", 1}, {"cols", 5}, {"blocked", json::array()}, {"cost", nullptr}}},
              {"start", {0, 2}},
              {"goal", {0, 4}},
              {"energy", 8},
              {"refinement",
               {{"root", {{"Rock", 0.5}, {"Flat", 0.5}}},
                {"levels",
                 {{"2", {{"Rock", {{"Fossil_Rock", 0.3}, {"Plain_Rock", 0.7}}}, {"Flat", {{"Plain", 1.0}}}}},
                  {"1",
                   {{"Fossil_Rock", {{"Fossil", 1.0}}},
                    {"Plain_Rock", {{"No_Sample", 1.0}}},
                    {"Plain", {{"No_Sample", 1.0}}}}}}}}},
              {"targets", {{"Fossil", {{"reward", 8}, {"service_energy", 3}}}}},
              {"environment",
               {{"seed", 1},
                {"cells",
                 {{{"cell", {0, 1}}, {"chain", {"Rock", "Fossil_Rock", "Fossil"}}},
                  {{"cell", {0, 0}}, {"chain", {"Flat", "Plain", "No_Sample"}}},
                  {{"cell", {0, 2}}, {"chain", {"Flat", "Plain", "No_Sample"}}},
                  {{"cell", {0, 3}}, {"chain", {"Flat", "Plain", "No_Sample"}}},
                  {{"cell", {0, 4}}, {"chain", {"Flat", "Plain", "No_Sample"}}}}}}},
              {"planner", {{"policy", "pomcp"}, {"simulations", 200}}}};
  const Scenario s = scenario_from_json(doc);
  const MissionTrace trace = run_mission(s);
  ASSERT_GE(trace.steps.size(), 2u);
  EXPECT_EQ(trace.steps[1].cell, s.grid.id(0, 1));
  EXPECT_DOUBLE_EQ(trace.result.service_reward, 8);
}

// ---- options ----

TEST(SamplingOptions, AreReadCheckedAndWritten) {
  json doc = scenario_to_json(test::mars());
  doc["planner"]["samples"] = 7;
  doc["planner"]["simulations"] = 50;
  doc["planner"]["exploration_c"] = 2.5;
  doc["planner"]["time_per_step_s"] = 0.25;
  const Scenario s = scenario_from_json(doc);
  EXPECT_EQ(s.planner.samples, 7);
  EXPECT_EQ(s.planner.simulations, 50);
  EXPECT_EQ(s.planner.exploration_c, 2.5);
  EXPECT_EQ(s.planner.time_per_step_s, 0.25);
  EXPECT_EQ(scenario_to_json(s)["planner"]["samples"], 7);
  EXPECT_EQ(HindsightPolicy(s).options()["samples"], 7);
  EXPECT_EQ(PomcpPolicy(s).options()["simulations"], 50);
  for (const auto& [key, bad] : std::vector<std::pair<std::string, json>>{
           {"samples", 0}, {"samples", 1.5}, {"simulations", 0}, {"exploration_c", -1}, {"time_per_step_s", 0}}) {
    json wrong = scenario_to_json(test::mars());
    wrong["planner"][key] = bad;
    try {
      scenario_from_json(wrong);
      ADD_FAILURE() << key << " = " << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("planner." + key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace eisp
