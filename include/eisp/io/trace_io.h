// The mission trace JSON of SPEC §5, and one step's record (for `eisp plan --json`).
#pragma once

#include <nlohmann/json.hpp>

#include "eisp/world/mission.h"

namespace eisp {

// rows x cols of {symbol, level} (the root: symbol null, level D + 1), null for blocked cells.
nlohmann::json knowledge_to_json(const Scenario& scenario, const std::vector<SymbolId>& knowledge);
// rows x cols of each cell's chain, level D first, null for blocked cells.
nlohmann::json environment_to_json(const Scenario& scenario, const Environment& environment);
// The trace's "allocation" (E_kappa, E_eps and N null under one pool) and "result" objects.
nlohmann::json allocation_to_json(const EnergySplit& allocation, bool pooled);
nlohmann::json result_to_json(const MissionSummary& result);
nlohmann::json step_to_json(const Scenario& scenario, const StepRecord& step);
nlohmann::json trace_to_json(const Scenario& scenario, const MissionTrace& trace);

}  // namespace eisp
