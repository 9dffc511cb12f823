// External observations (SPEC §8): a mission whose observations come from the caller equals the
// simulated one when the caller reports the hidden environment; every bad observation is an
// InputError naming the cell and leaves the mission exactly as it was.
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>

#include "eisp/evaluation/scenario_generator.h"
#include "eisp/input_error.h"
#include "eisp/model/environment.h"
#include "eisp/model/observation.h"
#include "eisp/world/mission.h"
#include "test_support.h"

namespace eisp {
namespace {

using Names = std::vector<std::pair<Cell, std::string>>;

// What a robot at `robot` reports of `env`: every free cell within D by its symbol's name.
Names perceive(const Scenario& s, const Environment& env, CellId robot) {
  Names seen;
  for (CellId x = 0; x < s.grid.size(); ++x) {
    const int d = s.grid.manhattan(x, robot);
    if (s.grid.free(x) && d <= s.refinement.depth())
      seen.emplace_back(s.grid.cell(x), s.refinement.name(env.symbol(x, d)));
  }
  return seen;
}

Observation from_names(const Scenario& s, CellId robot, const Names& seen) {
  return observation_from_names(s.grid, s.refinement, robot, seen);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(ExternalObservations, EachBadCellIsNamed) {
  Scenario s = test::mars();
  std::vector<std::uint8_t> blocked(64, 0);
  blocked[s.grid.id(1, 1)] = 1;
  s.grid = Grid(8, 8, blocked);
  const CellId robot = s.grid.id(0, 0);
  const std::vector<std::pair<Names, std::string>> cases = {
      {{{{8, 0}, "Rock"}}, "observation[8,0]: the cell is outside the grid"},
      {{{{0, -1}, "Rock"}}, "observation[0,-1]: the cell is outside the grid"},
      {{{{1, 1}, "Rock"}}, "observation[1,1]: the cell is blocked: it carries no symbol"},
      {{{{2, 1}, "Rock"}}, "observation[2,1]: the cell is at distance 3 from the robot, beyond the range D = 2"},
      {{{{0, 1}, "Igneous"}, {{0, 1}, "Igneous"}}, "observation[0,1]: the cell is given twice"},
      {{{{0, 2}, "Fossil"}},
       "observation[0,2]: \"Fossil\" is not a symbol of level 2 (the cell's distance from the robot)"},
      {{{{0, 0}, "Dry_Soil"}},
       "observation[0,0]: \"Dry_Soil\" is not a symbol of level 0 (the cell's distance from the robot)"},
  };
  for (const auto& [seen, expected] : cases) EXPECT_EQ(message_of([&] { from_names(s, robot, seen); }), expected);
  // The same names at their right levels are accepted.
  EXPECT_EQ(from_names(s, robot, {{{0, 1}, "Igneous"}, {{0, 2}, "Rock"}, {{0, 0}, "Fossil"}}).cells.size(), 3u);
}

struct Step {
  CellId cell;
  std::optional<std::string> serviced;
  int energy_left;
  std::optional<int> motion, service;
  std::vector<SymbolId> knowledge;
  std::optional<double> objective;
  bool operator==(const Step&) const = default;
};

// Drives an external mission to the goal with the environment's true symbols; `before_arrival`
// may try bad observations first.
std::vector<Step> drive(Mission& m, const Environment& env, const std::function<void(Mission&)>& before_arrival = {}) {
  std::vector<Step> steps;
  for (;;) {
    if (before_arrival) before_arrival(m);
    const auto service = m.arrive(from_names(m.scenario(), m.cell(), perceive(m.scenario(), env, m.cell())));
    Step step{m.cell(),
              service ? std::optional(service->symbol) : std::nullopt,
              m.energy_left(),
              m.motion_energy_left(),
              m.service_energy_left(),
              m.knowledge().knowledge(),
              std::nullopt};
    if (m.at_goal()) {
      steps.push_back(step);
      return steps;
    }
    const Decision d = m.decide();
    if (d.plan) step.objective = d.plan->objective;
    steps.push_back(step);
    m.move(d.next);
  }
}

std::vector<Step> simulated(const Scenario& s, const Environment& env) {
  std::vector<Step> steps;
  for (const StepRecord& r : run_mission(s, {}, &env).steps)
    steps.push_back({r.cell, r.serviced ? std::optional(r.serviced->symbol) : std::nullopt, r.energy_left,
                     r.motion_energy_left, r.service_energy_left, r.knowledge,
                     r.plan ? std::optional(r.plan->objective) : std::nullopt});
  return steps;
}

TEST(ExternalObservations, MissionEqualsSimulatedForEveryPolicyOnManyWorlds) {
  int missions = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Scenario s = generate_scenario({5 + static_cast<int>(seed % 3), 5 + static_cast<int>(seed % 2),
                                    16 + static_cast<int>(seed % 5), 2 + static_cast<int>(seed % 3)},
                                   seed);
    const Environment env = Environment::realise(s);
    for (const auto& policy : policy_names()) {
      s.planner.policy = policy;
      Mission m(s, ExternalObservations{});
      ASSERT_TRUE(m.external());
      const auto got = drive(m, env);
      EXPECT_EQ(got, simulated(s, env)) << "seed " << seed << ", policy " << policy;
      EXPECT_TRUE(m.at_goal());
      ++missions;
    }
  }
  EXPECT_EQ(missions, 12 * 5);  // 12 worlds, 5 policies
}

TEST(ExternalObservations, BadObservationChangesNothing) {
  const Scenario s = test::mars();
  const Environment env = Environment::realise(s);
  const Refinement& ref = s.refinement;
  int refused = 0;
  Mission m(s, ExternalObservations{});
  auto try_bad = [&](Mission& mission) {
    if (mission.world().t() != 0) return;  // at the second arrival, (0,1), with knowledge from the first
    ASSERT_EQ(mission.cell(), s.grid.id(0, 1));
    const CellId far = s.grid.id(0, 2);  // seen as level 2 from (0,0), now at distance 1
    const std::string level2 = ref.name(env.symbol(far, 2));
    const std::string wrong = level2 == "Rock" ? "Organic_Soil" : "Sedimentary";  // not below level2
    Names seen = perceive(s, env, mission.cell());
    for (auto& [cell, name] : seen)
      if (s.grid.id(cell) == far) name = wrong;
    std::rotate(seen.begin(), seen.begin() + 1, seen.end());  // good cells before and after it
    const auto knowledge = mission.knowledge().knowledge();
    const int t = mission.world().t(), energy = mission.energy_left();
    const Observation bad = from_names(s, mission.cell(), seen);
    EXPECT_EQ(message_of([&] { mission.arrive(bad); }), "observation[0,2]: \"" + wrong +
                                                            "\" (level 1) contradicts the cell's knowledge \"" +
                                                            level2 + "\" (level 2): it is not a refinement of it");
    EXPECT_EQ(mission.knowledge().knowledge(), knowledge);
    EXPECT_EQ(mission.world().t(), t);
    EXPECT_EQ(mission.energy_left(), energy);
    EXPECT_FALSE(mission.world().arrived());
    ++refused;
  };
  EXPECT_EQ(drive(m, env, try_bad), simulated(s, env));
  EXPECT_EQ(refused, 1);
}

TEST(ExternalObservations, CoarserConsistentSymbolsAndUnseenCellsKeepKnowledge) {
  const Scenario s = test::mars();
  Mission m(s, ExternalObservations{});
  const CellId start = s.start, right = s.grid.id(0, 1);
  m.arrive(from_names(s, start, {{{0, 0}, "No_Sample"}, {{0, 1}, "Sedimentary"}}));
  EXPECT_EQ(m.knowledge().level(start), 0);
  EXPECT_EQ(m.knowledge().unobserved_count(), 62);
  m.move(right);
  // From (0,1): (0,0) at distance 1 given its coarser level-1 symbol, (0,1) given nothing.
  m.arrive(from_names(s, right, {{{0, 0}, "No_Sample"}, {{1, 2}, "Soil"}}));
  EXPECT_EQ(s.refinement.name(m.knowledge().knowledge(start)), "No_Sample");
  EXPECT_EQ(m.knowledge().level(start), 0);
  EXPECT_EQ(m.knowledge().level(right), 1);
  EXPECT_EQ(m.knowledge().level(s.grid.id(1, 2)), 2);
  EXPECT_EQ(m.knowledge().unobserved_count(), 61);
}

TEST(ExternalObservations, TheCallerMustGiveTheObservation) {
  const Scenario s = test::mars();
  Mission m(s, ExternalObservations{});
  EXPECT_THROW(m.arrive(), std::logic_error);
  EXPECT_THROW(m.environment(), std::logic_error);
  m.arrive(Observation{});
  EXPECT_THROW(m.arrive(Observation{}), RuleViolation);  // a second arrival without a move
  EXPECT_EQ(m.knowledge().unobserved_count(), 64);
}

}  // namespace
}  // namespace eisp
