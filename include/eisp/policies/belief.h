// Exact draws of a whole hidden world from the robot's knowledge (SPEC §7 "hindsight", "pomcp"):
// cells are independent, and each cell's chain is drawn given its knowledge m(x).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "eisp/model/environment.h"
#include "eisp/model/tracking_model.h"
#include "eisp/rng.h"

namespace eisp {

class BeliefSampler {
 public:
  // The refinement must outlive the sampler.
  explicit BeliefSampler(const Refinement& refinement);

  // One cell's chain (chain[d], d = 0..D) given its knowledge m at level u: s_u = m; the chain
  // root -> s_D -> ... -> s_0 is a Markov chain, so the levels below u follow the refinement's edge
  // probabilities from m, and the levels above u are m's ancestors drawn from their posterior
  // P(s_{d+1} = p | s_d) proportional to P(s_{d+1} = p) * P(s_d | p). The root (unobserved) gives a
  // draw from the prior.
  std::vector<SymbolId> draw_chain(SymbolId m, Rng& rng) const;
  // The same into chain[0 .. D], without allocating.
  void draw_chain_into(SymbolId m, Rng& rng, SymbolId* chain) const;
  // Every free cell's chain given the knowledge, in row-major order; blocked cells have none.
  Environment draw(const Grid& grid, const TrackingModel& knowledge, Rng& rng) const;
  // The same as one flat array: chains[x * (D + 1) + d] (blocked cells hold -1).
  void draw_flat(const Grid& grid, const std::vector<SymbolId>& knowledge, Rng& rng,
                 std::vector<SymbolId>& chains) const;

 private:
  static SymbolId pick(const std::vector<std::pair<SymbolId, double>>& weighted, Rng& rng);

  const Refinement* refinement_;
  // Each node's parents with their posterior probabilities given the node.
  std::vector<std::vector<std::pair<SymbolId, double>>> parents_;
};

// The random stream of draw `k` at arrival `t` of a mission with seed `seed`: every draw of a
// sampling policy comes from (seed, t, k), so a mission is the same whatever the thread count.
Rng sample_rng(std::uint64_t seed, int t, std::uint64_t k);

}  // namespace eisp
