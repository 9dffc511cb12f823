#include "eisp/policies/eisp_policy.h"

#include <stdexcept>

namespace eisp {

PlanningPolicy::PlanningPolicy(const Scenario& scenario, ProductDag dag, Planner* planner)
    : scenario_(&scenario),
      dag_(std::move(dag)),
      owned_planner_(planner ? nullptr : make_planner(scenario.planner.backend)),
      planner_(planner ? planner : owned_planner_.get()) {
  // Refused before the mission starts, not at its first step.
  if (scenario.planner.horizon > 0 && !planner_->plans_horizons()) throw horizon_refused(planner_->name());
}

PlanRequest PlanningPolicy::request_from(ProductNode source, const std::vector<double>& rewards) const {
  if (source == kNoNode) throw std::logic_error("PlanningPolicy: the robot's state is not a node of the product DAG");
  const Scenario& scenario = *scenario_;
  PlanRequest r;
  r.grid = &scenario.grid;
  r.dag = &dag_;
  r.source = source;
  r.rewards = rewards;
  r.D = scenario.refinement.depth();
  r.lambda = scenario.planner.lambda;
  r.time_limit_s = scenario.planner.time_limit_s;
  r.node_limit = static_cast<std::int64_t>(scenario.planner.node_limit);
  r.threads = static_cast<int>(scenario.planner.threads);
  r.horizon = static_cast<int>(scenario.planner.horizon);
  r.gap_tolerance = scenario.planner.gap_tolerance;
  // The rest of the previous step's plan is still a valid plan from here.
  if (!rest_of_plan_.empty() && rest_of_plan_.front() == source) r.warm_start = rest_of_plan_;
  return r;
}

Decision PlanningPolicy::decide_by(std::vector<double> rewards, PlanResult plan) {
  if (plan.cells.size() < 2) throw std::logic_error("PlanningPolicy: the plan has no move");
  committed(plan);
  Decision d;
  d.next = plan.cells[1];
  d.intended = plan.cells;
  d.rewards = std::move(rewards);
  d.plan = std::move(plan);
  return d;
}

EispPolicy::EispPolicy(const Scenario& scenario, Planner* planner)
    : EispPolicy(scenario, EnergySplit::compute(scenario), planner) {}

EispPolicy::EispPolicy(const Scenario& scenario, const EnergySplit& split, Planner* planner)
    : PlanningPolicy(scenario, ProductDag::build(scenario.grid, scenario.start, scenario.goal, split.E_eps), planner),
      split_(split),
      reward_model_(scenario, split.N),
      planner_name_(planner ? std::string(planner->name()) : scenario.planner.backend) {}

nlohmann::json EispPolicy::options() const {
  const PlannerOptions& o = scenario_->planner;
  nlohmann::json j = {{"planner", planner_name_},
                      {"lambda", o.lambda},
                      {"exploration_reward", o.exploration_reward},
                      {"seed", o.seed_value()},
                      {"time_limit_s", o.time_limit_s}};
  if (o.service_energy)
    j["service_energy"] = *o.service_energy;
  else
    j["geometric_p"] = o.geometric_p;
  if (o.horizon > 0) j["horizon"] = static_cast<int>(o.horizon);  // docs/design.md, "Receding horizon"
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

ProductNode EispPolicy::source(const World& world) const {
  return dag_.find(world.cell(), *world.motion_energy_left());
}

Decision EispPolicy::decide(const World& world) {
  std::vector<double> R = rewards(world);
  PlanResult plan = solve(request(world, R));
  return decide_by(std::move(R), std::move(plan));
}

}  // namespace eisp
