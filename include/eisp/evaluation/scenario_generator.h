// Random scenarios of the regret evaluation (SPEC §4 "Regret table", paper Sec. V-B): the Mars
// refinement and targets, per-type counts Geometric(0.5) conditioned on their total, locations
// from a seeded shuffle of the free cells other than start and goal.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "eisp/model/scenario.h"
#include "eisp/rng.h"

namespace eisp {

// One case of the evaluation: an n x m grid, start [0, 0], goal [rows-1, cols-2], budget E and
// nu targets present.
struct GeneratorCase {
  int rows = 0;
  int cols = 0;
  int energy = 0;
  int targets = 0;
  friend bool operator==(const GeneratorCase&, const GeneratorCase&) = default;
};

// Seeds stay below 2^53 so they survive JSON readers that use doubles (and PlannerOptions::seed).
inline constexpr std::uint64_t kSeedMask = (std::uint64_t{1} << 53) - 1;

// The refinement of SPEC §4's table (our reconstruction of the paper's figure), D = 2.
Refinement mars_refinement();
// Biomarker (r 6, e 2) and Fossil (r 8, e 3), in name order, resolved in `refinement`.
std::vector<Target> mars_targets(const Refinement& refinement);

// Per-type counts from independent Geometric(p[i]) conditioned on summing to `total`, drawn
// exactly: every composition of `total` weighted by the product of the pmfs.
std::vector<int> draw_type_counts(std::span<const double> p, int total, Rng& rng);

// The scenario of `c` for `seed`: counts and locations from stream 0 of the seed, the environment
// seed and the planner seed derived from streams 1 and 2. Throws InputError naming the field
// ("rows", "cols", "energy", "targets") when the case cannot be built.
Scenario generate_scenario(const GeneratorCase& c, std::uint64_t seed);

// The seed of scenario `index` of case `case_index` in an evaluation with base seed `seed`.
std::uint64_t scenario_seed(std::uint64_t seed, int case_index, int index);

}  // namespace eisp
