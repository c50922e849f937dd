"""PNG figures of a ``Run``, like the thesis's: tracking, errors, adaptive parameters, forces.

Each function draws one figure of a ``Run``; ``write_figures`` writes the set the run's
``layout`` calls for (``figure_set``), each finished by ``finish``: a title naming the scenario
and its key settings, and a flat signal's axis kept readable (a joint that never moves is a flat
line, not rounding noise blown up to fill the axis). Lines a reader cannot tell apart at the
figure's resolution (q on q_r, two ankle currents) get their difference drawn on an axis of its
own, recorded in ``figure.differences``. Matplotlib runs headless (Agg).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the headless backend)
import numpy as np  # noqa: E402

from adaptleg.control.force_laws import FORCE_CONTROLLERS  # noqa: E402
from adaptleg.simulation.run import Run  # noqa: E402

_DPI = 120
# Settings a figure's title names when the run's configuration has them.
TITLE_KEYS = ("payload_lb", "trajectory", "experiment", "controller", "knee.theta0", "realism",
              "physics")  # fmt: skip
FLAT_SPAN = 1e-9  # a signal whose span is below this (of its unit) is drawn as a flat line


def save_figure(figure, path: Path) -> None:
    """Lay out, write as PNG and close."""
    figure.tight_layout()
    figure.savefig(path, dpi=_DPI)
    plt.close(figure)


def figure_title(run: Run) -> str:
    """The scenario and its key settings: ``squat — payload_lb 70, controller adaptive, …``."""
    settings = []
    for key in TITLE_KEYS:
        if key in run.config:
            value = run.config[key]
            settings.append(f"{key} {value:g}" if isinstance(value, float) else f"{key} {value}")
    if "payload_kg" in run.config and "payload_lb" not in run.config:
        settings.insert(0, f"payload {run.config['payload_kg']:.3g} kg")
    return f"{run.scenario} — {', '.join(settings)}" if settings else run.scenario


def _keep_flat_lines_flat(axis) -> None:
    """A flat signal's axis: ±1 of its unit about it, not its rounding noise filling the axis."""
    values = [np.asarray(line.get_ydata(), dtype=float) for line in axis.get_lines()]
    values = [v[np.isfinite(v)] for v in values if v.size]
    if not values or not all(v.size for v in values):
        return
    low, high = min(v.min() for v in values), max(v.max() for v in values)
    if high - low < FLAT_SPAN:
        middle = 0.5 * (low + high)
        axis.set_ylim(middle - 1.0, middle + 1.0)


def finish(figure, run: Run):
    """The figure's title, and its flat lines kept flat."""
    figure.suptitle(figure_title(run), fontsize="medium")
    for axis in figure.axes:
        _keep_flat_lines_flat(axis)
    return figure


def _bound_band(axis, run: Run, metric: str) -> None:
    """The thesis's ± bound of ``metric`` (the run's criterion) as a band about 0."""
    bound = dict(run.success).get(metric)
    if bound is not None:
        axis.axhspan(-bound, bound, color="tab:green", alpha=0.12, lw=0,
                     label=f"thesis: ±{bound:g}")  # fmt: skip


def _shows_difference(figure, first: str, second: str) -> None:
    """Record that ``figure`` draws ``first − second`` on an axis of its own."""
    if not hasattr(figure, "differences"):
        figure.differences = set()
    figure.differences.add((first, second))


def _push_marks(axis, run: Run) -> None:
    pushes = run.layout.pushes
    if pushes is None:
        return
    for start, duration, _, _ in pushes:
        axis.axvspan(start, start + duration, color="tab:red", alpha=0.15, lw=0)


