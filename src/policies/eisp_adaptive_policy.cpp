#include "eisp/policies/eisp_adaptive_policy.h"

#include <algorithm>

namespace eisp {

EispAdaptivePolicy::EispAdaptivePolicy(const Scenario& scenario)
    : PlanningPolicy(scenario, ProductDag::build_all(scenario.grid, scenario.start, scenario.goal, scenario.energy),
                     nullptr),
      reward_model_(scenario, 0.0),
      value_rule_(scenario.planner.service_rule == "value"),
      reserve_(static_cast<int>(scenario.planner.reserve_services * scenario.min_service_energy())) {}

int EispAdaptivePolicy::planning_energy(const World& world, int energy) const {
  const int spare = energy - world.energy_to_goal()[world.cell()];
  return energy - std::min(std::max(spare, 0), reserve_);
}

nlohmann::json EispAdaptivePolicy::options() const {
  const PlannerOptions& o = scenario_->planner;
  return {{"planner", o.backend}, {"reserve_services", o.reserve_services},     {"service_rule", o.service_rule},
          {"lambda", o.lambda},   {"exploration_reward", o.exploration_reward}, {"time_limit_s", o.time_limit_s}};
}

// The unobserved reward's N (SPEC §7): the targets the spare energy could still service.
static double spare_targets(const Scenario& scenario, const World& world, int energy) {
  const int spare = energy - world.energy_to_goal()[world.cell()];
  return spare > 0 ? spare / scenario.min_service_energy() : 0.0;
}

std::vector<double> EispAdaptivePolicy::rewards(const World& world) const {
  return reward_model_.compute(world.knowledge(), world.visited(),
                               spare_targets(*scenario_, world, world.energy_left()));
}

ProductNode EispAdaptivePolicy::source(const World& world) const {
  return dag_.find(world.cell(), planning_energy(world, world.energy_left()));
}

EispAdaptivePolicy::Solved EispAdaptivePolicy::solve_at(const World& world, int energy) {
  for (const Solved& s : solved_)
    if (s.t == world.t() && s.energy == energy) return s;
  Solved s;
  s.t = world.t();
  s.energy = energy;
  s.rewards = reward_model_.compute(world.knowledge(), world.visited(), spare_targets(*scenario_, world, energy));
  s.plan = solve(request_from(dag_.find(world.cell(), planning_energy(world, energy)), s.rewards));
  solved_.push_back(s);
  return s;
}

bool EispAdaptivePolicy::service(const World& world) {
  if (!value_rule_) return true;
  // The value test: the reward now against what the energy e(l) is worth to the coverage plan.
  const Target& target = scenario_->targets[static_cast<std::size_t>(world.target_here())];
  const double keep = solve_at(world, world.energy_left()).plan.objective;
  const double spend = solve_at(world, world.energy_left() - target.service_energy).plan.objective;
  return target.reward >= keep - spend;
}

Decision EispAdaptivePolicy::decide(const World& world) {
  Solved s = solve_at(world, world.energy_left());
  solved_.clear();
  return decide_by(std::move(s.rewards), std::move(s.plan));
}

}  // namespace eisp
