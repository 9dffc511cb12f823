// Policies by name (SPEC §7).
#include <algorithm>

#include "eisp/input_error.h"
#include "eisp/policies/eisp_adaptive_policy.h"
#include "eisp/policies/eisp_policy.h"
#include "eisp/policies/greedy_policy.h"
#include "eisp/policies/hindsight_policy.h"
#include "eisp/policies/policy.h"
#include "eisp/policies/pomcp_policy.h"

namespace eisp {

std::vector<std::string> policy_names() {
  return {"eisp", "eisp-adaptive", "greedy", "hindsight", "pomcp"};
}

namespace {

[[noreturn]] void unknown_policy(std::string_view name, const std::string& path) {
  std::string names;
  for (const auto& n : policy_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError(path, "unknown policy \"" + std::string(name) + "\" (" + names + ")");
}

}  // namespace

void check_policy_list(const std::vector<std::string>& names, const std::string& path) {
  const auto known = policy_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(known.begin(), known.end(), names[i]) == known.end()) unknown_policy(names[i], path);
    for (std::size_t j = 0; j < i; ++j)
      if (names[i] == names[j]) throw InputError(path, "\"" + names[i] + "\" is given twice");
  }
}

std::unique_ptr<Policy> make_policy(std::string_view name, const Scenario& scenario) {
  if (name == "eisp") return std::make_unique<EispPolicy>(scenario);
  if (name == "eisp-adaptive") return std::make_unique<EispAdaptivePolicy>(scenario);
  if (name == "greedy") return std::make_unique<GreedyPolicy>(scenario);
  if (name == "hindsight") return std::make_unique<HindsightPolicy>(scenario);
  if (name == "pomcp") return std::make_unique<PomcpPolicy>(scenario);
  unknown_policy(name, "policy");
}

std::unique_ptr<Policy> make_policy(const Scenario& scenario) {
  return make_policy(scenario.planner.policy, scenario);
}

}  // namespace eisp
