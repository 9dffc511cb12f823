#include "eisp/planning/product_dag.h"

#include <algorithm>

#include "eisp/input_error.h"

namespace eisp {

ProductDag ProductDag::build(const Grid& grid, CellId start, CellId goal, int energy) {
  return build_from(grid, start, goal, energy, false);
}

ProductDag ProductDag::build_all(const Grid& grid, CellId start, CellId goal, int energy) {
  return build_from(grid, start, goal, energy, true);
}

ProductDag ProductDag::build_from(const Grid& grid, CellId start, CellId goal, int energy, bool all_nodes) {
  ProductDag dag;
  dag.goal_ = goal;
  dag.max_energy_ = energy;
  dag.cells_ = grid.size();
  dag.to_goal_ = grid.least_energy_to(goal);
  const auto& to_goal = dag.to_goal_;
  if (to_goal[start] < 0 || energy < to_goal[start])
    throw InputError("energy",
                     "the goal cannot be reached from the start with motion energy " + std::to_string(energy));

  const std::size_t cells = static_cast<std::size_t>(grid.size());
  dag.index_.assign(cells * static_cast<std::size_t>(energy + 1), kNoNode);
  auto slot = [&](CellId x, int e) -> ProductNode& { return dag.index_[static_cast<std::size_t>(e) * cells + x]; };

  // Forward search level by level (energy strictly decreases along edges). A successor is
  // generated only if it can still reach the goal, so every generated node is kept: the
  // pruning of Alg. 3 happens during the construction.
  std::vector<std::vector<CellId>> bucket(static_cast<std::size_t>(energy + 1));
  bucket[energy].push_back(start);
  slot(start, energy) = 0;
  if (all_nodes)
    for (CellId x = 0; x < grid.size(); ++x)
      for (int e = std::max(to_goal[x], 0); to_goal[x] >= 0 && e <= energy; ++e)
        if (slot(x, e) == kNoNode) {
          slot(x, e) = 0;
          bucket[e].push_back(x);
        }
  CellId nb[4];
  for (int e = energy; e >= 0; --e) {
    auto& level = bucket[e];
    std::sort(level.begin(), level.end());
    for (CellId x : level) {
      slot(x, e) = static_cast<ProductNode>(dag.cell_.size());
      dag.cell_.push_back(x);
      dag.energy_.push_back(e);
      if (x == goal) continue;  // absorbing
      const int n = grid.neighbors(x, nb);
      for (int k = 0; k < n; ++k) {
        const int e2 = e - grid.cost(nb[k]);
        if (e2 < 0 || to_goal[nb[k]] < 0 || e2 < to_goal[nb[k]]) continue;
        ProductNode& s = slot(nb[k], e2);
        if (s == kNoNode) {
          s = 0;  // seen; numbered when its level is reached
          bucket[e2].push_back(nb[k]);
        }
      }
    }
    level.clear();
    level.shrink_to_fit();
  }

  dag.first_.reserve(dag.cell_.size() + 1);
  dag.first_.push_back(0);
  for (std::size_t v = 0; v < dag.cell_.size(); ++v) {
    const CellId x = dag.cell_[v];
    if (x != goal) {
      const int n = grid.neighbors(x, nb);
      for (int k = 0; k < n; ++k) {
        const int e2 = dag.energy_[v] - grid.cost(nb[k]);
        if (e2 < 0) continue;
        const ProductNode w = slot(nb[k], e2);
        if (w != kNoNode) dag.succ_.push_back(w);
      }
    }
    dag.first_.push_back(static_cast<std::int32_t>(dag.succ_.size()));
  }
  dag.source_ = slot(start, energy);
  return dag;
}

ProductNode ProductDag::find(CellId x, int e) const {
  if (e < 0 || e > max_energy_ || x < 0 || x >= cells_) return kNoNode;
  return index_[static_cast<std::size_t>(e) * static_cast<std::size_t>(cells_) + x];
}

std::vector<ProductNode> ProductDag::reachable_from(ProductNode v) const {
  std::vector<char> seen(cell_.size(), 0);
  seen[v] = 1;
  std::vector<ProductNode> out;
  // Indices increase along edges, so one sweep from v in index order finds every reachable node.
  for (ProductNode u = v; u < node_count(); ++u) {
    if (!seen[u]) continue;
    out.push_back(u);
    for (ProductNode w : successors(u)) seen[w] = 1;
  }
  return out;
}

double ProductDag::estimate_bytes(const Grid& grid, int energy) {
  // index table + per node (cell, energy, offset) + four successors per node, at most.
  const double slots = static_cast<double>(grid.size()) * (energy + 1.0);
  return slots * 4.0 + slots * (4.0 * 3 + 4.0 * 4);
}

}  // namespace eisp
