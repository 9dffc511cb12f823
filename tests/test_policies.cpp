// Every policy against the rules of the world (SPEC §7), the eisp policy against the missions of
// the implementation before the world/policy split, eisp-adaptive's service rules by hand, and a
// deliberately wrong policy that the world refuses.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "eisp/evaluation/evaluation.h"
#include "eisp/policies/eisp_adaptive_policy.h"
#include "eisp/policies/policy.h"
#include "eisp/world/mission.h"
#include "policy_support.h"
#include "test_support.h"

namespace eisp {
namespace {

using nlohmann::json;

class EveryPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPolicy, KeepsTheRulesOnRandomWorlds) {
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Scenario s = test::random_world(seed);
    s.planner.policy = GetParam();
    MissionOptions options;
    options.keep_maps = false;
    test::expect_mission_keeps_the_rules(s, run_mission(s, options));
  }
}

TEST_P(EveryPolicy, SameSeedSameMissionsForAnyJobs) {
  EvaluationConfig config;
  config.cases = {{"small", {5, 5, 17, 3}, std::nullopt}, {"wide", {4, 7, 16, 2}, std::nullopt}};
  config.scenarios = 4;
  config.seed = 11;
  config.policies = {GetParam()};
  config.jobs = 1;
  const auto one = run_evaluation(config);
  config.jobs = 2;
  const auto two = run_evaluation(config);
  ASSERT_EQ(one.size(), 8u);
  EXPECT_EQ(one, two);
}

INSTANTIATE_TEST_SUITE_P(Policies, EveryPolicy, ::testing::ValuesIn(policy_names()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
});

// The cells, services and objectives of eisp missions recorded before the world and the policy
// were split (tests/data/pinned: Mars and generated scenarios of several sizes). They were equal
// step for step when the split was made; since then bnb breaks ties between equally good plans
// in a fixed order (so that a proven step's plan does not depend on its thread count), and where
// the recorded plan was one of several optima the mission may take another. So: every step
// equal up to the first step whose move differs, and there the objective equal (a tie); 15 of
// the 17 missions are equal to the end.
TEST(EispPolicy, MissionsAreThoseOfThePreviousImplementation) {
  std::ifstream in(std::string(EISP_TEST_DATA) + "/pinned/eisp_missions.json");
  const json pinned = json::parse(in);
  ASSERT_GE(pinned["missions"].size(), 17u);
  int whole = 0;
  for (const auto& m : pinned["missions"]) {
    const std::string file = m["scenario"];
    SCOPED_TRACE(file);
    const Scenario s = read_scenario(file.starts_with("scenarios/") ? std::string(EISP_SCENARIOS) + file.substr(9)
                                                                    : std::string(EISP_TEST_DATA) + "/" + file);
    MissionOptions options;
    options.keep_maps = false;
    const MissionTrace trace = run_mission(s, options);
    std::vector<int> serviced;
    std::size_t k = 0;
    bool diverged = false;
    for (const auto& st : trace.steps) {
      const Cell c = s.grid.cell(st.cell);
      ASSERT_LT(static_cast<std::size_t>(st.t), m["cells"].size());
      ASSERT_EQ(json::array({c.row, c.col}), m["cells"][static_cast<std::size_t>(st.t)]) << "t = " << st.t;
      if (st.serviced) serviced.push_back(st.t);
      if (!st.plan) continue;
      EXPECT_NEAR(st.plan->objective, m["objectives"][k++].get<double>(), 1e-9) << "t = " << st.t;
      const Cell next = s.grid.cell(st.plan->cells[1]);
      if (json::array({next.row, next.col}) != m["cells"][static_cast<std::size_t>(st.t) + 1]) {
        diverged = true;  // another optimal plan of the same J: the rest may differ
        break;
      }
    }
    if (diverged) continue;
    ++whole;
    EXPECT_EQ(trace.steps.size(), m["cells"].size());
    EXPECT_EQ(k, m["objectives"].size());
    EXPECT_EQ(json(serviced), m["serviced"]);
    EXPECT_DOUBLE_EQ(trace.result.service_reward, m["service_reward"].get<double>());
  }
  EXPECT_GE(whole, 14);  // 3 of 17 take another plan of the same J at one step (docs/policies.md)
}

