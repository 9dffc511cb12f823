#include "eisp/model/refinement.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eisp/input_error.h"

namespace eisp {

namespace {

constexpr double kSumTolerance = 1e-9;

std::string format_number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

void check_distribution(const std::string& path, const Refinement::ChildMap& children) {
  if (children.empty()) throw InputError(path, "has no children");
  double sum = 0.0;
  for (const auto& [name, p] : children) {
    if (name.empty()) throw InputError(path, "a child has an empty name");
    if (!(p > 0.0) || p > 1.0 || !std::isfinite(p))
      throw InputError(path + "." + name, "probability " + format_number(p) + " is outside (0, 1]");
    sum += p;
  }
  if (std::abs(sum - 1.0) > kSumTolerance)
    throw InputError(path, "probabilities sum to " + format_number(sum) + ", expected 1");
}

}  // namespace

Refinement Refinement::build(const ChildMap& root, const LevelMap& levels) {
  Refinement r;
  int depth = 0;
  for (const auto& [d, symbols] : levels) {
    if (d < 1) throw InputError("refinement.levels." + std::to_string(d), "level keys must be >= 1");
    depth = std::max(depth, d);
  }
  for (int d = 1; d <= depth; ++d) {
    if (!levels.count(d))
      throw InputError("refinement.levels", "level " + std::to_string(d) + " is missing (levels must run from 1 to " +
                                                std::to_string(depth) + " without a skip)");
  }
  r.depth_ = depth;
  check_distribution("refinement.root", root);

  r.nodes_.push_back(Node{depth + 1, "", {}});
  // Nodes of the level being expanded, by name.
  std::map<std::string, SymbolId> current;
  for (const auto& [name, p] : root) {
    const auto id = static_cast<SymbolId>(r.nodes_.size());
    r.nodes_.push_back(Node{depth, name, {}});
    r.nodes_[0].children.emplace_back(id, p);
    current[name] = id;
  }
  for (int d = depth; d >= 1; --d) {
    const auto& symbols = levels.at(d);
    const std::string level_path = "refinement.levels." + std::to_string(d);
    for (const auto& [name, children] : symbols) {
      if (!current.count(name))
        throw InputError(level_path + "." + name, "is not a child of any level-" + std::to_string(d + 1) +
                                                      (d == depth ? " (root)" : "") + " symbol");
    }
    std::map<std::string, SymbolId> next;
    for (const auto& [name, id] : current) {
      auto it = symbols.find(name);
      if (it == symbols.end())
        throw InputError(level_path, "symbol " + name + " of level " + std::to_string(d) + " has no children");
      check_distribution(level_path + "." + name, it->second);
      for (const auto& [child, p] : it->second) {
        auto [pos, inserted] = next.emplace(child, static_cast<SymbolId>(r.nodes_.size()));
        if (inserted) r.nodes_.push_back(Node{d - 1, child, {}});
        r.nodes_[static_cast<std::size_t>(id)].children.emplace_back(pos->second, p);
      }
    }
    current = std::move(next);
  }
  for (const auto& [name, id] : current) r.ground_.push_back(id);

  r.ground_index_.assign(r.nodes_.size(), -1);
  for (std::size_t i = 0; i < r.ground_.size(); ++i)
    r.ground_index_[static_cast<std::size_t>(r.ground_[i])] = static_cast<int>(i);
  // Nodes were created level by level from the top, so the reverse order is bottom-up.
  r.dist_.assign(r.nodes_.size(), std::vector<double>(r.ground_.size(), 0.0));
  for (auto m = static_cast<SymbolId>(r.nodes_.size()) - 1; m >= 0; --m) {
    auto& dm = r.dist_[static_cast<std::size_t>(m)];
    const int gi = r.ground_index_[static_cast<std::size_t>(m)];
    if (gi >= 0) {
      dm[static_cast<std::size_t>(gi)] = 1.0;
      continue;
    }
    for (const auto& [child, p] : r.nodes_[static_cast<std::size_t>(m)].children) {
      const auto& dc = r.dist_[static_cast<std::size_t>(child)];
      for (std::size_t i = 0; i < dm.size(); ++i) dm[i] += p * dc[i];
    }
  }
  return r;
}

std::optional<SymbolId> Refinement::find(int level, std::string_view name) const {
  for (std::size_t i = 1; i < nodes_.size(); ++i)
    if (nodes_[i].level == level && nodes_[i].name == name) return static_cast<SymbolId>(i);
  return std::nullopt;
}

int Refinement::ground_index(SymbolId ground) const {
  return ground_index_[static_cast<std::size_t>(ground)];
}

double Refinement::probability(SymbolId m, SymbolId ground) const {
  const int gi = ground_index(ground);
  return gi < 0 ? 0.0 : dist_[static_cast<std::size_t>(m)][static_cast<std::size_t>(gi)];
}

bool Refinement::refines(SymbolId finer, SymbolId coarser) const {
  if (finer == coarser) return true;
  if (level(finer) >= level(coarser)) return false;
  // Depth-first over the children of `coarser` that are still above `finer`'s level.
  std::vector<SymbolId> stack{coarser};
  while (!stack.empty()) {
    const SymbolId m = stack.back();
    stack.pop_back();
    for (const auto& [child, p] : node(m).children) {
      if (child == finer) return true;
      if (level(child) > level(finer)) stack.push_back(child);
    }
  }
  return false;
}

}  // namespace eisp
