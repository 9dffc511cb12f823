// F.I. baseline (SPEC §3.6): Held-Karp over (serviced set, last serviced target) on pairwise
// least-energy distances; exact because any walk servicing S in some order costs at least the
// sum of the least energies between consecutive waypoints, and that sum is achievable.
#include "eisp/evaluation/oracle.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "eisp/input_error.h"

namespace eisp {

namespace {

constexpr int kInf = std::numeric_limits<int>::max() / 4;

// Least motion energy from `source` to every cell, with entering costs. The goal is absorbing
// (SPEC §3.2: a mission ends on arrival), so walks may end at it but never pass through it.
struct ShortestPaths {
  std::vector<int> dist;
  std::vector<CellId> pred;
};

ShortestPaths goal_avoiding_dijkstra(const Grid& grid, CellId source, CellId goal) {
  const auto n = static_cast<std::size_t>(grid.size());
  ShortestPaths sp{std::vector<int>(n, kInf), std::vector<CellId>(n, kNoCell)};
  using Item = std::pair<int, CellId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  sp.dist[static_cast<std::size_t>(source)] = 0;
  queue.push({0, source});
  CellId nb[4];
  while (!queue.empty()) {
    const auto [d, x] = queue.top();
    queue.pop();
    if (d != sp.dist[static_cast<std::size_t>(x)] || x == goal) continue;
    const int count = grid.neighbors(x, nb);
    for (int k = 0; k < count; ++k) {
      const auto y = static_cast<std::size_t>(nb[k]);
      const int nd = d + grid.cost(nb[k]);
      if (nd < sp.dist[y]) {
        sp.dist[y] = nd;
        sp.pred[y] = x;
        queue.push({nd, nb[k]});
      }
    }
  }
  return sp;
}

// Appends the cells after `from` up to `to` of the least-energy walk in `sp` (rooted at from).
void append_walk(const ShortestPaths& sp, CellId from, CellId to, std::vector<CellId>& path) {
  std::vector<CellId> back;
  for (CellId x = to; x != from; x = sp.pred[static_cast<std::size_t>(x)]) back.push_back(x);
  path.insert(path.end(), back.rbegin(), back.rend());
}

}  // namespace

std::vector<CellId> target_cells(const Scenario& s, const Environment& env) {
  std::vector<CellId> cells;
  for (CellId x = 0; x < s.grid.size(); ++x)
    if (s.grid.free(x) && s.target_index(env.ground_truth(x)) >= 0) cells.push_back(x);
  return cells;
}

OracleResult solve_full_information(const Scenario& s, const Environment& env) {
  OracleResult result;
  const Grid& grid = s.grid;
  const ShortestPaths from_start = goal_avoiding_dijkstra(grid, s.start, s.goal);
  const int e_goal = from_start.dist[static_cast<std::size_t>(s.goal)];
  if (e_goal >= kInf) throw InputError("goal", "cannot be reached from the start");
  if (s.energy < e_goal)
    throw InputError("energy",
                     std::to_string(s.energy) + " is below the least energy to the goal, " + std::to_string(e_goal));

  // Keep the targets that fit into E on their own: the others are in no feasible plan.
  const std::vector<CellId> present = target_cells(s, env);
  result.targets_present = static_cast<int>(present.size());
  std::vector<CellId> cell;
  std::vector<int> type;
  std::vector<ShortestPaths> from;
  for (const CellId x : present) {
    const int t = s.target_index(env.ground_truth(x));
    ShortestPaths sp = goal_avoiding_dijkstra(grid, x, s.goal);
    const long long need = static_cast<long long>(from_start.dist[static_cast<std::size_t>(x)]) +
                           s.targets[static_cast<std::size_t>(t)].service_energy +
                           sp.dist[static_cast<std::size_t>(s.goal)];
    if (need > s.energy) continue;
    cell.push_back(x);
    type.push_back(t);
    from.push_back(std::move(sp));
  }
  const int k = static_cast<int>(cell.size());
  result.targets_reachable = k;
  if (k > kOracleMaxTargets)
    throw InputError("environment", std::to_string(k) +
                                        " targets are reachable within E; the exact F.I. planner handles at most " +
                                        std::to_string(kOracleMaxTargets));

  auto dist = [&](int i, int j) {
    return from[static_cast<std::size_t>(i)].dist[static_cast<std::size_t>(cell[static_cast<std::size_t>(j)])];
  };
  auto to_goal = [&](int i) { return from[static_cast<std::size_t>(i)].dist[static_cast<std::size_t>(s.goal)]; };
  auto service = [&](int i) {
    return s.targets[static_cast<std::size_t>(type[static_cast<std::size_t>(i)])].service_energy;
  };
  auto reward = [&](int i) { return s.targets[static_cast<std::size_t>(type[static_cast<std::size_t>(i)])].reward; };

  // dp[mask * k + j]: least motion energy of a walk from the start that services the targets of
  // mask, the last one j. Entries that leave no energy for the services are pruned to kInf.
  const std::size_t masks = std::size_t{1} << k;
  std::vector<int> dp(masks * static_cast<std::size_t>(k), kInf);
  std::vector<int> mask_service(masks, 0);
  std::vector<double> mask_reward(masks, 0.0);
  for (std::size_t m = 1; m < masks; ++m) {
    const int low = std::countr_zero(m);
    mask_service[m] = mask_service[m & (m - 1)] + service(low);
    mask_reward[m] = mask_reward[m & (m - 1)] + reward(low);
  }
  auto at = [&](std::size_t m, int j) -> int& {
    return dp[m * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)];
  };
  for (int j = 0; j < k; ++j)
    if (from_start.dist[static_cast<std::size_t>(cell[static_cast<std::size_t>(j)])] + service(j) <= s.energy)
      at(std::size_t{1} << j, j) = from_start.dist[static_cast<std::size_t>(cell[static_cast<std::size_t>(j)])];
  for (std::size_t m = 1; m < masks; ++m) {
    for (int j = 0; j < k; ++j) {
      const int here = at(m, j);
      if (here >= kInf) continue;
      for (int i = 0; i < k; ++i) {
        if (m >> i & 1) continue;
        const std::size_t next = m | (std::size_t{1} << i);
        const int d = dist(j, i);
        if (d >= kInf || here + d + mask_service[next] > s.energy) continue;
        at(next, i) = std::min(at(next, i), here + d);
      }
    }
  }