def position_tracking(run: Run):
    """q, q_r and q_d of each joint [deg] (Figs 3.6, 5.4, 5.19; the hybrid leg's ankle too), and
    beneath each, q − q_d and q − q_r on an axis of their own: on the angles' scale the three
    curves lie on one another."""
    joints = run.layout.joints
    if run.layout.family == "hybrid" and "q_ankle_rad" in run.signals:  # its ankle PID's joint
        joints = (*joints, "ankle")
    figure, axes = plt.subplots(2 * len(joints), 1, figsize=(8, 4.6 * len(joints)),
                                sharex=True, squeeze=False,
                                gridspec_kw={"height_ratios": [2, 1] * len(joints)})  # fmt: skip
    for row, joint in enumerate(joints):
        angles, errors = axes[2 * row, 0], axes[2 * row + 1, 0]
        # (a joint under a PID, the hybrid leg's ankle, has no reference model: q_r = q_d)
        qd_rad = run.signal(f"qd_{joint}_rad")
        q, qd = np.degrees(run.signal(f"q_{joint}_rad")), np.degrees(qd_rad)
        qr = np.degrees(run.signals.get(f"qr_{joint}_rad", qd_rad))
        # A regulation's reference is its set point: one curve, named as both.
        one_reference = bool(np.max(np.abs(qr - qd)) < 1e-9)
        if one_reference:
            angles.plot(run.time_s, qd, ":", label="desired $q_d$ = reference $q_r$")
        else:
            angles.plot(run.time_s, qd, ":", label="desired $q_d$")
            angles.plot(run.time_s, qr, "--", label="reference $q_r$")
            errors.plot(run.time_s, q - qd, ":", label="$q - q_d$")
        angles.plot(run.time_s, q, label="$q$")
        errors.plot(run.time_s, q - qr, label="$q - q_r$" + (" = $q - q_d$" if one_reference
                                                             else ""))  # fmt: skip
        _bound_band(errors, run, f"{joint}.max_abs_position_error")
        for axis in (angles, errors):
            _push_marks(axis, run)
            axis.legend(loc="upper right", fontsize="small")
        angles.set_ylabel(f"{joint} angle [deg]")
        errors.set_ylabel(f"{joint} error [deg]")
        for first, second in (("$q$", "reference $q_r$"), ("$q$", "desired $q_d$"),
                              ("reference $q_r$", "desired $q_d$"),
                              ("$q$", "desired $q_d$ = reference $q_r$")):  # fmt: skip
            _shows_difference(figure, first, second)
    axes[-1, 0].set_xlabel("time [s]")
    return figure


def tracking_errors(run: Run):
    """Position error q − q_r [deg] and velocity error q̇ − q̇_r [deg/s] (Figs 3.7, 5.6)."""
    joints = run.layout.joints
    figure, axes = plt.subplots(len(joints), 2, figsize=(11, 3 * len(joints)), squeeze=False)
    for row, joint in enumerate(joints):
        e = np.degrees(run.signal(f"q_{joint}_rad") - run.signal(f"qr_{joint}_rad"))
        ev = np.degrees(run.signal(f"dq_{joint}_rad_per_s") - run.signal(f"dqr_{joint}_rad_per_s"))
        for axis, values, label in (
            (axes[row, 0], e, "position error [deg]"),
            (axes[row, 1], ev, "velocity error [deg/s]"),
        ):
            axis.plot(run.time_s, values)
            _push_marks(axis, run)
            axis.set_ylabel(f"{joint} {label}")
        _bound_band(axes[row, 0], run, f"{joint}.max_abs_position_error")
        if axes[row, 0].patches:
            axes[row, 0].legend(loc="upper right", fontsize="small")
    for axis in axes[-1]:
        axis.set_xlabel("time [s]")
    return figure


def adaptive_parameters(run: Run):
    """Each θ_i over time (Figs 3.8, 5.7), beside the simulated leg's own θ*_i where the run
    knows it: adaptation need not reach it (the reference need not excite every parameter)."""
    names = run.layout.theta
    figure, axes = plt.subplots(
        len(names), 1, figsize=(8, 1.4 * len(names) + 1), sharex=True, squeeze=False
    )
    true = run.layout.theta_true
    for index, (axis, name) in enumerate(zip(axes[:, 0], names)):
        axis.plot(run.time_s, run.signal(name), label="θ̂, adapted")
        if true:
            axis.axhline(true[index], color="k", linestyle=":", lw=1, label="θ* of the leg")
            axis.legend(loc="upper right", fontsize="small")
        _push_marks(axis, run)
        unit = run.units.get(name, "-")
        label = name.replace("theta_", "θ")
        axis.set_ylabel(f"{label} [{unit}]" if unit not in ("", "-") else label)
    axes[-1, 0].set_xlabel("time [s]")
    return figure


