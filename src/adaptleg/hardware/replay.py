"""A recorded hardware log replayed offline through the knee board's estimators and controllers
(the board's own C, host build): the encoder words, the relayed ankle word and the load cell's
ADC counts of each tick, as the board read them, into a fresh board, and what it computes out —
the AIVSDE's rates, the knee law's θ and q_r, the force set-point and the current. With the
run's own configuration it reproduces what the board did (a test checks it to the bit); with
other gains (``overrides``) it says what they would have commanded on the same data.

It is open loop: the recorded leg does not answer the replayed commands.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from adaptleg.config import flatten, parse_toml, resolve_config
from adaptleg.errors import AdaptLegError
from adaptleg.firmware import bindings as fw
from adaptleg.firmware.board_configs import knee_board_config
from adaptleg.hardware.hardware_log import RAW_COLUMNS
from adaptleg.scenarios import get_scenario
from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
from adaptleg.simulation.run import Run, RunLayout

# What the replay computes, from the board's state after each tick.
REPLAYED = (
    ("dq_ankle_rad_per_s", "rad/s", lambda b: b.dq1),
    ("dq_knee_estimate_rad_per_s", "rad/s", lambda b: b.dq2),
    ("force_knee_n", "N", lambda b: b.measured_n),
    ("desired_force_knee_n", "N", lambda b: b.set_point_n),
    ("current_knee_a", "A", lambda b: b.current_a),
    ("qr_law_knee_rad", "rad", lambda b: b.knee.reference_position),
    ("theta_1", "N·m", lambda b: b.knee.theta[0]),
    ("theta_2", "N·m", lambda b: b.knee.theta[1]),
    ("theta_3", "kg·m²", lambda b: b.knee.theta[2]),
)


def read_hardware_log(directory: str | Path) -> tuple[str, dict, dict[str, np.ndarray]]:
    """(scenario, configuration, signals) of a hardware run directory."""
    import pyarrow.parquet as pq

    path = Path(directory)
    try:
        table = pq.read_table(path / "signals.parquet")
        config = flatten(parse_toml((path / "config.toml").read_text()))
    except (OSError, ValueError) as exc:
        raise AdaptLegError(f"{path}: not a run directory ({exc})") from None
    metadata = table.schema.metadata or {}
    scenario = metadata.get(b"scenario", b"").decode()
    signals = {name: table.column(name).to_numpy() for name in table.column_names}
    missing = [name for name in ("time_s", *dict(RAW_COLUMNS)) if name not in signals]
    if missing:
        raise AdaptLegError(f"{path}: no {', '.join(missing)}: not a hardware run's log "
                            "(adaptleg hardware run writes them)")  # fmt: skip
    if not len(signals["time_s"]):
        raise AdaptLegError(f"{path}: its log is empty (the link closed before the first "
                            "tick): nothing to replay")  # fmt: skip
    for name, _ in RAW_COLUMNS:  # what the board read: whole counts, or the log is damaged
        values = np.asarray(signals[name], dtype=float)
        bad = np.flatnonzero(~np.isfinite(values) | (values != np.round(values)))
        if bad.size:
            raise AdaptLegError(f"{path}: {name} = {float(values[bad[0]])!r} in row {bad[0]} "
                                "(allowed: whole counts, as the board read them)")  # fmt: skip
    return scenario, config, signals


def replay(directory: str | Path, overrides: list[str] | dict | None = None) -> Run:
    """The run at ``directory`` replayed through a fresh knee board configured by the run's
    configuration with ``overrides``; the signals the board computes, and its inputs."""
    return replay_log(*read_hardware_log(directory), overrides)


def replay_log(scenario: str, recorded: dict, signals: dict[str, np.ndarray],
               overrides: list[str] | dict | None = None) -> Run:
    """``replay`` of a log already read (``read_hardware_log``'s scenario, configuration and
    signals)."""
    config = resolve_config(get_scenario(scenario).check(recorded), overrides or [])
    setup = hybrid_setup_from_config(config)
    library = fw.library()
    init, tick, pins = fw.knee_board(library)
    board, board_config = fw.CKneeBoard(), knee_board_config(setup)
    knee = signals["knee_encoder_counts"].astype(np.int64)
    ankle = signals["ankle_relayed_counts"].astype(np.int64)
    adc = signals["load_cell_adc_counts"].astype(np.int64)
    init(ctypes.byref(board), ctypes.byref(board_config), float(ankle[0]), float(knee[0]))
    out = np.empty((len(knee), len(REPLAYED)))
    for row in range(len(knee)):
        pins.knee_encoder_counts = int(knee[row])
        pins.load_cell_adc = int(adc[row])
        tick(ctypes.byref(board), ctypes.byref(board_config), int(ankle[row]))
        out[row] = [read(board) for _, _, read in REPLAYED]
    replayed = {name: out[:, i] for i, (name, _, _) in enumerate(REPLAYED)}
    inputs = {name: signals[name] for name, _ in RAW_COLUMNS}
    units = {**{n: u for n, u, _ in REPLAYED}, **dict(RAW_COLUMNS)}
    return Run(scenario=scenario, time_s=signals["time_s"], signals={**inputs, **replayed},
               units=units, config=config, kernel_s=0.0, layout=RunLayout("replay"))  # fmt: skip


def replay_summary(run: Run, recorded: dict[str, np.ndarray]) -> dict[str, float]:
    """Max |replayed − recorded| of each replayed signal the log (its signals) also has."""
    return {name: float(np.max(np.abs(run.signal(name) - recorded[name])))
            for name in run.signals if name in recorded and name not in dict(RAW_COLUMNS)}

