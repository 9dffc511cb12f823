"""Missions with external observations (SPEC §8): driven by observations copied from the hidden
environment they equal the simulated mission; every bad observation raises eisp.InputError naming
the cell and changes nothing."""

import math

import pytest

import eisp
from conftest import generate, mars_with_blocks, observation_from_chains, without_timings

PLANNING = {"eisp", "eisp-adaptive"}


def drive(m, chains, D, planning, on_arrival=None):
    """Runs an external mission to the goal on perfect observations; returns its steps."""
    steps = []
    while True:
        if on_arrival:
            on_arrival(m)
        served = m.arrive(observation_from_chains(chains, m.cell, D))
        step = {"t": m.t, "cell": list(m.cell), "serviced": served, "energy_left": m.energy_left,
                "motion_energy_left": m.motion_energy_left, "service_energy_left": m.service_energy_left,
                "knowledge": m.knowledge()}
        steps.append(step)
        if m.at_goal:
            return steps
        if planning:
            step["rewards"] = [[None if math.isnan(v) else v for v in row] for row in m.rewards().tolist()]
            p = m.plan()
            step["plan"], step["objective"] = [list(c) for c in p["cells"]], p["objective"]
            m.advance(p)
        else:
            m.move(m.decide()["next"])


def expected_steps(trace, planning):
    keys = ["t", "cell", "serviced", "energy_left", "motion_energy_left", "service_energy_left", "knowledge"]
    out = []
    for s in trace["steps"]:
        e = {k: s[k] for k in keys}
        if planning and s["plan"] is not None:
            e.update(rewards=s["rewards"], plan=s["plan"], objective=s["objective"])
        out.append(e)
    return out


def scenarios(binary, mars_path, tmp_path):
    yield eisp.load_scenario(mars_path)
    yield eisp.scenario_from_json(mars_with_blocks(mars_path, [(2, 2), (4, 5), (6, 0)]))
    for seed in (31, 32):
        yield eisp.load_scenario(generate(binary, tmp_path, 6, 6, 23, 4, seed))


@pytest.mark.parametrize("policy", eisp.policy_names())
def test_external_mission_equals_simulated(binary, mars_path, tmp_path, policy):
    planning = policy in PLANNING
    for sc in scenarios(binary, mars_path, tmp_path):
        trace = eisp.run(sc, policy=policy)
        m = eisp.Mission(sc, external=True, policy=policy)
        assert m.external and m.policy == policy
        got = drive(m, trace["environment"], sc.D, planning)
        assert got == expected_steps(trace, planning)
        assert without_timings(m.result) == without_timings(trace["result"])


def test_cells_not_given_keep_their_knowledge(mars):
    m = eisp.Mission(mars, external=True)
    assert m.arrive({(0, 2): "Rock", (1, 1): "Soil", (0, 1): "Sedimentary", (0, 0): "No_Sample"}) is None
    k = m.knowledge()
    assert k[0][2] == {"symbol": "Rock", "level": 2} and k[0][1] == {"symbol": "Sedimentary", "level": 1}
    assert k[1][0] == {"symbol": None, "level": 3} and k[0][0] == {"symbol": "No_Sample", "level": 0}
    m.advance(m.plan())
    m.arrive({})  # nothing seen: nothing changes
    assert m.knowledge() == k


def test_a_target_found_is_serviced_by_the_policys_rule(mars):
    m = eisp.Mission(mars, external=True, service_energy=3)
    assert m.arrive({(0, 0): "Fossil"}) == {"symbol": "Fossil", "reward": 8.0}
    assert (m.service_energy_left, m.energy_left, m.result["service_reward"]) == (0, 19, 8.0)


def contradiction(level2):
    """A level-1 symbol that does not refine the level-2 symbol `level2` (Mars refinement)."""
    return "Organic_Soil" if level2 == "Rock" else "Sedimentary"