// A policy that asks for what the rules forbid: the world throws, it does not correct.
class WrongPolicy final : public Policy {
 public:
  enum class Ask { blocked, jump, out_of_energy };
  explicit WrongPolicy(Ask ask) : ask_(ask) {}
  std::string_view name() const override { return "wrong"; }
  nlohmann::json options() const override { return json::object(); }
  bool service(const World&) override { return true; }
  Decision decide(const World& world) override {
    const Grid& g = world.grid();
    Decision d;
    switch (ask_) {
      case Ask::blocked:
        d.next = g.id(0, 1);
        break;  // blocked in the world below
      case Ask::jump:
        d.next = g.id(2, 0);
        break;  // two rows down
      case Ask::out_of_energy:
        d.next = g.id(1, 0);
        break;  // away from the goal, with nothing to spare
    }
    return d;
  }

 private:
  Ask ask_;
};

Scenario corridor_world() {
  // 3x3, [0,1] blocked, start [0,0], goal [0,2]: the way round is 4 moves, E = 4.
  json doc = {{"grid", {{"rows", 3}, {"cols", 3}, {"blocked", {{0, 1}}}, {"cost", nullptr}}},
              {"start", {0, 0}},
              {"goal", {0, 2}},
              {"energy", 4},
              {"refinement", {{"root", {{"Fossil", 0.3}, {"No_Sample", 0.7}}}, {"levels", json::object()}}},
              {"targets", {{"Fossil", {{"reward", 8}, {"service_energy", 3}}}}}};
  return scenario_from_json(doc);
}

TEST(World, RefusesAForbiddenMoveWithAnException) {
  const Scenario s = corridor_world();
  for (auto ask : {WrongPolicy::Ask::blocked, WrongPolicy::Ask::jump}) {
    EXPECT_THROW(run_mission(s, {}, nullptr, std::make_unique<WrongPolicy>(ask)), RuleViolation);
  }
  // [1,0] is on the way round; from there the goal needs 3 and 3 are left: allowed. Asking for
  // [1,0] again from [1,0] is a move of zero steps: refused.
  EXPECT_THROW(run_mission(s, {}, nullptr, std::make_unique<WrongPolicy>(WrongPolicy::Ask::out_of_energy)),
               RuleViolation);
  // One pool of exactly the way round: a step away from it is out of energy.
  Scenario tight = corridor_world();
  World world(tight, std::nullopt);
  world.arrive({});
  EXPECT_TRUE(world.can_move(tight.grid.id(1, 0)));
  EXPECT_FALSE(world.can_move(tight.grid.id(0, 1)));  // blocked
  world.move(tight.grid.id(1, 0));
  EXPECT_THROW(world.move(tight.grid.id(2, 0)), RuleViolation);  // no arrival observed yet
  world.arrive({});
  EXPECT_THROW(world.move(tight.grid.id(0, 0)), RuleViolation);  // back: 3 left, 4 needed from [0,0]
  EXPECT_NO_THROW(world.move(tight.grid.id(1, 1)));
}

TEST(World, RefusesAForbiddenServiceWithAnException) {
  Scenario s = corridor_world();
  s.energy = 7;  // 3 to spare: one Fossil
  const Refinement& r = s.refinement;
  const SymbolId fossil = *r.find(0, "Fossil"), none = *r.find(0, "No_Sample");
  World world(s, std::nullopt);
  world.arrive(Observation{{{s.start, none}}});
  EXPECT_FALSE(world.can_service());
  EXPECT_THROW(world.service(), RuleViolation);  // no target here
  world.move(s.grid.id(1, 0));
  world.arrive(Observation{{{s.grid.id(1, 0), fossil}}});
  ASSERT_TRUE(world.can_service());
  EXPECT_EQ(world.service().reward, 8);
  EXPECT_THROW(world.service(), RuleViolation);  // twice
  EXPECT_EQ(world.energy_left(), 7 - 1 - 3);
  world.move(s.grid.id(1, 1));
  world.arrive(Observation{{{s.grid.id(1, 1), fossil}}});
  EXPECT_FALSE(world.can_service());  // 2 left, 2 needed to the goal, 3 to service
  EXPECT_THROW(world.service(), RuleViolation);
}

