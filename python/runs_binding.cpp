// Whole runs from Python (SPEC §8): eisp.run (the mission trace), eisp.oracle (F.I.) and
// eisp.evaluate (results.json rows), each with the GIL released while it computes, and the
// option registry and policy names.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "bindings.h"
#include "convert.h"
#include "eisp/evaluation/evaluation.h"
#include "eisp/evaluation/oracle.h"
#include "eisp/input_error.h"
#include "eisp/io/trace_io.h"
#include "eisp/policies/policy.h"
#include "eisp/world/mission.h"

namespace eisp::python {

namespace {

py::object run(const Scenario& scenario, const py::kwargs& kwargs) {
  Scenario s = scenario;
  OptionOverrides::parse(kwargs, "run").apply(s);
  nlohmann::json trace;
  {
    py::gil_scoped_release release;
    trace = trace_to_json(s, run_mission(s));
  }
  return to_python(trace);
}

py::object oracle(const Scenario& s) {
  nlohmann::json out;
  {
    py::gil_scoped_release release;
    out = oracle_to_json(s, solve_full_information(s, Environment::realise(s)));
  }
  return to_python(out);
}

std::vector<EvaluationCase> cases_from_python(py::object cases) {
  if (py::isinstance<py::str>(cases) && cases.cast<std::string>() == "paper") return paper_cases();
  if (py::isinstance<py::list>(cases)) {
    const std::string text = py::module_::import("json").attr("dumps")(cases).cast<std::string>();
    return cases_from_json(nlohmann::json{{"cases", nlohmann::json::parse(text)}});
  }
  return read_cases(py::str(py::module_::import("os").attr("fspath")(cases)));
}

py::list evaluate(py::object cases, int scenarios, std::uint64_t seed, std::vector<std::string> policies,
                  std::optional<int> jobs, bool simulate_all, const py::kwargs& kwargs) {
  EvaluationConfig config;
  config.cases = cases_from_python(cases);
  if (scenarios < 1) throw InputError("scenarios", "must be >= 1");
  config.scenarios = scenarios;
  config.seed = seed;
  if (jobs && *jobs < 1) throw InputError("jobs", "must be >= 1");
  config.jobs = jobs ? *jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  check_policy_list(policies, "policies");
  config.policies = policies;
  config.simulate_all = simulate_all;
  const OptionOverrides overrides = OptionOverrides::parse(kwargs, "evaluate", {"seed", "policy"});
  config.adjust = [overrides](Scenario& s) { overrides.apply(s); };
  std::vector<ScenarioRow> rows;
  {
    py::gil_scoped_release release;
    rows = run_evaluation(config);
  }
  py::list out;
  for (const auto& r : rows) out.append(to_python(scenario_row_to_json(r)));
  return out;
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("run", &run, py::arg("scenario"),
        ("run(scenario, **options) -> dict\n\nRuns the whole mission with simulated sensing and returns its trace, "
         "the dict that `eisp run SCENARIO --trace FILE` writes (SPEC §5, §7): the same steps (cells, energies, "
         "services, objectives) for the same scenario and options. The GIL is released while it runs.\n\n"
         "Options (None: as the scenario says; eisp.InputError with the CLI's message for a bad value):\n" +
         OptionOverrides::doc())
            .c_str());
  m.def("oracle", &oracle, py::arg("scenario"),
        "oracle(scenario) -> dict\n\nThe full-information baseline F.I. (SPEC §3.6) on the scenario's realised "
        "environment, as `eisp oracle --json` prints it: path, serviced, service_reward, targets_serviced, "
        "targets_present, energy, motion_energy_used, service_energy_used, energy_used, proven_optimal.");
  m.def("evaluate", &evaluate, py::arg("cases") = "paper", py::arg("scenarios") = 10, py::arg("seed") = 1,
        py::arg("policies") = std::vector<std::string>{"eisp"}, py::arg("jobs") = py::none(),
        py::arg("simulate_all") = false,
        ("evaluate(cases='paper', scenarios=10, seed=1, policies=['eisp'], jobs=None, simulate_all=False, "
         "**options) -> list\n\nThe regret evaluation of `eisp evaluate` (paper Table I, SPEC §3.7, §7): F.I. and "
         "every policy on the same generated scenarios, `jobs` threads (None: every core; the rows do not depend "
         "on it), the GIL released. cases: 'paper' (the 7 cases of Table I), a case file's path, or a list of case "
         "dicts as in a case file. Returns the rows of results.json, one dict per (scenario, policy).\n\n"
         "Options (every generated scenario runs with them):\n" +
         OptionOverrides::doc({"seed", "policy"}))
            .c_str());
  m.def("planner_options", &option_table,
        "planner_options() -> list\n\nThe option registry: one dict per option (keyword, key, flag, kind, "
        "description, range or choices, default). Every option is a keyword argument of run, Mission, "
        "with_options and evaluate.");
  m.def("policy_names", &policy_names, "policy_names() -> list\n\nThe policies by name (SPEC §7).");
}

}  // namespace eisp::python
