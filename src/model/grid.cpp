#include "eisp/model/grid.h"

#include <cstdlib>
#include <functional>
#include <queue>
#include <stdexcept>
#include <utility>

namespace eisp {

Grid::Grid(int rows, int cols, std::vector<std::uint8_t> blocked, std::vector<int> cost)
    : rows_(rows), cols_(cols), blocked_(std::move(blocked)), cost_(std::move(cost)) {
  if (rows <= 0 || cols <= 0) throw std::invalid_argument("grid: rows and cols must be positive");
  const auto n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (blocked_.empty()) blocked_.assign(n, 0);
  if (cost_.empty()) cost_.assign(n, 1);
  if (blocked_.size() != n || cost_.size() != n)
    throw std::invalid_argument("grid: blocked/cost arrays must have rows * cols entries");
  for (std::size_t i = 0; i < n; ++i) {
    if (blocked_[i] == 0) {
      ++free_count_;
      if (cost_[i] < 1) throw std::invalid_argument("grid: entering costs must be >= 1");
    }
  }
}

int Grid::manhattan(CellId a, CellId b) const {
  return std::abs(a / cols_ - b / cols_) + std::abs(a % cols_ - b % cols_);
}

int Grid::neighbors(CellId x, CellId out[4]) const {
  static constexpr int kDr[4] = {-1, 0, 1, 0};
  static constexpr int kDc[4] = {0, 1, 0, -1};
  const int r = x / cols_;
  const int c = x % cols_;
  int n = 0;
  for (int k = 0; k < 4; ++k) {
    const int nr = r + kDr[k];
    const int nc = c + kDc[k];
    if (!inside(nr, nc)) continue;
    const CellId y = id(nr, nc);
    if (free(y)) out[n++] = y;
  }
  return n;
}

namespace {

// Dijkstra where the weight of the step a -> b is edge_cost(a, b).
template <class EdgeCost>
std::vector<int> dijkstra(const Grid& g, CellId source, EdgeCost edge_cost) {
  std::vector<int> dist(static_cast<std::size_t>(g.size()), -1);
  if (g.blocked(source)) return dist;
  using Item = std::pair<int, CellId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[source] = 0;
  queue.push({0, source});
  CellId nb[4];
  while (!queue.empty()) {
    auto [d, x] = queue.top();
    queue.pop();
    if (d != dist[x]) continue;
    const int n = g.neighbors(x, nb);
    for (int k = 0; k < n; ++k) {
      const int nd = d + edge_cost(x, nb[k]);
      if (dist[nb[k]] < 0 || nd < dist[nb[k]]) {
        dist[nb[k]] = nd;
        queue.push({nd, nb[k]});
      }
    }
  }
  return dist;
}

}  // namespace

std::vector<int> Grid::least_energy_to(CellId goal) const {
  // Walking backwards from the goal: the step y -> x of the reversed walk is the move x -> y,
  // which costs cost(y).
  return dijkstra(*this, goal, [this](CellId y, CellId) { return cost(y); });
}

std::vector<int> Grid::least_energy_from(CellId start) const {
  return dijkstra(*this, start, [this](CellId, CellId x) { return cost(x); });
}

}  // namespace eisp
