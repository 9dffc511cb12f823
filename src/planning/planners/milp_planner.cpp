// The coverage problem as a compact MILP on the sub-DAG reachable from the source (paper Eq. (4)):
// a unit flow source -> virtual sink t (a single path on a DAG), cell indicators y, assignments o.
#include "eisp/planning/planners/milp_planner.h"

#include <CbcEventHandler.hpp>
#include <CbcHeuristic.hpp>
#include <CbcHeuristicDiveCoefficient.hpp>
#include <CbcHeuristicFPump.hpp>
#include <CbcHeuristicLocal.hpp>
#include <CbcModel.hpp>
#include <ClpSimplex.hpp>
#include <CoinTypes.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <functional>
#include <optional>
#include <span>

#include "eisp/input_error.h"
#include "eisp/planning/planners/child_process.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Columns, and rows as (row, col, value) triplets; CBC minimises, so the objective is -J.
struct Formulation {
  std::vector<double> col_lb, col_ub, cost;
  std::vector<int> integer_cols;
  std::vector<int> trip_row, trip_col;
  std::vector<double> trip_val, row_lb, row_ub;

  int add_col(double ub, double c, bool integer) {
    const int j = static_cast<int>(cost.size());
    col_lb.push_back(0);
    col_ub.push_back(ub);
    cost.push_back(c);
    if (integer) integer_cols.push_back(j);
    return j;
  }
  int add_row(double lb, double ub) {
    row_lb.push_back(lb);
    row_ub.push_back(ub);
    return static_cast<int>(row_lb.size()) - 1;
  }
  void set(int row, int col, double v) {
    trip_row.push_back(row);
    trip_col.push_back(col);
    trip_val.push_back(v);
  }
  int cols() const { return static_cast<int>(cost.size()); }
  int rows() const { return static_cast<int>(row_lb.size()); }
};

// Where each part of the model lives, to read a solution back and to write a warm start.
struct Layout {
  std::vector<ProductNode> nodes;  // sub-DAG, topological order
  std::vector<int> local;          // product node -> index in nodes, or -1
  std::vector<int> first_edge;     // per local node: column of its first out-edge
  std::vector<int> sink_col;       // per local node: column of the edge to t, or -1
  std::vector<int> y_col;          // per cell: column of y_x, or -1 if not in the sub-DAG
  struct Assignment {
    CellId c, v;
    int col;
    double weight;
  };
  std::vector<Assignment> o;  // o_{c,v}
};

// True once `deadline` has passed, looked at every 1024 calls (model building watches the clock).
struct Watch {
  Clock::time_point deadline;
  int calls = 0;
  bool late = false;
  bool operator()() {
    if (!late && (++calls & 1023) == 0) late = Clock::now() > deadline;
    return late;
  }
};

void add_flow(const ProductDag& dag, Layout& lay, Formulation& f, Watch& late) {
  const int n = static_cast<int>(lay.nodes.size());
  for (int i = 0; i < n; ++i) {
    if (late()) return;
    lay.first_edge.push_back(f.cols());
    for (std::size_t k = 0; k < dag.successors(lay.nodes[i]).size(); ++k) f.add_col(1, 0, true);
    lay.sink_col.push_back(dag.is_goal(lay.nodes[i]) ? f.add_col(1, 0, true) : -1);
  }
  // Conservation: out - in = 1 at the source, 0 elsewhere; one unit enters t.
  std::vector<int> row(n);
  for (int i = 0; i < n; ++i) row[i] = f.add_row(i == 0 ? 1 : 0, i == 0 ? 1 : 0);
  const int sink_row = f.add_row(1, 1);
  for (int i = 0; i < n; ++i) {
    if (late()) return;
    const auto succ = dag.successors(lay.nodes[i]);
    for (std::size_t k = 0; k < succ.size(); ++k) {
      f.set(row[i], lay.first_edge[i] + static_cast<int>(k), 1);
      f.set(row[lay.local[succ[k]]], lay.first_edge[i] + static_cast<int>(k), -1);
    }
    if (lay.sink_col[i] >= 0) {
      f.set(row[i], lay.sink_col[i], 1);
      f.set(sink_row, lay.sink_col[i], 1);
    }
  }
}

