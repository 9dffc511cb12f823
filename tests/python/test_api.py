"""The Python API of SPEC §8: scenarios, errors with the CLI's messages, the option registry as
keyword arguments, Mission's state and arrays, oracle and evaluate against the CLI, docstrings."""

import glob
import json
import os
import pathlib
import pydoc

import numpy as np
import pytest

import eisp
from conftest import cli, cli_trace, mars_with_blocks, without_timings


def test_scenario_readers_agree(mars_path, mars):
    text = open(mars_path).read()
    assert eisp.scenario_from_json(text).to_json() == mars.to_json()
    assert eisp.scenario_from_json(json.loads(text)).to_json() == mars.to_json()
    assert eisp.load_scenario(pathlib.Path(mars_path)).to_json() == mars.to_json()
    assert (mars.rows, mars.cols, mars.shape) == (8, 8, (8, 8))
    assert (mars.start, mars.goal, mars.energy, mars.D) == ((0, 0), (7, 6), 22, 2)
    assert mars.targets == {"Fossil": {"reward": 8, "service_energy": 3},
                            "Biomarker": {"reward": 6, "service_energy": 2}}
    assert mars.blocked == [] and mars.planner["seed"] == 3
    # to_json reads back to the same scenario.
    assert eisp.scenario_from_json(mars.to_json()).to_json() == mars.to_json()


def bad_files(test_data):
    files = sorted(f for f in glob.glob(os.path.join(test_data, "bad", "*.json")) if not f.endswith("base.json"))
    assert len(files) > 50
    return files


def test_bad_scenarios_raise_input_error_with_the_cli_message(binary, test_data):
    for path in bad_files(test_data):
        _, stderr = cli(binary, "run", path, "--quiet", expect=2)
        with pytest.raises(eisp.InputError) as raised:
            eisp.run(eisp.load_scenario(path))
        assert isinstance(raised.value, ValueError)
        assert stderr.strip() == f"eisp: error: {raised.value}", path
        assert str(raised.value).startswith(raised.value.path), path


def test_syntax_errors_name_line_and_column():
    with pytest.raises(eisp.InputError, match=r"^<string>:2:2: JSON syntax error"):
        eisp.scenario_from_json('{"grid":\n ]')
    with pytest.raises(eisp.InputError, match="a scenario is JSON text"):
        eisp.scenario_from_json(42)
    with pytest.raises(eisp.InputError, match="cannot|No such|open"):
        eisp.load_scenario("/nonexistent/mars.json")


def test_registry_is_the_keyword_list(binary, mars_path):
    options = eisp.planner_options()
    help_text, _ = cli(binary, "run", "--help")
    keywords = {o["keyword"] for o in options}
    assert {"policy", "planner", "service_rule", "lambda_", "time_limit_s", "seed"} <= keywords
    for o in options:
        assert o["flag"] in help_text
    assert next(o for o in options if o["keyword"] == "policy")["choices"] == eisp.policy_names()
    assert eisp.policy_names()[0] == "eisp"


def test_numeric_options_raise_the_cli_message(binary, mars_path, mars):
    for o in (o for o in eisp.planner_options() if o["kind"] == "number"):
        _, stderr = cli(binary, "run", mars_path, "--quiet", f"{o['flag']}=-1", expect=2)
        with pytest.raises(eisp.InputError) as raised:
            eisp.run(mars, **{o["keyword"]: -1})
        assert raised.value.path == o["keyword"]
        # The same problem as the CLI's, the keyword in place of the flag.
        assert stderr.strip() == f"eisp: error: {o['flag']}: " + str(raised.value).split(": ", 1)[1]
        with pytest.raises(eisp.InputError, match=f"^{o['keyword']}: must be a number, got str"):
            eisp.Mission(mars, **{o["keyword"]: "1"})


def test_choice_options_raise_the_scenario_readers_message(mars, mars_path):
    for o in (o for o in eisp.planner_options() if o["kind"] == "choice"):
        document = json.loads(open(mars_path).read())
        document["planner"][o["key"]] = "nope"
        with pytest.raises(eisp.InputError) as from_file:
            eisp.scenario_from_json(document)
        with pytest.raises(eisp.InputError) as from_keyword:
            eisp.run(mars, **{o["keyword"]: "nope"})
        assert str(from_keyword.value) == str(from_file.value).replace(f"planner.{o['key']}", o["keyword"])
        assert "nope" in str(from_keyword.value)


def test_unknown_keywords_are_type_errors(mars):
    with pytest.raises(TypeError, match="unexpected keyword argument 'lamda'"):
        eisp.run(mars, lamda=0.5)
    with pytest.raises(TypeError, match="'policy'"):
        eisp.evaluate(scenarios=1, policy="greedy")
    with pytest.raises(eisp.InputError, match="^service_energy: 10 leaves E_eps below the least energy to the goal, 13"):
        eisp.run(mars, service_energy=10)


