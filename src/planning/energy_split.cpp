#include "eisp/planning/energy_split.h"

#include "eisp/input_error.h"
#include "eisp/rng.h"

namespace eisp {

EnergySplit EnergySplit::compute(const Scenario& s) {
  EnergySplit split;
  split.E = s.energy;
  const auto to_goal = s.grid.least_energy_from(s.start);
  split.E_goal = to_goal[s.goal];
  if (split.E_goal < 0) throw InputError("goal", "cannot be reached from the start");
  if (split.E < split.E_goal)
    throw InputError(
        "energy", std::to_string(split.E) + " is below the least energy to the goal, " + std::to_string(split.E_goal));
  const int spare = split.E - split.E_goal;
  if (s.planner.service_energy) {
    split.E_kappa = *s.planner.service_energy;
    if (split.E_kappa < 0) throw InputError("planner.energy_split.service_energy", "must be >= 0");
    if (split.E_kappa > spare)
      throw InputError("planner.energy_split.service_energy",
                       std::to_string(split.E_kappa) + " leaves E_eps = " + std::to_string(split.E - split.E_kappa) +
                           " below the least energy to the goal, " + std::to_string(split.E_goal));
  } else if (spare > 0 && !s.targets.empty()) {
    // Alg. 2: redraw until the estimate fits into the spare energy.
    // A count with alpha * e >= spare fails anyway, so each draw stops there (the accepted
    // draws keep their distribution).
    constexpr int kMaxRedraws = 1000000;
    Rng rng(s.planner.seed_value());
    int redraws = 0;
    do {
      if (++redraws > kMaxRedraws)
        throw InputError("planner.energy_split.geometric_p",
                         "no draw of E_kappa fitted into E - E_goal = " + std::to_string(spare) + " in " +
                             std::to_string(kMaxRedraws) + " tries; raise geometric_p");
      long long kappa = 0;
      for (const auto& t : s.targets) {
        const int cap = spare / t.service_energy + 1;
        kappa += static_cast<long long>(rng.geometric(s.planner.geometric_p, cap)) * t.service_energy;
      }
      split.E_kappa = kappa >= spare ? spare : static_cast<int>(kappa);
    } while (split.E_kappa >= spare);
  }
  split.E_eps = split.E - split.E_kappa;
  split.N = s.targets.empty() ? 0.0 : split.E_kappa / s.min_service_energy();
  return split;
}

}  // namespace eisp
