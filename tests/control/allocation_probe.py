"""Run each controller step in a compiled loop and print NRT allocations per extra step.

Executed by test_allocation_free.py in a subprocess with NUMBA_NRT_STATS=1 (it must be set
before numba is imported). Prints one line "name allocations" per controller.
"""

import numpy as np
from numba import njit
from numba.core.runtime import rtsys

from adaptleg import SagittalLeg
from adaptleg.compiled import spare_state
from adaptleg.control.ankle_pid import (
    ankle_pid_initial_state,
    ankle_pid_step,
    make_ankle_pid_params,
)
from adaptleg.control.force_adppi import adppi_initial_state, adppi_step, make_adppi_params
from adaptleg.control.force_mrac import make_mrac_params, mrac_initial_state, mrac_step
from adaptleg.control.force_pi import force_pi_initial_state, force_pi_step, make_force_pi_params
from adaptleg.control.knee_adaptive import (
    knee_adaptive_step,
    knee_initial_state,
    make_knee_adaptive_params,
)
from adaptleg.control.sagittal_adaptive import (
    make_sagittal_adaptive_params,
    sagittal_adaptive_step,
    sagittal_initial_state,
)
from adaptleg.estimation.aivsde import aivsde_initial_state, aivsde_step, make_aivsde_params

Z = np.zeros(2)


@njit
def sagittal_loop(p, s, spare, q, n):
    for i in range(n):
        q[0] = 0.01 * i
        _, new = sagittal_adaptive_step(p, s, q, Z, Z, Z, Z, 1e-3, spare)
        s, spare = new, s
    return s.theta[0]


@njit
def knee_loop(p, s, spare, n):
    for i in range(n):
        _, new = knee_adaptive_step(p, s, 0.0, 0.001 * i, 0.0, 0.0, Z, 0.0, 0.0, 0.0, 1e-3, spare)
        s, spare = new, s
    return s.theta[0]


@njit
def adppi_loop(p, s, spare, n):
    for i in range(n):
        _, new = adppi_step(p, s, 0.1 * i, 1.0, 1e-3, spare)
        s, spare = new, s
    return s.k_hat[0]


@njit
def ankle_loop(p, s, spare, q, n):
    for _ in range(n):
        _, new = ankle_pid_step(p, s, q, Z, 1e-3, spare)
        s, spare = new, s
    return s.integral[0]


@njit
def scalar_loop(pi, s_pi, mrac, s_mrac, aiv, s_aiv, n):
    for i in range(n):
        _, s_pi = force_pi_step(pi, s_pi, 0.1 * i, 1.0, 1e-3, s_pi)
        _, s_mrac = mrac_step(mrac, s_mrac, 0.1 * i, 1.0, 1e-3, s_mrac)
        _, s_aiv = aivsde_step(aiv, s_aiv, 0.1 * i, 1e-3, s_aiv)
    return s_pi.integral + s_mrac.theta_x + s_aiv.x0


def extra_allocations(run):
    """Allocations of run(1001) minus those of run(1): what 1000 more steps allocate."""
    run(1)
    before = rtsys.get_allocation_stats().alloc
    run(1)
    once = rtsys.get_allocation_stats().alloc - before
    before = rtsys.get_allocation_stats().alloc
    run(1001)
    return rtsys.get_allocation_stats().alloc - before - once


def main():
    leg = SagittalLeg.thor()
    sag = make_sagittal_adaptive_params(leg.parameters)
    s = sagittal_initial_state(Z, 0.5 * leg.theta_star())
    knee = make_knee_adaptive_params(leg.parameters.knee_actuator, use_knee_velocity_term=True)
    k = knee_initial_state(0.0, (1.0, -40.0, 1.7))
    adppi = make_adppi_params(
        0.6, 0.5, a=-0.01, b=100.0, phi_sine_rad_per_s=(86.0,), gamma_w=(1e-6, 1.0)
    )
    a = adppi_initial_state(adppi)
    pid = make_ankle_pid_params(3.0, 1.0, 0.1)
    p = ankle_pid_initial_state()
    q = np.array([0.01, -0.02])
    pi, mrac, aiv = (
        make_force_pi_params(0.2, 0.4),
        make_mrac_params(-5.0, 5.0, 1.0, 1.0),
        make_aivsde_params(),
    )
    cases = {
        "sagittal": lambda n: sagittal_loop(sag, s, spare_state(s), np.zeros(2), n),
        "knee": lambda n: knee_loop(knee, k, spare_state(k), n),
        "adppi": lambda n: adppi_loop(adppi, a, spare_state(a), n),
        "ankle_pid": lambda n: ankle_loop(pid, p, spare_state(p), q, n),
        "scalar_loops": lambda n: scalar_loop(
            pi,
            force_pi_initial_state(),
            mrac,
            mrac_initial_state(),
            aiv,
            aivsde_initial_state(0.0),
            n,
        ),
    }
    for name, run in cases.items():
        print(name, extra_allocations(run))


if __name__ == "__main__":
    main()
