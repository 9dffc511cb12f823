// The bound tables of the bnb planner, built once per step: the terms seen from each
// cell, the split into high-reward and DP cells, the move gains and the DP bound to the goal.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <thread>

#include "eisp/planning/planners/bnb_planner.h"

namespace eisp::bnb_bound {

// A DP state's slot: the last moves of the path into the current cell, at most memory - 1 of
// them (the credits of a move are measured against the memory - 1 cells before its own: see
// bnb_bound.cpp). Slots 0-3: one move (N, E, S, W) behind; 4: none (the root); then the states
// with 2, 3, ... moves behind, numbered offset(L) + sum of move_i 4^i (move_0 the last one).
inline constexpr int kNoSlot = 4;
inline constexpr int kSlots = 5;  // memory 2 (the default): 0-3 and none
inline constexpr int slot_count(int memory) {
  int slots = 1, block = 1;
  for (int L = 1; L < memory; ++L) slots += (block *= 4);
  return slots;
}
// The first slot of the states with L >= 2 moves behind (those with 1 are 0-3).
inline constexpr int slot_offset(int L) {
  return L <= 1 ? 0 : slot_count(L);
}
// The memory whose slot count is `slots`.
inline constexpr int memory_of(int slots) {
  int memory = 1;
  while (slot_count(memory) < slots) ++memory;
  return memory;
}
// The number of moves behind a slot, and their code (sum of move_i 4^i).
inline constexpr int slot_moves(int s) {
  if (s == kNoSlot) return 0;
  if (s < kNoSlot) return 1;
  int L = 2;
  while (slot_offset(L + 1) <= s) ++L;
  return L;
}
inline constexpr int slot_code(int s) {
  return s < kNoSlot ? s : s == kNoSlot ? 0 : s - slot_offset(slot_moves(s));
}

// The slot after a move in direction m from a state in slot s (of `slots` slots).
inline constexpr int next_slot(int slots, int m, int s) {
  if (slots == kSlots || s == kNoSlot) return m;
  const int memory = memory_of(slots);
  const int L = std::min(slot_moves(s) + 1, memory - 1);
  int keep = 1;
  for (int i = 1; i < L; ++i) keep *= 4;
  const int code = (slot_code(s) * 4 + m) % (keep * 4);
  return L == 1 ? code : slot_offset(L) + code;
}

// The row and column steps of the moves 0-3 (N, E, S, W), as move_direction numbers them.
inline constexpr int kRowStep[4] = {-1, 0, 1, 0};
inline constexpr int kColStep[4] = {0, 1, 0, -1};

// Direction of the move y -> z between grid neighbours (N/S tested first: with one column,
// +-1 is a vertical move).
inline int move_direction(CellId y, CellId z, int cols) {
  const CellId dz = z - y;
  if (dz == -cols) return 0;
  if (dz == cols) return 2;
  return dz == 1 ? 1 : 3;
}

using Clock = std::chrono::steady_clock;

// Fills every table of `t` but the search's own (count, nearest, current are reset), with the
// Lagrange multipliers at their start (1 on the levels the root has reached, 0 elsewhere). The
// DP runs on t.threads threads when the DAG is large. Returns false, the tables unusable, when
// `deadline` passed before they were done.
bool build(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline = Clock::time_point::max());

// On a thread of its own, when the tables have more than one thread and the memory-4 credit
// lists are not kept from an earlier step (they depend on the grid and D only) and would fit in
// max_mb: builds those lists, then the memory-4 DP and move gain tables (their pages touched),
// for lengthen_memory to find done. The caller goes on at memory 2, which reads none of them,
// and joins the thread (or lets it end) before lengthen_memory; a stop request (the jthread's
// destructor) ends it early, the lists left unbuilt. Returns the thread, or none when there is
// nothing to build.
std::jthread prepare_long_memory(const PlanRequest& request, BnbPlanner::Tables& t, double max_mb,
                                 Clock::time_point deadline = Clock::time_point::max());

// Moves the tables (at memory 2) to credits with a memory of 4, the multipliers kept (the bound
// can only go down). False, the tables left at memory 2, when the DP table would take more than
// `max_mb` or the switch would not leave time for a few DP solves before `deadline`.
bool lengthen_memory(const PlanRequest& request, BnbPlanner::Tables& t, double max_mb,
                     Clock::time_point deadline = Clock::time_point::max());

// Whether a DP of `slots` slots per node runs on t.threads threads (on a large DAG) or on one.
bool parallel_dp(const PlanRequest& request, const BnbPlanner::Tables& t, int slots);

// The memory-4 descent on a thread of its own, beside a search that goes on with `t`'s tables
// at memory 2 (which it reads, and which the descent must not change): lend_descent gives
// `descent` what lengthen_memory and tighten read (copies of the multipliers, the root's view,
// the memory-2 DP time and the deflection; the credit lists and the memory-4 buffers themselves, which the search
// does not read), to run at one thread. take_descent then gives them back, and, when `lengthened`
// (the descent's lengthen_memory returned true), moves the descent's memory-4 bound into `t`.
void lend_descent(const PlanRequest& request, BnbPlanner::Tables& t, BnbPlanner::Tables& descent);
void take_descent(BnbPlanner::Tables& t, BnbPlanner::Tables& descent, bool lengthened);

// Rebuilds the tables that depend on the multipliers nu (after they changed); false (the DP's
// table unusable) when `deadline` passed first.
bool rebuild(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline = Clock::time_point::max());

// The descent's trial tables (Tables::trial_gain, trial_to_go) for the multipliers nu: the move
// gains and the DP as rebuild makes them, in floats summed and rounded upward, so that each value
// is at least the search's table's for the same multipliers (a bound still, a little looser).
// tighten solves its trial multipliers there when the DP has kTrialStates states or more, and
// only the best in the search's tables. Returns root_bound of the trial tables.
inline constexpr std::int64_t kTrialStates = 1 << 16;
double rebuild_trial(const PlanRequest& request, BnbPlanner::Tables& t);

// The bound on what the DP's (ordinary) cells can add to the root's coverage:
// the unreached levels' Lagrange shares + the DP's best sum of credits to a goal node.
double root_bound(const PlanRequest& request, const BnbPlanner::Tables& t);

// Lowers root_bound by subgradient steps on the multipliers, towards `target` (a value it cannot
// go below: the best plan's gain over the root's coverage), at most `iterations` DP solves and
// none started unless it (and, at the end, restoring the best multipliers) is expected to end
// before `deadline` (from the time the DP took so far). Each solve's best plan (a valid plan of the DAG) goes to
// `on_plan`, which returns the target then known (e.g. raised by that plan). Leaves the tables
// at the best multipliers found and returns their root_bound. `start`, when it holds a value per
// level (the last step's multipliers), is where the descent begins on the levels not fixed.
// `first_theta` is the first Polyak step factor: measured on the 10x10..20x20 first steps at
// spare energy 16..30, a large first step from the start multipliers (the target is the
// incumbent's, often well below the optimum), 1 when the descent goes on from multipliers near
// their best (after lengthen_memory). `restore_by`, when later than `deadline` (the descent's
// share of a step, not the step's end), is when the restoring must end instead. With
// t.deflection > 0 the steps follow a deflected subgradient (BnbPlanner::Settings::descent_deflection).
double tighten(const PlanRequest& request, BnbPlanner::Tables& t, double target, int iterations,
               std::chrono::steady_clock::time_point deadline,
               const std::function<double(std::span<const ProductNode>)>& on_plan, std::span<const double> start = {},
               double first_theta = 4.0,
               std::chrono::steady_clock::time_point restore_by = std::chrono::steady_clock::time_point::min());

}  // namespace eisp::bnb_bound
