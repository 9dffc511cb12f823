// The first-step planning instances of the runtime table (paper Table II, SPEC §4):
// used by `eisp bench`, the Google Benchmark target and the bnb tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "eisp/model/scenario.h"
#include "eisp/world/mission.h"

namespace eisp {

struct RuntimeCase {
  int n = 0;      // n x n grid, start [0, 0], goal [n-1, n-2]
  int E_eps = 0;  // motion energy of the first step
  std::string label() const;
  // The least energy to the goal is 2n - 3; spare = E_eps minus it.
  static RuntimeCase with_spare(int n, int spare) { return {n, 2 * n - 3 + spare}; }
  int spare() const { return E_eps - with_spare(n, 0).E_eps; }
};

// Service energy fixed for every case: E_kappa = 6 (N = 3 Biomarkers), E = E_eps + 6.
inline constexpr int kRuntimeServiceEnergy = 6;

// The Mars refinement and targets on an n x n grid; no target placed (every cell is drawn from
// the prior conditioned on holding none, environment seed 1): only the start's view matters
// for the first step.
Scenario runtime_scenario(const RuntimeCase& c);

// A mission of `c` at its first planning step (arrived at the start, rewards computed).
struct FirstStep {
  Scenario scenario;
  std::unique_ptr<Mission> mission;
  std::vector<double> rewards;
  PlanRequest request(double time_limit_s) const;
};
std::unique_ptr<FirstStep> first_step(const RuntimeCase& c);

// Paper Table II: 4x4..9x9 with E_eps 11, 13, 16, 18, 20, 21.
std::vector<RuntimeCase> paper_table_cases();

}  // namespace eisp
