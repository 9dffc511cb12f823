// Receding-horizon plans: the completion rule and a plan's horizon plan (docs/design.md).
#include "eisp/planning/horizon.h"

#include <algorithm>
#include <stdexcept>

namespace eisp {

ProductNode completion_step(const ProductDag& dag, const Coverage& coverage, std::span<const double> current,
                            ProductNode v) {
  ProductNode pick = kNoNode;
  double most = -1;
  for (ProductNode w : dag.successors(v)) {
    // The same sum as the bnb search's exact gain (Search::gain_of), term by term.
    double gain = 0;
    for (const CoverageTerm& term : coverage.seen_from(dag.cell(w))) {
      const double g = term.weight - current[term.cell];
      if (g > 0) gain += g;
    }
    if (gain > most) most = gain, pick = w;
  }
  if (pick == kNoNode) throw std::logic_error("completion_step: a node without successors is not a goal node");
  return pick;
}

std::vector<ProductNode> horizon_plan(const ProductDag& dag, const Coverage& coverage,
                                      std::span<const ProductNode> plan, int horizon) {
  if (plan.empty()) return {};
  const std::size_t keep = std::min(plan.size(), static_cast<std::size_t>(horizon) + 1);
  std::vector<ProductNode> out(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(keep));
  std::vector<double> current(static_cast<std::size_t>(coverage.cells()), 0.0);
  const auto see = [&](ProductNode v) {
    for (const CoverageTerm& term : coverage.seen_from(dag.cell(v)))
      current[term.cell] = std::max(current[term.cell], term.weight);
  };
  for (ProductNode v : out) see(v);
  while (!dag.is_goal(out.back())) {
    out.push_back(completion_step(dag, coverage, current, out.back()));
    see(out.back());
  }
  return out;
}

}  // namespace eisp
