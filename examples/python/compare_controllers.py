"""Run the paper's disturbance-rejection scenario with the three controllers (in a thread pool:
each run releases the GIL) and plot the translation error of each.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/compare_controllers.py [OUT.png]
"""
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import cdpr  # noqa: E402

scenario = cdpr.load_scenario("scenarios/paper_disturbance.yaml")
with ThreadPoolExecutor() as pool:
    runs = dict(zip(scenario.controllers,
                    pool.map(lambda name: cdpr.simulate(scenario, name), scenario.controllers)))

fig, ax = plt.subplots(figsize=(7, 3.5))
for name, run in runs.items():
    m = run.metrics
    print(f"{name:8s} max e_trans {1e3 * m['max_translation_error']:.3f} mm, "
          f"max tension {m['max_tension']:.0f} N, energy {m['energy']:.1f} J")
    ax.plot(run.timeseries["t"], 1e3 * run.timeseries["e_trans"], label=name)
ax.set_xlabel("t (s)")
ax.set_ylabel("translation error (mm)")
ax.set_yscale("log")
ax.legend()
fig.tight_layout()
if len(sys.argv) > 1:
    fig.savefig(sys.argv[1], dpi=100)
assert all(run.complete for run in runs.values())
