// A robot's loop around eisp with external observations (SPEC §8): at every arrival the robot's
// "perception" reports what it sees within range D as symbol names, the mission updates its
// knowledge from them, services a target found here, and the policy picks the next move.
// Here the perception is scripted: it reads the scenario's hidden environment, as a stand-in
// for a camera and a classifier. Usage: robot_loop SCENARIO
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/model/environment.h"
#include "eisp/model/observation.h"
#include "eisp/world/mission.h"

namespace {

// What the robot at `robot` sees: every free cell within D, as the name of its symbol at the
// level of its distance (a real robot would classify its camera images here).
std::vector<std::pair<eisp::Cell, std::string>> perceive(const eisp::Scenario& s, const eisp::Environment& world,
                                                         eisp::CellId robot) {
  std::vector<std::pair<eisp::Cell, std::string>> seen;
  for (eisp::CellId x = 0; x < s.grid.size(); ++x) {
    const int d = s.grid.manhattan(x, robot);
    if (s.grid.free(x) && d <= s.refinement.depth())
      seen.emplace_back(s.grid.cell(x), s.refinement.name(world.symbol(x, d)));
  }
  return seen;
}

std::string text(const eisp::Grid& g, eisp::CellId x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "[%d,%d]", x / g.cols(), x % g.cols());
  return buffer;
}

int run(const std::string& path) {
  const eisp::Scenario scenario = eisp::read_scenario(path);
  const eisp::Environment world = eisp::Environment::realise(scenario);  // the scripted perception's truth
  eisp::Mission mission(scenario, eisp::ExternalObservations{});
  for (;;) {
    const auto seen = perceive(scenario, world, mission.cell());
    const auto observation = eisp::observation_from_names(scenario.grid, scenario.refinement, mission.cell(), seen);
    const auto service = mission.arrive(observation);
    std::printf("t %d at %s: energy left %d, saw %zu cells, serviced %s\n", mission.world().t(),
                text(scenario.grid, mission.cell()).c_str(), mission.energy_left(), seen.size(),
                service ? service->symbol.c_str() : "-");
    if (mission.at_goal()) break;
    mission.move(mission.decide().next);  // the robot drives to the next cell here
  }
  const eisp::MissionSummary& r = mission.summary();
  std::printf("reached the goal after %d moves: %d targets serviced, service reward %g, energy used %d\n", r.moves,
              r.targets_serviced, r.service_reward, r.motion_energy_used + r.service_energy_used);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: robot_loop SCENARIO\n");
    return 2;
  }
  try {
    return run(argv[1]);
  } catch (const eisp::InputError& e) {
    std::fprintf(stderr, "robot_loop: error: %s\n", e.what());
    return 2;
  }
}
