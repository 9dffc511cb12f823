// The one planner interface: every backend answers a PlanRequest with a PlanResult through
// solve() (STYLE: OMPL's single entry point, HiGHS's status + diagnostics).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "eisp/input_error.h"
#include "eisp/model/grid.h"
#include "eisp/planning/coverage.h"
#include "eisp/planning/product_dag.h"

namespace eisp {

// What was learned about the coverage problem (not whether the call worked: input errors are
// exceptions).
enum class PlanStatus {
  optimal,     // the plan is proven optimal
  time_limit,  // stopped at the time limit; best plan found returned
  node_limit,  // stopped at the node limit; best plan found returned
  within_gap,  // proven within the request's gap tolerance of its bound (bnb, milp), not optimal
  fallback,    // no plan found in time: a least-energy path to the goal was returned
};
std::string_view to_string(PlanStatus status);

struct PlanRequest {
  const Grid* grid = nullptr;
  const ProductDag* dag = nullptr;
  ProductNode source = 0;           // current node; the sub-DAG is what it reaches
  std::span<const double> rewards;  // R(x) per cell
  int D = 0;                        // sensing range
  double lambda = 0.5;              // discount lambda^d
  double time_limit_s = 10;         // wall clock
  std::int64_t node_limit = INT64_MAX;
  // Optional first incumbent (product nodes from source to a goal node), e.g. the rest of the
  // previous step's plan. Backends may ignore it.
  std::span<const ProductNode> warm_start;
  // Search threads (bnb); 0 = every core (std::thread::hardware_concurrency). The optimum and
  // the plan of a proven step do not depend on it.
  int threads = 0;
  // Receding horizon (docs/design.md): > 0 plans only the first `horizon` moves exactly, each
  // followed by the fixed completion of eisp/planning/horizon.h; `objective` is the exact J of the
  // whole plan, `bound` and "optimal" are then of this horizon problem. 0 = the full plan.
  int horizon = 0;
  // Relative gap tolerance: a backend may end a step once (bound - J) <= gap_tolerance x bound,
  // with status within_gap (so J >= (1 - gap_tolerance) x the optimum). 0 = prove optimality.
  double gap_tolerance = 0;
};

struct PlanResult {
  std::vector<ProductNode> path;  // product nodes, source first, a goal node last
  std::vector<CellId> cells;      // the cells of path
  double objective = 0;           // J of the plan
  double bound = 0;               // proven upper bound on J (>= objective)
  PlanStatus status = PlanStatus::optimal;
  bool proven_optimal() const { return status == PlanStatus::optimal; }
  // (bound - J) / bound: how far the plan may be from the optimum, as a fraction of its bound
  // (0 when the bound is not positive).
  double relative_gap() const { return bound > 0 ? (bound - objective) / bound : 0; }
  std::int64_t nodes_explored = 0;
  double solve_ms = 0;
  // Model size, for backends that build one (MILP); 0 otherwise.
  int binaries = 0;
  int continuous = 0;
  int constraints = 0;
  // CPU time of the child process the step ran in (milp: docs/design.md 30), which the caller's
  // process clock does not count; 0 otherwise.
  double child_cpu_ms = 0;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  virtual PlanResult solve(const PlanRequest& request) = 0;
  // Whether the backend plans with a receding horizon (PlanRequest::horizon > 0).
  virtual bool plans_horizons() const { return false; }
};

// The error of a backend asked for a horizon it does not plan (names planner.horizon).
InputError horizon_refused(std::string_view backend);
// The request's gap tolerance, checked against its option's range (else InputError naming
// planner.gap_tolerance: a request made by a caller, not read from a scenario, may hold anything).
double checked_gap_tolerance(const PlanRequest& request);

// Backends by name: "bnb" (default), "milp", "brute" (exhaustive, tiny instances only).
std::unique_ptr<Planner> make_planner(std::string_view name);
std::vector<std::string> planner_names();

// Helpers every backend uses.
// The cells of a product path.
std::vector<CellId> path_cells(const ProductDag& dag, std::span<const ProductNode> path);
// A least-energy path from `source` to a goal node (always exists in the pruned DAG).
std::vector<ProductNode> least_energy_path(const ProductDag& dag, ProductNode source);
// Whether `path` is a plan: from `source` along edges of the DAG to a goal node.
bool valid_plan(const ProductDag& dag, ProductNode source, std::span<const ProductNode> path);
// Fills cells and objective of `result` from its path.
void finish_result(const PlanRequest& request, const Coverage& coverage, PlanResult& result);

}  // namespace eisp
