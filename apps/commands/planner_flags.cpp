#include "commands/planner_flags.h"

#include "eisp/planning/option_overrides.h"
#include "eisp/planning/planner.h"

namespace eisp::cli {

void PlannerFlags::add_to(CLI::App& command, bool with_seed, bool with_policy) {
  for (const auto& option : choice_options()) {
    const std::string key = option.key;
    if (!with_policy && key == "policy") continue;
    const PlannerOptions defaults;
    command
        .add_option(option.flag, choices_[key],
                    std::string(option.description) + ": " + choice_list(option) +
                        " (default: the scenario's planner." + key + ", else " + defaults.*option.field + ")")
        ->check(CLI::IsMember(option.choices()));
  }
  for (const auto& option : numeric_options()) {
    const std::string key = option.key;
    if (!with_seed && key == "seed") continue;
    options_[key] = command.add_option(option_flag(option), values_[key],
                                       std::string(option.description) + ", in " + option_range(option) +
                                           " (overrides the scenario's planner." +
                                           (key == "geometric_p" ? "energy_split." : "") + key + ")");
    // The values are read as numbers and checked by the option's own rule (override_option):
    // the help names what the option takes.
    options_[key]->type_name(option.whole_number ? "INT" : "FLOAT");
  }
  command.add_option("--service-energy", service_energy_,
                     "fix E_kappa instead of drawing it (overrides planner.energy_split)");
}

void PlannerFlags::apply(Scenario& scenario) const {
  for (const auto& option : choice_options()) {
    const auto it = choices_.find(option.key);
    if (it != choices_.end() && it->second) override_choice(scenario, option, *it->second, option.flag);
  }
  for (const auto& option : numeric_options()) {
    const auto it = options_.find(option.key);
    if (it == options_.end() || it->second->count() == 0) continue;
    override_option(scenario, option, values_.at(option.key), option_flag(option));
  }
  if (service_energy_) override_service_energy(scenario, *service_energy_, "--service-energy");
}

}  // namespace eisp::cli