def test_mission_state_follows_the_trace(binary, mars_path, mars, tmp_path):
    trace = cli_trace(binary, mars_path, tmp_path)
    m = eisp.Mission(mars)
    assert (m.cell, m.t, m.at_goal, m.external, m.policy) == ((0, 0), -1, False, False, "eisp")
    assert m.allocation == trace["allocation"]
    for step in trace["steps"]:
        service = m.arrive()
        assert service == step["serviced"]
        assert (list(m.cell), m.t) == (step["cell"], step["t"])
        assert (m.energy_left, m.motion_energy_left, m.service_energy_left) == (
            step["energy_left"], step["motion_energy_left"], step["service_energy_left"])
        assert m.knowledge() == step["knowledge"]
        if m.at_goal:
            assert step["plan"] is None
            break
        r = m.rewards()
        assert r.shape == (8, 8) and r.dtype == np.float64
        assert r.tolist() == step["rewards"]
        p = m.plan()
        assert set(p) == {"cells", "objective", "bound", "proven_optimal", "solve_ms", "status", "nodes_explored"}
        assert [list(c) for c in p["cells"]] == step["plan"]
        assert (p["objective"], p["bound"], p["proven_optimal"]) == (step["objective"], step["bound"], True)
        m.advance(p)
        assert m.cell == p["cells"][1]
    assert m.at_goal and without_timings(m.result) == without_timings(trace["result"])
    assert m.environment() == trace["environment"]


def test_a_gap_tolerance_reaches_the_planner(mars):
    # The keyword is the registry's planner.gap_tolerance: steps may end within it (not optimal).
    steps = [s for s in eisp.run(mars, gap_tolerance=0.5)["steps"] if s["plan"] is not None]
    statuses = {s["status"] for s in steps}
    assert "within_gap" in statuses and statuses <= {"optimal", "within_gap"}
    for s in steps:
        assert s["bound"] - s["objective"] <= 0.5 * s["bound"] + 1e-9
        assert s["proven_optimal"] == (s["status"] == "optimal")
    with pytest.raises(eisp.InputError, match=r"^gap_tolerance: 1 is outside \[0, 1\)"):
        eisp.run(mars, gap_tolerance=1)


def test_step_gives_the_trace_records(mars):
    trace = eisp.run(mars)
    m = eisp.Mission(mars)
    steps = [m.step()]
    while steps[-1]["cell"] != list(mars.goal):
        steps.append(m.step())
    assert m.at_goal and len(steps) == 18
    assert without_timings(steps) == without_timings(trace["steps"])


def test_rewards_are_nan_exactly_where_blocked(mars_path):
    blocked = [(3, 3), (5, 1), (0, 7), (1, 0)]
    sc = eisp.scenario_from_json(mars_with_blocks(mars_path, blocked))
    assert sc.blocked == sorted(blocked)
    m = eisp.Mission(sc)
    trace = eisp.run(sc)
    for step in trace["steps"][:-1]:
        m.arrive()
        r = m.rewards()
        assert r.shape == (sc.rows, sc.cols)
        nan = {(int(a), int(b)) for a, b in zip(*np.nonzero(np.isnan(r)))}
        assert nan == set(blocked)
        expected = np.array([[np.nan if v is None else v for v in row] for row in step["rewards"]])
        np.testing.assert_array_equal(r, expected)
        m.advance(m.plan())


def test_pooled_policies_and_policies_without_plans(mars):
    adaptive = eisp.Mission(mars, policy="eisp-adaptive")
    adaptive.arrive()
    assert adaptive.motion_energy_left is None and adaptive.service_energy_left is None
    assert adaptive.energy_left == 22 and adaptive.allocation["E_kappa"] is None
    greedy = eisp.Mission(mars, policy="greedy")
    greedy.arrive()
    with pytest.raises(RuntimeError, match="greedy policy does not plan"):
        greedy.plan()
    # decide + move drive any policy, as eisp.run does.
    trace = eisp.run(mars, policy="greedy")
    cells = [list(greedy.cell)]
    while not greedy.at_goal:
        d = greedy.decide()
        greedy.move(d["next"])
        greedy.arrive()
        cells.append(list(greedy.cell))
    assert cells == [s["cell"] for s in trace["steps"]]


def test_advance_takes_any_feasible_plan_and_refuses_others(mars):
    m = eisp.Mission(mars)
    m.arrive()
    down = [(r, 0) for r in range(8)] + [(7, c) for c in range(1, 7)]  # a least-energy path to the goal
    for bad, message in [
        ([(0, 1)] + down[1:], r"plan.cells\[0\]: a plan starts at the robot's cell"),
        (down[:1] + [(2, 0)] + down[2:], r"plan.cells\[1\]: not a move"),
        (down[:5], "plan.cells: a plan has at least one move and ends at the goal"),
        (down[:1] + [(-1, 0)], r"plan.cells\[1\]: \[-1,0\] is outside the 8x8 grid"),
        ([(0, "a")], r"plan.cells\[0\]: a cell is a \(row, col\) pair"),
    ]:
        with pytest.raises(eisp.InputError, match=message):
            m.advance(bad)
        assert m.cell == (0, 0)
    m.advance({"cells": down})
    assert (m.cell, m.motion_energy_left) == ((1, 0), 16)
    with pytest.raises(eisp.RuleViolation, match="second arrival"):
        m.arrive()
        m.arrive()
    with pytest.raises(eisp.RuleViolation):
        m.move((3, 3))


