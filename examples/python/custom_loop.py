"""Step the MPC in your own loop (here: a measurement with a constant 1 mm bias on z, something
simulate() does not offer) and compare with the unbiased run.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/custom_loop.py
"""
import numpy as np

import cdpr

scenario = cdpr.load_scenario("scenarios/paper_disturbance.yaml")
scenario.hold = 0.2  # shorter: the motion, then 0.2 s at the goal
controller = cdpr.make_controller(scenario, "mpc")
plant = cdpr.make_plant(scenario)
reference = cdpr.make_trajectory(scenario)
period = scenario.control_period
bias = np.array([0, 0, 1e-3, 0, 0, 0])  # m

state = plant.reset()
controller.reset(0.0, state, reference)
errors = []
last = round(scenario.duration / period)
for k in range(last + 1):
    t = k * period
    measured = plant.measure(t)
    tau = controller.step(t, cdpr.State(measured.pose + bias, measured.twist), reference)
    errors.append(plant.pose[2] - reference.sample(t)["pose"][2])
    if k < last:
        plant.advance(t, tau)

steady = np.mean(errors[-100:])
print(f"steady z error with a +1 mm sensor bias: {1e3 * steady:.3f} mm (the MPC follows the bias)")
assert -1.2e-3 < steady < -0.8e-3
