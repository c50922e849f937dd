"""Register a force law of one's own and run a force rig with it; prints "ok" (or fails).

Run by test_force_laws.py in a subprocess with its own NUMBA_CACHE_DIR: the classes defined here
must not enter the shared compile cache's index.
"""

from typing import NamedTuple

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.control.force_laws import ForceLaw, register_force_law
from adaptleg.estimation.filters import make_low_pass_params
from adaptleg.scenarios.force_experiments import PRELOAD_N, build_force_rig
from adaptleg.simulation.force_loop import ForceLoopSetup, simulate_force_rig
from adaptleg.simulation.force_trajectory import force_trajectory
from adaptleg.simulation.timing import make_timing


class ProportionalGains(NamedTuple):
    kp: float


class ProportionalState(NamedTuple):
    output: float


@kernel(inline="always")
def _proportional_step(gains, state, measured, desired, dt, spare):
    output = gains.kp * (measured - desired)  # e_f = x − x_d (4.1), the PI's convention
    return output, ProportionalState(output)


@kernel(inline="always")
def _proportional_logged(state):
    return (state[0], 2.0 * state[0])


def main():
    law = ForceLaw(lambda config: ProportionalGains(0.3),
                   lambda g, c, o: ProportionalState(o), -1.0,
                   _proportional_step, _proportional_logged,
                   (("output_a", "A", "u"), ("twice_a", "A", "2u")))  # fmt: skip
    register_force_law("P", ProportionalGains, law)
    config = {"actuator_file": "", "leg_file": "", "payload_kg": 0.0,
              "joint_damping_n_m_s": 0.0, "gains.kp": 0.3}  # fmt: skip
    actuator, rig, _ = build_force_rig(config, inverted=False, command_sign=-1.0)
    timing = make_timing(0.5, 10_000.0, 1000.0, 1000.0)
    x0 = [PRELOAD_N / rig.transmission.stiffness_n_per_m, 0.0, 0.0, 0.0, 0.0]
    setup = ForceLoopSetup(rig, np.array(x0), actuator.load_cell, make_low_pass_params(50.0), "P",
                           ProportionalGains(0.3), ProportionalState(0.0),
                           force_trajectory([0.0], [PRELOAD_N], 20.0, 5.0, 0.0))  # fmt: skip
    run = simulate_force_rig(setup, timing, 1)
    np.testing.assert_array_equal(run.signals["twice_a"], 2.0 * run.signals["output_a"])
    np.testing.assert_array_equal(run.signals["output_a"], run.signals["controller_output_a"])
    assert run.layout.force_controller == "P" and run.units["output_a"] == "A"
    print("ok")


if __name__ == "__main__":
    main()
