// Shared fixtures of the tests: the Mars scenario, small random worlds, an independent J.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/model/grid.h"
#include "eisp/model/scenario.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/product_dag.h"
#include "eisp/process_times.h"

namespace eisp::test {

// The message of the InputError that reading `doc` as a scenario throws, or "no error".
inline std::string scenario_error(const nlohmann::json& doc) {
  try {
    scenario_from_json(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

inline Scenario mars() {
  return read_scenario(std::string(EISP_SCENARIOS) + "/mars.json");
}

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

// The contract every backend's answer meets: a product-DAG path from the request's source to a
// goal node, its cells, its J (by the definition above) and a finite bound >= J, equal to J when
// the status is optimal.
// `path` is a plan of the DAG: from `source` along its edges to a goal node.
inline void expect_plan_of_dag(const ProductDag& dag, ProductNode source, std::span<const ProductNode> path) {
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), source);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto succ = dag.successors(path[i]);
    ASSERT_NE(std::find(succ.begin(), succ.end(), path[i + 1]), succ.end())
        << "move " << i << " of the plan is not an edge of the product DAG";
  }
  EXPECT_TRUE(dag.is_goal(path.back()));
}

inline void expect_valid_plan(const PlanRequest& req, const PlanResult& r) {
  const ProductDag& dag = *req.dag;
  ASSERT_FALSE(r.path.empty());
  expect_plan_of_dag(dag, req.source, r.path);
  EXPECT_EQ(r.cells, path_cells(dag, r.path));
  const std::vector<double> R(req.rewards.begin(), req.rewards.end());
  const double J = coverage_by_definition(*req.grid, R, req.D, req.lambda, r.cells);
  EXPECT_NEAR(r.objective, J, 1e-9);
  EXPECT_TRUE(std::isfinite(r.bound));
  EXPECT_GE(r.bound, r.objective - 1e-12);
  if (r.status == PlanStatus::optimal) {
    EXPECT_NEAR(r.bound, r.objective, 1e-6 * (1 + std::abs(r.objective)));
  }
}

// Solves `req` with both planners: `reference` must prove its optimum, `tested` must return a
// valid plan, proven optimal, with the same objective.
inline void expect_same_optimum(Planner& reference, Planner& tested, const PlanRequest& req) {
  const PlanResult want = reference.solve(req);
  ASSERT_EQ(want.status, PlanStatus::optimal);
  const PlanResult got = tested.solve(req);
  expect_valid_plan(req, got);
  EXPECT_EQ(got.status, PlanStatus::optimal);
  EXPECT_NEAR(got.objective, want.objective, 1e-6);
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

// A random instance with its product DAG, and requests on it.
struct BuiltInstance {
  TinyInstance t;
  ProductDag dag;
  PlanRequest request(ProductNode source, double time_limit = 60, std::int64_t node_limit = INT64_MAX) const {
    return PlanRequest{&t.grid, &dag, source, t.rewards, t.D, t.lambda, time_limit, node_limit, {}};
  }
};

inline BuiltInstance random_built(std::mt19937& rng, int rows, int cols, int max_spare) {
  BuiltInstance b{random_instance(rng, rows, cols, max_spare), {}};
  b.dag = ProductDag::build(b.t.grid, b.t.start, b.t.goal, b.t.energy);
  return b;
}

// What the VM's host ran for others since it was made (process_times.h), in ms, counted in whole
// ticks (one more for the rounding): a step's wall clock runs on while the host runs others, so
// that time is no part of what a planner or policy spent. 0 when the host took nothing.
class HostSteal {
 public:
  HostSteal() : before_(host_times().stolen_ms) {}
  double ms() const {
    const double stolen = host_times().stolen_ms - before_;
    return stolen > 0 ? stolen + clock_tick_ms() : 0;
  }

 private:
  double before_;
};

}  // namespace eisp::test
