"""eisp.run gives the trace `eisp run --trace` writes, step for step (SPEC §8), for every policy,
on Mars, on Mars with blocked cells and costs, and on generated scenarios; the keyword options
act as the CLI's flags."""

import json

import pytest

import eisp
from conftest import cli_trace, generate, mars_with_blocks, without_timings

STEP_FIELDS = ("t", "cell", "energy_left", "motion_energy_left", "service_energy_left", "serviced", "objective",
               "bound", "plan", "knowledge", "rewards")


def assert_same_trace(got, expected):
    assert len(got["steps"]) == len(expected["steps"])
    for a, b in zip(got["steps"], expected["steps"]):
        for key in STEP_FIELDS:
            assert a[key] == b[key], f"step {b['t']}: {key} differs"
    assert without_timings(got) == without_timings(expected)


@pytest.mark.parametrize("policy", eisp.policy_names())
def test_mars_trace_equals_cli(binary, mars_path, mars, tmp_path, policy):
    expected = cli_trace(binary, mars_path, tmp_path, "--policy", policy)
    got = eisp.run(mars, policy=policy)
    assert got["policy"]["name"] == policy
    assert got["steps"][-1]["cell"] == [7, 6] and got["result"]["reached_goal"]
    assert_same_trace(got, expected)


def test_mars_result_is_the_papers_mission(mars):
    # The README's Mars run: 17 moves, the Fossil at [2,3] serviced at t = 5, reward 8.
    trace = eisp.run(mars)
    assert trace["result"]["moves"] == 17 and trace["result"]["service_reward"] == 8
    serviced = [(s["t"], s["cell"], s["serviced"]) for s in trace["steps"] if s["serviced"]]
    assert serviced == [(5, [2, 3], {"symbol": "Fossil", "reward": 8.0})]
    assert [s["motion_energy_left"] for s in trace["steps"][:3]] == [17, 16, 15]


@pytest.mark.parametrize("case", [(5, 5, 17, 3, 11), (6, 6, 23, 4, 12), (8, 8, 20, 2, 13), (7, 9, 30, 5, 14)])
@pytest.mark.parametrize("policy", ["eisp", "eisp-adaptive", "greedy"])
def test_generated_trace_equals_cli(binary, tmp_path, case, policy):
    path = generate(binary, tmp_path, *case)
    expected = cli_trace(binary, path, tmp_path, "--policy", policy)
    assert_same_trace(eisp.run(eisp.load_scenario(path), policy=policy), expected)


def test_blocked_cells_and_costs_equal_cli(binary, mars_path, tmp_path):
    cost = [[1] * 8 for _ in range(8)]
    cost[1][1] = cost[4][3] = 2
    document = mars_with_blocks(mars_path, [(3, 3), (5, 1), (1, 4)], cost)
    path = tmp_path / "blocked.json"
    path.write_text(json.dumps(document))
    expected = cli_trace(binary, path, tmp_path)
    got = eisp.run(eisp.scenario_from_json(document))
    assert got["steps"][0]["rewards"][3][3] is None and got["steps"][0]["knowledge"][5][1] is None
    assert_same_trace(got, expected)


@pytest.mark.parametrize(
    "options, flags",
    [
        ({"lambda_": 0.7, "exploration_reward": 0.3}, ["--lambda", "0.7", "--exploration-reward", "0.3"]),
        ({"lambda": 0.25}, ["--lambda", "0.25"]),
        ({"seed": 5, "geometric_p": 0.3}, ["--seed", "5", "--geometric-p", "0.3"]),
        ({"service_energy": 6}, ["--service-energy", "6"]),
        ({"node_limit": 50, "time_limit_s": 60}, ["--node-limit", "50", "--time-limit-s", "60"]),
        ({"policy": "eisp-adaptive", "service_rule": "always"}, ["--policy", "eisp-adaptive", "--service-rule", "always"]),
    ],
)
def test_keyword_options_act_as_cli_flags(binary, mars_path, mars, tmp_path, options, flags):
    expected = cli_trace(binary, mars_path, tmp_path, *flags)
    got = eisp.run(mars, **options)
    assert_same_trace(got, expected)
    # The options changed the mission from the scenario's own (else this test could not fail).
    assert without_timings(got) != without_timings(eisp.run(mars))


def test_options_apply_to_a_copy(mars):
    before = mars.to_json()
    eisp.run(mars, lambda_=0.9, policy="greedy")
    assert mars.to_json() == before
    copy = mars.with_options(lambda_=0.9, service_energy=4)
    assert copy.planner["lambda"] == 0.9 and copy.planner["energy_split"] == {"service_energy": 4}
    assert mars.planner["lambda"] == 0.5


def test_planner_backend_by_name_equals_cli(binary, tmp_path):
    # CBC's MILP (SPEC §7 backends) on a small Table I case, where it takes seconds.
    path = generate(binary, tmp_path, 4, 4, 15, 3, 21)
    expected = cli_trace(binary, path, tmp_path, "--planner", "milp")
    got = eisp.run(eisp.load_scenario(path), planner="milp")
    assert got["policy"]["planner"] == "milp"
    assert_same_trace(got, expected)
