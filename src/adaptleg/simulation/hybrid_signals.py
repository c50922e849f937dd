"""What Fig. 5.9's loops log besides the plant's state, in one typed structure, and their log.

The composed loop (``composed_loops.simulate_hybrid_composed``) and the boards' C code in the
loop (``firmware.board_in_the_loop``) fill a ``HybridSignals`` at every 1 kHz sample;
``hybrid_log`` reads it with the plant's state in the order of the fused loop's columns
(``hybrid_loop.columns_of``), so the three runs share their columns by construction.
"""

from __future__ import annotations

from dataclasses import dataclass

from adaptleg.simulation.hybrid_loop import COLUMNS
from adaptleg.simulation.logger import Logger
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.pushes import hip_force_at


@dataclass(slots=True)
class HybridSignals:
    """The last 1 kHz sample's values (SI units; the knee's between its own samples)."""

    q_knee_measured_rad: float = 0.0  # the knee encoder's reading
    dq_knee_estimate_rad_per_s: float = 0.0  # the AIVSDE's estimate of q̇2
    reference: tuple[float, float] = (0.0, 0.0)  # the knee's (q_r, q̇_r), run on from its sample
    qd_knee_rad: float = 0.0
    qd_ankle_rad: float = 0.0  # the squat law's (5.47)
    force_knee_n: float = 0.0  # the knee load cell's force, noise-free
    set_point_n: float = 0.0  # the knee law's force, the force loop's set point
    currents_a: tuple[float, float, float] = (0.0, 0.0, 0.0)  # knee, ankle 1, ankle 2
    limited: float = 0.0  # 1.0 when a drive limited its current
    folded_back: float = 0.0  # 1.0 when a drive's limit was folded back to its continuous current
    hip_x_m: float = 0.0
    law_values: tuple[float, ...] = (0.0, 0.0, 0.0)  # the knee law's own (θ of the thesis's)
    fault_count: float = 0.0  # the largest of the loops' consecutive faults


def hybrid_log(plant: Plant, signals: HybridSignals, period_s: float,
               columns=COLUMNS) -> Logger:  # fmt: skip
    """The log of ``columns`` every ``period_s`` (``hybrid_loop.columns_of`` the knee's law;
    the thesis's law's by default): the plant's state and time, and ``signals``."""
    pushes = plant.dynamics.pushes

    def row() -> list[float]:
        x, s = plant.state, signals
        return [x[0], x[1], x[2], x[3], x[4], s.q_knee_measured_rad, s.dq_knee_estimate_rad_per_s,
                s.reference[0], s.reference[1], s.qd_knee_rad, s.qd_ankle_rad, s.force_knee_n,
                s.set_point_n, *s.currents_a, s.limited, s.folded_back, s.hip_x_m,
                hip_force_at(pushes, plant.time_s)[0], *s.law_values, s.fault_count]  # fmt: skip

    return Logger.of_rows(columns, period_s, row)
