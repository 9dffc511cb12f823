// Shared fixtures of the tests: the Mars scenario, small random worlds, an independent J.
#pragma once

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "eisp/grid.h"
#include "eisp/product_dag.h"
#include "eisp/scenario.h"
#include "eisp/scenario_io.h"

namespace eisp::test {

inline Scenario mars() { return read_scenario(std::string(EISP_SCENARIOS) + "/mars.json"); }

// J computed from its definition (SPEC §3.4), independently of eisp::Coverage.
inline double coverage_by_definition(const Grid& g, const std::vector<double>& R, int D, double lambda,
                                     const std::vector<CellId>& visited) {
  double J = 0;
  for (CellId c = 0; c < g.size(); ++c) {
    if (g.blocked(c)) continue;
    double best = 0;
    for (CellId v : visited) {
      const int d = std::abs(c / g.cols() - v / g.cols()) + std::abs(c % g.cols() - v % g.cols());
      if (d <= D) best = std::max(best, std::pow(lambda, d) * R[c]);
    }
    J += best;
  }
  return J;
}

// A small random planning instance: grid with blocks and costs, start, goal, energy, rewards.
struct TinyInstance {
  Grid grid;
  CellId start = 0, goal = 0;
  int energy = 0;
  int D = 1;
  double lambda = 0.5;
  std::vector<double> rewards;
};

inline TinyInstance random_instance(std::mt19937& rng, int rows, int cols, int max_spare) {
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  for (;;) {
    TinyInstance t;
    const int n = rows * cols;
    std::vector<std::uint8_t> blocked(n, 0);
    std::vector<int> cost(n, 1);
    for (int x = 0; x < n; ++x) {
      blocked[x] = pick(6) == 0;
      cost[x] = 1 + pick(3);
    }
    t.start = pick(n);
    t.goal = pick(n);
    blocked[t.start] = blocked[t.goal] = 0;
    t.grid = Grid(rows, cols, blocked, cost);
    const int to_goal = t.grid.least_energy_from(t.start)[t.goal];
    if (to_goal < 0) continue;
    t.energy = to_goal + pick(max_spare + 1);
    t.D = pick(3);
    t.lambda = pick(2) ? 0.5 : 0.7;
    const double choices[] = {-1, 0, 0.1, 0.5, 1, 2.5, 4, 8};
    t.rewards.assign(n, 0);
    for (int x = 0; x < n; ++x)
      if (!blocked[x]) t.rewards[x] = choices[pick(8)];
    return t;
  }
}

}  // namespace eisp::test
