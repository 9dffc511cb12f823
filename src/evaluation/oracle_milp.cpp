// The F.I. problem (SPEC §3.6) as a MILP for CBC: a unit flow from (start, 0) on the product of
// cells with energy used so far, move arcs, service arcs and goal -> sink arcs. Energy strictly
// grows on every arc, so the product is acyclic and a unit flow is one walk. Cross-check only.
#include <CbcModel.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "eisp/evaluation/oracle.h"

namespace eisp {

namespace {

struct Model {
  std::vector<int> row, col;
  std::vector<double> val, cost, col_ub;
  int cols = 0;
  int add_arc(int from_row, int to_row, double reward) {
    row.push_back(from_row);
    col.push_back(cols);
    val.push_back(1.0);  // flows out of from
    if (to_row >= 0) {
      row.push_back(to_row);
      col.push_back(cols);
      val.push_back(-1.0);
    }
    cost.push_back(-reward);  // CBC minimises
    col_ub.push_back(1.0);
    return cols++;
  }
};

}  // namespace

double solve_full_information_milp(const Scenario& s, const Environment& env) {
  const Grid& grid = s.grid;
  const int E = s.energy;
  const auto from_start = grid.least_energy_from(s.start);
  const auto to_goal = grid.least_energy_to(s.goal);
  const int cells = grid.size();
  // Node (x, u) keeps a row only if some walk start -> (x, u) -> goal fits into E.
  std::vector<int> node_row(static_cast<std::size_t>(cells) * static_cast<std::size_t>(E + 1), -1);
  int rows = 0;
  auto keep = [&](CellId x, int u) {
    const auto i = static_cast<std::size_t>(x);
    return grid.free(x) && from_start[i] >= 0 && to_goal[i] >= 0 && u >= from_start[i] && u + to_goal[i] <= E;
  };
  for (int u = 0; u <= E; ++u)
    for (CellId x = 0; x < cells; ++x)
      if (keep(x, u))
        node_row[static_cast<std::size_t>(u) * static_cast<std::size_t>(cells) + static_cast<std::size_t>(x)] = rows++;
  auto row_of = [&](CellId x, int u) {
    return u > E
               ? -1
               : node_row[static_cast<std::size_t>(u) * static_cast<std::size_t>(cells) + static_cast<std::size_t>(x)];
  };

  Model m;
  std::vector<std::vector<int>> service_arcs(static_cast<std::size_t>(cells));
  CellId nb[4];
  for (int u = 0; u <= E; ++u) {
    for (CellId x = 0; x < cells; ++x) {
      const int r = row_of(x, u);
      if (r < 0) continue;
      const int t = s.target_index(env.ground_truth(x));
      if (t >= 0) {
        const auto& target = s.targets[static_cast<std::size_t>(t)];
        const int to = row_of(x, u + target.service_energy);
        if (to >= 0) service_arcs[static_cast<std::size_t>(x)].push_back(m.add_arc(r, to, target.reward));
      }
      if (x == s.goal) {
        m.add_arc(r, -1, 0.0);  // to the sink: the walk ends here
        continue;               // the goal is absorbing
      }
      const int count = grid.neighbors(x, nb);
      for (int k = 0; k < count; ++k) {
        const int to = row_of(nb[k], u + grid.cost(nb[k]));
        if (to >= 0) m.add_arc(r, to, 0.0);
      }
    }
  }
  // Flow balance: out - in = 1 at (start, 0), 0 elsewhere; then one row per target cell.
  std::vector<double> row_lb(static_cast<std::size_t>(rows), 0.0), row_ub(static_cast<std::size_t>(rows), 0.0);
  const int source = row_of(s.start, 0);
  if (source < 0) throw std::runtime_error("F.I. MILP: the goal cannot be reached within E");
  row_lb[static_cast<std::size_t>(source)] = row_ub[static_cast<std::size_t>(source)] = 1.0;
  for (const auto& arcs : service_arcs) {
    if (arcs.empty()) continue;
    for (const int c : arcs) {
      m.row.push_back(rows);
      m.col.push_back(c);
      m.val.push_back(1.0);
    }
    row_lb.push_back(0.0);
    row_ub.push_back(1.0);  // each target serviced at most once
    ++rows;
  }

  const CoinPackedMatrix matrix(true, m.row.data(), m.col.data(), m.val.data(),
                                static_cast<CoinBigIndex>(m.val.size()));
  std::vector<double> col_lb(static_cast<std::size_t>(m.cols), 0.0);
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.getModelPtr()->setLogLevel(0);
  solver.loadProblem(matrix, col_lb.data(), m.col_ub.data(), m.cost.data(), row_lb.data(), row_ub.data());
  std::vector<int> integer(static_cast<std::size_t>(m.cols));
  for (int c = 0; c < m.cols; ++c) integer[static_cast<std::size_t>(c)] = c;
  solver.setInteger(integer.data(), m.cols);
  CbcModel model(solver);
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.setAllowableGap(1e-9);
  model.setAllowableFractionGap(0);
  model.setAllowablePercentageGap(0);
  model.branchAndBound();
  if (!model.isProvenOptimal() || !model.bestSolution())
    throw std::runtime_error("F.I. MILP: CBC did not prove an optimum");
  return std::abs(model.getObjValue()) < 1e-12 ? 0.0 : -model.getObjValue();
}

}  // namespace eisp
