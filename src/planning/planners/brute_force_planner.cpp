// Exhaustive enumeration of the plans from the source (the reference backend, tiny instances):
// every path to a goal node, or with a horizon every horizon plan (docs/design.md).
#include "eisp/planning/planners/brute_force_planner.h"

#include <chrono>

#include "eisp/planning/horizon.h"

namespace eisp {

namespace {

struct Enumeration {
  const PlanRequest& request;
  const Coverage& coverage;
  std::chrono::steady_clock::time_point deadline;
  std::vector<ProductNode> path;
  std::vector<ProductNode> best_path;
  double best = -1;
  std::int64_t nodes = 0;
  bool stopped = false;
  PlanStatus stop_status = PlanStatus::optimal;

  void visit(ProductNode v) {
    if (stopped) return;
    if (++nodes > request.node_limit) return stop(PlanStatus::node_limit);
    if ((nodes & 1023) == 0 && std::chrono::steady_clock::now() > deadline) return stop(PlanStatus::time_limit);
    path.push_back(v);
    if (request.dag->is_goal(v)) {
      offer(path);
    } else if (request.horizon > 0 && path.size() > static_cast<std::size_t>(request.horizon)) {
      // At the horizon the plan is the path and its completion (which takes time: the clock).
      if (std::chrono::steady_clock::now() > deadline) stop(PlanStatus::time_limit);
      if (!stopped) offer(horizon_plan(*request.dag, coverage, path, request.horizon));
    } else {
      for (ProductNode w : request.dag->successors(v)) visit(w);
    }
    path.pop_back();
  }
  void offer(const std::vector<ProductNode>& plan) {
    const double J = coverage.objective(path_cells(*request.dag, plan));
    if (J > best) {
      best = J;
      best_path = plan;
    }
  }
  void stop(PlanStatus s) {
    stopped = true;
    stop_status = s;
  }
};

}  // namespace

PlanResult BruteForcePlanner::solve(const PlanRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  checked_gap_tolerance(request);  // (checked, not used: the enumeration is exact)
  const Coverage coverage(*request.grid, request.rewards, request.D, request.lambda);
  Enumeration e{request,
                coverage,
                start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(request.time_limit_s)),
                {},
                {},
                -1,
                0,
                false,
                PlanStatus::optimal};
  e.visit(request.source);
  PlanResult result;
  result.nodes_explored = e.nodes;
  if (e.best_path.empty()) {
    result.path = least_energy_path(*request.dag, request.source);
    result.status = PlanStatus::fallback;
  } else {
    result.path = e.best_path;
    result.status = e.stopped ? e.stop_status : PlanStatus::optimal;
  }
  result.bound = e.stopped ? coverage.trivial_bound() : e.best;
  finish_result(request, coverage, result);
  result.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace eisp
