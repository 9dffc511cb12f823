#include "eisp/policies/eisp_policy.h"

#include <stdexcept>

namespace eisp {

PlanRequest planning_request(const Scenario& scenario, const ProductDag& dag, ProductNode source,
                             const std::vector<double>& rewards, const std::vector<ProductNode>& rest_of_plan) {
  if (source == kNoNode) throw std::logic_error("planning_request: the robot's state is not a node of the product DAG");
  PlanRequest r;
  r.grid = &scenario.grid;
  r.dag = &dag;
  r.source = source;
  r.rewards = rewards;
  r.D = scenario.refinement.depth();
  r.lambda = scenario.planner.lambda;
  r.time_limit_s = scenario.planner.time_limit_s;
  r.node_limit = static_cast<std::int64_t>(scenario.planner.node_limit);
  // The rest of the previous step's plan is still a valid plan from here.
  if (!rest_of_plan.empty() && rest_of_plan.front() == source) r.warm_start = rest_of_plan;
  return r;
}

Decision plan_decision(std::vector<double> rewards, PlanResult plan) {
  if (plan.cells.size() < 2) throw std::logic_error("plan_decision: the plan has no move");
  Decision d;
  d.next = plan.cells[1];
  d.intended = plan.cells;
  d.rewards = std::move(rewards);
  d.plan = std::move(plan);
  return d;
}

EispPolicy::EispPolicy(const Scenario& scenario, Planner* planner)
    : scenario_(&scenario),
      split_(EnergySplit::compute(scenario)),
      dag_(ProductDag::build(scenario.grid, scenario.start, scenario.goal, split_.E_eps)),
      reward_model_(scenario, split_.N),
      owned_planner_(planner ? nullptr : make_planner(scenario.planner.backend)),
      planner_(planner ? planner : owned_planner_.get()) {}

nlohmann::json EispPolicy::options() const {
  const PlannerOptions& o = scenario_->planner;
  nlohmann::json j = {{"planner", std::string(planner_->name())},
                      {"lambda", o.lambda},
                      {"exploration_reward", o.exploration_reward},
                      {"seed", o.seed_value()},
                      {"time_limit_s", o.time_limit_s}};
  if (o.service_energy)
    j["service_energy"] = *o.service_energy;
  else
    j["geometric_p"] = o.geometric_p;
  return j;
}

// Alg. 1 lines 8-11: a new target is serviced whenever E_kappa affords it, which is what the
// world allows under the split.
bool EispPolicy::service(const World&) {
  return true;
}

std::vector<double> EispPolicy::rewards(const World& world) const {
  return reward_model_.compute(world.knowledge(), world.visited());
}

PlanRequest EispPolicy::request(const World& world, const std::vector<double>& rewards) const {
  return planning_request(*scenario_, dag_, dag_.find(world.cell(), *world.motion_energy_left()), rewards,
                          rest_of_plan_);
}

void EispPolicy::committed(const PlanResult& plan) {
  rest_of_plan_.assign(plan.path.begin() + 1, plan.path.end());
}

Decision EispPolicy::decide(const World& world) {
  std::vector<double> R = rewards(world);
  PlanResult plan = solve(request(world, R));
  committed(plan);
  return plan_decision(std::move(R), std::move(plan));
}

}  // namespace eisp
