// The product of the grid with the motion energy left: a DAG (paper Alg. 3, SPEC §3.2).
// Nodes (x, e), edges (x, e) -> (x', e - w(x, x')) with e - w >= 0; only nodes that can reach a
// goal node are kept, and goal nodes are absorbing. Nodes are numbered by decreasing energy
// (then by cell), which is a topological order: every edge goes to a higher index.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "eisp/model/grid.h"

namespace eisp {

using ProductNode = std::int32_t;
inline constexpr ProductNode kNoNode = -1;

class ProductDag {
 public:
  // Throws InputError if the goal cannot be reached from (start, energy).
  static ProductDag build(const Grid& grid, CellId start, CellId goal, int energy);
  // Every (x, e) with the least energy from x to the goal <= e <= energy, whether or not the
  // start reaches it by moves (SPEC §7, eisp-adaptive: a service lowers e without a move).
  // source() is then (start, energy).
  static ProductDag build_all(const Grid& grid, CellId start, CellId goal, int energy);

  int node_count() const { return static_cast<int>(cell_.size()); }
  int edge_count() const { return static_cast<int>(succ_.size()); }
  ProductNode source() const { return source_; }
  CellId goal() const { return goal_; }
  int max_energy() const { return max_energy_; }

  CellId cell(ProductNode v) const { return cell_[v]; }
  int energy(ProductNode v) const { return energy_[v]; }
  bool is_goal(ProductNode v) const { return cell_[v] == goal_; }
  std::span<const ProductNode> successors(ProductNode v) const {
    return {succ_.data() + first_[v], succ_.data() + first_[v + 1]};
  }
  // The node (x, e), or kNoNode if it is not in the (pruned) DAG.
  ProductNode find(CellId x, int e) const;
  // Least motion energy from each cell to the goal (-1 where unreachable).
  const std::vector<int>& energy_to_goal() const { return to_goal_; }

  // Nodes reachable from v (v included), in increasing index order (a topological order).
  std::vector<ProductNode> reachable_from(ProductNode v) const;

  // Bytes the DAG of this size would take (for refusing worlds too large up front).
  static double estimate_bytes(const Grid& grid, int energy);

 private:
  static ProductDag build_from(const Grid& grid, CellId start, CellId goal, int energy, bool all_nodes);

  CellId goal_ = kNoCell;
  ProductNode source_ = 0;
  int max_energy_ = 0;
  int cells_ = 0;
  std::vector<CellId> cell_;
  std::vector<int> energy_;
  std::vector<std::int32_t> first_;  // CSR offsets, node_count + 1
  std::vector<ProductNode> succ_;
  std::vector<ProductNode> index_;  // (e * cells + x) -> node, or kNoNode
  std::vector<int> to_goal_;
};

}  // namespace eisp
