#include "eisp/planning/option_overrides.h"

#include "eisp/input_error.h"

namespace eisp {

void override_option(Scenario& scenario, const NumericOption& option, double value, const std::string& path) {
  check_option(option, value, path);
  scenario.planner.*option.field = value;
  if (std::string(option.key) == "geometric_p") scenario.planner.service_energy.reset();
}

void override_choice(Scenario& scenario, const ChoiceOption& option, const std::string& value,
                     const std::string& path) {
  check_choice(option, value, path);
  scenario.planner.*option.field = value;
}

void override_service_energy(Scenario& scenario, int service_energy, const std::string& path) {
  const int to_goal = scenario.grid.least_energy_from(scenario.start)[scenario.goal];
  if (service_energy < 0 || scenario.energy - service_energy < to_goal)
    throw InputError(path, std::to_string(service_energy) + " leaves E_eps below the least energy to the goal, " +
                               std::to_string(to_goal));
  scenario.planner.service_energy = service_energy;
}

}  // namespace eisp
