// The compact MILP of the coverage problem on the product DAG, solved by COIN-OR CBC
// (paper Eq. (4)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "eisp/planning/planner.h"
#include "eisp/planning/planners/child_process.h"

namespace eisp {

class Coverage;

class MilpPlanner final : public Planner {
 public:
  std::string_view name() const override { return "milp"; }
  PlanResult solve(const PlanRequest& request) override;
};

// What the step's child process sends (docs/design.md 30) and what the step makes of it, apart
// from solve() so that a child killed after its incumbents can be tested without a CBC that
// overruns its limit.
namespace milp_child {
// The model's size, once built.
std::vector<std::byte> size_message(int binaries, int continuous, int constraints);
// CBC's progress: a better plan (empty: none new) and its best upper bound on J.
std::vector<std::byte> progress_message(double bound, std::span<const ProductNode> path);
// CBC's outcome: its status, bound, search nodes and plan (empty: it found none).
std::vector<std::byte> outcome_message(PlanStatus status, double bound, std::int64_t nodes,
                                       std::span<const ProductNode> path);
// The step's result from what arrived of those (in order): the outcome's plan, else (a child
// killed before its outcome) the last valid progress plan with status time_limit, else the
// request's warm start (time_limit) or a least-energy path (fallback). The bound is the least
// one sent, and at most the coverage's trivial bound. Not solve_ms nor child_cpu_ms.
PlanResult result_of(const PlanRequest& request, const Coverage& coverage, const ChildResult& child);
}  // namespace milp_child

}  // namespace eisp