// y_x <= sum of the outflow z_u over the nodes u of cell x.
void add_cells(const ProductDag& dag, int cells, Layout& lay, Formulation& f, Watch& late) {
  lay.y_col.assign(cells, -1);
  std::vector<int> y_row(cells, -1);
  for (std::size_t i = 0; i < lay.nodes.size(); ++i) {
    if (late()) return;
    const CellId x = dag.cell(lay.nodes[i]);
    if (lay.y_col[x] < 0) {
      lay.y_col[x] = f.add_col(1, 0, false);
      y_row[x] = f.add_row(-COIN_DBL_MAX, 0);
      f.set(y_row[x], lay.y_col[x], 1);
    }
    const int out_edges = static_cast<int>(dag.successors(lay.nodes[i]).size());
    for (int k = 0; k < out_edges; ++k) f.set(y_row[x], lay.first_edge[i] + k, -1);
    if (lay.sink_col[i] >= 0) f.set(y_row[x], lay.sink_col[i], -1);
  }
}

// o_{c,v} <= y_v and sum_v o_{c,v} <= 1, paying w(c,v) = lambda^|c-v| R(c).
void add_coverage(const Coverage& coverage, Layout& lay, Formulation& f, Watch& late) {
  std::vector<int> assign_row(coverage.cells(), -1);
  for (CellId v = 0; v < coverage.cells(); ++v) {
    if (lay.y_col[v] < 0) continue;
    if (late()) return;
    for (const CoverageTerm& t : coverage.seen_from(v)) {
      const int col = f.add_col(1, -t.weight, false);
      lay.o.push_back({t.cell, v, col, t.weight});
      const int link = f.add_row(-COIN_DBL_MAX, 0);
      f.set(link, col, 1);
      f.set(link, lay.y_col[v], -1);
      if (assign_row[t.cell] < 0) assign_row[t.cell] = f.add_row(-COIN_DBL_MAX, 1);
      f.set(assign_row[t.cell], col, 1);
    }
  }
}

// False for a model far too large for the time left, which is not started (measured: building
// takes about 0.2 us per node of the sub-DAG on the 2-vCPU VM of docs/benchmarks.md).
bool model_may_fit(const PlanRequest& request, Clock::time_point deadline) {
  constexpr double kSecondsPerNode = 0.2e-6;
  const double nodes = request.dag->node_count() - request.source;
  return Clock::now() +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(nodes * kSecondsPerNode)) <=
         deadline;
}

// The model, or none when `deadline` passed while it was being built.
std::optional<Layout> build_model(const PlanRequest& request, const Coverage& coverage, Formulation& f,
                                  Clock::time_point deadline) {
  const ProductDag& dag = *request.dag;
  Watch late{deadline};
  const double nodes = dag.node_count() - request.source;
  // Reserved up front (an upper bound), so that no vector's growth copies a large model at once.
  const double edges = static_cast<double>(dag.edge_count()) * nodes / dag.node_count();
  const auto cols = static_cast<std::size_t>(edges + nodes + request.grid->size() * 14.0);
  f.col_lb.reserve(cols), f.col_ub.reserve(cols), f.cost.reserve(cols), f.integer_cols.reserve(cols);
  const auto rows = static_cast<std::size_t>(nodes + 1 + request.grid->size() * 15.0);
  f.row_lb.reserve(rows), f.row_ub.reserve(rows);
  const auto trips = static_cast<std::size_t>(3 * edges + 2 * nodes + request.grid->size() * 40.0);
  f.trip_row.reserve(trips), f.trip_col.reserve(trips), f.trip_val.reserve(trips);
  Layout lay;
  lay.nodes = dag.reachable_from(request.source);
  if (Clock::now() > deadline) return {};
  lay.local.assign(dag.node_count(), -1);
  for (std::size_t i = 0; i < lay.nodes.size(); ++i) lay.local[lay.nodes[i]] = static_cast<int>(i);
  add_flow(dag, lay, f, late);
  if (!late.late) add_cells(dag, request.grid->size(), lay, f, late);
  if (!late.late) add_coverage(coverage, lay, f, late);
  if (late.late || Clock::now() > deadline) return {};
  return lay;
}

