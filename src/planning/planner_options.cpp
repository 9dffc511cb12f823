#include "eisp/planning/planner_options.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "eisp/input_error.h"
#include "eisp/planning/planner.h"
#include "eisp/policies/policy.h"

namespace eisp {

namespace {

const std::array<NumericOption, 14> kOptions = {{
    {"lambda", "discount of a reward seen from distance d: lambda^d", &PlannerOptions::lambda, 0.0, false, 1.0, false,
     false},
    {"exploration_reward", "reward r_eps of an observed cell that can hold no target",
     &PlannerOptions::exploration_reward, 0.0, false, 1e12, true, false},
    {"seed", "seed of the energy-split draw (Alg. 2) and of the sampling policies' draws", &PlannerOptions::seed, 0.0,
     true, 9007199254740991.0, true, true},
    // p >= 0.01 bounds the work of Alg. 2's redraws (about 1/p per geometric draw).
    {"geometric_p", "parameter p of the Geometric(p) draws of the energy split", &PlannerOptions::geometric_p, 0.01,
     true, 1.0, true, false},
    {"time_limit_s", "wall-clock limit of one planning step, seconds", &PlannerOptions::time_limit_s, 0.0, false, 1e6,
     true, false},
    {"node_limit", "search-node limit of one planning step (bnb)", &PlannerOptions::node_limit, 1.0, true, 1e15, true,
     true},
    {"threads", "search threads of one planning step (bnb), 0 = every core", &PlannerOptions::threads, 0.0, true,
     1024.0, true, true},
    {"horizon",
     "bnb, brute: plan the next H moves exactly, then a fixed greedy completion to the goal (docs/design.md); 0 = "
     "the full plan",
     &PlannerOptions::horizon, 0.0, true, 1e9, true, true},
    {"gap_tolerance",
     "bnb, milp: a planning step may end once its plan is proven within this fraction of its bound (bound - J <= "
     "gap_tolerance x bound; status within_gap); 0 = prove every step optimal",
     &PlannerOptions::gap_tolerance, 0.0, true, 1.0, false, false},
    {"reserve_services",
     "eisp-adaptive: the coverage plan leaves energy for this many of the cheapest services unspent (while there "
     "is that much to spare)",
     &PlannerOptions::reserve_services, 0.0, true, 1000.0, true, true},
    {"samples", "hindsight: worlds sampled from the knowledge at each step", &PlannerOptions::samples, 1.0, true, 1e6,
     true, true},
    {"simulations", "pomcp: simulations of the search at each step", &PlannerOptions::simulations, 1.0, true, 1e9, true,
     true},
    {"exploration_c", "pomcp: UCB1 exploration constant", &PlannerOptions::exploration_c, 0.0, true, 1e6, true, false},
    {"time_per_step_s", "hindsight, pomcp: wall-clock limit of one step's decision, seconds",
     &PlannerOptions::time_per_step_s, 0.0, false, 1e6, true, false},
}};

std::vector<std::string> service_rules() {
  return {"always", "value"};
}

const std::array<ChoiceOption, 3> kChoices = {{
    {"policy", "--policy", "who decides where to go (SPEC §7)", &PlannerOptions::policy, &policy_names},
    {"backend", "--planner", "planner backend of the policies that plan", &PlannerOptions::backend, &planner_names},
    {"service_rule", "--service-rule",
     "eisp-adaptive: service whenever the pool affords it (always), or when the reward is at least what its energy is "
     "worth to the coverage plan (value)",
     &PlannerOptions::service_rule, &service_rules},
}};

std::string number(double v) {
  if (std::isinf(v)) return "inf";
  if (v == std::floor(v) && std::abs(v) < 1e17) return std::to_string(static_cast<long long>(v));
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

}  // namespace

std::span<const NumericOption> numeric_options() {
  return kOptions;
}
const NumericOption& numeric_option(std::string_view key) {
  for (const NumericOption& option : kOptions)
    if (key == option.key) return option;
  throw std::logic_error("no planner option " + std::string(key));
}
std::span<const ChoiceOption> choice_options() {
  return kChoices;
}

std::string choice_list(const ChoiceOption& o, const std::string& separator) {
  std::string out;
  for (const auto& c : o.choices()) out += (out.empty() ? "" : separator) + c;
  return out;
}

void check_choice(const ChoiceOption& o, const std::string& value, const std::string& path) {
  const auto choices = o.choices();
  if (std::find(choices.begin(), choices.end(), value) == choices.end())
    throw InputError(path, "unknown " + std::string(o.key) + " \"" + value + "\" (" + choice_list(o, ", ") + ")");
}

std::string option_range(const NumericOption& o) {
  return std::string(o.min_inclusive ? "[" : "(") + number(o.min) + ", " + number(o.max) +
         (o.max_inclusive ? "]" : ")");
}

void check_option(const NumericOption& o, double value, const std::string& path) {
  const bool below = o.min_inclusive ? value < o.min : value <= o.min;
  const bool above = o.max_inclusive ? value > o.max : value >= o.max;
  if (std::isnan(value) || below || above) throw InputError(path, number(value) + " is outside " + option_range(o));
  if (o.whole_number && value != std::floor(value))
    throw InputError(path, "must be a whole number, got " + number(value));
}

std::string option_flag(const NumericOption& o) {
  std::string flag = "--";
  for (const char* c = o.key; *c; ++c) flag += (*c == '_') ? '-' : *c;
  return flag;
}

std::string options_markdown() {
  const PlannerOptions defaults;
  std::string out = "| key | flag | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& o : numeric_options())
    out += "| `" + std::string(o.key) + "` | `" + option_flag(o) + "` | " + option_range(o) +
           (o.whole_number ? ", whole" : "") + " | " + number(defaults.*o.field) + " | " + o.description + " |\n";
  for (const auto& o : choice_options())
    out += "| `" + std::string(o.key) + "` | `" + o.flag + "` | " + choice_list(o, ", ") + " | " + defaults.*o.field +
           " | " + o.description + " |\n";
  out +=
      "| (`energy_split.service_energy`) | `--service-energy` | `E_eps >= E_goal` | drawn | fixes `E_kappa` "
      "instead of drawing it (Alg. 2) |\n";
  return out;
}

}  // namespace eisp
