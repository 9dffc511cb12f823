#include "eisp/planning/planner.h"

#include <algorithm>
#include <stdexcept>

#include "eisp/planning/planner_options.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/planning/planners/brute_force_planner.h"
#include "eisp/planning/planners/milp_planner.h"

namespace eisp {

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::optimal:
      return "optimal";
    case PlanStatus::time_limit:
      return "time_limit";
    case PlanStatus::node_limit:
      return "node_limit";
    case PlanStatus::within_gap:
      return "within_gap";
    case PlanStatus::fallback:
      return "fallback";
  }
  return "unknown";
}

std::vector<std::string> planner_names() {
  return {"bnb", "milp", "brute"};
}

std::unique_ptr<Planner> make_planner(std::string_view name) {
  if (name == "bnb") return std::make_unique<BnbPlanner>();
  if (name == "milp") return std::make_unique<MilpPlanner>();
  if (name == "brute") return std::make_unique<BruteForcePlanner>();
  throw std::invalid_argument("unknown planner \"" + std::string(name) + "\" (bnb, milp, brute)");
}

std::vector<CellId> path_cells(const ProductDag& dag, std::span<const ProductNode> path) {
  std::vector<CellId> cells;
  cells.reserve(path.size());
  for (ProductNode v : path) cells.push_back(dag.cell(v));
  return cells;
}

InputError horizon_refused(std::string_view backend) {
  return InputError("planner.horizon",
                    "the " + std::string(backend) + " backend plans the full problem only: use bnb or brute, or 0");
}

double checked_gap_tolerance(const PlanRequest& request) {
  check_option(numeric_option("gap_tolerance"), request.gap_tolerance, "planner.gap_tolerance");
  return request.gap_tolerance;
}

std::vector<ProductNode> least_energy_path(const ProductDag& dag, ProductNode source) {
  // Greedy descent on the grid's energy-to-goal: a successor whose cell is one least-energy step
  // closer always exists in the pruned DAG.
  const auto& to_goal = dag.energy_to_goal();
  std::vector<ProductNode> path{source};
  ProductNode v = source;
  while (!dag.is_goal(v)) {
    ProductNode next = kNoNode;
    for (ProductNode w : dag.successors(v))
      if (to_goal[dag.cell(w)] + (dag.energy(v) - dag.energy(w)) == to_goal[dag.cell(v)]) {
        next = w;
        break;
      }
    if (next == kNoNode) throw std::logic_error("least_energy_path: no least-energy successor");
    path.push_back(next);
    v = next;
  }
  return path;
}

bool valid_plan(const ProductDag& dag, ProductNode source, std::span<const ProductNode> path) {
  if (path.empty() || path.front() != source || !dag.is_goal(path.back())) return false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto succ = dag.successors(path[i - 1]);
    if (std::find(succ.begin(), succ.end(), path[i]) == succ.end()) return false;
  }
  return true;
}

void finish_result(const PlanRequest& request, const Coverage& coverage, PlanResult& result) {
  result.cells = path_cells(*request.dag, result.path);
  result.objective = coverage.objective(result.cells);
  result.bound = std::max(result.bound, result.objective);
}

}  // namespace eisp
