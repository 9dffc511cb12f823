// The split of the budget E into service energy E_kappa and motion energy E_eps (paper Alg. 2,
// SPEC §3.1).
#pragma once

#include "eisp/model/scenario.h"

namespace eisp {

struct EnergySplit {
  int E = 0;        // total budget
  int E_goal = 0;   // least motion energy start -> goal
  int E_kappa = 0;  // energy kept for servicing targets
  int E_eps = 0;    // energy for motion, E - E_kappa
  double N = 0;     // E_kappa / min_l e(l): estimated number of serviceable targets

  // Alg. 2 with the scenario's seed, or the fixed service energy. Throws InputError when the
  // goal is unreachable, E < E_goal, or a fixed E_kappa leaves E_eps < E_goal.
  static EnergySplit compute(const Scenario& scenario);
};

}  // namespace eisp
