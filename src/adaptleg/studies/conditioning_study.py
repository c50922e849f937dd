"""The thesis's first recommendation, measured: condition the load cell's signal before its ADC
(chapter 6). Under the lab profile (``realism = "lab"``), each conditioning of
``CONDITIONINGS`` — analog RC and Butterworth filters over a range of cutoffs, oversampling with
a boxcar decimator (``simulation.signal_conditioning``) — against the thesis's bench without
any, on the observations it was meant to fix: the stand (MRAC's ringing, ADP-PI's and PI's
tracking), the inverted leg, the squats (the 70 lb oscillation, the 20 lb velocity vibration,
the knee's error). Each figure is the mean over ``SEEDS`` noise draws: a realization of the
noise moves the squats' oscillation by as much as a filter does. What each costs and gives is
computed from its response: its delay and its phase at the mounts' resonance, its gain at the
drives' PWM pickup, the broadband noise it leaves. ``adaptleg conditioning-study`` prints it
(docs/experiments.md, "Conditioning the load cell's signal"); D29 has the decisions.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from adaptleg.scenarios.conditioning_options import CONDITIONING_DEFAULTS
from adaptleg.scenarios.lab_realism import load_lab_profile
from adaptleg.scenarios.registry import get_scenario
from adaptleg.simulation.actuator_parameters import load_actuator_description, reflected_mass
from adaptleg.simulation.sensors import counts_per_newton
from adaptleg.simulation.signal_conditioning import chain_response, conditioned_noise
from adaptleg.studies.figure_format import to_markdown

SEEDS = tuple(range(1, 9))
PERIOD_S = 1e-3  # the force loops' and the boards' 1 kHz
NOISE_SAMPLES = 20_000


@functools.cache
def mount_resonance_hz() -> float:
    """The nut on the load cell and the printed mounts: the actuator's series stiffness on the
    rotor's reflected mass (1000 N/mm on 33 kg: 28 Hz), where a lag costs the force loop. Read
    from the actuator's description once (every column asks for it)."""
    actuator = load_actuator_description()
    mass = reflected_mass(actuator.motor, actuator.transmission)
    return math.sqrt(actuator.transmission.stiffness_n_per_m / mass) / (2 * math.pi)


class Conditioning(NamedTuple):
    """A column: its label and its settings (``conditioning.*``)."""

    label: str
    analog_order: int = 0
    analog_cutoff_hz: float = CONDITIONING_DEFAULTS["conditioning.analog_cutoff_hz"]
    oversampling: int = 1

    @property
    def overrides(self) -> list[str]:
        return [f"conditioning.analog_order={self.analog_order}",
                f"conditioning.analog_cutoff_hz={self.analog_cutoff_hz}",
                f"conditioning.oversampling={self.oversampling}"]  # fmt: skip


NONE = Conditioning("none (the thesis's bench)")
CONDITIONINGS = (
    NONE,
    *(Conditioning(f"RC {f / 1000:g} kHz" if f >= 1000 else f"RC {f:g} Hz", 1, f)
      for f in (10_000.0, 5000.0, 2000.0, 1000.0, 500.0)),
    *(Conditioning(f"Butterworth {f / 1000:g} kHz", 2, f) for f in (5000.0, 2000.0, 1000.0)),
    Conditioning("8 conversions averaged", oversampling=8),
)  # fmt: skip


class Observation(NamedTuple):
    """A row: what the thesis saw, the run that measures it, its metric and unit."""

    text: str
    scenario: str
    overrides: tuple[str, ...]
    metric: str
    unit: str


OBSERVATIONS = (
    Observation("MRAC rings on the stand (Figs 4.8-4.9)", "stand-mrac", (), "force.oscillation",
                "N"),
    Observation("ADP-PI on the stand (Fig. 4.10)", "stand-adppi", (), "force.oscillation", "N"),
    Observation("PI tracks a 10 rad/s sine on the stand", "stand-pi-sine", (), "force.rms_error",
                "N"),
    Observation("inverted leg: PI's force tracking (Fig. 4.16)", "inverted-pi", (),
                "force.rms_error", "N"),
    Observation("70 lb squat: oscillation visible in position", "squat", ("payload_lb=70",),
                "knee.position_oscillation_p2p", "° p-p"),
    Observation("20 lb squat: velocity vibrates (Fig. 5.21)", "squat", ("payload_lb=20",),
                "knee.velocity_oscillation", "°/s"),
    Observation("70 lb squat: the knee's largest error", "squat", ("payload_lb=70",),
                "knee.max_abs_position_error", "°"),
)  # fmt: skip


class Column(NamedTuple):
    """A conditioning's figures: each observation's mean over the seeds and its spread (the
    standard deviation), and what its response costs and gives."""

    conditioning: Conditioning
    means: tuple[float, ...]
    spreads: tuple[float, ...]
    delay_ms: float  # the low-frequency group delay
    phase_at_resonance_deg: float  # its phase at the mounts' resonance
    pickup_gain: float  # at the lab's PWM pickup frequency
    noise_counts_rms: float  # the lab's broadband noise as the board reads it


