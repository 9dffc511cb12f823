#include "eisp/policies/belief.h"

namespace eisp {

BeliefSampler::BeliefSampler(const Refinement& refinement)
    : refinement_(&refinement), parents_(static_cast<std::size_t>(refinement.size())) {
  // Prior marginals P(s_d = node), level by level from the root down.
  const int n = refinement.size();
  std::vector<double> prior(static_cast<std::size_t>(n), 0.0);
  prior[static_cast<std::size_t>(refinement.root())] = 1.0;
  for (int level = refinement.depth() + 1; level >= 1; --level)
    for (SymbolId p = 0; p < n; ++p) {
      if (refinement.level(p) != level) continue;
      for (const auto& [child, w] : refinement.node(p).children)
        prior[static_cast<std::size_t>(child)] += prior[static_cast<std::size_t>(p)] * w;
    }
  for (SymbolId p = 0; p < n; ++p)
    for (const auto& [child, w] : refinement.node(p).children)
      parents_[static_cast<std::size_t>(child)].push_back(
          {p, prior[static_cast<std::size_t>(p)] * w / prior[static_cast<std::size_t>(child)]});
}

SymbolId BeliefSampler::pick(const std::vector<std::pair<SymbolId, double>>& weighted, Rng& rng) {
  double total = 0;
  for (const auto& [s, w] : weighted) total += w;
  double u = rng.uniform() * total;
  for (const auto& [s, w] : weighted) {
    if (u < w) return s;
    u -= w;
  }
  return weighted.back().first;  // rounding left u at the very end
}

void BeliefSampler::draw_chain_into(SymbolId m, Rng& rng, SymbolId* chain) const {
  const Refinement& r = *refinement_;
  const int level = r.level(m);
  SymbolId at = m;
  for (int d = level - 1; d >= 0; --d) chain[d] = at = pick(r.node(at).children, rng);
  if (level > r.depth()) return;  // unobserved: the whole chain came from the prior
  chain[level] = m;
  at = m;
  for (int d = level + 1; d <= r.depth(); ++d) chain[d] = at = pick(parents_[static_cast<std::size_t>(at)], rng);
}

std::vector<SymbolId> BeliefSampler::draw_chain(SymbolId m, Rng& rng) const {
  std::vector<SymbolId> chain(static_cast<std::size_t>(refinement_->depth() + 1), -1);
  draw_chain_into(m, rng, chain.data());
  return chain;
}

void BeliefSampler::draw_flat(const Grid& grid, const std::vector<SymbolId>& knowledge, Rng& rng,
                              std::vector<SymbolId>& chains) const {
  const auto stride = static_cast<std::size_t>(refinement_->depth() + 1);
  chains.assign(stride * static_cast<std::size_t>(grid.size()), -1);
  for (CellId x = 0; x < grid.size(); ++x)
    if (grid.free(x)) draw_chain_into(knowledge[static_cast<std::size_t>(x)], rng, &chains[stride * x]);
}

Environment BeliefSampler::draw(const Grid& grid, const TrackingModel& knowledge, Rng& rng) const {
  std::vector<std::vector<SymbolId>> chains(static_cast<std::size_t>(grid.size()));
  for (CellId x = 0; x < grid.size(); ++x)
    if (grid.free(x)) chains[static_cast<std::size_t>(x)] = draw_chain(knowledge.knowledge(x), rng);
  return Environment(std::move(chains));
}

Rng sample_rng(std::uint64_t seed, int t, std::uint64_t k) {
  return Rng(derive_seed(derive_seed(seed, static_cast<std::uint64_t>(t)), k));
}

}  // namespace eisp
