// The mission trace of SPEC §5 as the renderers read it: parsed and checked once, independent of
// the planner library so that pictures can be drawn from any trace file.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace eisp::render {

struct GridCell {
  int row = 0;
  int col = 0;
  friend bool operator==(const GridCell&, const GridCell&) = default;
};

// m(x): a refinement symbol and its level; the root has no symbol and level D + 1.
struct Knowledge {
  std::optional<std::string> symbol;
  int level = 0;
};

struct TargetType {
  double reward = 0;
  int service_energy = 0;
};

struct ServiceEvent {
  std::string symbol;
  double reward = 0;
};

// The energies describe the robot at the step's cell, after its arrival and its servicing there
// (SPEC §5): energy_left = E minus all energy used so far; the motion and service parts are the
// split policy's (E_eps and E_kappa minus what each has used) and absent for a pooled policy.
struct TraceStep {
  int t = 0;
  GridCell cell;
  int energy_left = 0;
  std::optional<int> motion_energy_left;
  std::optional<int> service_energy_left;
  std::optional<ServiceEvent> serviced;
  std::vector<std::optional<Knowledge>> knowledge;  // row-major; nullopt for blocked cells
  std::optional<std::vector<double>> rewards;       // row-major; NaN for blocked; none at the goal
  std::optional<std::vector<GridCell>> plan;        // current cell .. goal; none at the goal
  std::optional<double> objective;
  std::optional<double> bound;
  std::optional<double> decide_ms;  // SPEC §7; absent in traces written before policies
};

struct Trace {
  int rows = 0;
  int cols = 0;
  int D = 0;  // sensing range = highest refinement level
  GridCell start;
  GridCell goal;
  std::map<std::string, TargetType> targets;
  // Hidden chain per cell, symbols of level D .. 0; nullopt for blocked cells.
  std::vector<std::optional<std::vector<std::string>>> environment;
  std::vector<TraceStep> steps;
  std::optional<std::string> policy;  // the name in the trace's `policy` object (SPEC §7), if any
  nlohmann::json json;                // the trace as read, for the replay page

  int index(GridCell c) const { return c.row * cols + c.col; }
  bool blocked(GridCell c) const { return !environment[index(c)].has_value(); }
  // h(x) when it is a target type, else nullopt.
  std::optional<std::string> target_at(GridCell c) const;
  // Index of the first step at which the robot knows h(x) (knowledge level 0), or -1.
  int first_step_knowing(GridCell c) const;
  // Index of the step at which the target at c was serviced, or -1.
  int service_step(GridCell c) const;
};

// Parses and checks a trace; throws eisp::InputError naming the JSON path at fault.
Trace parse_trace(const nlohmann::json& json);
// Reads a trace file; a missing or unreadable file, malformed JSON or a trace that breaks SPEC §5
// is an eisp::InputError (the user's input is at fault, exit code 2).
Trace read_trace(const std::string& path);

}  // namespace eisp::render