def forces_and_torques(run: Run):
    """Actuator force [N] and joint torque [N·m] of each joint (Figs 3.9, 5.8)."""
    joints = run.layout.joints
    figure, axes = plt.subplots(len(joints), 2, figsize=(11, 3 * len(joints)), squeeze=False)
    for row, joint in enumerate(joints):
        axes[row, 0].plot(run.time_s, run.signal(f"force_{joint}_n"))
        axes[row, 0].set_ylabel(f"{joint} actuator force [N]")
        axes[row, 1].plot(run.time_s, run.signal(f"torque_{joint}_n_m"))
        axes[row, 1].set_ylabel(f"{joint} torque [N·m]")
        for axis in axes[row]:
            _push_marks(axis, run)
    for axis in axes[-1]:
        axis.set_xlabel("time [s]")
    return figure


def _force_and_set_point(axis, run: Run, force: str, set_point: str, label: str) -> None:
    """A measured load-cell force and its set point on one axis [N]."""
    axis.plot(run.time_s, run.signal(set_point), ":", label=label)
    axis.plot(run.time_s, run.signal(force), label="load cell")
    axis.legend(loc="upper right")


def force_tracking(run: Run):
    """Measured and desired actuator force [N], and their difference (Figs 4.6-4.20)."""
    figure, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    _force_and_set_point(axes[0], run, "force_n", "desired_force_n", "desired")
    axes[0].set_ylabel("actuator force [N]")
    axes[1].plot(run.time_s, run.signal("force_n") - run.signal("desired_force_n"))
    axes[1].set_ylabel("force error [N]")
    axes[1].set_xlabel("time [s]")
    return figure


def current_and_angle(run: Run):
    """Drive current [A] (limit hits marked) and, on the inverted leg, the knee angle [deg]."""
    figure, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(run.time_s, run.signal("current_a"))
    limited = run.signal("current_limited") > 0
    axes[0].plot(
        run.time_s[limited], run.signal("current_a")[limited], "r.", ms=2, label="at the limit"
    )
    axes[0].set_ylabel("motor current [A]")
    axes[0].legend(loc="upper right")
    axes[1].plot(run.time_s, np.degrees(run.signal("q_knee_rad")))
    axes[1].set_ylabel("knee angle [deg]")
    axes[1].set_xlabel("time [s]")
    return figure


FIXED_GAIN_KEYS = ("gains.kp", "gains.ki", "gains.kp_slope")  # a PI's (5.41), (4.1)-(4.2)


def force_loop_gains(run: Run):
    """The force controller's adaptive gains (or the PI's integral) over time (Figs 4.11, 4.18):
    the values its ``force_laws`` entry declares it logs."""
    logged = FORCE_CONTROLLERS.get(str(run.layout.force_controller)).logged_columns
    figure, axes = plt.subplots(
        len(logged), 1, figsize=(8, 1.8 * len(logged) + 1), sharex=True, squeeze=False
    )
    for axis, (name, unit, label) in zip(axes[:, 0], logged):
        axis.plot(run.time_s, run.signal(name))
        axis.set_ylabel(label if "[" in label else f"{label} [{unit or '-'}]")
    fixed = [f"{key.split('.')[-1]} = {run.config[key]:g}" for key in FIXED_GAIN_KEYS
             if key in run.config]  # fmt: skip
    if fixed:  # a PI adapts nothing: its gains, beside the integral it logs
        axes[0, 0].set_title("its fixed gains: " + ", ".join(fixed), fontsize="small")
    axes[-1, 0].set_xlabel("time [s]")
    return figure


def knee_force_and_currents(run: Run):
    """Knee actuator force and its set point [N]; the knee's motor current and the ankle's two
    [A] (Figs 5.13, 5.22), and beneath them the ankle's two currents' difference: the ankle's
    pitch loop drives both alike, so on the currents' scale they lie on one another, and what
    tells them apart is the roll loop's share."""
    figure, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True,
                                gridspec_kw={"height_ratios": [2, 2, 1]})  # fmt: skip
    _force_and_set_point(axes[0], run, "force_knee_n", "desired_force_knee_n", "commanded $F_A$")
    axes[0].set_ylabel("knee actuator force [N]")
    ankle = [run.signal(f"current_ankle_{i}_a") for i in (1, 2)]
    axes[1].plot(run.time_s, run.signal("current_knee_a"), label="knee")
    axes[1].plot(run.time_s, ankle[0], label="ankle 1")
    axes[1].plot(run.time_s, ankle[1], "--", label="ankle 2")
    axes[1].set_ylabel("motor current [A]")
    axes[1].legend(loc="upper right")
    axes[2].plot(run.time_s, ankle[0] - ankle[1], color="tab:green", label="ankle 1 − ankle 2")
    axes[2].set_ylabel("ankle 1 − 2 [A]")
    axes[2].legend(loc="upper right")
    _shows_difference(figure, "ankle 1", "ankle 2")
    axes[2].set_xlabel("time [s]")
    for axis in axes:
        _push_marks(axis, run)
    return figure