def _response_figures(conditioning: Conditioning, chain) -> tuple[float, float, float, float]:
    """(delay [ms], phase at the mounts' resonance [°], gain at the pickup, noise [counts])."""
    chain = chain._replace(analog_order=conditioning.analog_order,
                           analog_cutoff_hz=conditioning.analog_cutoff_hz,
                           oversampling=conditioning.oversampling)  # fmt: skip
    low = 0.1  # Hz: the phase's slope there is the delay
    delay_s = -np.angle(chain_response(chain, low, PERIOD_S)) / (2 * math.pi * low)
    phase = math.degrees(np.angle(chain_response(chain, mount_resonance_hz(), PERIOD_S)))
    # The pickup aliases after the filter, at the sampling: its reading is the filter's gain
    # times the decimator's at the pickup itself.
    pickup = abs(chain_response(chain, chain.pickup_hz, PERIOD_S))
    noise = conditioned_noise(chain, NOISE_SAMPLES, PERIOD_S, seed=1).mean(axis=1)
    return (1e3 * delay_s, phase, pickup,
            float(np.std(noise)) * counts_per_newton(chain) / chain.volts_per_newton)  # fmt: skip


def _lab_chain():
    """The lab profile's load-cell chain (its noise and pickup), before any conditioning."""
    cell = load_actuator_description().load_cell
    lab = load_lab_profile()
    pickup_v, pickup_hz = lab["pwm_pickup"]
    band = CONDITIONING_DEFAULTS["conditioning.noise_bandwidth_hz"]
    return cell._replace(noise_v_rms=lab["load_cell_noise"][0], pickup_v=pickup_v,
                         pickup_hz=pickup_hz, noise_bandwidth_hz=band)  # fmt: skip


def conditioning_study(conditionings=CONDITIONINGS, observations=OBSERVATIONS, seeds=SEEDS,
                       progress: Callable[[str], None] | None = None) -> list[Column]:
    """Each conditioning's column, every run under the lab profile; each distinct run once."""
    runs: dict[tuple, dict] = {}
    chain = _lab_chain()
    columns = []
    for conditioning in conditionings:
        if progress:
            progress(conditioning.label)
        means, spreads = [], []
        for observation in observations:
            values = []
            for seed in seeds:
                key = (observation.scenario, observation.overrides, conditioning, seed)
                if key not in runs:
                    overrides = ["realism=lab", f"seed={seed}", *observation.overrides,
                                 *conditioning.overrides]  # fmt: skip
                    runs[key] = get_scenario(observation.scenario).run(overrides).metrics
                values.append(float(runs[key][observation.metric].value))
            means.append(float(np.mean(values)))
            spreads.append(float(np.std(values)))
        columns.append(Column(conditioning, tuple(means), tuple(spreads),
                              *_response_figures(conditioning, chain)))  # fmt: skip
    return columns


def harmless(column: Column, bench: Column, seeds: int, tolerance: float = 0.1) -> bool:
    """No observation worse than on the bench, beyond ``tolerance`` of it or the noise of
    the means (twice the standard error of their difference over ``seeds`` draws, whichever
    is larger): a change that small, or that uncertain, is not a loss shown."""
    for mean, spread, base, base_spread in zip(column.means, column.spreads, bench.means,
                                               bench.spreads):  # fmt: skip
        error = math.sqrt((spread**2 + base_spread**2) / seeds)
        if mean - base > max(tolerance * base, 2.0 * error):
            return False
    return True


def recommended(columns: list[Column], seeds: int = len(SEEDS)) -> Column:
    """The conditioning that takes most off the aliased pickup and is ``harmless`` (the bench
    itself if none is)."""
    bench = next(c for c in columns if c.conditioning == NONE)
    return min((c for c in columns if harmless(c, bench, seeds)), key=lambda c: c.pickup_gain)


def markdown_table(columns: list[Column], observations=OBSERVATIONS) -> str:
    """One row per observation (mean over the seeds), then the response's rows; a column per
    conditioning."""
    rows = []
    for i, observation in enumerate(observations):
        scenario = " ".join((observation.scenario, *observation.overrides))
        rows.append([observation.text, scenario, observation.unit,
                     *(f"{c.means[i]:.2g}" for c in columns)])  # fmt: skip
    rows.append(["delay (low frequencies)", "its response", "ms",
                 *(f"{c.delay_ms + 0.0:.2f}" for c in columns)])  # fmt: skip
    rows.append([f"phase at the mounts' {mount_resonance_hz():.0f} Hz resonance", "its response",
                 "°", *(f"{c.phase_at_resonance_deg + 0.0:.1f}" for c in columns)])  # fmt: skip
    rows.append(["the drives' PWM pickup as read (aliased to 8 Hz)", "its response", "×",
                 *(f"{c.pickup_gain:.2g}" for c in columns)])  # fmt: skip
    rows.append(["broadband noise the board reads (lab: 5 mV)", "its noise", "counts RMS",
                 *(f"{c.noise_counts_rms:.2f}" for c in columns)])  # fmt: skip
    header = ["observation", "run (realism=lab)", "unit", *(c.conditioning.label for c in columns)]
    best = recommended(columns)
    return (to_markdown(header, rows) + f"\n\nRecommended: {best.conditioning.label}: of those "
            "that leave every observation as it was (worse by at most 10 % or twice the "
            "standard error of the means over the seeds), the one that reads the least of the "
            "aliased pickup.\n")
