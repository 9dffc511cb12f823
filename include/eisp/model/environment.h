// The hidden environment: every free cell's chain root -> s_D -> ... -> s_0 (SPEC §2), given by
// the scenario or drawn from the prior, conditioned as SPEC §4 says.
#pragma once

#include <vector>

#include "eisp/model/scenario.h"
#include "eisp/rng.h"

namespace eisp {

class Environment {
 public:
  Environment() = default;
  // chains[x][d] = s_d of cell x (d = 0..D); empty for blocked cells.
  explicit Environment(std::vector<std::vector<SymbolId>> chains) : chains_(std::move(chains)) {}

  // Realises a scenario's environment: given chains as they are, given symbols and all other
  // free cells drawn (in row-major order) from the environment seed. Throws InputError.
  static Environment realise(const Scenario& scenario);

  SymbolId symbol(CellId x, int level) const {
    return chains_[static_cast<std::size_t>(x)][static_cast<std::size_t>(level)];
  }
  SymbolId ground_truth(CellId x) const { return symbol(x, 0); }
  const std::vector<SymbolId>& chain(CellId x) const { return chains_[static_cast<std::size_t>(x)]; }
  int size() const { return static_cast<int>(chains_.size()); }

 private:
  std::vector<std::vector<SymbolId>> chains_;
};

// Draws a chain from the prior conditioned on its level-0 symbol being one for which
// `allowed[ground_index]` is true. Returns chain[d] for d = 0..D. The condition must have
// positive probability.
std::vector<SymbolId> draw_chain(const Refinement& refinement, const std::vector<bool>& allowed, Rng& rng);

// Checks a named chain (level D first) and returns it as chain[d], d = 0..D; throws InputError(path).
std::vector<SymbolId> resolve_chain(const Refinement& refinement, const std::vector<std::string>& names,
                                    const std::string& path);

}  // namespace eisp
