// Mid-mission F.I. (SPEC §3.6): depth-first branch and bound over service orders. A node is an
// order so far (its set, its last target, its motion energy); it is pruned when a node with the
// same set and last target was reached with no more motion energy (dominance, as in Held-Karp's
// table), or when a fractional-knapsack bound on the reward still to come cannot beat the best
// plan found.
#include "eisp/policies/full_information.h"

#include <algorithm>
#include <array>
#include <functional>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace eisp {

GoalAvoidingDistances::GoalAvoidingDistances(const Grid& grid, CellId goal)
    : grid_(&grid), goal_(goal), rows_(static_cast<std::size_t>(grid.size())) {}

const std::vector<int>& GoalAvoidingDistances::row(CellId from) const {
  std::vector<int>& dist = rows_[static_cast<std::size_t>(from)];
  if (!dist.empty()) return dist;
  dist.assign(static_cast<std::size_t>(grid_->size()), kUnreachable);
  using Item = std::pair<int, CellId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[static_cast<std::size_t>(from)] = 0;
  queue.push({0, from});
  CellId nb[4];
  while (!queue.empty()) {
    const auto [d, x] = queue.top();
    queue.pop();
    if (d != dist[static_cast<std::size_t>(x)] || x == goal_) continue;  // the goal is absorbing
    const int count = grid_->neighbors(x, nb);
    for (int k = 0; k < count; ++k) {
      const int nd = d + grid_->cost(nb[k]);
      if (nd < dist[static_cast<std::size_t>(nb[k])]) {
        dist[static_cast<std::size_t>(nb[k])] = nd;
        queue.push({nd, nb[k]});
      }
    }
  }
  return dist;
}

std::vector<CellId> GoalAvoidingDistances::walk(CellId from, CellId to) const {
  if ((*this)(from, to) >= kUnreachable) throw std::invalid_argument("GoalAvoidingDistances::walk: unreachable");
  std::vector<CellId> cells{from};
  CellId nb[4];
  for (CellId x = from; x != to;) {
    const int count = grid_->neighbors(x, nb);
    CellId next = kNoCell;
    for (int k = 0; k < count && next == kNoCell; ++k)
      if ((*this)(nb[k], to) < kUnreachable && grid_->cost(nb[k]) + (*this)(nb[k], to) == (*this)(x, to)) next = nb[k];
    cells.push_back(next);
    x = next;
  }
  return cells;
}

std::vector<FiTarget> remaining_targets(const Scenario& s, std::span<const SymbolId> ground,
                                        std::span<const std::uint8_t> serviced) {
  std::vector<FiTarget> out;
  for (CellId x = 0; x < s.grid.size(); ++x) {
    if (s.grid.blocked(x) || (!serviced.empty() && serviced[static_cast<std::size_t>(x)])) continue;
    const int ti = s.target_index(ground[static_cast<std::size_t>(x)]);
    if (ti >= 0)
      out.push_back(
          {x, s.targets[static_cast<std::size_t>(ti)].reward, s.targets[static_cast<std::size_t>(ti)].service_energy});
  }
  return out;
}

std::vector<SymbolId> ground_truths(const Environment& environment) {
  std::vector<SymbolId> ground(static_cast<std::size_t>(environment.size()), -1);
  for (CellId x = 0; x < environment.size(); ++x)
    if (!environment.chain(x).empty()) ground[static_cast<std::size_t>(x)] = environment.ground_truth(x);
  return ground;
}