// The column values of a plan given as a product path, or nullopt if it is not a valid plan.
std::optional<std::vector<double>> plan_columns(const ProductDag& dag, const Layout& lay, int cols,
                                                std::span<const ProductNode> path) {
  if (path.empty() || path.front() != lay.nodes.front() || !dag.is_goal(path.back())) return {};
  std::vector<double> x(cols, 0.0);
  for (std::size_t p = 0; p < path.size(); ++p) {
    const int i = lay.local[path[p]];
    if (i < 0) return {};
    x[lay.y_col[dag.cell(path[p])]] = 1;
    if (p + 1 == path.size()) break;
    const auto succ = dag.successors(path[p]);
    const auto it = std::find(succ.begin(), succ.end(), path[p + 1]);
    if (it == succ.end()) return {};
    x[lay.first_edge[i] + static_cast<int>(it - succ.begin())] = 1;
  }
  x[lay.sink_col[lay.local[path.back()]]] = 1;
  // Each cell goes to its best visited viewpoint.
  std::vector<int> best(lay.y_col.size(), -1);
  for (std::size_t k = 0; k < lay.o.size(); ++k) {
    const auto& a = lay.o[k];
    if (x[lay.y_col[a.v]] > 0.5 && (best[a.c] < 0 || a.weight > lay.o[best[a.c]].weight))
      best[a.c] = static_cast<int>(k);
  }
  for (int k : best)
    if (k >= 0) x[lay.o[k].col] = 1;
  return x;
}

// The product path of a solution: follow the edges with value > 0.5 from the source.
std::vector<ProductNode> solution_path(const ProductDag& dag, const Layout& lay, const double* x) {
  std::vector<ProductNode> path{lay.nodes.front()};
  while (!dag.is_goal(path.back())) {
    const int i = lay.local[path.back()];
    const auto succ = dag.successors(path.back());
    ProductNode next = kNoNode;
    for (std::size_t k = 0; k < succ.size(); ++k)
      if (x[lay.first_edge[i] + static_cast<int>(k)] > 0.5) next = succ[k];
    if (next == kNoNode) return {};
    path.push_back(next);
  }
  return path;
}

struct CbcOutcome {
  std::vector<ProductNode> path;  // empty if CBC found no solution
  double bound = COIN_DBL_MAX;    // upper bound on J
  PlanStatus status = PlanStatus::optimal;
  std::int64_t nodes = 0;
};

void silence(OsiSolverInterface& solver) {
  solver.messageHandler()->setLogLevel(0);
  solver.setHintParam(OsiDoReducePrint, true, OsiHintTry);
  if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(&solver)) clp->getModelPtr()->setLogLevel(0);
}

void configure(CbcModel& model, const PlanRequest& request) {
  silence(*model.solver());
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  // Exact optimum (unless the request allows a gap): no gap, and no cutoff increment that would
  // prune ties within it.
  model.setAllowableGap(1e-9);
  model.setAllowableFractionGap(request.gap_tolerance);
  model.setAllowablePercentageGap(0);
  model.setCutoffIncrement(1e-7);
  model.setIntegerTolerance(1e-7);
  model.setUseElapsedTime(true);
  model.setMaximumNodes(static_cast<int>(std::min<std::int64_t>(request.node_limit, INT_MAX)));
  // Primal heuristics but no cut generators: on the paper's Table II instances root cuts cost
  // more than they prune, while the heuristics give the time-limited solves an incumbent.
  CbcRounding rounding(model);
  model.addHeuristic(&rounding);
  CbcHeuristicFPump pump(model);
  model.addHeuristic(&pump);
  CbcHeuristicDiveCoefficient dive(model);
  model.addHeuristic(&dive);
  CbcHeuristicLocal local(model);
  model.addHeuristic(&local);
}

