"""eisp: energy-constrained active exploration under incremental-resolution symbolic perception.

The EISP planner of Kamale, Haesaert and Vasile (CDC 2023) from Python (SPEC §8):

    import eisp
    sc = eisp.load_scenario("scenarios/mars.json")
    trace = eisp.run(sc)                  # the dict `eisp run --trace` writes
    m = eisp.Mission(sc, external=True)   # observations from your perception
    m.arrive({(0, 1): "Rock"}); p = m.plan(); m.advance(p)

See docs/python.md for a worked example.
"""

from ._eisp import (
    InputError,
    Mission,
    RuleViolation,
    Scenario,
    __version__,
    evaluate,
    load_scenario,
    oracle,
    planner_options,
    policy_names,
    run,
    scenario_from_json,
)

__all__ = [
    "InputError",
    "Mission",
    "RuleViolation",
    "Scenario",
    "__version__",
    "evaluate",
    "load_scenario",
    "oracle",
    "planner_options",
    "policy_names",
    "run",
    "scenario_from_json",
]
