// End-to-end: the eisp binary on the Mars scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace eisp {
namespace {

const std::string kMars = std::string(EISP_SCENARIOS) + "/mars.json";

TEST(Cli, RunMarsEndsAtTheDockAndWritesATrace) {
  const auto trace = std::filesystem::temp_directory_path() / "eisp_cli_trace.json";
  std::filesystem::remove(trace);
  const auto r = test::run_eisp("run " + kMars + " --trace " + trace.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reached the goal"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_text(trace.string()));
  EXPECT_EQ(j["steps"].back()["cell"], nlohmann::json::array({7, 6}));
  EXPECT_TRUE(j["result"]["reached_goal"].get<bool>());
  // SPEC §5: the energies are the robot's at each cell; at the start all of E_eps and E_kappa.
  const auto& first = j["steps"][0];
  EXPECT_EQ(first["motion_energy_left"], 17);
  EXPECT_EQ(first["service_energy_left"], 5);
  EXPECT_EQ(first["energy_left"], 22);
  for (const auto& step : j["steps"])
    EXPECT_EQ(step["energy_left"], step["motion_energy_left"].get<int>() + step["service_energy_left"].get<int>());
  const auto& last = j["steps"].back();
  EXPECT_EQ(last["motion_energy_left"], 17 - j["result"]["motion_energy_used"].get<int>());
  EXPECT_EQ(last["energy_left"],
            22 - j["result"]["motion_energy_used"].get<int>() - j["result"]["service_energy_used"].get<int>());
  EXPECT_EQ(j["policy"]["name"], "eisp");
  std::filesystem::remove(trace);
}

TEST(Docs, OptionTableIsTheRegistry) {
  // docs/formats.md holds `eisp options` verbatim between its markers.
  const auto r = test::run_eisp("options");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string doc = test::read_text(std::string(EISP_DOCS) + "/formats.md");
  const std::string begin = "<!-- options: begin (eisp options) -->\n", end = "<!-- options: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), r.out)
      << "regenerate the table in docs/formats.md with `eisp options`";
}

TEST(Cli, VersionIsTheCMakeProjectVersion) {
  const auto r = test::run_eisp("--version");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, std::string("eisp ") + EISP_PROJECT_VERSION + "\n");
}

TEST(Cli, PlanJsonPrintsOneStepRecord) {
  const auto r = test::run_eisp("plan " + kMars + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["t"], 0);
  EXPECT_EQ(j["cell"], nlohmann::json::array({0, 0}));
  EXPECT_EQ(j["plan"][0], nlohmann::json::array({0, 0}));
  EXPECT_TRUE(j["proven_optimal"].get<bool>());
  EXPECT_EQ(j["knowledge"].size(), 8u);
}

TEST(Cli, MalformedFieldFailsNamingIt) {
  const auto bad = std::filesystem::temp_directory_path() / "eisp_cli_bad.json";
  auto doc = nlohmann::json::parse(test::read_text(kMars));
  doc["targets"]["Fossil"]["reward"] = -8;
  std::ofstream(bad) << doc.dump();
  const auto r = test::run_eisp("run " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "eisp: error: targets.Fossil.reward: must be > 0\n");
  std::filesystem::remove(bad);
}

TEST(Cli, HelpAndUsage) {
  EXPECT_EQ(test::run_eisp("--help").exit_code, 0);
  const auto run_help = test::run_eisp("run --help");
  EXPECT_EQ(run_help.exit_code, 0);
  EXPECT_NE(run_help.out.find("--trace"), std::string::npos);
  EXPECT_NE(run_help.out.find("--time-limit-s"), std::string::npos);
  EXPECT_EQ(test::run_eisp("").exit_code, 2);
  EXPECT_EQ(test::run_eisp("run").exit_code, 2);
  EXPECT_EQ(test::run_eisp("run " + kMars + " --lambda 2").exit_code, 2);
}

}  // namespace
}  // namespace eisp