// The root LP under the time left (CBC's own limit only starts with the tree search); true if
// it was solved to optimality.
bool solve_root_lp(CbcModel& model, double seconds_left) {
  if (seconds_left <= 0) return false;
  ClpSimplex* clp = dynamic_cast<OsiClpSolverInterface*>(model.solver())->getModelPtr();
  double saved = -1;
  clp->getDblParam(ClpMaxWallSeconds, saved);
  clp->setMaximumWallSeconds(seconds_left);
  // Clp's dual simplex directly: OsiClp's initialSolve may first run a presolve and crash
  // heuristics that do not look at the clock (a 30x30 root LP overran a 2 s limit by 40 s).
  clp->dual(0);
  clp->setMaximumWallSeconds(saved);
  return clp->status() == 0;  // what OsiClpSolverInterface::isProvenOptimal() tests
}

// The rows' triplets as Clp's column-ordered matrix, each column's rows in increasing order: a
// counting sort, where CoinPackedMatrix's triplet constructor sorts them (3.7 s of a 100x100
// world's 2 s step, 2026-12-20).
struct ColumnMatrix {
  std::vector<CoinBigIndex> start;
  std::vector<int> row;
  std::vector<double> value;
};

ColumnMatrix by_column(const Formulation& f) {
  ColumnMatrix m;
  m.start.assign(f.cols() + 1, 0);
  for (int c : f.trip_col) ++m.start[c + 1];
  for (int c = 0; c < f.cols(); ++c) m.start[c + 1] += m.start[c];
  m.row.resize(f.trip_col.size());
  m.value.resize(f.trip_col.size());
  std::vector<CoinBigIndex> next(m.start.begin(), m.start.end() - 1);
  for (std::size_t k = 0; k < f.trip_col.size(); ++k) {
    const CoinBigIndex at = next[f.trip_col[k]]++;
    m.row[at] = f.trip_row[k];
    m.value[at] = f.trip_val[k];
  }
  for (int c = 0; c < f.cols(); ++c)  // a handful of rows each: an insertion sort
    for (CoinBigIndex i = m.start[c] + 1; i < m.start[c + 1]; ++i)
      for (CoinBigIndex j = i; j > m.start[c] && m.row[j - 1] > m.row[j]; --j) {
        std::swap(m.row[j - 1], m.row[j]);
        std::swap(m.value[j - 1], m.value[j]);
      }
  return m;
}

// The child's messages: the model's size once built, CBC's progress, its outcome.
enum class Sent : std::uint8_t { size, progress, outcome };

// What a running solve has found so far: a plan (empty: none new) and an upper bound on J
// (COIN_DBL_MAX: none yet), for a caller that may have to stop it before it returns.
using Report = std::function<void(std::span<const ProductNode> path, double bound)>;

// Reports CBC's incumbent whenever it improves, and its bound at most every 100 ms, from the
// tree search's events.
class ProgressHandler final : public CbcEventHandler {
 public:
  ProgressHandler(const ProductDag& dag, const Layout& lay, const Report& report)
      : dag_(dag), lay_(lay), report_(report) {}
  CbcEventHandler* clone() const override { return new ProgressHandler(*this); }
  CbcAction event(CbcEvent which) override {
    if (which != node && which != solution && which != heuristicSolution) return noAction;
    const double incumbent = model_->getMinimizationObjValue();  // on -J; 1e50 without one
    const bool better = incumbent < sent_incumbent_ && model_->bestSolution();
    const auto now = Clock::now();
    if (!better && now - sent_at_ < std::chrono::milliseconds(100)) return noAction;
    // (The bound looks at every open node: not at every event.)
    const double lower = model_->getBestPossibleObjValue();
    const double bound = std::isfinite(lower) && std::abs(lower) < 1e40 ? -lower : COIN_DBL_MAX;
    std::vector<ProductNode> path;
    if (better) path = solution_path(dag_, lay_, model_->bestSolution());
    if (!path.empty() || bound < sent_bound_) report_(path, bound);
    if (!path.empty()) sent_incumbent_ = incumbent;
    sent_bound_ = std::min(sent_bound_, bound);
    sent_at_ = now;
    return noAction;
  }

