// The planner flags shared by run, plan and evaluate, derived from the one option table
// (include/eisp/planner_options.h): --planner, --lambda, --time-limit-s, ...
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <optional>
#include <string>

#include "eisp/model/scenario.h"

namespace eisp::cli {

class PlannerFlags {
 public:
  // Adds the flags to `command`; without --seed when the command has its own (evaluate).
  void add_to(CLI::App& command, bool with_seed = true);
  // Overrides the scenario's planner options with the flags that were given.
  void apply(Scenario& scenario) const;

 private:
  std::optional<std::string> backend_;
  std::map<std::string, double> values_;
  std::map<std::string, CLI::Option*> options_;
  std::optional<int> service_energy_;
};

}  // namespace eisp::cli
