#include "eisp/world/mission.h"

#include <stdexcept>

namespace eisp {

Mission::Mission(const Scenario& scenario, const Environment* environment)
    : scenario_(&scenario),
      owned_environment_(environment ? Environment{} : Environment::realise(scenario)),
      environment_(environment ? environment : &owned_environment_),
      split_(EnergySplit::compute(scenario)),
      dag_(ProductDag::build(scenario.grid, scenario.start, scenario.goal, split_.E_eps)),
      knowledge_(scenario.grid, scenario.refinement),
      reward_model_(scenario, split_.N),
      node_(dag_.source()),
      service_left_(split_.E_kappa),
      visited_(scenario.grid.size(), 0),
      serviced_(scenario.grid.size(), 0) {}

std::optional<Service> Mission::arrive() {
  const CellId x = cell();
  visited_[x] = 1;
  knowledge_.observe(x, *environment_);
  // Alg. 1 lines 8-11: service the target here if it is new and affordable.
  const int ti = scenario_->target_index(environment_->ground_truth(x));
  if (ti < 0 || serviced_[x]) return std::nullopt;
  const Target& target = scenario_->targets[ti];
  if (target.service_energy > service_left_) return std::nullopt;
  serviced_[x] = 1;
  service_left_ -= target.service_energy;
  summary_.service_reward += target.reward;
  summary_.service_energy_used += target.service_energy;
  ++summary_.targets_serviced;
  return Service{target.symbol, target.reward};
}

std::vector<double> Mission::rewards() const {
  return reward_model_.compute(knowledge_, visited_);
}

PlanRequest Mission::request(const std::vector<double>& rewards) const {
  PlanRequest r;
  r.grid = &scenario_->grid;
  r.dag = &dag_;
  r.source = node_;
  r.rewards = rewards;
  r.D = scenario_->refinement.depth();
  r.lambda = scenario_->planner.lambda;
  r.time_limit_s = scenario_->planner.time_limit_s;
  r.node_limit = static_cast<std::int64_t>(scenario_->planner.node_limit);
  r.threads = static_cast<int>(scenario_->planner.threads);
  if (!rest_of_plan_.empty() && rest_of_plan_.front() == node_) r.warm_start = rest_of_plan_;
  return r;
}

void Mission::advance(const PlanResult& plan) {
  if (plan.path.size() < 2 || plan.path.front() != node_)
    throw std::logic_error("Mission::advance: the plan does not start at the current node");
  const ProductNode next = plan.path[1];
  bool edge = false;
  for (ProductNode w : dag_.successors(node_)) edge = edge || w == next;
  if (!edge) throw std::logic_error("Mission::advance: the plan's first move is not an edge of the product DAG");
  summary_.motion_energy_used += dag_.energy(node_) - dag_.energy(next);
  ++summary_.moves;
  node_ = next;
  rest_of_plan_.assign(plan.path.begin() + 1, plan.path.end());
}

MissionTrace run_mission(const Scenario& scenario, Planner& planner, const MissionOptions& options,
                         const Environment* environment) {
  Mission mission(scenario, environment);
  MissionTrace trace;
  trace.allocation = mission.allocation();
  trace.product_nodes = mission.dag().node_count();
  trace.product_edges = mission.dag().edge_count();
  trace.environment = mission.environment();
  double planning_ms = 0;
  for (int t = 0;; ++t) {
    StepRecord step;
    step.t = t;
    step.cell = mission.cell();
    step.serviced = mission.arrive();
    if (options.keep_maps) step.knowledge = mission.knowledge().knowledge();
    const bool done = mission.at_goal();
    if (!done) {
      auto rewards = mission.rewards();
      PlanResult plan = planner.solve(mission.request(rewards));
      planning_ms += plan.solve_ms;
      mission.advance(plan);
      if (options.keep_maps) step.rewards = std::move(rewards);
      step.plan = std::move(plan);
    }
    step.motion_energy_left = mission.motion_energy_left();
    step.service_energy_left = mission.service_energy_left();
    if (options.on_step) options.on_step(step);
    trace.steps.push_back(std::move(step));
    if (done) break;
  }
  trace.result = mission.summary();
  trace.result.reached_goal = mission.at_goal();
  trace.result.planning_ms = planning_ms;
  return trace;
}

}  // namespace eisp
