"""The model summary behind ``adaptleg model``: parameters, θ*, moment arms, fits, squat slope.

``summarize_model`` computes the figures (a plain dict a user can inspect or serialize) and
``format_model_report`` lays them out as text; the CLI only prints the latter.
"""

from __future__ import annotations

import json
import math

import numpy as np

from adaptleg.models.actuator_geometry import (
    angular_distance_to_singularity,
    moment_arm,
    moment_arm_zeros,
)
from adaptleg.models.moment_arm_fit import fit_moment_arm_cubic
from adaptleg.models.parameter_file import section_keys
from adaptleg.models.regressor import THETA_LABELS
from adaptleg.models.sagittal_leg import SagittalLeg
from adaptleg.models.squat_kinematics import SQUAT_FIT_KNEE_RANGE_DEG, fit_squat_line

_GRID_POINTS = 2001


def _joint_summary(q_min: float, q_max: float, geometry) -> dict:
    grid = np.linspace(q_min, q_max, _GRID_POINTS)
    arm = moment_arm(grid, geometry)
    fit = fit_moment_arm_cubic(geometry, q_min, q_max)
    return {
        "range_deg": (math.degrees(q_min), math.degrees(q_max)),
        "moment_arm_at_zero_mm": 1e3 * float(moment_arm(0.0, geometry)),
        "moment_arm_min_mm": 1e3 * float(arm.min()),
        "moment_arm_max_mm": 1e3 * float(arm.max()),
        "singular_angles_deg": tuple(math.degrees(z) for z in moment_arm_zeros(geometry)),
        "clearance_to_singularity_deg": math.degrees(
            min(angular_distance_to_singularity(q, geometry) for q in (q_min, q_max))
        ),
        "cubic_fit_coefficients": tuple(float(c) for c in fit.coefficients),
        "cubic_fit_max_error_mm": 1e3 * fit.max_abs_error_m,
        "cubic_fit_r_squared": fit.r_squared,
    }


def summarize_model(leg: SagittalLeg) -> dict:
    """Every figure of the model summary, SI or with the unit in the key."""
    description, params = leg.description, leg.parameters
    joint_range = description.joint_range
    squat = fit_squat_line(params.shin.length_m, params.thigh.length_m)
    theta = leg.theta_star()
    return {
        "name": description.name,
        "source": description.source,
        "payload_kg": leg.payload_kg,
        "assumed": description.assumed,
        "sagittal": params,
        "knee_model": description.knee_model,
        "ankle_lateral": description.ankle_lateral,
        "theta_star": [
            {"symbol": s, "meaning": m, "unit": u, "value": float(v)}
            for (s, m, u), v in zip(THETA_LABELS, theta)
        ],
        "ankle": _joint_summary(
            joint_range.ankle_min_rad, joint_range.ankle_max_rad, params.ankle_actuator
        ),
        "knee": _joint_summary(
            joint_range.knee_min_rad, joint_range.knee_max_rad, params.knee_actuator
        ),
        "squat": {
            "knee_range_deg": SQUAT_FIT_KNEE_RANGE_DEG,
            "slope": squat.slope,
            "intercept_deg": math.degrees(squat.intercept_rad),
            "max_error_deg": math.degrees(squat.max_abs_error_rad),
        },
    }


def _plain(value):
    """A summary value as JSON has it: a NamedTuple an object of its fields, a tuple a list."""
    if hasattr(value, "_asdict"):
        return {k: _plain(v) for k, v in value._asdict().items()}
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def model_json(summary: dict) -> str:
    """The summary as JSON (``adaptleg model --json``): SI values unless a key names its unit;
    ``cubic_fit_coefficients`` highest power first, q in rad, f_m in m."""
    return json.dumps(_plain(summary), indent=2, allow_nan=False)


def _tuple_lines(title: str, values, section: str, assumed: tuple[str, ...]) -> list[str]:
    lines = [f"  {title}"]
    keys = section_keys(section)
    for key, (name, value) in zip(keys, values._asdict().items()):
        mark = "  (assumed)" if f"{section}.{key}" in assumed else ""
        lines.append(f"    {name:<16} {value:>12.6g}{mark}")
    return lines


def format_model_report(summary: dict) -> str:
    """The summary as readable text (what ``adaptleg model`` prints)."""
    s = summary
    p = s["sagittal"]
    out = [
        f"{s['name']}",
        f"  source: {s['source']}",
        f"  payload at the hip: {s['payload_kg']:g} kg",
        "",
    ]
    out.append("Parameters (SI)")
    out.append(f"  gravity_m_per_s2 {p.gravity_m_per_s2:>12.6g}")
    groups = (
        ("shin (link 1)", p.shin, "shin"),
        ("thigh (link 2, payload included)", p.thigh, "thigh"),
        ("ankle actuator, Table 3.1", p.ankle_actuator, "ankle_actuator"),
        ("knee actuator, Table 3.1", p.knee_actuator, "knee_actuator"),
        ("ankle lateral offsets, Appendix B", s["ankle_lateral"], "ankle_lateral"),
        ("knee model, section 5.3", s["knee_model"], "knee_model"),
    )
    for title, values, section in groups:
        out += _tuple_lines(title, values, section, s["assumed"])
    out.append("")
    out.append("theta* (3.55), erratum 1 applied")
    for entry in s["theta_star"]:
        out.append(
            f"  {entry['symbol']:<9} {entry['value']:>12.6g} {entry['unit']:<6} {entry['meaning']}"
        )
    out.append("")
    out.append("Moment arms f_m (3.8) over the joint range")
    for joint in ("ankle", "knee"):
        j = s[joint]
        lo, hi = j["range_deg"]
        mark = "  (assumed)" if f"joint_range.{joint}_min_deg" in s["assumed"] else ""
        out.append(f"  {joint}: range [{lo:g}, {hi:g}] deg{mark}")
        out.append(
            f"    f_m(0) = {j['moment_arm_at_zero_mm']:.3f} mm, "
            f"min {j['moment_arm_min_mm']:.3f} mm, max {j['moment_arm_max_mm']:.3f} mm"
        )
        zeros = ", ".join(f"{z:.1f}" for z in j["singular_angles_deg"])
        out.append(
            f"    singular at {zeros} deg; "
            f"range keeps {j['clearance_to_singularity_deg']:.1f} deg clear"
        )
        coeffs = ", ".join(f"{c:.6e}" for c in j["cubic_fit_coefficients"])
        out.append(f"    cubic fit (q in rad, f_m in m, highest power first): [{coeffs}]")
        out.append(
            f"    cubic fit on the 0.1 deg grid: max error {j['cubic_fit_max_error_mm']:.4f} mm, "
            f"R^2 = {j['cubic_fit_r_squared']:.8f}"
        )
    sq = s["squat"]
    lo, hi = sq["knee_range_deg"]
    out.append("")
    out.append(f"Squat ankle law (5.47), fitted over q2 in [{lo:g}, {hi:g}] deg")
    out.append(
        f"  q1,d = {sq['slope']:.4f} * q2   (thesis: -0.4892; "
        f"intercept {sq['intercept_deg']:.4f} deg, "
        f"max error of the line {sq['max_error_deg']:.3f} deg)"
    )
    return "\n".join(out)
