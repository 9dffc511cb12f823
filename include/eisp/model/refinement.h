// The perception refinement DAG: levels D..0 below a root, edge probabilities, and P(l | m)
// (SPEC §2, paper Sec. II "Incremental-resolution Perception", Eq. for P(l | m(x))).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace eisp {

// Index of a DAG node (a (level, symbol) pair, or the root).
using SymbolId = std::int32_t;

class Refinement {
 public:
  struct Node {
    int level = 0;     // D + 1 for the root
    std::string name;  // empty for the root
    std::vector<std::pair<SymbolId, double>> children;
  };
  // children of a symbol, by name, with probabilities
  using ChildMap = std::map<std::string, double>;
  // levels[d][symbol] = children of the level-d symbol on level d - 1
  using LevelMap = std::map<int, std::map<std::string, ChildMap>>;

  // Builds and validates the DAG (throws InputError naming "refinement..." paths).
  // D is the highest key of `levels` (0 if `levels` is empty).
  static Refinement build(const ChildMap& root, const LevelMap& levels);

  int depth() const { return depth_; }  // D, the sensing range
  SymbolId root() const { return 0; }
  int size() const { return static_cast<int>(nodes_.size()); }
  const Node& node(SymbolId s) const { return nodes_[static_cast<std::size_t>(s)]; }
  int level(SymbolId s) const { return node(s).level; }
  const std::string& name(SymbolId s) const { return node(s).name; }
  std::optional<SymbolId> find(int level, std::string_view name) const;

  // Level-0 (ground-truth) symbols, in name order.
  const std::vector<SymbolId>& ground_symbols() const { return ground_; }
  // P(l | m) for a node m and a level-0 node l: sum over DAG paths of products of probabilities.
  double probability(SymbolId m, SymbolId ground) const;
  // Every node's distribution over ground symbols, indexed [m][ground index].
  const std::vector<double>& ground_distribution(SymbolId m) const { return dist_[static_cast<std::size_t>(m)]; }
  int ground_index(SymbolId ground) const;
  // Whether `finer` is `coarser` or one of its descendants (a refinement of it).
  bool refines(SymbolId finer, SymbolId coarser) const;

 private:
  int depth_ = 0;
  std::vector<Node> nodes_;
  std::vector<SymbolId> ground_;
  std::vector<int> ground_index_;          // node -> index in ground_ or -1
  std::vector<std::vector<double>> dist_;  // node -> P(ground | node)
};

}  // namespace eisp