namespace {

// The targets within reach as a small dense instance: targets 0..k-1, node k the robot's cell.
struct Instance {
  int k = 0;
  int energy = 0;
  std::vector<int> index;    // into the caller's targets
  std::vector<int> d;        // d[i * k + j]: node i to target j
  std::vector<int> to_goal;  // per node
  std::vector<double> reward;
  std::vector<int> service;
  std::vector<int> weight;      // service energy + least energy of any leg into the target
  std::vector<int> by_density;  // targets by reward / weight, highest first
  int dist(int i, int j) const { return d[static_cast<std::size_t>(i * k + j)]; }
};

Instance make_instance(const GoalAvoidingDistances& dist, CellId from, int energy, std::span<const FiTarget> targets) {
  Instance in;
  in.energy = energy;
  const CellId goal = dist.goal();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const long long need =
        static_cast<long long>(dist(from, targets[i].cell)) + targets[i].service_energy + dist(targets[i].cell, goal);
    if (need <= energy) in.index.push_back(static_cast<int>(i));
  }
  in.k = static_cast<int>(in.index.size());
  const int k = in.k;
  auto cell = [&](int node) { return node == k ? from : targets[static_cast<std::size_t>(in.index[node])].cell; };
  in.d.resize(static_cast<std::size_t>((k + 1) * k));
  in.to_goal.resize(static_cast<std::size_t>(k + 1));
  for (int i = 0; i <= k; ++i) {
    const auto& row = dist.row(cell(i));
    for (int j = 0; j < k; ++j) in.d[static_cast<std::size_t>(i * k + j)] = row[static_cast<std::size_t>(cell(j))];
    in.to_goal[static_cast<std::size_t>(i)] = row[static_cast<std::size_t>(goal)];
  }
  for (int j = 0; j < k; ++j) {
    const FiTarget& t = targets[static_cast<std::size_t>(in.index[j])];
    int entry = kUnreachable;
    for (int i = 0; i <= k; ++i)
      if (i != j) entry = std::min(entry, in.dist(i, j));
    in.reward.push_back(t.reward);
    in.service.push_back(t.service_energy);
    in.weight.push_back(t.service_energy + entry);
    in.by_density.push_back(j);
  }
  std::stable_sort(in.by_density.begin(), in.by_density.end(),
                   [&](int a, int b) { return in.reward[a] * in.weight[b] > in.reward[b] * in.weight[a]; });
  return in;
}

template <int W>
struct Mask {
  std::array<std::uint64_t, W> w{};
  bool test(int i) const { return (w[static_cast<std::size_t>(i >> 6)] >> (i & 63) & 1) != 0; }
  Mask with(int i) const {
    Mask m = *this;
    m.w[static_cast<std::size_t>(i >> 6)] |= std::uint64_t{1} << (i & 63);
    return m;
  }
  friend bool operator==(const Mask&, const Mask&) = default;
};

template <int W>
struct State {
  Mask<W> mask;
  int last = 0;
  friend bool operator==(const State&, const State&) = default;
};

