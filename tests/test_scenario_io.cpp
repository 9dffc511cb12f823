// The scenario reader and the trace writer (SPEC §5).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eisp/input_error.h"
#include "eisp/io/trace_io.h"
#include "eisp/world/mission.h"
#include "test_support.h"

namespace eisp {
namespace {

using nlohmann::json;

json mars_json() {
  return scenario_to_json(test::mars());
}

TEST(ScenarioIo, ReadsMars) {
  const Scenario s = test::mars();
  EXPECT_EQ(s.grid.rows(), 8);
  EXPECT_EQ(s.start, s.grid.id(0, 0));
  EXPECT_EQ(s.goal, s.grid.id(7, 6));
  EXPECT_EQ(s.energy, 22);
  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_EQ(s.targets[s.target_index(*s.refinement.find(0, "Fossil"))].reward, 8);
  EXPECT_EQ(s.cells.size(), 3u);
  EXPECT_EQ(s.planner.lambda, 0.5);
}

TEST(ScenarioIo, RoundTripsThroughJson) {
  const json a = mars_json();
  const json b = scenario_to_json(scenario_from_json(a));
  EXPECT_EQ(a, b);
}

TEST(ScenarioIo, DefaultsWhenOptionalPartsAreMissing) {
  json doc = mars_json();
  doc.erase("planner");
  doc.erase("environment");
  const Scenario s = scenario_from_json(doc);
  EXPECT_EQ(s.planner.lambda, 0.5);
  EXPECT_EQ(s.planner.exploration_reward, 0.1);
  EXPECT_EQ(s.planner.seed_value(), 1u);
  EXPECT_EQ(s.planner.geometric_p, 0.5);
  EXPECT_EQ(s.planner.time_limit_s, 10);
  EXPECT_EQ(s.environment_seed, 1u);
}

TEST(ScenarioIo, ErrorsNameTheField) {
  json doc = mars_json();
  doc["grid"]["colour"] = 1;
  EXPECT_EQ(test::scenario_error(doc), "grid.colour: unknown key (allowed here: rows, cols, blocked, cost)");
  doc = mars_json();
  doc["grid"]["rows"] = "eight";
  EXPECT_EQ(test::scenario_error(doc), "grid.rows: expected an integer, got a string");
  doc = mars_json();
  doc["refinement"]["levels"]["1"]["Sedimentary"]["Fossil"] = 0.5;
  EXPECT_EQ(test::scenario_error(doc), "refinement.levels.1.Sedimentary: probabilities sum to 0.9, expected 1");
  doc = mars_json();
  doc["start"] = {9, 0};
  EXPECT_EQ(test::scenario_error(doc), "start: [9, 0] is outside the 8x8 grid");
  doc = mars_json();
  doc["energy"] = 12;
  EXPECT_EQ(test::scenario_error(doc), "energy: 12 is below the least energy to the goal, 13");
  doc = mars_json();
  doc["planner"]["lambda"] = 1.5;
  EXPECT_EQ(test::scenario_error(doc), "planner.lambda: 1.5 is outside (0, 1)");
  doc = mars_json();
  doc["environment"]["cells"][0]["symbol"] = "Rock";
  EXPECT_EQ(test::scenario_error(doc), "environment.cells.0.symbol: \"Rock\" is not a level-0 symbol");
  doc = mars_json();
  doc["environment"]["cells"][1] = {{"cell", {4, 4}}, {"chain", {"Rock", "Organic_Soil", "No_Sample"}}};
  EXPECT_EQ(test::scenario_error(doc),
            "environment.cells.1.chain.1: \"Organic_Soil\" is not a level-1 child of \"Rock\"");
  doc = mars_json();
  doc.erase("targets");
  EXPECT_EQ(test::scenario_error(doc), "targets: is missing");
}

TEST(TraceIo, FollowsSpecFieldByField) {
  const Scenario s = test::mars();
  auto planner = make_planner("bnb");
  const MissionTrace trace = run_mission(s, *planner);
  const json j = trace_to_json(s, trace);
  for (const char* key : {"allocation", "product", "environment", "steps", "result"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"E", "E_goal", "E_kappa", "E_eps", "N"}) EXPECT_TRUE(j["allocation"].contains(key)) << key;
  EXPECT_EQ(j["allocation"]["E"], 22);
  EXPECT_EQ(j["product"]["nodes"], trace.product_nodes());
  EXPECT_EQ(j["product"]["edges"], trace.product_edges());
  ASSERT_EQ(j["environment"].size(), 8u);
  EXPECT_EQ(j["environment"][2][3].back(), "Fossil");
  EXPECT_EQ(j["environment"][2][3].size(), 3u);  // levels D..0
  for (const char* key :
       {"reached_goal", "service_reward", "targets_serviced", "moves", "motion_energy_used", "service_energy_used"})
    EXPECT_TRUE(j["result"].contains(key)) << key;
  const json& steps = j["steps"];
  ASSERT_EQ(steps.size(), trace.steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const json& st = steps[i];
    EXPECT_EQ(st["t"], i);
    for (const char* key : {"cell", "motion_energy_left", "service_energy_left", "serviced", "knowledge", "rewards",
                            "plan", "objective", "bound", "proven_optimal", "solve_ms"})
      EXPECT_TRUE(st.contains(key)) << key;
    ASSERT_EQ(st["knowledge"].size(), 8u);
    EXPECT_EQ(st["knowledge"][st["cell"][0].get<int>()][st["cell"][1].get<int>()]["level"], 0);
    const bool last = i + 1 == steps.size();
    EXPECT_EQ(st["plan"].is_null(), last);
    EXPECT_EQ(st["rewards"].is_null(), last);
    EXPECT_EQ(st["objective"].is_null(), last);
    if (!last) {
      EXPECT_EQ(st["plan"][0], st["cell"]);
      EXPECT_EQ(st["plan"].back(), json::array({7, 6}));
      EXPECT_EQ(st["rewards"].size(), 8u);
      EXPECT_TRUE(st["proven_optimal"].get<bool>());
    }
  }
  // The first step: the root is {"symbol": null, "level": D + 1} far away.
  EXPECT_TRUE(steps[0]["knowledge"][7][7]["symbol"].is_null());
  EXPECT_EQ(steps[0]["knowledge"][7][7]["level"], 3);
  EXPECT_EQ(steps[0]["knowledge"][0][2]["level"], 2);
  EXPECT_EQ(steps.back()["cell"], json::array({7, 6}));
}

}  // namespace
}  // namespace eisp