# Each case: (name, bad cells to add to a good observation at the robot's second cell (0, 1) or
# (1, 0), the message's path and problem). `env` is the hidden environment, `at` the robot's cell.
def bad_cases(env, at):
    r, c = at
    return [
        ("outside the grid", {(8, 0): "Rock"}, "observation[8,0]", "outside the grid"),
        ("negative cell", {(-1, c): "Rock"}, f"observation[-1,{c}]", "outside the grid"),
        ("out of range", {(r + 3, c): "Rock"}, f"observation[{r + 3},{c}]", "beyond the range D = 2"),
        ("not a symbol of that level", {(r, c + 1): "Fossil"}, f"observation[{r},{c + 1}]",
         'is not a symbol of level 1'),
        ("unknown symbol", {(r + 2, c): "Unobtainium"}, f"observation[{r + 2},{c}]", 'is not a symbol of level 2'),
        ("level-2 symbol at the robot's cell", {(r, c): "Rock"}, f"observation[{r},{c}]", "not a symbol of level 0"),
        ("contradicts the knowledge", {(0, 2) if at == (0, 1) else (2, 0): contradiction(
            env[0][2][0] if at == (0, 1) else env[2][0][0])}, "observation[0,2]" if at == (0, 1) else "observation[2,0]",
         "contradicts the cell's knowledge"),
        ("not a string", {(r, c + 1): 3}, f"observation[{r},{c + 1}]", "a symbol is a name"),
        ("not a cell", {"r1c1": "Rock"}, "observation", "a cell is a (row, col) pair"),
        ("a triple", {(1, 1, 1): "Rock"}, "observation", "a cell is a (row, col) pair"),
    ]


@pytest.mark.parametrize("index", range(10))
def test_bad_observation_raises_naming_the_cell_and_changes_nothing(mars, index):
    trace = eisp.run(mars)
    env, D = trace["environment"], mars.D
    m = eisp.Mission(mars, external=True)
    checked = []

    def inject(mission):
        if mission.t != 0:  # at the second arrival, with knowledge from the first
            return
        name, bad, path, problem = bad_cases(env, mission.cell)[index]
        good = observation_from_chains(env, mission.cell, D)
        before = (mission.knowledge(), mission.t, mission.energy_left, mission.cell, mission.result)
        with pytest.raises(eisp.InputError) as raised:
            mission.arrive({**good, **bad})
        assert str(raised.value).startswith(f"{path}: ") and problem in str(raised.value), name
        assert raised.value.path == path
        assert (mission.knowledge(), mission.t, mission.energy_left, mission.cell, mission.result) == before
        checked.append(name)

    got = drive(m, env, D, True, on_arrival=inject)
    assert len(checked) == 1
    # After the refused observation the mission goes on as the simulated one.
    assert got == expected_steps(trace, True)


def test_bad_observation_on_a_blocked_cell(mars_path):
    sc = eisp.scenario_from_json(mars_with_blocks(mars_path, [(1, 1)]))
    m = eisp.Mission(sc, external=True)
    with pytest.raises(eisp.InputError, match=r"^observation\[1,1\]: the cell is blocked"):
        m.arrive({(0, 2): "Rock", (1, 1): "Rock"})
    assert m.t == -1 and m.knowledge()[0][2] == {"symbol": None, "level": 3}
    assert m.arrive({(0, 2): "Rock"}) is None and m.t == 0


def test_observation_and_mission_kind_must_match(mars):
    with pytest.raises(eisp.InputError, match="^observation: an external mission needs"):
        eisp.Mission(mars, external=True).arrive()
    with pytest.raises(eisp.InputError, match="^observation: a simulated mission observes"):
        eisp.Mission(mars).arrive({(0, 0): "No_Sample"})
    with pytest.raises(eisp.InputError, match="^observation: an observation is a dict"):
        eisp.Mission(mars, external=True).arrive([((0, 0), "No_Sample")])
    with pytest.raises(RuntimeError, match="observations come from the caller"):
        eisp.Mission(mars, external=True).environment()