  // Best set: most reward, then least energy, then the lowest mask (deterministic).
  std::size_t best_mask = 0;
  int best_last = -1;
  int best_motion = e_goal;
  for (std::size_t m = 1; m < masks; ++m) {
    for (int j = 0; j < k; ++j) {
      if (at(m, j) >= kInf || to_goal(j) >= kInf) continue;
      const int motion = at(m, j) + to_goal(j);
      if (motion + mask_service[m] > s.energy) continue;
      const double gain = mask_reward[m] - mask_reward[best_mask];
      const bool more = gain > 1e-9;
      const bool same = gain >= -1e-9 && !more;
      if (more || (same && motion + mask_service[m] < best_motion + mask_service[best_mask])) {
        best_mask = m;
        best_last = j;
        best_motion = motion;
      }
    }
  }

  // Walk back through the DP to recover the service order.
  std::vector<int> order;
  for (std::size_t m = best_mask; m != 0;) {
    order.push_back(best_last);
    const std::size_t prev = m & ~(std::size_t{1} << best_last);
    if (prev == 0) break;
    int pick = -1;
    for (int i = 0; i < k && pick < 0; ++i)
      if ((prev >> i & 1) && at(prev, i) < kInf && dist(i, best_last) < kInf &&
          at(prev, i) + dist(i, best_last) == at(m, best_last))
        pick = i;
    m = prev;
    best_last = pick;
  }
  std::reverse(order.begin(), order.end());

  result.path.push_back(s.start);
  CellId here = s.start;
  const ShortestPaths* sp = &from_start;
  for (const int i : order) {
    append_walk(*sp, here, cell[static_cast<std::size_t>(i)], result.path);
    here = cell[static_cast<std::size_t>(i)];
    sp = &from[static_cast<std::size_t>(i)];
    result.serviced.push_back({here, type[static_cast<std::size_t>(i)], static_cast<int>(result.path.size()) - 1});
  }
  append_walk(*sp, here, s.goal, result.path);
  result.reward = mask_reward[best_mask];
  result.motion_energy = best_motion;
  result.service_energy = mask_service[best_mask];
  return result;
}

}  // namespace eisp
