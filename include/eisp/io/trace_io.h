// The mission trace JSON of SPEC §5, and one step's record (for `eisp plan --json`).
#pragma once

#include <nlohmann/json.hpp>

#include "eisp/world/mission.h"

namespace eisp {

nlohmann::json step_to_json(const Scenario& scenario, const StepRecord& step);
nlohmann::json trace_to_json(const Scenario& scenario, const MissionTrace& trace);

}  // namespace eisp
