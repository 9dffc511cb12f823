// Scenario generator of the regret evaluation (SPEC §4).
#include "eisp/evaluation/scenario_generator.h"

#include <cmath>
#include <string>

#include "eisp/input_error.h"

namespace eisp {

Refinement mars_refinement() {
  const Refinement::ChildMap root = {{"Rock", 0.4}, {"Soil", 0.4}, {"Flat", 0.2}};
  const Refinement::LevelMap levels = {
      {2,
       {{"Rock", {{"Sedimentary", 0.5}, {"Igneous", 0.5}}},
        {"Soil", {{"Organic_Soil", 0.4}, {"Dry_Soil", 0.6}}},
        {"Flat", {{"No_Sample", 1.0}}}}},
      {1,
       {{"Sedimentary", {{"Fossil", 0.6}, {"No_Sample", 0.4}}},
        {"Igneous", {{"Fossil", 0.1}, {"No_Sample", 0.9}}},
        {"Organic_Soil", {{"Biomarker", 0.7}, {"No_Sample", 0.3}}},
        {"Dry_Soil", {{"Biomarker", 0.1}, {"No_Sample", 0.9}}},
        {"No_Sample", {{"No_Sample", 1.0}}}}},
  };
  return Refinement::build(root, levels);
}

std::vector<Target> mars_targets(const Refinement& refinement) {
  // In name order, as a scenario file read back lists them.
  std::vector<Target> targets = {{"Biomarker", -1, 6.0, 2}, {"Fossil", -1, 8.0, 3}};
  for (auto& t : targets) t.node = *refinement.find(0, t.symbol);
  return targets;
}

namespace {

// Calls visit(counts) for every composition of `total` into counts.size() non-negative parts.
template <class Visit>
void for_each_composition(std::vector<int>& counts, std::size_t i, int left, Visit& visit) {
  if (i + 1 == counts.size()) {
    counts[i] = left;
    visit(counts);
    return;
  }
  for (int k = 0; k <= left; ++k) {
    counts[i] = k;
    for_each_composition(counts, i + 1, left - k, visit);
  }
}

}  // namespace

std::vector<int> draw_type_counts(std::span<const double> p, int total, Rng& rng) {
  if (p.empty()) throw InputError("targets", "no target types to draw counts for");
  std::vector<int> counts(p.size(), 0);
  auto weight = [&](const std::vector<int>& c) {
    double w = 1;
    for (std::size_t i = 0; i < c.size(); ++i) w *= p[i] * std::pow(1 - p[i], c[i]);
    return w;
  };
  double sum = 0;
  auto add = [&](const std::vector<int>& c) { sum += weight(c); };
  for_each_composition(counts, 0, total, add);
  // Second pass: the composition where the cumulative weight first exceeds u (one uniform draw).
  double u = rng.uniform() * sum;
  std::vector<int> pick;
  auto choose = [&](const std::vector<int>& c) {
    if (!pick.empty()) return;
    const double w = weight(c);
    if (u < w)
      pick = c;
    else
      u -= w;
  };
  for_each_composition(counts, 0, total, choose);
  if (pick.empty()) pick = counts;  // rounding left u at the very end: the last composition
  return pick;
}

std::uint64_t scenario_seed(std::uint64_t seed, int case_index, int index) {
  return derive_seed(derive_seed(seed, static_cast<std::uint64_t>(case_index)), static_cast<std::uint64_t>(index)) &
         kSeedMask;
}

Scenario generate_scenario(const GeneratorCase& c, std::uint64_t seed) {
  if (c.rows < 1) throw InputError("rows", "must be >= 1, got " + std::to_string(c.rows));
  if (c.cols < 2)
    throw InputError("cols", "must be >= 2 (the goal is [rows-1, cols-2]), got " + std::to_string(c.cols));
  if (c.rows * c.cols < 3) throw InputError("rows", "the grid needs a start, a goal and another cell");
  const int places = c.rows * c.cols - 2;
  if (c.targets < 0 || c.targets > places)
    throw InputError("targets", "must be in [0, " + std::to_string(places) +
                                    "] (free cells other than start and goal), got " + std::to_string(c.targets));
  const int e_goal = (c.rows - 1) + (c.cols - 2);
  if (c.energy < e_goal)
    throw InputError("energy",
                     std::to_string(c.energy) + " is below the least energy to the goal, " + std::to_string(e_goal));

  Scenario s;
  s.grid = Grid(c.rows, c.cols);
  s.start = s.grid.id(0, 0);
  s.goal = s.grid.id(c.rows - 1, c.cols - 2);
  s.energy = c.energy;
  s.refinement = mars_refinement();
  s.targets = mars_targets(s.refinement);
  s.environment_seed = derive_seed(seed, 1) & kSeedMask;
  s.planner.seed = static_cast<double>(derive_seed(seed, 2) & kSeedMask);

  Rng rng(derive_seed(seed, 0));
  const std::vector<double> p(s.targets.size(), 0.5);
  const std::vector<int> counts = draw_type_counts(p, c.targets, rng);
  // Fisher-Yates over the free cells other than start and goal; the first nu get the targets.
  std::vector<CellId> cells;
  for (CellId x = 0; x < s.grid.size(); ++x)
    if (x != s.start && x != s.goal) cells.push_back(x);
  for (std::size_t i = cells.size(); i > 1; --i) std::swap(cells[i - 1], cells[rng.below(i)]);
  std::size_t next = 0;
  for (std::size_t t = 0; t < counts.size(); ++t)
    for (int n = 0; n < counts[t]; ++n)
      s.cells.push_back({s.grid.cell(cells[next++]), s.targets[t].symbol, std::nullopt});
  return s;
}

}  // namespace eisp
