// P(l | m) on the Mars refinement (SPEC §4) against hand-computed values, and DAG validation.
#include <gtest/gtest.h>

#include "eisp/input_error.h"
#include "eisp/model/refinement.h"
#include "test_support.h"

namespace eisp {
namespace {

struct Expected {
  int level;
  const char* name;
  double fossil, biomarker, no_sample;
};

// Hand-computed: e.g. P(Fossil | Rock) = 0.5 * 0.6 + 0.5 * 0.1 = 0.35,
// P(Biomarker | Soil) = 0.4 * 0.7 + 0.6 * 0.1 = 0.34, P(Fossil | root) = 0.4 * 0.35 = 0.14.
const Expected kMars[] = {
    {2, "Rock", 0.35, 0.0, 0.65},      {2, "Soil", 0.0, 0.34, 0.66},    {2, "Flat", 0.0, 0.0, 1.0},
    {1, "Sedimentary", 0.6, 0.0, 0.4}, {1, "Igneous", 0.1, 0.0, 0.9},   {1, "Organic_Soil", 0.0, 0.7, 0.3},
    {1, "Dry_Soil", 0.0, 0.1, 0.9},    {1, "No_Sample", 0.0, 0.0, 1.0}, {0, "Fossil", 1.0, 0.0, 0.0},
    {0, "Biomarker", 0.0, 1.0, 0.0},   {0, "No_Sample", 0.0, 0.0, 1.0},
};

TEST(Refinement, MarsProbabilitiesOfEveryNode) {
  const Scenario s = test::mars();
  const Refinement& r = s.refinement;
  ASSERT_EQ(r.depth(), 2);
  ASSERT_EQ(r.size(), 12);  // root + 3 + 5 + 3
  const SymbolId fossil = *r.find(0, "Fossil"), bio = *r.find(0, "Biomarker"), none = *r.find(0, "No_Sample");
  for (const auto& e : kMars) {
    SCOPED_TRACE(e.name);
    const auto m = r.find(e.level, e.name);
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(r.probability(*m, fossil), e.fossil, 1e-12);
    EXPECT_NEAR(r.probability(*m, bio), e.biomarker, 1e-12);
    EXPECT_NEAR(r.probability(*m, none), e.no_sample, 1e-12);
  }
  EXPECT_NEAR(r.probability(r.root(), fossil), 0.14, 1e-12);
  EXPECT_NEAR(r.probability(r.root(), bio), 0.136, 1e-12);
  EXPECT_NEAR(r.probability(r.root(), none), 0.724, 1e-12);
  EXPECT_EQ(r.level(r.root()), 3);
  // The same name on two levels is two nodes.
  EXPECT_NE(*r.find(1, "No_Sample"), *r.find(0, "No_Sample"));
}

TEST(Refinement, DepthZeroHasGroundSymbolsBelowTheRoot) {
  const Refinement r = Refinement::build({{"A", 0.25}, {"B", 0.75}}, {});
  EXPECT_EQ(r.depth(), 0);
  EXPECT_EQ(r.level(r.root()), 1);
  EXPECT_NEAR(r.probability(r.root(), *r.find(0, "B")), 0.75, 1e-15);
}

TEST(Refinement, RejectsBadDistributionsAndStructure) {
  using L = Refinement::LevelMap;
  auto message = [](const Refinement::ChildMap& root, const L& levels) {
    try {
      Refinement::build(root, levels);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"A", 0.5}, {"B", 0.4}}, {}), "refinement.root: probabilities sum to 0.9, expected 1");
  EXPECT_EQ(message({{"A", 1.0}}, L{{1, {{"A", {{"x", 0.6}, {"y", 0.3}}}}}}),
            "refinement.levels.1.A: probabilities sum to 0.9, expected 1");
  EXPECT_EQ(message({{"A", 1.0}}, L{{1, {{"A", {{"x", 1.5}, {"y", -0.5}}}}}}),
            "refinement.levels.1.A.x: probability 1.5 is outside (0, 1]");
  EXPECT_EQ(message({{"A", 1.0}}, L{{2, {{"A", {{"x", 1.0}}}}}}),
            "refinement.levels: level 1 is missing (levels must run from 1 to 2 without a skip)");
  EXPECT_EQ(message({{"A", 1.0}}, L{{1, {{"A", {{"x", 1.0}}}, {"Z", {{"x", 1.0}}}}}}),
            "refinement.levels.1.Z: is not a child of any level-2 (root) symbol");
  EXPECT_EQ(message({{"A", 0.5}, {"B", 0.5}}, L{{1, {{"A", {{"x", 1.0}}}}}}),
            "refinement.levels.1: symbol B of level 1 has no children");
}

}  // namespace
}  // namespace eisp