FIGURES = {
    "position_tracking.png": position_tracking,
    "tracking_errors.png": tracking_errors,
    "adaptive_parameters.png": adaptive_parameters,
    "forces_torques.png": forces_and_torques,
}
FORCE_FIGURES = {
    "force_tracking.png": force_tracking,
    "current_and_angle.png": current_and_angle,
    "force_loop_gains.png": force_loop_gains,
}


def parameter_estimates(run: Run):
    """Every θ_i in one axes, as its change from θ_i(0) over |θ_i(0)|: a URDF leg adapts dozens
    of (base) parameters in kg, kg·m and kg·m², which share no other scale (a θ_i(0) of 0 is
    left out; their count is in the label)."""
    figure, axis = plt.subplots(figsize=(9, 5))
    zero = 0
    for name in run.layout.theta:
        theta = run.signal(name)
        if theta[0] == 0.0:
            zero += 1
            continue
        axis.plot(run.time_s, (theta - theta[0]) / abs(theta[0]), linewidth=0.8)
    skipped = f"; {zero} starting at 0 not shown" if zero else ""
    axis.set_ylabel(f"(θ − θ(0)) / |θ(0)| [-]: {len(run.layout.theta)} parameters{skipped}")
    axis.set_xlabel("time [s]")
    return figure


def _merged(series: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Signals within 0.1 % of the axis's span of one another everywhere (a fraction of a
    pixel) as one, named as all of them (``hip_roll = hip_yaw``): a reader sees one line."""
    groups: list[tuple[list[str], np.ndarray]] = []
    every = np.concatenate(list(series.values())) if series else np.zeros(1)
    span = max(float(np.ptp(every)), 1e-12)
    for name, values in series.items():
        for names, first in groups:
            if float(np.max(np.abs(first - values))) < 1e-3 * span:
                names.append(name)
                break
        else:
            groups.append(([name], values))
    return {" = ".join(names): values for names, values in groups}


def actuators_and_torques(run: Run):
    """A URDF leg's strut forces [N], rotary motors' torques [N·m] and joint torques [N·m];
    signals that coincide (a symmetric ankle's pair, joints at rest) drawn once, named as all."""
    figure, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    groups = (("force_", "strut force [N]"), ("motor_", "motor torque [N·m]"),
              ("torque_", "joint torque [N·m]"))  # fmt: skip
    for axis, (prefix, label) in zip(axes, groups, strict=True):
        series = {name[len(prefix):].rsplit("_n", 1)[0]: run.signal(name)
                  for name in run.signals if name.startswith(prefix)}  # fmt: skip
        for name, values in _merged(series).items():
            axis.plot(run.time_s, values, label=name)
        axis.set_ylabel(label)
        if axis.lines:
            axis.legend(loc="upper right", fontsize="small")
    axes[-1].set_xlabel("time [s]")
    return figure


URDF_FIGURES = {
    "position_tracking.png": position_tracking,
    "tracking_errors.png": tracking_errors,
    "adaptive_parameters.png": parameter_estimates,
    "actuators_torques.png": actuators_and_torques,
}


HYBRID_FIGURES = {
    "position_tracking.png": position_tracking,
    "tracking_errors.png": tracking_errors,
    "adaptive_parameters.png": adaptive_parameters,
    "knee_force_currents.png": knee_force_and_currents,
}


def figure_set(run: Run) -> dict:
    """File name → drawing function of the figures the run's layout calls for."""
    families = {"force": FORCE_FIGURES, "hybrid": HYBRID_FIGURES, "urdf": URDF_FIGURES}
    return families.get(run.layout.family, FIGURES)


def write_figures(run: Run, directory: Path) -> list[Path]:
    """Write the run's figures (joint tracking, force loop, hybrid, URDF) into ``directory``."""
    paths = []
    for filename, draw in figure_set(run).items():
        path = Path(directory) / filename
        save_figure(finish(draw(run), run), path)
        paths.append(path)
    return paths
