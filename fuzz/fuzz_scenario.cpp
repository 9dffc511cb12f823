// libFuzzer target: arbitrary bytes through the scenario reader and validator,
// and, for the small worlds that pass, one planning step with each fast backend. Input errors
// are the expected outcome; any other exception, a sanitizer report or an invalid plan is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/product_dag.h"
#include "eisp/world/mission.h"

namespace {

using eisp::PlanResult;

// Worlds above these sizes are still validated but not planned: a planning step on them is
// correct but too slow for the fuzzer to make progress.
constexpr double kMaxPlannedCells = 400;
constexpr int kMaxPlannedEnergy = 300;
constexpr double kMaxValidatedCells = 1e5;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_scenario: %s\n", what);
  std::abort();
}

// Validation of huge grids is linear in their size (Dijkstra); skip it so each input stays fast.
bool grid_too_large_to_validate(std::string_view text) {
  const auto doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object() || !doc.contains("grid") || !doc["grid"].is_object()) return false;
  const auto& g = doc["grid"];
  if (!g.contains("rows") || !g.contains("cols") || !g["rows"].is_number() || !g["cols"].is_number()) return false;
  return g["rows"].get<double>() * g["cols"].get<double>() > kMaxValidatedCells;
}

void check_plan(const eisp::Mission& mission, const eisp::PlanRequest& request, const PlanResult& plan) {
  const eisp::ProductDag& dag = mission.dag();
  if (plan.path.empty() || plan.path.front() != request.source) fail("plan does not start at the source");
  for (std::size_t i = 0; i + 1 < plan.path.size(); ++i) {
    bool edge = false;
    for (eisp::ProductNode w : dag.successors(plan.path[i])) edge = edge || w == plan.path[i + 1];
    if (!edge) fail("plan move is not a product-DAG edge");
  }
  if (!dag.is_goal(plan.path.back())) fail("plan does not end at the goal");
  if (!(plan.bound >= plan.objective - 1e-6 * (1 + std::abs(plan.objective)))) fail("bound below objective");
}

void plan_one_step(const eisp::Scenario& scenario) {
  eisp::Mission mission(scenario);
  mission.arrive();
  if (mission.at_goal()) return;
  const auto rewards = mission.rewards();
  for (const char* backend : {"brute", "bnb"}) {
    auto planner = eisp::make_planner(backend);
    eisp::PlanRequest request = mission.request(rewards);
    request.time_limit_s = 0.01;
    request.node_limit = 5000;
    check_plan(mission, request, planner->solve(request));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (grid_too_large_to_validate(text)) return 0;
  eisp::Scenario scenario;
  try {
    scenario = eisp::parse_scenario(text, "fuzz");
  } catch (const eisp::InputError&) {
    return 0;
  }
  // Round trip: what the writer produces must read back.
  try {
    eisp::scenario_from_json(eisp::scenario_to_json(scenario));
  } catch (const eisp::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    fail("scenario_to_json output does not read back");
  }
  if (scenario.grid.size() > kMaxPlannedCells || scenario.energy > kMaxPlannedEnergy) return 0;
  // Alg. 2's redraws are slow for tiny geometric_p (reported; bounded by 1e6 tries).
  if (!scenario.planner.service_energy && scenario.planner.geometric_p < 0.05) return 0;
  try {
    plan_one_step(scenario);
  } catch (const eisp::InputError&) {
    // Some input errors appear only when the environment is realised (SPEC §4's conditioning).
  }
  return 0;
}
