// Overriding a scenario's planner options by name, as the CLI's flags and the Python module's
// keyword arguments do, checked against the one option registry (planner_options.h).
#pragma once

#include <string>

#include "eisp/model/scenario.h"

namespace eisp {

// Sets a numeric option; InputError(path) when `value` is outside its range. Setting
// geometric_p drops a fixed service_energy (the split is drawn again).
void override_option(Scenario& scenario, const NumericOption& option, double value, const std::string& path);
// Sets a choice option; InputError(path) unless `value` is one of its choices.
void override_choice(Scenario& scenario, const ChoiceOption& option, const std::string& value, const std::string& path);
// Fixes E_kappa (SPEC §3.1); InputError(path) unless it is >= 0 and leaves E_eps >= E_goal (SPEC §6).
void override_service_energy(Scenario& scenario, int service_energy, const std::string& path);

}  // namespace eisp
