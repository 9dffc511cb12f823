// The tracking model on a 5x5 grid: knowledge after each step of a short walk (SPEC §2).
#include <gtest/gtest.h>

#include <cstdlib>

#include "eisp/model/environment.h"
#include "eisp/model/tracking_model.h"
#include "eisp/world/sensor.h"
#include "test_support.h"

namespace eisp {
namespace {

Scenario five_by_five() {
  Scenario s = test::mars();
  s.grid = Grid(5, 5);
  s.start = s.grid.id(0, 0);
  s.goal = s.grid.id(4, 4);
  s.energy = 12;
  s.cells = {
      {{2, 3}, std::nullopt, std::vector<std::string>{"Rock", "Sedimentary", "Fossil"}},
      {{1, 1}, std::nullopt, std::vector<std::string>{"Soil", "Dry_Soil", "No_Sample"}},
      {{0, 4}, std::nullopt, std::vector<std::string>{"Flat", "No_Sample", "No_Sample"}},
      {{3, 1}, "Biomarker", std::nullopt},
  };
  return s;
}

TEST(TrackingModel, WalkOnFiveByFive) {
  const Scenario s = five_by_five();
  const Environment env = Environment::realise(s);
  const Refinement& r = s.refinement;
  TrackingModel tm(s.grid, r);
  const Cell walk[] = {{0, 0}, {0, 1}, {1, 1}, {2, 1}, {2, 2}};
  auto sym = [&](int row, int col) {
    const SymbolId m = tm.knowledge(s.grid.id(row, col));
    return m == r.root() ? std::string("root") : r.name(m) + "@" + std::to_string(r.level(m));
  };
  // Hand-worked: what the robot knows of four cells after each arrival.
  const char* expected[5][4] = {
      //  [2,3]            [1,1]              [0,4]   [3,1]
      {"root", "Soil@2", "root", "root"},
      {"root", "Dry_Soil@1", "root", "root"},
      {"root", "No_Sample@0", "root", "Soil@2"},
      {"Rock@2", "No_Sample@0", "root", "level 1"},
      {"Sedimentary@1", "No_Sample@0", "root", "level 1"},
  };
  // [3,1] holds a Biomarker drawn from the prior given its ground truth: Soil on level 2 for
  // sure, Organic_Soil or Dry_Soil on level 1 (read from the drawn chain).
  const std::string bio1 = r.name(env.symbol(s.grid.id(3, 1), 1)) + "@1";
  ASSERT_TRUE(bio1 == "Organic_Soil@1" || bio1 == "Dry_Soil@1");
  std::vector<int> previous_level(s.grid.size(), r.depth() + 1);
  for (int t = 0; t < 5; ++t) {
    tm.apply(SimulatedSensor(s.grid, r, env).observe(s.grid.id(walk[t])));
    SCOPED_TRACE("t = " + std::to_string(t));
    EXPECT_EQ(sym(2, 3), expected[t][0]);
    EXPECT_EQ(sym(1, 1), expected[t][1]);
    EXPECT_EQ(sym(0, 4), expected[t][2]);
    EXPECT_EQ(sym(3, 1), t >= 3 ? bio1 : std::string(expected[t][3]));
    // Every cell: knowledge is s_u for u the least distance to the walk so far (root if > D),
    // and it never coarsens.
    int unobserved = 0;
    for (CellId x = 0; x < s.grid.size(); ++x) {
      int u = 1 << 20;
      for (int k = 0; k <= t; ++k) u = std::min(u, s.grid.manhattan(x, s.grid.id(walk[k])));
      const SymbolId want = u <= r.depth() ? env.symbol(x, u) : r.root();
      EXPECT_EQ(tm.knowledge(x), want) << "cell " << x;
      EXPECT_LE(tm.level(x), previous_level[x]);
      previous_level[x] = tm.level(x);
      unobserved += want == r.root();
    }
    EXPECT_EQ(tm.unobserved_count(), unobserved);
  }
  EXPECT_EQ(tm.unobserved_count(), 25 - 19);  // 19 cells lie within distance 2 of the walk
}

TEST(Environment, DrawnChainsFollowTheConditions) {
  Scenario s = five_by_five();
  const Refinement& r = s.refinement;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    s.environment_seed = seed;
    const Environment env = Environment::realise(s);
    for (CellId x = 0; x < s.grid.size(); ++x) {
      // Every chain is a DAG path root -> level D -> ... -> level 0.
      SymbolId parent = r.root();
      for (int d = r.depth(); d >= 0; --d) {
        const SymbolId m = env.symbol(x, d);
        bool child = false;
        for (const auto& [c, p] : r.node(parent).children) child = child || c == m;
        ASSERT_TRUE(child);
        parent = m;
      }
      const std::string truth = r.name(env.ground_truth(x));
      if (x == s.grid.id(3, 1)) {
        EXPECT_EQ(truth, "Biomarker");
      } else if (x == s.grid.id(2, 3)) {
        EXPECT_EQ(truth, "Fossil");
      } else {
        EXPECT_EQ(truth, "No_Sample");  // not a target
      }
    }
  }
}

TEST(Environment, ConditionedDrawMatchesThePosterior) {
  // P(Rock | Fossil) = 0.14 / 0.14 = 1; P(Sedimentary | Fossil) = 0.5*0.6 / 0.35 = 6/7.
  // P(Flat | not a target) = 0.2 / 0.724.
  const Scenario s = test::mars();
  const Refinement& r = s.refinement;
  Rng rng(42);
  std::vector<bool> fossil(r.ground_symbols().size(), false), none(r.ground_symbols().size(), false);
  fossil[r.ground_index(*r.find(0, "Fossil"))] = true;
  none[r.ground_index(*r.find(0, "No_Sample"))] = true;
  const int n = 200000;
  int sedimentary = 0, flat = 0;
  for (int i = 0; i < n; ++i) {
    const auto a = draw_chain(r, fossil, rng);
    ASSERT_EQ(r.name(a[2]), "Rock");
    sedimentary += r.name(a[1]) == "Sedimentary";
    flat += r.name(draw_chain(r, none, rng)[2]) == "Flat";
  }
  EXPECT_NEAR(sedimentary / double(n), 6.0 / 7.0, 0.005);
  EXPECT_NEAR(flat / double(n), 0.2 / 0.724, 0.005);
}

}  // namespace
}  // namespace eisp
