// The parts of the Python module `eisp` (SPEC §8), each registered by one function.
#pragma once

#include <pybind11/pybind11.h>

namespace eisp::python {

// eisp.Scenario, eisp.load_scenario, eisp.scenario_from_json.
void bind_scenario(pybind11::module_& module);
// eisp.Mission: simulated or external observations, stepped by the caller.
void bind_mission(pybind11::module_& module);
// eisp.run, eisp.oracle, eisp.evaluate, eisp.planner_options, eisp.policy_names.
void bind_runs(pybind11::module_& module);

}  // namespace eisp::python
