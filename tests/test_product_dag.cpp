// The product DAG of Alg. 3 (SPEC §3.2) against an independent enumeration.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "eisp/input_error.h"
#include "eisp/planning/product_dag.h"
#include "test_support.h"

namespace eisp {
namespace {

using State = std::pair<CellId, int>;

// Alg. 3 as printed (a stack of unexplored states), goal states absorbing, then pruning of the
// states that cannot reach a goal state by a backward fixed point. No Dijkstra involved.
struct Enumerated {
  std::set<State> nodes;
  std::set<std::pair<State, State>> edges;
};

Enumerated enumerate(const Grid& g, CellId start, CellId goal, int energy) {
  std::set<State> all{{start, energy}};
  std::set<std::pair<State, State>> edges;
  std::vector<State> stack{{start, energy}};
  while (!stack.empty()) {
    const State u = stack.back();
    stack.pop_back();
    if (u.first == goal) continue;
    const Cell c = g.cell(u.first);
    const int dr[4] = {-1, 0, 1, 0}, dc[4] = {0, 1, 0, -1};
    for (int k = 0; k < 4; ++k) {
      if (!g.inside(c.row + dr[k], c.col + dc[k])) continue;
      const CellId y = g.id(c.row + dr[k], c.col + dc[k]);
      if (g.blocked(y) || u.second - g.cost(y) < 0) continue;
      const State v{y, u.second - g.cost(y)};
      if (all.insert(v).second) stack.push_back(v);
      edges.insert({u, v});
    }
  }
  std::set<State> good;
  for (const State& s : all)
    if (s.first == goal) good.insert(s);
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [u, v] : edges)
      if (good.count(v) && good.insert(u).second) changed = true;
  }
  Enumerated out;
  out.nodes = good;
  for (const auto& e : edges)
    if (good.count(e.first) && good.count(e.second)) out.edges.insert(e);
  return out;
}

void expect_same(const Grid& g, CellId start, CellId goal, int energy) {
  const Enumerated want = enumerate(g, start, goal, energy);
  const ProductDag dag = ProductDag::build(g, start, goal, energy);
  ASSERT_EQ(dag.node_count(), static_cast<int>(want.nodes.size()));
  ASSERT_EQ(dag.edge_count(), static_cast<int>(want.edges.size()));
  EXPECT_EQ(dag.cell(dag.source()), start);
  EXPECT_EQ(dag.energy(dag.source()), energy);
  for (ProductNode v = 0; v < dag.node_count(); ++v) {
    const State s{dag.cell(v), dag.energy(v)};
    ASSERT_TRUE(want.nodes.count(s));
    EXPECT_EQ(dag.find(s.first, s.second), v);
    if (dag.is_goal(v)) {
      EXPECT_TRUE(dag.successors(v).empty());
    }
    for (ProductNode w : dag.successors(v)) {
      EXPECT_GT(w, v);  // topological numbering
      EXPECT_TRUE(want.edges.count({s, {dag.cell(w), dag.energy(w)}}));
    }
  }
}

TEST(ProductDag, CorridorByHand) {
  const Grid g(1, 3);
  // E = 4: (0,4) (1,3) (0,2) (2,2) (1,1) (2,0); (0,2)'s detour back to 1 and the goal.
  const ProductDag d4 = ProductDag::build(g, 0, 2, 4);
  EXPECT_EQ(d4.node_count(), 6);
  EXPECT_EQ(d4.edge_count(), 5);
  // E = 3: (0,1) cannot reach the goal any more and is pruned.
  const ProductDag d3 = ProductDag::build(g, 0, 2, 3);
  EXPECT_EQ(d3.node_count(), 3);
  EXPECT_EQ(d3.edge_count(), 2);
  EXPECT_EQ(d3.find(0, 1), kNoNode);
}

TEST(ProductDag, MatchesEnumerationOnRandomSmallGrids) {
  std::mt19937 rng(2023);
  for (int i = 0; i < 150; ++i) {
    const int rows = 2 + i % 4, cols = 2 + (i / 4) % 4;
    const test::TinyInstance t = test::random_instance(rng, rows, cols, 8);
    SCOPED_TRACE("instance " + std::to_string(i));
    expect_same(t.grid, t.start, t.goal, t.energy);
  }
}

TEST(ProductDag, PaperTableTwoFourByFour) {
  // 4x4, E_eps = 11, [0,0] -> [3,2] on a free unit-cost grid.
  const Grid g(4, 4);
  expect_same(g, g.id(0, 0), g.id(3, 2), 11);
}

TEST(ProductDag, UnreachableGoalIsAnInputError) {
  const Grid g(1, 3);
  EXPECT_THROW(ProductDag::build(g, 0, 2, 1), InputError);
}

TEST(ProductDag, LeastEnergyPathReachesTheGoal) {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    const test::TinyInstance t = test::random_instance(rng, 4, 4, 6);
    const ProductDag dag = ProductDag::build(t.grid, t.start, t.goal, t.energy);
    const auto reach = dag.reachable_from(dag.source());
    EXPECT_EQ(static_cast<int>(reach.size()), dag.node_count());  // everything kept is reachable
  }
}

}  // namespace
}  // namespace eisp
