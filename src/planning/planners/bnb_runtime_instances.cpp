// The first-step instances of the runtime table (paper Table II), built in code.
#include "eisp/planning/planners/bnb_runtime_instances.h"

#include "eisp/evaluation/scenario_generator.h"

namespace eisp {

std::string RuntimeCase::label() const {
  return std::to_string(n) + "x" + std::to_string(n);
}

Scenario runtime_scenario(const RuntimeCase& c) {
  Scenario s;
  s.grid = Grid(c.n, c.n);
  s.start = s.grid.id(0, 0);
  s.goal = s.grid.id(c.n - 1, c.n - 2);
  s.energy = c.E_eps + kRuntimeServiceEnergy;
  s.refinement = mars_refinement();
  s.targets = mars_targets(s.refinement);
  s.environment_seed = 1;
  s.planner.service_energy = kRuntimeServiceEnergy;
  return s;
}

PlanRequest FirstStep::request(double time_limit_s) const {
  PlanRequest r = mission->request(rewards);
  r.time_limit_s = time_limit_s;
  return r;
}

std::unique_ptr<FirstStep> first_step(const RuntimeCase& c) {
  auto step = std::make_unique<FirstStep>();
  step->scenario = runtime_scenario(c);
  step->mission = std::make_unique<Mission>(step->scenario);
  step->mission->arrive();
  step->rewards = step->mission->rewards();
  return step;
}

std::vector<RuntimeCase> paper_table_cases() {
  return {{4, 11}, {5, 13}, {6, 16}, {7, 18}, {8, 20}, {9, 21}};
}

}  // namespace eisp
