"""PNG figures of a ``Run``, like the thesis's: tracking, errors, adaptive parameters, forces.

Each function takes a ``Run`` and a path and writes one figure; ``write_figures`` writes the set
the run's ``layout`` calls for. Matplotlib runs headless (Agg).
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


def save_figure(figure, path: Path) -> None:
    """Lay out, write as PNG and close."""
    figure.tight_layout()
    figure.savefig(path, dpi=_DPI)
    plt.close(figure)


def _push_marks(axis, run: Run) -> None:
    pushes = run.layout.pushes
    if pushes is None:
        return
    for start, duration, _, _ in pushes:
        axis.axvspan(start, start + duration, color="tab:red", alpha=0.15, lw=0)


def position_tracking(run: Run, path: Path) -> None:
    """q, q_r and q_d of each joint [deg] (Figs 3.6, 5.4)."""
    joints = run.layout.joints
    figure, axes = plt.subplots(len(joints), 1, figsize=(8, 3 * len(joints)), squeeze=False)
    for axis, joint in zip(axes[:, 0], joints):
        for name, label, style in (
            ("qd", "desired $q_d$", ":"),
            ("qr", "reference $q_r$", "--"),
            ("q", "$q$", "-"),
        ):
            axis.plot(run.time_s, np.degrees(run.signal(f"{name}_{joint}_rad")), style, label=label)
        _push_marks(axis, run)
        axis.set_ylabel(f"{joint} angle [deg]")
        axis.legend(loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    save_figure(figure, path)


def tracking_errors(run: Run, path: Path) -> None:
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
    for axis in axes[-1]:
        axis.set_xlabel("time [s]")
    save_figure(figure, path)


def adaptive_parameters(run: Run, path: Path) -> None:
    """Each θ_i over time (Figs 3.8, 5.7)."""
    names = run.layout.theta
    figure, axes = plt.subplots(
        len(names), 1, figsize=(8, 1.4 * len(names) + 1), sharex=True, squeeze=False
    )
    for axis, name in zip(axes[:, 0], names):
        axis.plot(run.time_s, run.signal(name))
        _push_marks(axis, run)
        unit = run.units.get(name, "-")
        label = name.replace("theta_", "θ")
        axis.set_ylabel(f"{label} [{unit}]" if unit not in ("", "-") else label)
    axes[-1, 0].set_xlabel("time [s]")
    save_figure(figure, path)


def forces_and_torques(run: Run, path: Path) -> None:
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
    save_figure(figure, path)


def _force_and_set_point(axis, run: Run, force: str, set_point: str, label: str) -> None:
    """A measured load-cell force and its set point on one axis [N]."""
    axis.plot(run.time_s, run.signal(set_point), ":", label=label)
    axis.plot(run.time_s, run.signal(force), label="load cell")
    axis.legend(loc="upper right")


def force_tracking(run: Run, path: Path) -> None:
    """Measured and desired actuator force [N], and their difference (Figs 4.6-4.20)."""
    figure, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    _force_and_set_point(axes[0], run, "force_n", "desired_force_n", "desired")
    axes[0].set_ylabel("actuator force [N]")
    axes[1].plot(run.time_s, run.signal("force_n") - run.signal("desired_force_n"))
    axes[1].set_ylabel("force error [N]")
    axes[1].set_xlabel("time [s]")
    save_figure(figure, path)


def current_and_angle(run: Run, path: Path) -> None:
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
    save_figure(figure, path)


def force_loop_gains(run: Run, path: Path) -> None:
    """The force controller's adaptive gains (or the PI's integral) over time (Figs 4.11, 4.18):
    the values its ``force_laws`` entry declares it logs."""
    logged = FORCE_CONTROLLERS.get(str(run.layout.force_controller)).logged_columns
    figure, axes = plt.subplots(
        len(logged), 1, figsize=(8, 1.8 * len(logged) + 1), sharex=True, squeeze=False
    )
    for axis, (name, _, label) in zip(axes[:, 0], logged):
        axis.plot(run.time_s, run.signal(name))
        axis.set_ylabel(label)
    axes[-1, 0].set_xlabel("time [s]")
    save_figure(figure, path)


def knee_force_and_currents(run: Run, path: Path) -> None:
    """Knee actuator force and its set point [N], the three motor currents [A] (Figs 5.13, 5.22)."""
    figure, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    _force_and_set_point(axes[0], run, "force_knee_n", "desired_force_knee_n", "commanded $F_A$")
    axes[0].set_ylabel("knee actuator force [N]")
    for name, label in (("knee", "knee"), ("ankle_1", "ankle 1"), ("ankle_2", "ankle 2")):
        axes[1].plot(run.time_s, run.signal(f"current_{name}_a"), label=label)
    axes[1].set_ylabel("motor current [A]")
    axes[1].legend(loc="upper right")
    axes[1].set_xlabel("time [s]")
    _push_marks(axes[0], run)
    save_figure(figure, path)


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


def parameter_estimates(run: Run, path: Path) -> None:
    """Every θ_i in one axes: a URDF leg adapts dozens of (base) parameters."""
    figure, axis = plt.subplots(figsize=(9, 5))
    for name in run.layout.theta:
        axis.plot(run.time_s, run.signal(name), linewidth=0.8)
    axis.set_ylabel(f"θ: {len(run.layout.theta)} adapted parameters")
    axis.set_xlabel("time [s]")
    save_figure(figure, path)


def actuators_and_torques(run: Run, path: Path) -> None:
    """A URDF leg's strut forces [N], rotary motors' torques [N·m] and joint torques [N·m]."""
    figure, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    groups = (("force_", "strut force [N]"), ("motor_", "motor torque [N·m]"),
              ("torque_", "joint torque [N·m]"))  # fmt: skip
    for axis, (prefix, label) in zip(axes, groups, strict=True):
        for name in (n for n in run.signals if n.startswith(prefix)):
            axis.plot(run.time_s, run.signal(name), label=name[len(prefix):].rsplit("_n", 1)[0])
        axis.set_ylabel(label)
        if axis.lines:
            axis.legend(loc="upper right", fontsize="small")
    axes[-1].set_xlabel("time [s]")
    save_figure(figure, path)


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


def write_figures(run: Run, directory: Path) -> list[Path]:
    """Write the run's figures (joint tracking, force loop, hybrid, URDF) into ``directory``."""
    families = {"force": FORCE_FIGURES, "hybrid": HYBRID_FIGURES, "urdf": URDF_FIGURES}
    figures = families.get(run.layout.family, FIGURES)
    paths = []
    for filename, draw in figures.items():
        path = Path(directory) / filename
        draw(run, path)
        paths.append(path)
    return paths
