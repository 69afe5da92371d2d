"""Runs release the GIL (other Python threads keep running, a pool of runs works) and Ctrl-C
stops a long run cleanly."""
import _thread
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import cdpr
from conftest import PAPER


def test_a_run_releases_the_gil():
    scenario = cdpr.load_scenario(str(PAPER))
    worker = threading.Thread(target=cdpr.simulate, args=(scenario, "smc"))
    worker.start()
    python_ticks_during_the_run = 0
    while worker.is_alive():
        python_ticks_during_the_run += 1
        time.sleep(0.001)
    worker.join()
    # With the GIL held for the whole run this loop could not have turned while it ran.
    assert python_ticks_during_the_run > 10


def test_a_thread_pool_of_runs_gives_each_run_its_own_result():
    scenario = cdpr.load_scenario(str(PAPER))
    scenario.duration = 0.5
    alone = {name: cdpr.simulate(scenario, name).metrics for name in ("pid_plus", "smc")}
    with ThreadPoolExecutor(max_workers=4) as pool:
        names = ["pid_plus", "smc"] * 2
        runs = list(pool.map(lambda name: cdpr.simulate(scenario, name), names))
    for name, run in zip(names, runs):
        assert run.metrics["max_translation_error"] == alone[name]["max_translation_error"]
        assert run.metrics["energy"] == alone[name]["energy"]


def test_ctrl_c_stops_a_long_run():
    scenario = cdpr.load_scenario(str(PAPER))
    scenario.hold = 60.0  # a minute-long run, which the interrupt cuts short
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        cdpr.simulate(scenario, "smc")
    timer.join()
    assert time.monotonic() - start < 10.0
    # The module is still usable after the interrupt.
    scenario.duration = 0.05
    assert cdpr.simulate(scenario, "smc").complete
