#include "eisp/world/mission.h"

#include <chrono>
#include <stdexcept>

#include "eisp/policies/eisp_policy.h"

namespace eisp {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::unique_ptr<Policy> or_scenario_policy(std::unique_ptr<Policy> policy, const Scenario& scenario) {
  return policy ? std::move(policy) : make_policy(scenario);
}

// E and E_goal for every policy; the split's numbers when it has one.
EnergySplit allocation_of(const Scenario& scenario, const Policy& policy) {
  if (auto split = policy.split()) return *split;
  EnergySplit a;
  a.E = scenario.energy;
  a.E_goal = scenario.grid.least_energy_from(scenario.start)[scenario.goal];
  return a;
}

}  // namespace

Mission::Mission(const Scenario& scenario, const Environment* environment, std::unique_ptr<Policy> policy)
    : scenario_(&scenario),
      owned_environment_(environment ? std::nullopt : std::optional<Environment>(Environment::realise(scenario))),
      environment_(environment ? environment : &*owned_environment_),
      policy_(or_scenario_policy(std::move(policy), scenario)),
      world_(scenario, policy_->split()),
      allocation_(allocation_of(scenario, *policy_)),
      sensor_(std::in_place, scenario.grid, scenario.refinement, *environment_) {}

Mission::Mission(const Scenario& scenario, ExternalObservations, std::unique_ptr<Policy> policy)
    : scenario_(&scenario),
      policy_(or_scenario_policy(std::move(policy), scenario)),
      world_(scenario, policy_->split()),
      allocation_(allocation_of(scenario, *policy_)) {}

const Environment& Mission::environment() const {
  if (!environment_) throw std::logic_error("Mission::environment: observations come from the caller");
  return *environment_;
}

std::optional<Service> Mission::arrive() {
  if (!sensor_) throw std::logic_error("Mission::arrive: an external mission needs the caller's observation");
  return arrive(sensor_->observe(world_.cell()));
}

std::optional<Service> Mission::arrive(const Observation& observation) {
  world_.arrive(observation);
  decide_ms_ = 0;
  if (!world_.can_service()) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  const bool wanted = policy_->service(world_);
  decide_ms_ += ms_since(start);
  if (!wanted) return std::nullopt;
  return world_.service();
}

Decision Mission::decide() {
  const auto start = std::chrono::steady_clock::now();
  Decision d = policy_->decide(world_);
  decide_ms_ += ms_since(start);
  return d;
}

void Mission::move(CellId next) {
  world_.move(next);
}

const PlanningPolicy& Mission::planning() const {
  const auto* p = dynamic_cast<const PlanningPolicy*>(policy_.get());
  if (!p) throw std::logic_error("the " + std::string(policy_->name()) + " policy does not plan coverage paths");
  return *p;
}

PlanningPolicy& Mission::planning() {
  return const_cast<PlanningPolicy&>(std::as_const(*this).planning());
}

std::vector<double> Mission::rewards() const {
  return planning().rewards(world_);
}

PlanRequest Mission::request(const std::vector<double>& rewards) const {
  return planning().request(world_, rewards);
}

ProductNode Mission::node() const {
  return planning().source(world_);
}

PlanResult Mission::plan() {
  const auto start = std::chrono::steady_clock::now();
  const auto R = rewards();
  PlanResult p = planning().solve(request(R));
  decide_ms_ += ms_since(start);
  return p;
}

void Mission::advance(const PlanResult& plan) {
  if (plan.path.size() < 2 || plan.path.front() != node())
    throw std::logic_error("Mission::advance: the plan does not start at the current node");
  planning().committed(plan);
  world_.move(dag().cell(plan.path[1]));
}

StepRecord take_step(Mission& mission, bool keep_maps) {
  StepRecord step;
  step.cell = mission.cell();
  step.serviced = mission.arrive();
  step.t = mission.world().t();
  step.motion_energy_left = mission.motion_energy_left();
  step.service_energy_left = mission.service_energy_left();
  step.energy_left = mission.energy_left();
  if (keep_maps) step.knowledge = mission.knowledge().knowledge();
  if (!mission.at_goal()) {
    Decision d = mission.decide();
    mission.move(d.next);
    if (keep_maps) step.rewards = std::move(d.rewards);
    step.plan = std::move(d.plan);
    step.intended = std::move(d.intended);
    step.at_limit = d.at_limit;
  }
  step.decide_ms = mission.decide_ms();
  return step;
}

MissionTrace run_mission(const Scenario& scenario, const MissionOptions& options, const Environment* environment,
                         std::unique_ptr<Policy> policy) {
  Mission mission(scenario, environment, std::move(policy));
  MissionTrace trace;
  trace.policy = mission.policy().name();
  trace.policy_options = mission.policy().options();
  trace.allocation = mission.allocation();
  trace.pooled = !mission.policy().split().has_value();
  trace.product = mission.policy().product_size();
  trace.environment = mission.environment();
  if (options.on_start) options.on_start(mission);
  double planning_ms = 0, decide_ms = 0;
  for (;;) {
    StepRecord step = take_step(mission, options.keep_maps);
    if (step.plan) planning_ms += step.plan->solve_ms;
    decide_ms += step.decide_ms;
    if (options.on_step) options.on_step(step);
    const bool done = step.cell == scenario.goal;  // the goal ends the mission at its arrival
    trace.steps.push_back(std::move(step));
    if (done) break;
  }
  trace.result = mission.summary();
  trace.result.reached_goal = mission.at_goal();
  trace.result.planning_ms = planning_ms;
  trace.result.decide_ms = decide_ms;
  return trace;
}

MissionTrace run_mission(const Scenario& scenario, Planner& planner, const MissionOptions& options,
                         const Environment* environment) {
  return run_mission(scenario, options, environment, std::make_unique<EispPolicy>(scenario, &planner));
}

}  // namespace eisp
