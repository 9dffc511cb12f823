#include "eisp/policies/pomcp_policy.h"

namespace eisp {

namespace {

PomcpOptions options_of(const PlannerOptions& o) {
  return {static_cast<int>(o.simulations), o.exploration_c, o.time_per_step_s, o.seed_value(), o.lambda};
}

}  // namespace

PomcpPolicy::PomcpPolicy(const Scenario& scenario)
    : options_(options_of(scenario.planner)),
      distances_(scenario.grid, scenario.goal),
      search_(scenario, distances_, options_) {}

nlohmann::json PomcpPolicy::options() const {
  return {{"simulations", options_.simulations},
          {"exploration_c", options_.exploration_c},
          {"time_per_step_s", options_.time_per_step_s},
          {"seed", options_.seed},
          {"lambda", options_.lambda}};
}

bool PomcpPolicy::service(const World& world) {
  if (world.at_goal()) return true;  // the mission ends here: the reward is all that is left
  search_.search(world, true);
  const CellId a = search_.best_action(world);
  searched_t_ = world.t();
  serviced_ = a == kServiceAction;
  move_ = a;
  return serviced_;
}

Decision PomcpPolicy::decide(const World& world) {
  Decision d;
  if (searched_t_ == world.t() && serviced_ == world.serviced_here()) {
    d.next = serviced_ ? search_.best_move_after_service(world) : move_;
  } else {
    search_.search(world, false);
    d.next = search_.best_action(world);
  }
  searched_t_ = -1;
  d.at_limit = search_.at_limit();
  return d;
}

}  // namespace eisp