 private:
  const ProductDag& dag_;
  const Layout& lay_;
  const Report& report_;
  double sent_incumbent_ = 1e40, sent_bound_ = COIN_DBL_MAX;
  Clock::time_point sent_at_{};
};

CbcOutcome run_cbc(const PlanRequest& request, const Formulation& f, const Layout& lay, Clock::time_point deadline,
                   const Report& report) {
  OsiClpSolverInterface solver;
  silence(solver);
  {
    const ColumnMatrix m = by_column(f);
    solver.loadProblem(f.cols(), f.rows(), m.start.data(), m.row.data(), m.value.data(), f.col_lb.data(),
                       f.col_ub.data(), f.cost.data(), f.row_lb.data(), f.row_ub.data());
  }
  solver.setInteger(f.integer_cols.data(), static_cast<int>(f.integer_cols.size()));
  CbcModel model(solver);
  configure(model, request);
  std::optional<std::vector<double>> warm;
  if (!request.warm_start.empty()) warm = plan_columns(*request.dag, lay, f.cols(), request.warm_start);

  CbcOutcome out;
  const auto seconds_left = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  // The warm start goes in after the root LP: as an incumbent it sets a cutoff, and an LP whose
  // optimum equals the warm start's value would then stop at that limit unproven.
  const bool lp_solved = solve_root_lp(model, seconds_left());
  if (lp_solved) report({}, -model.solver()->getObjValue());
  if (!lp_solved || seconds_left() <= 0) {
    // No time for the tree: the LP optimum (if reached) still bounds J; the warm start is the plan.
    if (lp_solved) out.bound = -model.solver()->getObjValue();
    if (warm) out.path.assign(request.warm_start.begin(), request.warm_start.end());
    out.status = PlanStatus::time_limit;
    return out;
  }
  // (CBC checks the warm start with an LP of its own: 4.7 s on a 100x100 world, so only for the tree.)
  if (warm) model.setBestSolution(warm->data(), f.cols(), COIN_DBL_MAX, true);
  const ProgressHandler progress(*request.dag, lay, report);
  model.passInEventHandler(&progress);
  model.setMaximumSeconds(seconds_left());
  model.branchAndBound();
  out.nodes = model.getNodeCount();
  if (model.bestSolution()) out.path = solution_path(*request.dag, lay, model.bestSolution());
  const double lower = model.getBestPossibleObjValue();  // on -J
  if (std::isfinite(lower) && std::abs(lower) < 1e40) out.bound = -lower;
  if (model.isProvenOptimal() && !out.path.empty() && request.gap_tolerance > 0) {
    // CBC ends once the gap is within the tolerance (relative to the incumbent or the bound), its
    // reported bound then possibly the incumbent's own: J^* <= J / (1 - tolerance) is what is proven.
    out.status = PlanStatus::within_gap;
    const double within = -model.getObjValue() / (1 - request.gap_tolerance);
    out.bound = out.bound < COIN_DBL_MAX ? std::max(out.bound, within) : within;
  } else if (model.isProvenOptimal() && !out.path.empty())
    out.status = PlanStatus::optimal;
  else if (model.isNodeLimitReached())
    out.status = PlanStatus::node_limit;
  else
    out.status = PlanStatus::time_limit;
  return out;
}

}  // namespace

