// The full-information baseline F.I. (SPEC §3.6): knows every cell's ground truth and plans once,
// exactly, the start -> goal walk and the targets serviced on it that maximise the service reward.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "eisp/model/environment.h"
#include "eisp/model/scenario.h"

namespace eisp {

// Held-Karp over subsets of targets costs O(2^k k^2) time and 2^k k ints of memory.
inline constexpr int kOracleMaxTargets = 20;

struct OracleService {
  CellId cell = kNoCell;
  int target = -1;  // index into Scenario::targets
  int step = 0;     // index into OracleResult::path of the arrival at which it is serviced
};

struct OracleResult {
  std::vector<CellId> path;             // start first, goal last; never enters the goal before the end
  std::vector<OracleService> serviced;  // in the order of servicing
  double reward = 0;                    // R_serv(F.I.)
  int motion_energy = 0;
  int service_energy = 0;
  int targets_present = 0;     // free cells whose ground truth is a target
  int targets_reachable = 0;   // those that fit into E on their own (the DP's k)
  bool proven_optimal = true;  // the method is exact
  int energy_used() const { return motion_energy + service_energy; }
};

// Free cells whose ground truth is a target symbol, in row-major order.
std::vector<CellId> target_cells(const Scenario& scenario, const Environment& environment);

// Exact F.I. plan by Held-Karp dynamic programming over (set of serviced targets, last target)
// on goal-avoiding least-energy distances. Ties in reward go to the least energy used.
// Throws InputError when the goal is unreachable, E is below the least energy to the goal, or
// more than kOracleMaxTargets targets are individually reachable within E.
OracleResult solve_full_information(const Scenario& scenario, const Environment& environment);

// The same problem as a MILP solved by CBC (unit flow on the (cell, energy used) product with
// service arcs); exponentially slower, for cross-checks on small instances. Returns the
// optimal service reward; throws std::runtime_error if CBC does not prove optimality.
double solve_full_information_milp(const Scenario& scenario, const Environment& environment);

// The plan as `eisp oracle --json` prints it: path, serviced targets (cell, symbol, reward,
// service_energy, step), service reward, targets serviced and present, the energies used.
nlohmann::json oracle_to_json(const Scenario& scenario, const OracleResult& result);

}  // namespace eisp
