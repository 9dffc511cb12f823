// The planner options, declared once (name, description, bounds, default). The scenario reader,
// the command-line flags and docs/formats.md all use this one table (STYLE: one registry).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace eisp {

struct PlannerOptions {
  double lambda = 0.5;                // sensing discount lambda^d (SPEC §3.4)
  double exploration_reward = 0.1;    // r_eps (SPEC §3.3)
  double seed = 1;                    // energy-split seed (an integer; double for the table)
  double geometric_p = 0.5;           // Alg. 2 draw parameter
  std::optional<int> service_energy;  // fixes E_kappa instead of drawing it
  double time_limit_s = 10;           // wall clock per planning step
  double node_limit = 1e12;           // search nodes per planning step (bnb)
  std::string backend = "bnb";        // planner backend name
  double threads = 0;                 // search threads (bnb), 0 = every core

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

std::span<const NumericOption> numeric_options();
// Throws InputError("planner.<key>") when `value` is outside the option's range.
void check_option(const NumericOption& option, double value, const std::string& path);
// The option's CLI flag, e.g. "--time-limit-s".
std::string option_flag(const NumericOption& option);
// Range as text, e.g. "(0, 1)" or "[0, 1e12]".
std::string option_range(const NumericOption& option);

}  // namespace eisp
