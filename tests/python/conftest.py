"""Fixtures of the Python tests (SPEC §8): the eisp module comes from PYTHONPATH (build/python),
the command-line tool from EISP_BINARY and the scenarios from EISP_SCENARIOS, as CTest sets them
(tests/CMakeLists.txt), never from the working directory."""

import copy
import json
import os
import subprocess

import pytest

import eisp

# nodes_explored too: with several planner threads a parallel pass counts the nodes its threads
# reach before the proof stops them, which depends on their interleaving (docs/formats.md).
TIMINGS = {"solve_ms", "decide_ms", "planning_ms", "nodes_explored"}


def env_path(name):
    value = os.environ.get(name)
    assert value, f"{name} is not set: run the Python tests through ctest (tests/CMakeLists.txt)"
    return value


@pytest.fixture(scope="session")
def binary():
    return env_path("EISP_BINARY")


@pytest.fixture(scope="session")
def mars_path():
    return os.path.join(env_path("EISP_SCENARIOS"), "mars.json")


@pytest.fixture(scope="session")
def mars(mars_path):
    return eisp.load_scenario(mars_path)


@pytest.fixture(scope="session")
def test_data():
    return env_path("EISP_TEST_DATA")


def cli(binary, *args, expect=0):
    """Runs the eisp tool; returns (stdout, stderr), asserting its exit code."""
    done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
    assert done.returncode == expect, f"eisp {' '.join(map(str, args))}: exit {done.returncode}\n{done.stderr}"
    return done.stdout, done.stderr


def cli_trace(binary, scenario_path, tmp_path, *flags):
    """The trace `eisp run SCENARIO --trace FILE [flags]` writes."""
    out = tmp_path / f"trace{len(list(tmp_path.iterdir()))}.json"
    cli(binary, "run", scenario_path, "--quiet", "--trace", out, *flags)
    return json.loads(out.read_text())


def generate(binary, tmp_path, rows, cols, energy, targets, seed):
    """A scenario file from `eisp generate` (as paper Table I draws them)."""
    out = tmp_path / f"g_{rows}x{cols}_{targets}_{seed}.json"
    cli(binary, "generate", "--rows", rows, "--cols", cols, "--energy", energy, "--targets", targets, "--seed", seed,
        "--out", out)
    return out


def without_timings(value):
    """The value with every timing field (and the node count: both vary from run to run) removed."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def mars_with_blocks(mars_path, blocked, cost=None):
    """Mars with blocked cells (and an optional cost grid), as a scenario dict."""
    document = json.loads(open(mars_path).read())
    document = copy.deepcopy(document)
    document["grid"]["blocked"] = [list(c) for c in blocked]
    document["grid"]["cost"] = cost
    return document


def observation_from_chains(chains, robot, D):
    """What the robot at `robot` sees of hidden chains (level D first, None for blocked cells):
    every free cell within D as its symbol of the level of its distance (SPEC §2)."""
    r0, c0 = robot
    seen = {}
    for r, row in enumerate(chains):
        for c, chain in enumerate(row):
            d = abs(r - r0) + abs(c - c0)
            if chain is not None and d <= D:
                seen[(r, c)] = chain[D - d]
    return seen
