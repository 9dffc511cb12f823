// The planner and policy options, declared once (name, description, bounds or choices, default).
// The scenario reader, the command-line flags, the Python keyword arguments and docs/formats.md
// all use these tables (STYLE: one registry).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace eisp {

struct PlannerOptions {
  double lambda = 0.5;                  // sensing discount lambda^d (SPEC §3.4)
  double exploration_reward = 0.1;      // r_eps (SPEC §3.3)
  double seed = 1;                      // energy-split seed (an integer; double for the table)
  double geometric_p = 0.5;             // Alg. 2 draw parameter
  std::optional<int> service_energy;    // fixes E_kappa instead of drawing it
  double time_limit_s = 10;             // wall clock per planning step
  double node_limit = 1e12;             // search nodes per planning step (bnb)
  double threads = 0;                   // search threads (bnb), 0 = every core
  double horizon = 0;                   // moves planned exactly before the fixed completion (0 = all)
  double gap_tolerance = 0;             // bnb, milp: a step may end once proven within this gap
  double reserve_services = 1;          // eisp-adaptive: cheapest services the plan's moves leave energy for
  std::string backend = "bnb";          // planner backend name
  std::string policy = "eisp";          // who decides (SPEC §7)
  std::string service_rule = "always";  // eisp-adaptive's service rule (docs/policies.md)
  double samples = 64;                  // hindsight: sampled worlds per step (SPEC §7)
  double simulations = 1600;            // pomcp: simulations per step
  double exploration_c = 4;             // pomcp: UCB1 exploration constant
  double time_per_step_s = 1;           // hindsight, pomcp: wall-clock limit of one step's decision

  std::uint64_t seed_value() const { return static_cast<std::uint64_t>(seed); }
};

// One numeric option: JSON key inside "planner" (and the CLI flag --<key with '-' for '_'>).
struct NumericOption {
  const char* key;
  const char* description;
  double PlannerOptions::*field;
  double min;
  bool min_inclusive;
  double max;
  bool max_inclusive;
  bool whole_number;  // must be an integer value
};

// One option whose value is a name out of a list: JSON key inside "planner", CLI flag as above.
struct ChoiceOption {
  const char* key;
  const char* flag;  // the CLI flag, e.g. "--planner" for key "backend"
  const char* description;
  std::string PlannerOptions::*field;
  std::vector<std::string> (*choices)();
};

std::span<const NumericOption> numeric_options();
// The numeric option of `key` (std::logic_error if the registry has none: a caller's typo).
const NumericOption& numeric_option(std::string_view key);
std::span<const ChoiceOption> choice_options();
// Throws InputError(path) unless `value` is one of the option's choices.
void check_choice(const ChoiceOption& option, const std::string& value, const std::string& path);
// The option table of docs/formats.md, made from the registry (`eisp options` prints it).
std::string options_markdown();
// The choices joined by `separator`, e.g. "bnb|milp|brute".
std::string choice_list(const ChoiceOption& option, const std::string& separator = "|");
// Throws InputError("planner.<key>") when `value` is outside the option's range.
void check_option(const NumericOption& option, double value, const std::string& path);
// The option's CLI flag, e.g. "--time-limit-s".
std::string option_flag(const NumericOption& option);
// Range as text, e.g. "(0, 1)" or "[0, 1e12]".
std::string option_range(const NumericOption& option);

}  // namespace eisp
