#include "eisp/io/trace_io.h"

namespace eisp {

using nlohmann::json;

namespace {

json cell_json(const Grid& g, CellId x) {
  return json::array({x / g.cols(), x % g.cols()});
}

// rows x cols of value(x), null for blocked cells.
template <class F>
json grid_map(const Grid& g, F value) {
  json rows = json::array();
  for (int r = 0; r < g.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < g.cols(); ++c) {
      const CellId x = g.id(r, c);
      row.push_back(g.blocked(x) ? json(nullptr) : json(value(x)));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

json symbol_json(const Refinement& ref, SymbolId m) {
  return {{"symbol", m == ref.root() ? json(nullptr) : json(ref.name(m))}, {"level", ref.level(m)}};
}

}  // namespace

json knowledge_to_json(const Scenario& s, const std::vector<SymbolId>& knowledge) {
  return grid_map(s.grid, [&](CellId x) { return symbol_json(s.refinement, knowledge[x]); });
}

json environment_to_json(const Scenario& s, const Environment& environment) {
  const Refinement& ref = s.refinement;
  return grid_map(s.grid, [&](CellId x) {
    json chain = json::array();
    for (int d = ref.depth(); d >= 0; --d) chain.push_back(ref.name(environment.symbol(x, d)));
    return chain;
  });
}

json allocation_to_json(const EnergySplit& a, bool pooled) {
  if (pooled) return {{"E", a.E}, {"E_goal", a.E_goal}, {"E_kappa", nullptr}, {"E_eps", nullptr}, {"N", nullptr}};
  return {{"E", a.E}, {"E_goal", a.E_goal}, {"E_kappa", a.E_kappa}, {"E_eps", a.E_eps}, {"N", a.N}};
}

json result_to_json(const MissionSummary& r) {
  return {{"reached_goal", r.reached_goal},
          {"service_reward", r.service_reward},
          {"targets_serviced", r.targets_serviced},
          {"moves", r.moves},
          {"motion_energy_used", r.motion_energy_used},
          {"service_energy_used", r.service_energy_used},
          {"planning_ms", r.planning_ms},
          {"decide_ms", r.decide_ms}};
}

json step_to_json(const Scenario& s, const StepRecord& step) {
  const Grid& g = s.grid;
  json j;
  j["t"] = step.t;
  j["cell"] = cell_json(g, step.cell);
  auto optional_int = [](const std::optional<int>& v) { return v ? json(*v) : json(nullptr); };
  j["motion_energy_left"] = optional_int(step.motion_energy_left);
  j["service_energy_left"] = optional_int(step.service_energy_left);
  j["energy_left"] = step.energy_left;
  j["serviced"] =
      step.serviced ? json{{"symbol", step.serviced->symbol}, {"reward", step.serviced->reward}} : json(nullptr);
  j["knowledge"] = step.knowledge.empty() ? json(nullptr) : knowledge_to_json(s, step.knowledge);
  j["rewards"] = step.rewards ? grid_map(g, [&](CellId x) { return (*step.rewards)[x]; }) : json(nullptr);
  if (step.plan) {
    json plan = json::array();
    for (CellId x : step.plan->cells) plan.push_back(cell_json(g, x));
    j["plan"] = plan;
    j["objective"] = step.plan->objective;
    j["bound"] = step.plan->bound;
    j["proven_optimal"] = step.plan->proven_optimal();
    j["solve_ms"] = step.plan->solve_ms;
    // Beyond SPEC §5: which backend status and how much search it took.
    j["status"] = std::string(to_string(step.plan->status));
    j["nodes_explored"] = step.plan->nodes_explored;
  } else {
    for (const char* key : {"plan", "objective", "bound", "proven_optimal", "solve_ms", "status", "nodes_explored"})
      j[key] = nullptr;
    // A policy without a coverage plan may still say where it intends to go (SPEC §7).
    if (!step.intended.empty()) {
      json plan = json::array();
      for (CellId x : step.intended) plan.push_back(cell_json(g, x));
      j["plan"] = plan;
    }
  }
  j["decide_ms"] = step.decide_ms;
  return j;
}

json trace_to_json(const Scenario& s, const MissionTrace& trace) {
  const Grid& g = s.grid;
  const Refinement& ref = s.refinement;
  json j;
  json policy = trace.policy_options.is_object() ? trace.policy_options : json::object();
  policy["name"] = trace.policy;
  j["policy"] = policy;
  j["allocation"] = allocation_to_json(trace.allocation, trace.pooled);
  j["product"] =
      trace.product ? json{{"nodes", trace.product->first}, {"edges", trace.product->second}} : json(nullptr);
  j["environment"] = trace.environment ? environment_to_json(s, *trace.environment) : json(nullptr);
  // Beyond SPEC §5, for viewers: the world's fixed facts.
  j["grid"] = {{"rows", g.rows()}, {"cols", g.cols()}};
  j["start"] = cell_json(g, s.start);
  j["goal"] = cell_json(g, s.goal);
  j["D"] = ref.depth();
  json targets = json::object();
  for (const auto& t : s.targets) targets[t.symbol] = {{"reward", t.reward}, {"service_energy", t.service_energy}};
  j["targets"] = targets;
  json steps = json::array();
  for (const auto& step : trace.steps) steps.push_back(step_to_json(s, step));
  j["steps"] = std::move(steps);
  j["result"] = result_to_json(trace.result);
  return j;
}

}  // namespace eisp