// eisp-adaptive's value rule by hand. A 2x3 world with [1,2] blocked, D = 2, start [0,0] on a
// Pebble (r 6, e 3), goal [0,2], E = 6: every free cell is seen from the start (so no unobserved
// reward, whose N would change with the energy), the direct way is 2 moves and the way round by
// [1,0] and [1,1] is 4. From the start, [1,0] is seen at distance 1 as Fossil_Site, which is a
// Fossil (r 20, e 2) for sure; or as Plain (No_Sample). The plan keeps no energy in reserve.
Scenario pebble_world(bool fossil) {
  json cells = json::array({{{"cell", {0, 0}}, {"symbol", "Pebble"}}});
  cells.push_back({{"cell", {1, 0}},
                   {"chain", fossil ? json{"Site", "Fossil_Site", "Fossil"} : json{"Flat", "Plain", "No_Sample"}}});
  json doc = {
      {"grid", {{"rows", 2}, {"cols", 3}, {"blocked", {{1, 2}}}, {"cost", nullptr}}},
      {"start", {0, 0}},
      {"goal", {0, 2}},
      {"energy", 6},
      {"refinement",
       {{"root", {{"Site", 0.5}, {"Flat", 0.5}}},
        {"levels",
         {{"2", {{"Site", {{"Fossil_Site", 0.5}, {"Pebble_Site", 0.5}}}, {"Flat", {{"Plain", 1.0}}}}},
          {"1",
           {{"Fossil_Site", {{"Fossil", 1.0}}},
            {"Pebble_Site", {{"Pebble", 1.0}}},
            {"Plain", {{"No_Sample", 1.0}}}}}}}}},
      {"targets",
       {{"Fossil", {{"reward", 20}, {"service_energy", 2}}}, {"Pebble", {{"reward", 6}, {"service_energy", 3}}}}},
      {"environment", {{"seed", 3}, {"cells", cells}}},
      {"planner", {{"policy", "eisp-adaptive"}, {"service_rule", "value"}, {"reserve_services", 0}}}};
  return scenario_from_json(doc);
}

TEST(EispAdaptive, ValueRuleServicesEarlyWhenNothingBetterNeedsTheEnergy) {
  // Without the Fossil, servicing the Pebble leaves 1 spare: J* from the start is then the direct
  // way's r_eps cells either way (J*(6) - J*(3) = 0 < 6), so the value rule services at once, as
  // "always" does.
  for (const char* rule : {"value", "always"}) {
    Scenario s = pebble_world(false);
    s.planner.service_rule = rule;
    const MissionTrace trace = run_mission(s);
    SCOPED_TRACE(rule);
    ASSERT_TRUE(trace.steps[0].serviced.has_value());
    EXPECT_EQ(trace.steps[0].serviced->symbol, "Pebble");
    EXPECT_EQ(trace.steps[0].energy_left, 3);
    EXPECT_DOUBLE_EQ(trace.result.service_reward, 6);
  }
}

TEST(EispAdaptive, ValueRuleKeepsTheEnergyForTheFossil) {
  // With the Fossil at [1,0], servicing the Pebble (3) leaves 3: too little for the way round by
  // [1,0] (4), so J* loses the Fossil cell's gain from being visited rather than seen from
  // distance 1 (20 - 20 lambda = 10) > 6. The value rule keeps the energy, goes by [1,0] and
  // services the Fossil (20; 5 - 2 = 3 left, the way on); "always" services the Pebble (6) and
  // can then never afford the Fossil.
  Scenario value = pebble_world(true);
  const MissionTrace kept = run_mission(value);
  EXPECT_FALSE(kept.steps[0].serviced.has_value());
  EXPECT_EQ(kept.steps[1].cell, value.grid.id(1, 0));
  ASSERT_TRUE(kept.steps[1].serviced.has_value());
  EXPECT_EQ(kept.steps[1].serviced->symbol, "Fossil");
  EXPECT_DOUBLE_EQ(kept.result.service_reward, 20);

  Scenario always = pebble_world(true);
  always.planner.service_rule = "always";
  const MissionTrace spent = run_mission(always);
  ASSERT_TRUE(spent.steps[0].serviced.has_value());
  EXPECT_DOUBLE_EQ(spent.result.service_reward, 6);
}

TEST(EispAdaptive, PlansOnEveryEnergyFromWhichTheGoalIsReachable) {
  // After a service of odd energy the robot's (x, e) has the other parity than the moves from
  // (start, E) reach; the DAG of every (x, e) with e >= least energy to the goal holds it.
  const Scenario s = pebble_world(true);
  EispAdaptivePolicy policy(s);
  const auto to_goal = s.grid.least_energy_to(s.goal);
  int nodes = 0;
  for (CellId x = 0; x < s.grid.size(); ++x)
    for (int e = to_goal[x]; to_goal[x] >= 0 && e <= s.energy; ++e) {
      EXPECT_NE(policy.dag().find(x, e), kNoNode) << x << " " << e;
      ++nodes;
    }
  EXPECT_EQ(policy.dag().node_count(), nodes);
  EXPECT_EQ(nodes, 5 + 6 + 7 + 4 + 5);  // e from the least energy to the goal (2, 1, 0; 3, 2) up to 6
  EXPECT_EQ(policy.dag().find(s.start, s.energy), policy.dag().source());
}

}  // namespace
}  // namespace eisp
