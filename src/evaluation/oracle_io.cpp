// The F.I. plan as JSON (what `eisp oracle --json` prints and the Python module returns).
#include <nlohmann/json.hpp>

#include "eisp/evaluation/oracle.h"

namespace eisp {

namespace {

nlohmann::json cell_json(const Grid& g, CellId x) {
  return nlohmann::json::array({x / g.cols(), x % g.cols()});
}

}  // namespace

nlohmann::json oracle_to_json(const Scenario& s, const OracleResult& r) {
  nlohmann::json path = nlohmann::json::array();
  for (const CellId x : r.path) path.push_back(cell_json(s.grid, x));
  nlohmann::json serviced = nlohmann::json::array();
  for (const auto& sv : r.serviced) {
    const Target& t = s.targets[static_cast<std::size_t>(sv.target)];
    serviced.push_back({{"cell", cell_json(s.grid, sv.cell)},
                        {"symbol", t.symbol},
                        {"reward", t.reward},
                        {"service_energy", t.service_energy},
                        {"step", sv.step}});
  }
  return {{"path", path},
          {"serviced", serviced},
          {"service_reward", r.reward},
          {"targets_serviced", r.serviced.size()},
          {"targets_present", r.targets_present},
          {"energy", s.energy},
          {"motion_energy_used", r.motion_energy},
          {"service_energy_used", r.service_energy},
          {"energy_used", r.energy_used()},
          {"proven_optimal", r.proven_optimal}};
}

}  // namespace eisp