def test_oracle_equals_cli(binary, mars_path, mars):
    stdout, _ = cli(binary, "oracle", mars_path, "--json")
    fi = eisp.oracle(mars)
    assert fi == json.loads(stdout)
    assert fi["service_reward"] == 16 and fi["targets_present"] == 3


CASES = [{"name": "small", "rows": 4, "cols": 4, "energy": 15, "targets": 3},
         {"name": "wide", "rows": 5, "cols": 6, "energy": 18, "targets": 2}]


def test_evaluate_equals_cli_rows(binary, tmp_path):
    cases = tmp_path / "cases.json"
    cases.write_text(json.dumps({"cases": CASES}))
    out = tmp_path / "out"
    cli(binary, "evaluate", "--cases", cases, "--scenarios", 3, "--seed", 4, "--policies", "eisp,greedy",
        "--jobs", 2, "--lambda", 0.6, "--out", out)
    expected = json.loads((out / "results.json").read_text())["rows"]
    rows = eisp.evaluate(cases=CASES, scenarios=3, seed=4, policies=["eisp", "greedy"], jobs=1, lambda_=0.6)
    assert rows == expected and len(rows) == 2 * 3 * 2
    assert eisp.evaluate(cases=str(cases), scenarios=3, seed=4, policies=["eisp", "greedy"], jobs=2,
                         lambda_=0.6) == expected
    assert {r["policy"] for r in rows} == {"eisp", "greedy"}
    assert all(r["regret"] == r["fi_reward"] - r["reward"] for r in rows)


def test_evaluate_errors():
    with pytest.raises(eisp.InputError, match="^scenarios: must be >= 1"):
        eisp.evaluate(scenarios=0)
    with pytest.raises(eisp.InputError, match='^policies: unknown policy "nope"'):
        eisp.evaluate(scenarios=1, policies=["nope"])
    with pytest.raises(eisp.InputError, match='^policies: "eisp" is given twice'):
        eisp.evaluate(scenarios=1, policies=["eisp", "eisp"])
    with pytest.raises(eisp.InputError, match="^jobs: must be >= 1"):
        eisp.evaluate(scenarios=1, jobs=0)


def test_docstrings_for_help():
    text = pydoc.render_doc(eisp.Mission, renderer=pydoc.plaintext)
    for phrase in ["Mission(scenario, external=False, **options)", "arrive(observation=None)",
                   "observation[r,c]", "NaN where blocked", "advance(plan)", "lambda_", "time_limit_s",
                   "motion_energy_left", "GIL released"]:
        assert phrase in text, phrase
    for name in ["arrive", "rewards", "plan", "advance", "decide", "move", "step", "knowledge"]:
        assert len(getattr(eisp.Mission, name).__doc__) > 60, name
    for f in [eisp.run, eisp.load_scenario, eisp.scenario_from_json, eisp.oracle, eisp.evaluate]:
        assert len(f.__doc__) > 100, f.__name__
    assert "service_rule" in eisp.run.__doc__ and "policy:" not in eisp.evaluate.__doc__


def test_version_is_the_projects(binary):
    stdout, _ = cli(binary, "--version")
    assert stdout.strip() == f"eisp {eisp.__version__}"


def test_docs_name_every_keyword():
    text = open(os.path.join(os.environ["EISP_DOCS"], "python.md")).read()
    for o in eisp.planner_options():
        assert f"`{o['keyword']}`" in text, o["keyword"]
    for name in eisp.policy_names():
        assert name in text, name


def test_cli_and_python_share_the_checks(binary, mars_path, mars):
    _, stderr = cli(binary, "run", mars_path, "--quiet", "--service-energy", 10, expect=2)
    with pytest.raises(eisp.InputError) as raised:
        eisp.run(mars, service_energy=10)
    assert stderr.strip() == "eisp: error: --service-energy: " + str(raised.value).split(": ", 1)[1]
    for policies in (["eisp", "greedy", "eisp"], ["eisp", "nope"]):
        _, stderr = cli(binary, "evaluate", "--scenarios", 1, "--policies", ",".join(policies), expect=2)
        with pytest.raises(eisp.InputError) as raised:
            eisp.evaluate(scenarios=1, policies=policies)
        assert stderr.strip() == "eisp: error: --policies: " + str(raised.value).split(": ", 1)[1]