template <int W>
struct StateHash {
  std::size_t operator()(const State<W>& s) const {
    std::uint64_t h = static_cast<std::uint64_t>(s.last) * 0x9E3779B97F4A7C15ULL;
    for (const std::uint64_t v : s.mask.w) h = (h ^ v) * 0xBF58476D1CE4E5B9ULL;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

template <int W>
class Search {
 public:
  Search(const Instance& in, Deadline deadline) : in_(in), deadline_(deadline), candidates_(in.k + 1) {}

  FiPlan run() {
    dfs(in_.k, Mask<W>{}, 0, 0, 0.0, 0);
    FiPlan plan;
    plan.feasible = true;
    plan.reward = best_reward_;
    plan.energy_used = best_energy_;
    for (const int j : best_order_) plan.order.push_back(in_.index[j]);
    plan.proven_optimal = !stopped_;
    plan.nodes = nodes_;
    return plan;
  }

 private:
  void dfs(int last, const Mask<W>& mask, int motion, int service, double reward, int depth) {
    if ((++nodes_ & 1023) == 0 && std::chrono::steady_clock::now() >= deadline_) stopped_ = true;
    if (stopped_) return;
    const int used = motion + service + in_.to_goal[static_cast<std::size_t>(last)];
    if (reward > best_reward_ + 1e-9 || (reward > best_reward_ - 1e-9 && used < best_energy_)) {
      best_reward_ = reward;
      best_energy_ = used;
      best_order_ = order_;
    }
    // Targets that still fit on their own after this one; no other can be added later either
    // (least energies obey the triangle inequality).
    std::vector<int>& cand = candidates_[static_cast<std::size_t>(depth)];
    cand.clear();
    int last_leg = kUnreachable;
    for (const int j : in_.by_density) {
      if (mask.test(j)) continue;
      const int after = motion + in_.dist(last, j) + service + in_.service[static_cast<std::size_t>(j)];
      if (after + in_.to_goal[static_cast<std::size_t>(j)] > in_.energy) continue;
      cand.push_back(j);
      last_leg = std::min(last_leg, in_.to_goal[static_cast<std::size_t>(j)]);
    }
    if (cand.empty() || bound(cand, in_.energy - motion - service - last_leg, reward) <= best_reward_ + 1e-9) return;
    for (const int j : cand) {
      const int m2 = motion + in_.dist(last, j);
      const State<W> next{mask.with(j), j};
      const auto [it, fresh] = memo_.try_emplace(next, m2);
      if (!fresh) {
        if (it->second <= m2) continue;
        it->second = m2;
      }
      order_.push_back(j);
      dfs(j, next.mask, m2, service + in_.service[static_cast<std::size_t>(j)],
          reward + in_.reward[static_cast<std::size_t>(j)], depth + 1);
      order_.pop_back();
      if (stopped_) return;
    }
  }

  // The reward still to come is at most a fractional knapsack over the candidates: each serviced
  // target needs its service energy and a leg into it (at least its weight's entry part), and the
  // walk's last leg to the goal at least `last_leg`, all within the energy left.
  double bound(const std::vector<int>& cand, int capacity, double reward) const {
    double ub = reward;
    for (const int j : cand) {  // in density order
      const int w = in_.weight[static_cast<std::size_t>(j)];
      if (w <= capacity) {
        ub += in_.reward[static_cast<std::size_t>(j)];
        capacity -= w;
      } else {
        if (capacity > 0) ub += in_.reward[static_cast<std::size_t>(j)] * capacity / w;
        break;
      }
    }
    return ub;
  }

  const Instance& in_;
  Deadline deadline_;
  std::vector<std::vector<int>> candidates_;  // per depth, reused
  std::unordered_map<State<W>, int, StateHash<W>> memo_;
  std::vector<int> order_;
  double best_reward_ = 0;
  int best_energy_ = kUnreachable;
  std::vector<int> best_order_;
  bool stopped_ = false;
  std::int64_t nodes_ = 0;
};

}  // namespace

FiPlan solve_full_information_from(const GoalAvoidingDistances& distances, CellId from, int energy,
                                   std::span<const FiTarget> targets, Deadline deadline) {
  if (distances(from, distances.goal()) > energy) {
    FiPlan none;
    none.feasible = false;
    return none;
  }
  const Instance in = make_instance(distances, from, energy, targets);
  if (in.k <= 64) return Search<1>(in, deadline).run();
  if (in.k <= 128) return Search<2>(in, deadline).run();
  if (in.k <= 256) return Search<4>(in, deadline).run();
  if (in.k <= 512) return Search<8>(in, deadline).run();
  throw std::invalid_argument("solve_full_information_from: " + std::to_string(in.k) +
                              " targets within reach; at most 512");
}

std::vector<CellId> plan_walk(const GoalAvoidingDistances& distances, CellId from, std::span<const FiTarget> targets,
                              const FiPlan& plan) {
  std::vector<CellId> cells{from};
  CellId here = from;
  auto append = [&](CellId to) {
    const auto leg = distances.walk(here, to);
    cells.insert(cells.end(), leg.begin() + 1, leg.end());
    here = to;
  };
  for (const int i : plan.order) append(targets[static_cast<std::size_t>(i)].cell);
  append(distances.goal());
  return cells;
}

}  // namespace eisp
