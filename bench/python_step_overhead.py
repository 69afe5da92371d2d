"""How much a Python loop adds per control step: the same closed loop run by simulate() (the C++
loop) and stepped from Python (plant.measure, controller.step, plant.advance), per controller;
then a thread pool of runs against the same runs one after another.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_step_overhead.py [--repeat 3]

Prints µs per step (best of the repeats). docs/python.md reports the numbers.
"""
import argparse
import time
from concurrent.futures import ThreadPoolExecutor

import cdpr


def python_loop(scenario, name):
    controller = cdpr.make_controller(scenario, name)
    plant = cdpr.make_plant(scenario)
    reference = cdpr.make_trajectory(scenario)
    period = scenario.control_period
    last = round(scenario.duration / period)
    controller.reset(0.0, plant.reset(), reference)
    for k in range(last + 1):
        t = k * period
        tau = controller.step(t, plant.measure(t), reference)
        if k < last:
            plant.advance(t, tau)
    return last + 1


def best_seconds(function, repeat):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="scenarios/paper_disturbance.yaml")
    parser.add_argument("--duration", type=float, default=2.0, help="simulated s per run")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    scenario = cdpr.load_scenario(args.scenario)
    scenario.duration = args.duration
    steps = round(args.duration / scenario.control_period) + 1
    print(f"{args.scenario}, {steps} steps per run, best of {args.repeat}")
    print(f"{'controller':10s} {'C++ loop':>10s} {'Python loop':>12s} {'overhead':>10s}  (µs/step)")
    for name in scenario.controllers:
        # The C++ loop as simulate() runs it, without turning its texts into Python objects (it
        # still records every sample and formats timeseries.csv, which the Python loop does not).
        cpp = best_seconds(lambda: cdpr._cdpr.run_scenario(scenario, name), args.repeat) / steps * 1e6
        py = best_seconds(lambda: python_loop(scenario, name), args.repeat) / steps * 1e6
        print(f"{name:10s} {cpp:10.1f} {py:12.1f} {py - cpp:10.1f}")
    names = scenario.controllers * 2
    sequential = best_seconds(lambda: [cdpr.simulate(scenario, n) for n in names], 1)
    with ThreadPoolExecutor(max_workers=2) as pool:
        pooled = best_seconds(lambda: list(pool.map(lambda n: cdpr.simulate(scenario, n), names)), 1)
    print(f"{len(names)} runs: one after another {sequential:.2f} s, thread pool of 2 {pooled:.2f} s "
          f"(speed-up {sequential / pooled:.2f})")


if __name__ == "__main__":
    main()
