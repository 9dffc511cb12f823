// The robot's workspace: a rows x cols grid with blocked cells and entering costs (SPEC §2).
#pragma once

#include <cstdint>
#include <vector>

namespace eisp {

// A cell is a flat index row * cols + col; -1 means "no cell".
using CellId = std::int32_t;
inline constexpr CellId kNoCell = -1;

struct Cell {
  int row = 0;
  int col = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

class Grid {
 public:
  Grid() = default;
  // blocked and cost are row-major, rows * cols long (empty means none blocked / all cost 1).
  Grid(int rows, int cols, std::vector<std::uint8_t> blocked = {}, std::vector<int> cost = {});

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int size() const { return rows_ * cols_; }
  int free_count() const { return free_count_; }

  CellId id(int row, int col) const { return row * cols_ + col; }
  CellId id(Cell c) const { return id(c.row, c.col); }
  Cell cell(CellId x) const { return {x / cols_, x % cols_}; }
  bool inside(int row, int col) const { return row >= 0 && row < rows_ && col >= 0 && col < cols_; }
  bool blocked(CellId x) const { return blocked_[x] != 0; }
  bool free(CellId x) const { return blocked_[x] == 0; }
  // Energy of moving into x: w(x', x) = cost[x] (SPEC §2).
  int cost(CellId x) const { return cost_[x]; }
  int manhattan(CellId a, CellId b) const;

  // Free 4-neighbours of x, in the order N, E, S, W.
  int neighbors(CellId x, CellId out[4]) const;

  // Least motion energy from every cell to `goal` (Dijkstra; -1 where unreachable or blocked).
  std::vector<int> least_energy_to(CellId goal) const;
  // Least motion energy from `start` to every cell (-1 where unreachable or blocked).
  std::vector<int> least_energy_from(CellId start) const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  int free_count_ = 0;
  std::vector<std::uint8_t> blocked_;
  std::vector<int> cost_;
};

}  // namespace eisp