PlanResult MilpPlanner::solve(const PlanRequest& request) {
  const auto start = Clock::now();
  // The horizon plans' completion (docs/design.md) is a rule, not constraints of this model.
  if (request.horizon > 0) throw horizon_refused(name());
  checked_gap_tolerance(request);
  const Coverage coverage(*request.grid, request.rewards, request.D, request.lambda);
  if (request.dag->is_goal(request.source)) {
    PlanResult result;
    result.path = {request.source};
    finish_result(request, coverage, result);
    result.solve_ms = ms_since(start);
    return result;
  }
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(request.time_limit_s));
  ChildResult child;  // none when the model cannot be built in time
  if (model_may_fit(request, deadline)) {
    // The model and CBC in a child process (docs/design.md 30), which sends the model's size once
    // built, the root LP's bound and each better incumbent, and then CBC's outcome. CBC's own limits end a little late:
    // the child has half the step's slack (5% of the limit) for that before it is killed.
    const auto kill_at = deadline + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(0.05 * request.time_limit_s));
    child = run_in_child(
        [&](const ChildPipe& pipe) {
          Formulation f;
          const std::optional<Layout> lay = build_model(request, coverage, f, deadline);
          const int binaries = static_cast<int>(f.integer_cols.size());
          pipe.send(milp_child::size_message(binaries, f.cols() - binaries, f.rows()));
          if (!lay) return;
          const Report report = [&](std::span<const ProductNode> path, double bound) {
            pipe.send(milp_child::progress_message(bound, path));
          };
          const CbcOutcome o = run_cbc(request, f, *lay, deadline, report);
          pipe.send(milp_child::outcome_message(o.status, o.bound, o.nodes, o.path));
        },
        kill_at);
  }
  PlanResult result = milp_child::result_of(request, coverage, child);
  result.child_cpu_ms = 1000 * child.cpu_seconds;
  result.solve_ms = ms_since(start);
  return result;
}

namespace milp_child {

namespace {
std::vector<std::byte> bytes_of(const MessageWriter& message) {
  const auto bytes = message.bytes();
  return {bytes.begin(), bytes.end()};
}
}  // namespace

std::vector<std::byte> size_message(int binaries, int continuous, int constraints) {
  return bytes_of(MessageWriter().put(Sent::size).put(binaries).put(continuous).put(constraints));
}

std::vector<std::byte> progress_message(double bound, std::span<const ProductNode> path) {
  return bytes_of(MessageWriter().put(Sent::progress).put(bound).put_all(path));
}

std::vector<std::byte> outcome_message(PlanStatus status, double bound, std::int64_t nodes,
                                       std::span<const ProductNode> path) {
  return bytes_of(MessageWriter().put(Sent::outcome).put(status).put(bound).put(nodes).put_all(path));
}

PlanResult result_of(const PlanRequest& request, const Coverage& coverage, const ChildResult& child) {
  PlanResult result;
  CbcOutcome out{{}, COIN_DBL_MAX, PlanStatus::time_limit, 0};
  // A child killed before its outcome leaves its last incumbent and best bound, if any.
  for (const auto& message : child.messages) {
    MessageReader m(message);
    switch (m.get<Sent>()) {
      case Sent::size:
        result.binaries = m.get<int>();
        result.continuous = m.get<int>();
        result.constraints = m.get<int>();
        break;
      case Sent::progress: {
        out.bound = std::min(out.bound, m.get<double>());
        auto path = m.get_all<ProductNode>();
        if (valid_plan(*request.dag, request.source, path)) out.path = std::move(path);
        break;
      }
      case Sent::outcome:
        out.status = m.get<PlanStatus>();
        out.bound = m.get<double>();
        out.nodes = m.get<std::int64_t>();
        out.path = m.get_all<ProductNode>();
        break;
    }
  }
  result.nodes_explored = out.nodes;
  result.bound = std::min(out.bound, coverage.trivial_bound());
  if (out.path.empty() && valid_plan(*request.dag, request.source, request.warm_start)) {
    result.path.assign(request.warm_start.begin(), request.warm_start.end());
    result.status = PlanStatus::time_limit;
  } else if (out.path.empty()) {
    result.path = least_energy_path(*request.dag, request.source);
    result.status = PlanStatus::fallback;
  } else {
    result.path = out.path;
    result.status = out.status;
  }
  finish_result(request, coverage, result);
  return result;
}

}  // namespace milp_child

}  // namespace eisp
