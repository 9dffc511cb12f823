// The policy and planner flags shared by run, plan and evaluate, derived from the one option
// registry (include/eisp/planning/planner_options.h): --policy, --planner, --lambda, ...
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <optional>
#include <string>

#include "eisp/model/scenario.h"

namespace eisp::cli {

class PlannerFlags {
 public:
  // Adds the flags to `command`; without --seed when the command has its own (evaluate), and
  // without --policy when it takes several (evaluate --policies).
  void add_to(CLI::App& command, bool with_seed = true, bool with_policy = true);
  // Overrides the scenario's options with the flags that were given.
  void apply(Scenario& scenario) const;

 private:
  std::map<std::string, std::optional<std::string>> choices_;
  std::map<std::string, double> values_;
  std::map<std::string, CLI::Option*> options_;
  std::optional<int> service_energy_;
};

}  // namespace eisp::cli
