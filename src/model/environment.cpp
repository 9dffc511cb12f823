#include "eisp/model/environment.h"

#include "eisp/input_error.h"

namespace eisp {

std::vector<SymbolId> draw_chain(const Refinement& refinement, const std::vector<bool>& allowed, Rng& rng) {
  const int depth = refinement.depth();
  std::vector<SymbolId> chain(static_cast<std::size_t>(depth + 1), -1);
  auto mass = [&](SymbolId s) {
    const auto& dist = refinement.ground_distribution(s);
    double m = 0;
    for (std::size_t i = 0; i < dist.size(); ++i)
      if (allowed[i]) m += dist[i];
    return m;
  };
  SymbolId at = refinement.root();
  for (int d = depth; d >= 0; --d) {
    // Child k has weight p_k * P(allowed | child_k): the prior conditioned on the event.
    const auto& children = refinement.node(at).children;
    double total = 0;
    for (const auto& [child, p] : children) total += p * mass(child);
    if (!(total > 0)) throw InputError("environment", "the condition on the chain has probability 0");
    double u = rng.uniform() * total;
    SymbolId pick = -1;
    for (const auto& [child, p] : children) {
      const double w = p * mass(child);
      if (w <= 0) continue;
      pick = child;
      if (u < w) break;
      u -= w;
    }
    chain[static_cast<std::size_t>(d)] = pick;
    at = pick;
  }
  return chain;
}

std::vector<SymbolId> resolve_chain(const Refinement& refinement, const std::vector<std::string>& names,
                                    const std::string& path) {
  const int depth = refinement.depth();
  if (static_cast<int>(names.size()) != depth + 1)
    throw InputError(path, "has " + std::to_string(names.size()) + " symbols, expected " + std::to_string(depth + 1) +
                               " (levels " + std::to_string(depth) + " to 0)");
  std::vector<SymbolId> chain(names.size(), -1);
  SymbolId parent = refinement.root();
  for (int i = 0; i <= depth; ++i) {
    const int level = depth - i;
    SymbolId found = -1;
    for (const auto& [child, p] : refinement.node(parent).children)
      if (refinement.name(child) == names[static_cast<std::size_t>(i)]) found = child;
    if (found < 0)
      throw InputError(
          path + "." + std::to_string(i),
          "\"" + names[static_cast<std::size_t>(i)] + "\" is not a level-" + std::to_string(level) + " child of " +
              (parent == refinement.root() ? std::string("the root") : "\"" + refinement.name(parent) + "\""));
    chain[static_cast<std::size_t>(level)] = found;
    parent = found;
  }
  return chain;
}

Environment Environment::realise(const Scenario& s) {
  const Refinement& ref = s.refinement;
  const auto& grounds = ref.ground_symbols();
  std::vector<std::vector<SymbolId>> chains(static_cast<std::size_t>(s.grid.size()));
  std::vector<int> given(static_cast<std::size_t>(s.grid.size()), -1);
  for (std::size_t i = 0; i < s.cells.size(); ++i)
    given[static_cast<std::size_t>(s.grid.id(s.cells[i].cell))] = static_cast<int>(i);

  std::vector<bool> non_target(grounds.size(), true);
  for (const auto& t : s.targets) non_target[static_cast<std::size_t>(ref.ground_index(t.node))] = false;

  Rng rng(s.environment_seed);
  for (CellId x = 0; x < s.grid.size(); ++x) {
    if (s.grid.blocked(x)) continue;
    const int g = given[static_cast<std::size_t>(x)];
    const std::string path = "environment.cells." + std::to_string(g);
    if (g >= 0 && s.cells[static_cast<std::size_t>(g)].chain) {
      chains[static_cast<std::size_t>(x)] =
          resolve_chain(ref, *s.cells[static_cast<std::size_t>(g)].chain, path + ".chain");
    } else if (g >= 0 && s.cells[static_cast<std::size_t>(g)].symbol) {
      const auto leaf = ref.find(0, *s.cells[static_cast<std::size_t>(g)].symbol);
      if (!leaf)
        throw InputError(path + ".symbol",
                         "\"" + *s.cells[static_cast<std::size_t>(g)].symbol + "\" is not a level-0 symbol");
      std::vector<bool> only(grounds.size(), false);
      only[static_cast<std::size_t>(ref.ground_index(*leaf))] = true;
      chains[static_cast<std::size_t>(x)] = draw_chain(ref, only, rng);
    } else {
      try {
        chains[static_cast<std::size_t>(x)] = draw_chain(ref, non_target, rng);
      } catch (const InputError&) {
        throw InputError(
            "refinement",
            "every level-0 symbol is a target, so a cell without a given symbol cannot be drawn as a non-target");
      }
    }
  }
  return Environment(std::move(chains));
}

}  // namespace eisp
