// Reading and writing scenario files (SPEC §5 "Scenario file"). Unknown keys are errors; every
// error names the JSON path of the field at fault.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "eisp/model/scenario.h"

namespace eisp {

// Parses and validates; throws InputError (path + problem).
Scenario scenario_from_json(const nlohmann::json& document);
// Parses JSON text (syntax errors name `source`, a line and a column; repeated keys are errors)
// and validates it.
Scenario parse_scenario(std::string_view text, const std::string& source);
// Reads a file and parses it as parse_scenario does.
Scenario read_scenario(const std::string& path);
// The scenario as a JSON document that scenario_from_json reads back to the same scenario.
nlohmann::json scenario_to_json(const Scenario& scenario);

}  // namespace eisp
