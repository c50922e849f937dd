"""The boards' telemetry as the rows of a hybrid run: the run directory of a hardware run is the
one a simulated run writes (the columns of ``simulation.hybrid_loop.COLUMNS``, with their units),
so every metric, figure and comparison applies to it; and the knee board's raw inputs besides
(``RAW_COLUMNS``: its encoder word, the relayed ankle word, the load cell's ADC counts), so that
a log can be replayed through the board's estimators and controllers (``replay``).

What a leg cannot measure is taken from what its boards measured: the joint angles are the
encoders', the rates the AIVSDE's, the knee force the filtered load cell's; the reference q_r
between the knee law's samples is advanced from the sample the board reported, as the simulation
logs it (a knee_slow of tick k carries q_r of tick k + the law's period, as the law advanced it,
and comes before tick k's knee_fast); the hip's position follows from the measured angles; the
pushes are the scenario's plan.
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.control.reference_model import reference_advance, reference_input
from adaptleg.firmware.board_configs import knee_board_config
from adaptleg.link.messages import LINK_COUNTS
from adaptleg.models.sagittal_dynamics import hip_position_entries
from adaptleg.scenarios.registry import draw_figures
from adaptleg.simulation.hybrid_loop import COLUMNS, THETA_NAMES
from adaptleg.simulation.pushes import hip_force_at
from adaptleg.simulation.run import Metric, Run, RunLayout, run_from_log
from adaptleg.simulation.trajectory import desired_at

# Ticks of records kept for rows still to be made (5 s at the knee's 1 kHz). A host reads one
# link and then the other, and on a loaded machine a link's messages come in bursts: each knee
# record must still meet its ankle record. With 64, bursts of a tenth of a second made rows from
# the knee's older relayed angle instead, and a run's log depended on the machine's load.
KEPT = 5000
RAW_COLUMNS = (("knee_encoder_counts", "counts"), ("ankle_relayed_counts", "counts"),
               ("load_cell_adc_counts", "counts"))  # fmt: skip
HARDWARE_COLUMNS = (*COLUMNS, *RAW_COLUMNS)


class HardwareLog:
    """Rows of ``COLUMNS`` from the knee and ankle boards' telemetry, by the knee board's tick."""

    def __init__(self, setup) -> None:
        self.setup = setup
        c = setup.controllers
        self._rad_per_count = 2.0 * math.pi / 2.0**c.encoder_bits
        self._wn = c.knee.reference.omega_n_rad_per_s[0]
        self._zeta = c.knee.reference.zeta[0]
        self._q2_start = float(knee_board_config(setup).q2_0)  # float32, as the board has it
        self._every = setup.knee_steps // setup.timing.controller_steps  # ticks per law sample
        self._slow: dict | None = None
        self._ankle_slow: dict | None = None
        self._tick = -1  # the last row's
        # (tick, q_r, dq_r, r) of the law's samples, oldest first: the one a row's q_r grows
        # from, with the reference model's input r of that tick (5.8), computed once per sample
        self._held: list[tuple[int, float, float, float]] = []
        self._ankle: dict[int, dict] = {}
        self._last_ankle: dict | None = None  # the last row's own ankle record
        self._newest_ankle = -1
        # knee_fast records (with the knee_slow before them) whose ankle record may still come:
        # the two boards' links are read one after the other, in any order
        self._waiting: list[tuple[dict, dict]] = []
        self.rows: list[list[float]] = []
        self.faults: list[dict] = []

    def add(self, board: str, name: str, values: dict) -> None:
        """Take one telemetry message."""
        if name == "knee_slow":
            self._slow = values
            self._held.append(self._sample(values["tick"] + self._every, values["reference_rad"],
                                           values["reference_rad_per_s"]))  # fmt: skip
            del self._held[:-KEPT]
        elif name == "ankle_slow":
            self._ankle_slow = values
        elif name == "ankle_fast":
            self._ankle[values["tick"]] = values
            self._newest_ankle = max(self._newest_ankle, values["tick"])
            if len(self._ankle) > KEPT:  # the oldest (they come in tick order) is done with
                del self._ankle[next(iter(self._ankle))]
            self._make_rows()
        elif name == "knee_fast" and self._slow is not None and values["tick"] > self._tick:
            self._tick = values["tick"]  # (a tick that ran no law, a fault's, repeats the last)
            self._waiting.append((values, self._slow))
            self._make_rows()
        elif name == "fault":
            self.faults.append({"board": board, **values})

    def _make_rows(self, flush: bool = False) -> None:
        """The rows of the waiting knee records whose ankle record has come, or will not (a
        later one has, or the ankle has gone quiet for ``KEPT`` ticks, or ``flush``)."""
        while self._waiting:
            fast, slow = self._waiting[0]
            wanted = fast["ankle_tick"] + 1
            if not (flush or wanted in self._ankle or self._newest_ankle > wanted
                    or len(self._waiting) > KEPT):  # fmt: skip
                return
            self._waiting.pop(0)
            self.rows.append(self._row(fast, slow))

    def _row(self, fast: dict, slow: dict) -> list[float]:
        s, rpc = self.setup, self._rad_per_count
        t = fast["tick"] * s.timing.controller_period_s
        # The ankle's record of the same tick of the leg: the one after the relayed angle the
        # knee used (the host's relay is a tick late); lost, its angle is the knee's relayed
        # one and the rest is held from the ankle's last record, as a board holds a lost relay
        # (with zeros the row's ankle error was its whole desired angle: 8° at 1 % lost).
        ankle = self._ankle.get(fast["ankle_tick"] + 1)
        q1 = (ankle["pitch_counts"] if ankle else fast["ankle_counts"]) * rpc
        if ankle is None:
            ankle = self._last_ankle
        else:
            self._last_ankle = ankle
        q2 = fast["knee_counts"] * rpc
        qr, dqr = self._reference(fast["tick"])
        currents = (fast["current_a"], ankle["current_1_a"] if ankle else 0.0,
                    ankle["current_2_a"] if ankle else 0.0)  # fmt: skip
        limited = fast["limited"] or (ankle["limited"] if ankle else 0)
        values = {
            "q_ankle_rad": q1, "q_knee_rad": q2, "dq_ankle_rad_per_s": fast["dq_ankle"],
            "dq_knee_rad_per_s": fast["dq_knee"],
            "q_roll_rad": (ankle["roll_counts"] * rpc) if ankle else 0.0,
            "qm_knee_rad": q2, "dq_knee_estimate_rad_per_s": fast["dq_knee"],
            "qr_knee_rad": qr, "dqr_knee_rad_per_s": dqr,
            "qd_knee_rad": desired_at(s.trajectory, 0, t)[0],
            "qd_ankle_rad": ankle["desired_pitch_rad"] if ankle else 0.0,
            "force_knee_n": fast["force_n"], "desired_force_knee_n": fast["set_point_n"],
            "current_knee_a": currents[0], "current_ankle_1_a": currents[1],
            "current_ankle_2_a": currents[2], "current_limited": float(limited),
            "current_folded_back": 0.0,  # the drives' own state: the boards do not report it
            "hip_x_m": hip_position_entries(q1, q2, s.plant.leg)[0],
            "hip_force_x_n": hip_force_at(s.plant.pushes, t)[0],
            "theta_1": slow["theta_1"], "theta_2": slow["theta_2"], "theta_3": slow["theta_3"],
            "fault_count": float(max(slow["knee_faults"], slow["force_faults"])),
        }  # fmt: skip
        values["knee_encoder_counts"] = fast["knee_counts"]
        values["ankle_relayed_counts"] = fast["ankle_counts"]
        values["load_cell_adc_counts"] = fast["adc"]
        return [t, *(float(values[n]) for n, _ in HARDWARE_COLUMNS)]

    def _sample(self, tick: int, qr: float, dqr: float) -> tuple[int, float, float, float]:
        """A law sample of ``tick``, with its reference input r."""
        t = tick * self.setup.timing.controller_period_s
        return tick, qr, dqr, reference_input(self._wn, self._zeta,
                                              *desired_at(self.setup.trajectory, 0, t))

    def _reference(self, tick: int) -> tuple[float, float]:
        """q_r, dq_r at ``tick``: advanced from the law's last sample at or before it."""
        if not self.rows:  # the run's first tick: the law starts q_r at its configured start
            self._held.insert(0, self._sample(tick, self._q2_start, 0.0))
        # the latest sample at or before the tick (the oldest kept, when that one was lost)
        start, qr, dqr, r = next((h for h in reversed(self._held) if h[0] <= tick),
                                 self._held[0])  # fmt: skip
        period = self.setup.timing.controller_period_s
        return reference_advance(self._wn, self._zeta, qr, dqr, r, (tick - start) * period)

    def keep_ticks(self, ticks: int) -> None:
        """The rows of every record received; then keep those of the first ``ticks`` ticks."""
        self._make_rows(flush=True)
        period = self.setup.timing.controller_period_s
        self.rows = [r for r in self.rows if round(r[0] / period) < ticks]

    def run(self, name: str, config: dict) -> Run:
        """The log as a hybrid ``Run`` (its metrics those of a simulated one)."""
        from adaptleg.scenarios.hybrid_experiments import add_hybrid_metrics

        self._make_rows(flush=True)
        table = np.array(self.rows, dtype=float).reshape(-1, 1 + len(HARDWARE_COLUMNS))
        layout = RunLayout("hybrid", joints=("knee",), theta=THETA_NAMES,
                           pushes=self.setup.plant.pushes)  # fmt: skip
        run = run_from_log(name, config, table, HARDWARE_COLUMNS, 0.0, layout)
        if len(self.rows) > 1:
            add_hybrid_metrics(run, self.setup, name)
        run.metrics.update(self._link_metrics())
        run.draw_figures = draw_figures  # the scenario's figures, as for a simulated run
        return run

    def _link_metrics(self) -> dict[str, Metric]:
        """What the link lost: the knee ticks without a row, and each board's counts of its
        links (its last slow telemetry): the host's frames that failed their CRC or never
        came, the receptions its UARTs lost or dropped."""
        period = self.setup.timing.controller_period_s
        ticks = round(self.rows[-1][0] / period) + 1 if self.rows else 0
        metrics = {"link.missing_samples": Metric(ticks - len(self.rows), "samples")}
        for board, slow in (("knee", self._slow), ("ankle", self._ankle_slow)):
            for field in LINK_COUNTS:
                unit = ("overruns" if "overruns" in field.name
                        else "bytes" if "uart" in field.name else "frames")  # fmt: skip
                value = int(slow[field.name]) if slow else 0
                metrics[f"link.{board}_{field.name}"] = Metric(value, unit)
        return metrics
