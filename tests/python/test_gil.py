"""The GIL is released while eisp computes (SPEC §8): another Python thread runs meanwhile."""

import threading
import time

import eisp
from conftest import generate

CASES = [{"rows": 8, "cols": 8, "energy": 29, "targets": 6}]


def ticks_during(call):
    """How often the main thread woke up (1 ms sleeps) while `call` ran in another thread. With
    the GIL held for the whole call the main thread could not run until it returned: a tick or
    two at most (as for a builtin like sum(range(10**7)), which holds it)."""
    inside = threading.Event()
    done = threading.Event()

    def worker():
        inside.set()
        call()
        done.set()

    thread = threading.Thread(target=worker)
    thread.start()
    inside.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    thread.join()
    return ticks


def test_evaluate_releases_the_gil():
    # Two 8x8 scenarios with E = 29 take well over 100 ms of planning and F.I.
    assert ticks_during(lambda: eisp.evaluate(cases=CASES, scenarios=2, jobs=1, policies=["eisp", "eisp-adaptive"])) >= 10


def test_plan_and_run_release_the_gil(binary, tmp_path):
    # CBC's MILP on a 5x5 Table I scenario: tens of milliseconds for the first plan, a few hundred
    # for the mission.
    sc = eisp.load_scenario(generate(binary, tmp_path, 5, 5, 17, 3, 3))
    m = eisp.Mission(sc, planner="milp")
    m.arrive()
    assert ticks_during(m.plan) >= 10
    assert ticks_during(lambda: eisp.run(sc, planner="milp")) >= 10
