// Receding-horizon plans (docs/design.md, "Receding horizon"): the first H moves of a plan
// followed by a fixed, deterministic completion to a goal node. bnb and brute share these.
#pragma once

#include <span>
#include <vector>

#include "eisp/planning/coverage.h"
#include "eisp/planning/product_dag.h"

namespace eisp {

// The completion's next node from v (not a goal node): the successor whose cell adds the most
// coverage to the cells at their weights `current` (per cell, the best weight of the plan so
// far), the first in successor order on a tie.
ProductNode completion_step(const ProductDag& dag, const Coverage& coverage, std::span<const double> current,
                            ProductNode v);
// The horizon plan of `plan` (product nodes from a node to a goal node): its first `horizon`
// moves (all of them if it reaches the goal node sooner), then the completion.
std::vector<ProductNode> horizon_plan(const ProductDag& dag, const Coverage& coverage,
                                      std::span<const ProductNode> plan, int horizon);

}  // namespace eisp
