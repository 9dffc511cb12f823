// Exact depth-first branch and bound over plans of the sub-DAG (issue 3): the default backend.
// Exact incremental coverage per move, and an additive bound solved once per step by a DP.
#pragma once

#include <cstdint>
#include <vector>

#include "eisp/planner.h"
#include "eisp/planners/bnb_seen_table.h"

namespace eisp {

class BnbPlanner final : public Planner {
 public:
  std::string_view name() const override { return "bnb"; }
  // Honours the time and node limits; the result's bound is proven (>= objective) whatever the
  // status. The warm start, when it is a valid plan, is the first incumbent.
  PlanResult solve(const PlanRequest& request) override;

  // The tables below are kept between steps so that a mission's solves reuse their memory.
  struct Tables {
    int D = 0;
    int cols = 0;
    std::vector<std::int32_t> term_first;  // per cell v: offsets into term_cell / term_dist
    std::vector<std::int32_t> term_cell;   // cells c with R(c) > 0 seen from v
    std::vector<std::int8_t> term_dist;    // |c - v|_1
    std::vector<double> term_weight;       // lambda^|c - v|_1 R(c)
    std::vector<double> weight;            // [c * (D + 1) + d] = lambda^d R(c)
    std::vector<std::int32_t> count;       // [c * (D + 1) + d] = path cells at distance d of c
    std::vector<std::int8_t> nearest;      // per cell: least d with count > 0, D + 1 if none
    std::vector<double> current;           // per cell: weight at distance nearest (0 if none)
    std::vector<double> move_gain;         // [z * 20 + m * 5 + s]: bound on the gain of a move, below
    std::vector<double> to_go;             // [node * 5 + s]: DP bound on the gain still to come
    // The few high-reward cells are bounded by what is left of them (capacity) rather than by
    // the DP, which could collect them again after every loop.
    std::vector<std::int32_t> high_index;  // per cell: index in high_cells, or -1 (DP cells)
    std::vector<std::int32_t> high_cells;
    std::vector<std::int32_t> high_need;  // [(x * high_cells + h) * (D + 1) + d]: energy needed
                                          // from x to see high cell h within distance d
    std::vector<std::uint8_t> near_high;  // per cell v: some high cell is seen from v
    // Finished search states (cell, set of plan cells) with their energy: a state reached again
    // with no more energy cannot do better (its completions are the finished one's).
    BnbSeenTable seen;
    std::vector<std::uint64_t> path_set;  // bitset of the cells on the current path
    std::vector<std::uint64_t> cell_key;  // Zobrist keys: [2 x]: x in the set, [2 x + 1]: at x
    std::vector<std::int32_t> visits;     // per cell: times on the current path
  };

 private:
  Tables tables_;
};

}  // namespace eisp
