"""``adaptleg excite``: an exciting trajectory for identifying a leg; ``adaptleg identify``: the
leg identified from a run's log (``identification``)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from adaptleg.errors import AdaptLegError
from adaptleg.partial_output import new_file

DEFAULT_PERIOD_S = 10.0
DEFAULT_HARMONICS = 3
# A shipped leg's scenario, whose sinusoids the excitation is compared with.
SCENARIO_OF_LEG = {"thor_6dof": "urdf-tracking", "thor_sagittal": "urdf-sagittal-tracking"}
KNEE = "knee"  # the LEG of the fixed shin's knee (knee-sim)


def command_excite(args: argparse.Namespace) -> int:
    from adaptleg.identification.excitation import design_excitation, shown_condition
    from adaptleg.identification.excitation_table import sinusoids_condition
    from adaptleg.identification.urdf_identification import urdf_identification
    from adaptleg.models.strut_actuators import load_struts
    from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg
    from adaptleg.scenarios.urdf_simulations import struts_file
    from adaptleg.simulation.trajectory_file import trajectory_text

    if args.harmonics < 1 or not (math.isfinite(args.duration_s) and args.duration_s > 0):
        raise AdaptLegError(f"--harmonics {args.harmonics}, --duration-s {args.duration_s:g}: "
                            "allowed at least 1 harmonic over a period above 0 s")  # fmt: skip
    if args.leg == KNEE:
        return _excite_knee(args)
    if args.leg_file:
        raise AdaptLegError(f"--leg-file with LEG {args.leg}: a leg file is the knee's "
                            f"(allowed: --leg-file with LEG {KNEE})")  # fmt: skip
    shipped = args.leg in SCENARIO_OF_LEG
    path = shipped_leg(f"{args.leg}.urdf") if shipped else Path(args.leg)
    leg = UrdfLeg.from_urdf(path, args.joints.split(",") if args.joints else None)
    sidecar = struts_file(path, args.actuators or "")
    struts = load_struts(sidecar) if sidecar is not None else ()
    out = Path(args.out or f"{leg.name}-excitation.toml")
    with new_file(out, "--out") as partial:  # refused before the design, not after
        identification = urdf_identification(leg, struts)
        found = design_excitation(identification.regressor, identification.base,
                                  identification.cad, identification.limits, args.duration_s,
                                  args.harmonics, seed=args.seed,
                                  strut_loads=identification.strut_loads if struts else None)
        partial.write_text(trajectory_text(found.trajectory, leg.joint_names,
                                           args.leg if shipped else str(path),
                                           found.condition_number), "utf-8")  # fmt: skip
    print(f"{leg.name}: {identification.base.count} base parameters (joints "
          f"{', '.join(leg.joint_names)}); a Fourier series of {args.harmonics} harmonics "
          f"over {args.duration_s:g} s")  # fmt: skip
    print(f"condition number of the stacked base regressor: {found.condition_number:.4g}"
          + ("" if found.converged else " (the optimizer stopped short of converging)"))
    if struts:
        print("strut forces bounded by their drives' peak current: " + ", ".join(
            f"{s.name} {f:.0f} N" for s, f in zip(struts, identification.strut_force_limits_n,
                                                   strict=True)))  # fmt: skip
    if shipped and not args.joints:
        from adaptleg.scenarios import get_scenario

        name = SCENARIO_OF_LEG[args.leg]
        thesis_like = sinusoids_condition(identification, get_scenario(name).check([]))
        print(f"{name}'s sinusoids: {shown_condition(thesis_like)}")
    print(f"wrote {out}")
    return 0


def _excite_knee(args: argparse.Namespace) -> int:
    """``adaptleg excite knee``: the fixed shin's knee (``identification.knee_excitation``),
    compared with knee-sim's cosine."""
    from adaptleg.identification.excitation import shown_condition
    from adaptleg.identification.knee_excitation import (
        KNEE_JOINT,
        knee_excitation,
        knee_sinusoid_condition,
    )
    from adaptleg.scenarios import get_scenario
    from adaptleg.simulation.trajectory_file import trajectory_text

    out = Path(args.out or "knee-excitation.toml")
    with new_file(out, "--out") as partial:  # refused before the design, not after
        found = knee_excitation(args.leg_file, None, args.duration_s, args.harmonics,
                                args.seed)  # fmt: skip
        partial.write_text(trajectory_text(found.trajectory, (KNEE_JOINT,),
                                           args.leg_file or KNEE, found.condition_number),
                           "utf-8")  # fmt: skip
    print(f"the knee on the fixed shin of 5.3: 6 parameters (θ, friction, the load cell's "
          f"offset); a Fourier series of {args.harmonics} harmonics over {args.duration_s:g} s")
    print(f"condition number of the stacked regressor: {found.condition_number:.4g}"
          + ("" if found.converged else " (the optimizer stopped short of converging)"))
    config = get_scenario("knee-sim").check([f"leg_file={args.leg_file or ''}"])
    print(f"knee-sim's cosine: {shown_condition(knee_sinusoid_condition(config))}")
    print(f"wrote {out}")
    return 0


def command_identify(args: argparse.Namespace) -> int:
    from adaptleg.identification.knee_identification import is_knee_rig_run

    if is_knee_rig_run(args.run_dir):
        return _identify_knee(args)
    from adaptleg.identification.joint_log import read_joint_log
    from adaptleg.identification.log_identification import (
        identification_file,
        identify_log,
        prediction_rms,
    )

    log = read_joint_log(args.run_dir)
    validation = read_joint_log(args.validate) if args.validate else None
    out = Path(args.out or f"{log.leg.name}-identified.toml")
    with new_file(out, "--out") as partial:
        identified = identify_log(log, args.method, args.cutoff_hz)
        checked = prediction_rms(identified, validation) if validation is not None else None
        partial.write_text(identification_file(identified, str(args.run_dir)), "utf-8")
    lines = _fit_lines(f"{len(identified.joints)} joints ({', '.join(identified.joints)})",
                       identified, "base parameter (leading column)", identified.names)
    lines.append(identified.consistency())
    if checked is not None:
        error, size = checked
        lines.append(_validation_line(args.validate, zip(identified.joints, error, size,
                                                         strict=True)))  # fmt: skip
    for line in lines:
        print(line)
    print(f"wrote {out}")
    return 0


def _identify_knee(args: argparse.Namespace) -> int:
    """``adaptleg identify`` of a knee rig's run: the knee law's θ and the knee's friction."""
    from adaptleg.identification.knee_identification import (
        PARAMETERS,
        identify_knee_log,
        knee_identification_file,
        knee_prediction_rms,
        read_knee_log,
    )

    log = read_knee_log(args.run_dir)
    validation = read_knee_log(args.validate) if args.validate else None
    out = Path(args.out or "knee-identified.toml")
    with new_file(out, "--out") as partial:
        identified = identify_knee_log(log, args.method, args.cutoff_hz)
        checked = knee_prediction_rms(identified, validation) if validation else None
        partial.write_text(knee_identification_file(identified, str(args.run_dir)), "utf-8")
    names = [f"{name} [{unit}]" for name, unit in PARAMETERS]
    lines = _fit_lines(f"the knee of {log.scenario}'s rig", identified, "parameter", names,
                       "parameters")
    lines.append(identified.consistency())
    if checked is not None:
        lines.append(_validation_line(args.validate, [("knee", *checked)]))
    for line in lines:
        print(line)
    print(f"wrote {out}")
    return 0


def _fit_lines(what: str, identified, header: str, names: list[str],
               noun: str = "base parameters") -> list[str]:  # fmt: skip
    """What ``adaptleg identify`` prints of any fit: the filter, and the parameters' table."""
    from adaptleg.studies.figure_format import to_markdown

    fit, motion = identified.fit, identified.motion
    lines = [f"{what}; {len(fit.values)} {noun} from {fit.rows} equations "
             f"({fit.method}, condition number {fit.condition_number:.3g})",
             f"filter: zero-phase Butterworth at {motion.cutoff_hz:.3g} Hz (the motion's "
             f"bandwidth: {identified.bandwidth_hz:.3g} Hz), every {motion.decimation}th "
             "sample kept", ""]  # fmt: skip
    columns = [header, "identified", "σ", "σ/|value|", "CAD"]
    if identified.truth is not None:
        columns.append("simulated plant")
    rows = []
    for i, name in enumerate(names):
        relative = fit.relative_std[i]
        row = [name, f"{fit.values[i]:.6g}", f"{fit.std[i]:.2g}",
               f"{100 * relative:.2g} %" if math.isfinite(relative) else "-",
               f"{identified.cad[i]:.6g}"]  # fmt: skip
        if identified.truth is not None:
            row.append(f"{identified.truth[i]:.6g}")
        rows.append(row)
    return [*lines, to_markdown(columns, rows), ""]


def _validation_line(directory, errors) -> str:
    """The validation's torque RMS error per (joint, error, RMS of the torque)."""
    return f"validation on {directory}: torque RMS error " + ", ".join(
        f"{j} {e:.3g} N·m ({100 * e / s:.2g} % of {s:.3g})" for j, e, s in errors)


def add_commands(commands) -> None:
    excite = commands.add_parser(
        "excite", help="design an exciting trajectory to identify a leg (Fourier series)")
    excite.add_argument("leg", metavar="LEG",
                        help=f"a shipped leg ({', '.join(SCENARIO_OF_LEG)}), a URDF file, or "
                        f"{KNEE} (the knee on the fixed shin of knee-sim)")
    excite.add_argument("--duration-s", type=float, default=DEFAULT_PERIOD_S, metavar="T",
                        help=f"the period [s] (default {DEFAULT_PERIOD_S:g})")
    excite.add_argument("--harmonics", type=int, default=DEFAULT_HARMONICS, metavar="N",
                        help=f"harmonics per joint (default {DEFAULT_HARMONICS})")
    excite.add_argument("--joints", metavar="A,B,…", help="the joints left free (default all)")
    excite.add_argument("--actuators", metavar="FILE",
                        help="the struts' sidecar (default the URDF's <stem>_actuators.toml "
                        "beside it, if any; none: no struts)")
    excite.add_argument("--leg-file", metavar="FILE",
                        help=f"with LEG {KNEE}: the leg file (default THOR's)")
    excite.add_argument("--seed", type=int, default=0, help="the optimizer's starts")
    excite.add_argument("--out", metavar="FILE",
                        help="the trajectory file (default LEG-excitation.toml)")
    excite.set_defaults(handler=command_excite)

    identify = commands.add_parser(
        "identify", help="identify a leg's base parameters from a run's log (least squares)")
    identify.add_argument("run_dir", metavar="RUN_DIR",
                          help="a run of a URDF leg (its angles and strut forces or torques)")
    identify.add_argument("--method", default="wls", choices=("ols", "wls", "ml"),
                          help="ordinary, each joint weighted by its noise, or the maximum "
                          "likelihood of each joint's noise (default wls)")
    identify.add_argument("--cutoff-hz", type=float, metavar="F",
                          help="the low-pass's cutoff (default 10 × the motion's bandwidth)")
    identify.add_argument("--validate", metavar="RUN_DIR",
                          help="a second run of the leg: the identified model's torque error")
    identify.add_argument("--out", metavar="FILE",
                          help="the identification file (default LEG-identified.toml)")
    identify.set_defaults(handler=command_identify)
