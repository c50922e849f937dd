"""adaptleg's commands: model, list, show, run, compare, sweep, bench, lab-sensitivity,
conditioning-study, emulate, hardware, excite, identify, warmup.

A thin layer over the library: each command is a library call. User errors (``AdaptLegError``)
print one line on stderr and exit with code 2, having written nothing.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

from adaptleg import __version__
from adaptleg.analysis.metrics_table import metrics_table
from adaptleg.cli import interrupts
from adaptleg.cli.exit_codes import (
    EXIT_DIVERGED,
    EXIT_HARDWARE,
    EXIT_USER_ERROR,
    diverged_exit,
)
from adaptleg.errors import AdaptLegError, HardwareError
from adaptleg.export.live_view import DEFAULT_ADDRESS as LIVE_DEFAULT
from adaptleg.partial_output import new_file

FORCE_COMPARISON_DURATION_S = 10.0


def _whole_number(text: str, minimum: int) -> int:
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or value < minimum:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed a whole number >= {minimum}")
    return value


def _at_least_one(text: str) -> int:
    """argparse type of a count: a whole number >= 1."""
    return _whole_number(text, 1)


SCHEDULER_HELP = ("run on a Dask cluster: its scheduler's address (tcp://HOST:PORT), or "
                  "local[:N] for N worker processes here (needs adaptleg[dask])")  # fmt: skip


def _scheduler(text: str) -> str:
    """argparse type of ``--scheduler`` (checked before anything runs)."""
    from adaptleg.studies.cluster_pool import check_scheduler

    try:
        return check_scheduler(text)
    except AdaptLegError as error:
        raise argparse.ArgumentTypeError(str(error).removeprefix("--scheduler ")) from None


def _non_negative(text: str) -> int:
    """argparse type of a seed: a whole number >= 0."""
    return _whole_number(text, 0)


def _command_model(args: argparse.Namespace) -> int:
    from adaptleg.analysis.model_report import format_model_report, model_json, summarize_model
    from adaptleg.models.sagittal_leg import SagittalLeg

    if args.float32 and args.emit_c is None:  # it would change nothing
        raise AdaptLegError("--float32 goes with --emit-c DIR (the generated C's precision)")
    if args.template:
        return _print_template(args)
    if args.urdf is not None:
        if args.json:
            raise AdaptLegError("--json goes with a leg file (--leg FILE or THOR's), not --urdf")
        return _model_from_urdf(args)
    if args.actuators is not None or args.joints is not None or args.emit_c is not None:
        raise AdaptLegError("--actuators, --joints and --emit-c go with --urdf FILE")

    leg = SagittalLeg.thor() if args.leg is None else SagittalLeg.from_file(args.leg)
    if args.payload_kg:
        leg = leg.with_payload(args.payload_kg)
    mjcf = None
    if args.mjcf is not None:  # first: a refused path prints nothing else
        from adaptleg.models.mjcf_leg import sagittal_spec, write_mjcf

        mjcf = write_mjcf(sagittal_spec(leg.parameters, payload_kg=leg.payload_kg),
                          Path(args.mjcf))  # fmt: skip
    if args.json:
        print(model_json(summarize_model(leg)))
    else:
        print(format_model_report(summarize_model(leg)))
    if mjcf is not None and not args.json:  # (the JSON alone on stdout)
        print(f"\nMuJoCo model (MJCF): {mjcf}  (view: python -m mujoco.viewer --mjcf {mjcf})")
    return 0


def _print_template(args: argparse.Namespace) -> int:
    """A commented leg file on stdout; with any other option, what it would ignore is named."""
    from adaptleg.models.leg_file_guide import leg_file_template

    others = [flag for flag, given in (("--leg", args.leg), ("--urdf", args.urdf),
                                       ("--payload-kg", args.payload_kg), ("--json", args.json),
                                       ("--mjcf", args.mjcf), ("--emit-c", args.emit_c),
                                       ("--actuators", args.actuators),
                                       ("--joints", args.joints)) if given]  # fmt: skip
    if others:
        raise AdaptLegError(f"--template takes no other option (given: {', '.join(others)}); "
                            "redirect it to a file: adaptleg model --template > my_leg.toml")
    sys.stdout.write(leg_file_template())
    return 0


def _model_from_urdf(args: argparse.Namespace) -> int:
    from adaptleg.analysis.urdf_report import urdf_report
    from adaptleg.models.strut_actuators import StrutKinematics, load_struts
    from adaptleg.models.urdf_leg import UrdfLeg

    if args.payload_kg or args.leg is not None:  # (a URDF leg's payload is its scenarios')
        raise AdaptLegError("--leg and --payload-kg go with the sagittal leg, not --urdf (a "
                            "URDF leg carries a payload in its scenarios: --set payload_kg)")
    joints = [j.strip() for j in args.joints.split(",")] if args.joints else None
    leg = UrdfLeg.from_urdf(args.urdf, joints)
    struts = StrutKinematics(leg, load_struts(args.actuators)) if args.actuators else None
    mjcf = None
    if args.mjcf is not None:  # first: a refused path prints nothing else
        from adaptleg.models.mjcf_leg import urdf_spec, write_mjcf

        spec = urdf_spec(args.urdf, struts.struts if struts else (), joints)
        mjcf = write_mjcf(spec, Path(args.mjcf))
    print(urdf_report(leg, struts))
    if mjcf is not None:
        print(f"\nMuJoCo model (MJCF): {mjcf}  (view: python -m mujoco.viewer --mjcf {mjcf})")
    if args.emit_c is not None:
        _emit_c(leg, struts.struts if struts else (), Path(args.emit_c), args.float32)
    return 0


def _emit_c(leg, struts, directory: Path, float32: bool) -> None:
    """The leg's generated C into ``directory`` (new, written whole or not at all)."""
    import shutil
    import tempfile

    from adaptleg.models.leg_codegen import write_leg_sources

    if directory.exists():
        raise AdaptLegError(f"--emit-c {directory}: exists (name a new directory)")
    if not directory.parent.is_dir():
        raise AdaptLegError(f"--emit-c {directory}: its parent is not a directory")
    partial = Path(tempfile.mkdtemp(prefix=f".{directory.name}.", dir=directory.parent))
    try:
        files = write_leg_sources(leg, struts, partial, "float" if float32 else "double")
        partial.rename(directory)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    names = ", ".join(f.name for f in files)
    print(f"  generated C ({'float' if float32 else 'double'}): {directory}/ ({names})")


def _command_render(args: argparse.Namespace) -> int:
    from adaptleg.analysis.leg_video import read_run, render_run
    from adaptleg.scenarios.urdf_simulations import run_leg_files

    frames = None
    if args.frame is not None:
        try:
            frames = [float(t) for t in args.frame.split(",")]
        except ValueError:
            raise AdaptLegError(f"--frame {args.frame}: times in seconds, T or T1,T2,...") \
                from None
    out = args.out or str(Path(args.run_dir) / ("frames.png" if frames else "leg.gif"))
    record = read_run(Path(args.run_dir))
    urdf_leg = None
    if "urdf_file" in record.config:  # a run of a URDF leg: its URDF and struts
        from adaptleg.models.strut_actuators import load_struts

        urdf, actuators = run_leg_files(record.config, record.scenario)
        urdf_leg = (urdf, load_struts(actuators) if actuators is not None else ())
    print(f"wrote {render_run(args.run_dir, out, frames, args.camera, urdf_leg)}")
    return 0


def _realisms(text: str) -> tuple[str, ...]:
    """argparse type of --realism: a comma-separated list of ideal and lab."""
    from adaptleg.studies.report import REALISMS

    chosen = tuple(part.strip() for part in text.split(",") if part.strip())
    unknown = [r for r in chosen if r not in REALISMS]
    if not chosen or unknown:
        raise argparse.ArgumentTypeError(f"{text!r}: allowed a comma-separated list of "
                                         f"{', '.join(REALISMS)}")  # fmt: skip
    return tuple(dict.fromkeys(chosen))


def _command_report(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from adaptleg.simulation.run_directory import claimed_directory
    from adaptleg.studies.report import build_report, planned_sections
    from adaptleg.studies.report_html import write_report

    with claimed_directory(args.out, "report") as out:  # claimed before hours of runs
        steps = len(planned_sections(args.realism)) + (1 if args.quick else 3)
        with tqdm(total=steps, desc="report", unit="step", file=sys.stderr) as bar:
            begun: list[str] = []

            def progress(label: str) -> None:  # before each step: the one before is done
                if begun:
                    bar.update(1)
                begun.append(label)
                bar.set_postfix_str(label)

            report = build_report(args.realism, args.quick, progress)
            bar.update(steps - bar.n)
        path = write_report(report, out)
    failed = [f"{s.scenario} ({s.realism})" for s in report.sections if s.passed is False]
    print(f"report: {path}  ({len(report.sections)} sections; "
          f"{len(failed)} miss the thesis's criterion{': ' + ', '.join(failed) if failed else ''})")
    return 0


def _command_export(args: argparse.Namespace) -> int:
    from adaptleg.export import export

    print(f"wrote {export(args.run_dir, args.format, args.out)}")
    return 0


def _command_list(args: argparse.Namespace) -> int:
    from adaptleg.scenarios import get_scenario, scenario_names

    names = scenario_names()
    width = max(len(n) for n in names)
    for name in names:
        scenario = get_scenario(name)
        print(f"{name:<{width}}  {scenario.description}  [{scenario.thesis}]")
    return 0


def _command_show(args: argparse.Namespace) -> int:
    from adaptleg.config import config_toml
    from adaptleg.scenarios import get_scenario

    scenario = get_scenario(args.name)
    print(config_toml(scenario.check(args.set or [])), end="")  # checked as `run` checks it
    return 0


def _command_run(args: argparse.Namespace) -> int:
    from adaptleg.config import resolve_config
    from adaptleg.scenarios import get_scenario, scenario_names
    from adaptleg.simulation.run_directory import claimed_directory

    scenario = get_scenario(args.name)
    if args.batch is not None:
        return _run_batch(args, scenario)
    if args.scheduler is not None:
        raise AdaptLegError("--scheduler: for a batch (--batch FILE); one run runs here")
    overrides = list(args.set or [])
    if args.ideal:
        overrides.append("ideal=true")
    if args.rate_hz is not None:
        overrides += ["ideal=false", f"controller_rate_hz={args.rate_hz!r}"]
    if args.physics is not None:
        if "physics" not in scenario.defaults:
            on_mujoco = [n for n in scenario_names() if "physics" in get_scenario(n).defaults]
            raise AdaptLegError(f"--physics: {scenario.name} runs on adaptleg's plant only (on "
                                f"MuJoCo: {', '.join(on_mujoco)})")
        overrides.append(f"physics={args.physics}")
    config = resolve_config(scenario.defaults, overrides)  # fails before anything runs
    if args.live is not None:
        from adaptleg.export.live_view import parse_address

        parse_address(args.live)  # (its error before the run)
    with claimed_directory(args.out, scenario.name) as out:  # claimed before the run
        run = scenario.run_config(config)
        print(metrics_table(run))
        path = run.save(out, plots=not args.no_plots)
    print(f"run directory: {path}")
    if args.live is not None:
        interrupted = _serve_live(run, args.live, path)
        if interrupted is not None:
            return interrupted
    if run.metrics["run.diverged"].value:
        at_s = run.metrics["run.diverged_at_s"].value
        why = run.metrics["run.divergence"].value
        print(f"adaptleg: error: the run diverged at t = {at_s:.4g} s ({why}); kept in {path}",
              file=sys.stderr)  # fmt: skip
        return EXIT_DIVERGED
    return 0


def _serve_live(run, address: str, path: Path) -> int | None:
    """The finished run on a live view, at its own clock's pace once a viewer subscribes
    (``export.live_view``); the exit code if Ctrl-C ended it (the run directory is kept)."""
    from adaptleg.export.live_view import LiveView, play

    view = LiveView(address, list(run.signals), dict(run.units), name=run.scenario)
    try:
        print(f"live view: {view.url} (Foxglove: Open connection); waiting for a viewer "
              "(Ctrl-C to stop)", file=sys.stderr, flush=True)  # fmt: skip
        view.wait_for_viewer()
        play(view, run.time_s, run.signals)
        print(f"live view: served {view.published} samples", file=sys.stderr)
    except KeyboardInterrupt:
        interrupts.handled()
        print(f"adaptleg: live view {interrupts.what_ended()}; the run directory is kept: "
              f"{path}", file=sys.stderr)  # fmt: skip
        return interrupts.exit_code()
    finally:
        view.close()
    return None


def _run_batch(args: argparse.Namespace, scenario) -> int:
    from adaptleg.cli.sweeps import batch_client
    from adaptleg.simulation.run_directory import claimed_directory
    from adaptleg.studies.batch import (
        read_batch_file,
        run_batch,
        summary_table,
        write_batch_summary,
    )

    if args.set or args.ideal or args.rate_hz is not None or args.physics is not None:
        raise AdaptLegError(
            "--batch: put every override in the batch file (no --set/--ideal/--rate-hz/--physics)"
        )
    variants = read_batch_file(args.batch)
    cluster = batch_client(args)  # (its errors before the directory is claimed)
    with claimed_directory(args.out, f"{scenario.name}-batch") as out, cluster as client:
        table = summary_table(variants, run_batch(scenario.name, variants, client=client))
        path = write_batch_summary(table, out)
    print(f"{len(variants)} variants of {scenario.name}: {path / 'summary.csv'}")
    return diverged_exit(table.column("run.diverged").to_pylist(), "variants", path)


_SCENARIO_COMPARISON_OPTIONS = ("samples", "seed", "controllers", "vary", "set", "workers",
                                 "scheduler")  # fmt: skip


def _check_compare_options(args: argparse.Namespace) -> None:
    """Each kind of comparison refuses the other kind's options instead of ignoring them."""
    if args.name == "force":
        given = [f"--{o}" for o in _SCENARIO_COMPARISON_OPTIONS if getattr(args, o) is not None]
        if given:
            raise AdaptLegError(
                f"compare force: {', '.join(given)} not allowed (allowed: --duration-s, --out)"
            )
    elif args.duration_s is not None:
        raise AdaptLegError(
            f"compare {args.name}: --duration-s is for compare force (here: --set duration_s=S)"
        )


def _command_compare(args: argparse.Namespace) -> int:
    from adaptleg.simulation.run_directory import claimed_directory

    _check_compare_options(args)
    with claimed_directory(args.out, f"compare-{args.name}") as out:
        return _compare(args, out)


def _compare(args: argparse.Namespace, out: Path) -> int:
    if args.name == "force":
        from adaptleg.analysis.force_comparison import comparison_table, write_comparison
        from adaptleg.scenarios.force_experiments import compare_force_controllers

        duration_s = FORCE_COMPARISON_DURATION_S if args.duration_s is None else args.duration_s
        results = compare_force_controllers(duration_s=duration_s)
        print(comparison_table(results))
        print(f"comparison: {write_comparison(results, out)}")
        return 0
    from adaptleg.cli.sweeps import compare_scenario

    return compare_scenario(args, out)


def _command_sweep(args: argparse.Namespace) -> int:
    from adaptleg.cli.sweeps import command_sweep

    return command_sweep(args)


def _command_bench(args: argparse.Namespace) -> int:
    import json

    from adaptleg.studies.benchmark import BENCHMARK_HEADER, format_case, run_benchmarks

    # Each case as it finishes (a bench takes minutes): the table on stdout, or with --json on
    # stderr, the JSON array on stdout at the end.
    table = sys.stderr if args.json else sys.stdout
    print(BENCHMARK_HEADER, file=table, flush=True)

    def show(case: dict) -> None:
        print(format_case(case), file=table, flush=True)

    cases = run_benchmarks(repeats=args.repeats, quick=args.quick, on_case=show)
    if args.json:
        print(json.dumps(cases, indent=2))
    return 0


def _command_lab_sensitivity(args: argparse.Namespace) -> int:
    from adaptleg.studies.lab_sensitivity import markdown_table, sensitivity_table

    return _print_table(args.out, lambda show: markdown_table(sensitivity_table(progress=show)))


def _command_conditioning_study(args: argparse.Namespace) -> int:
    from adaptleg.studies.conditioning_study import conditioning_study, markdown_table

    return _print_table(args.out, lambda show: markdown_table(conditioning_study(progress=show)))


def _print_table(out: str | None, table: Callable[[Callable[[str], None]], str]) -> int:
    """A study's Markdown table (``table(progress)``) on stdout, or written to ``out``."""

    def show(label: str) -> None:
        print(f"running {label}", file=sys.stderr, flush=True)

    if out is None:
        print(table(show), end="")
        return 0
    with new_file(out, "--out") as partial:  # refused before minutes of runs, not after
        partial.write_text(table(show), "utf-8")
    print(f"wrote {out}")
    return 0


class _OneLineParser(argparse.ArgumentParser):
    """argparse, with its usage errors in the one-line form of every other error (exit 2)."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(EXIT_USER_ERROR, f"adaptleg: error: {self.prog}: {message} (see --help)\n")


def _command_warmup(args: argparse.Namespace) -> int:
    from adaptleg.studies.warmup import warm_up

    def done(label: str, seconds: float) -> None:
        print(f"{label}: ready ({seconds:.1f} s)", flush=True)

    print(f"{warm_up(done)} scenario runs: every kernel compiled and cached")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``adaptleg`` command."""
    parser = _OneLineParser(prog="adaptleg", description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--version", action="version", version=f"adaptleg {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    model = commands.add_parser("model", help="print the leg model's summary")
    model.add_argument("--leg", metavar="FILE", help="leg parameter file (TOML); default: THOR")
    model.add_argument(
        "--payload-kg", type=float, default=0.0, metavar="KG", help="payload at the hip [kg]"
    )
    model.add_argument("--urdf", metavar="FILE", help="a leg from a URDF (needs adaptleg[urdf])")
    model.add_argument("--actuators", metavar="FILE", help="its ball-screw struts (TOML)")
    model.add_argument("--joints", metavar="A,B", help="the URDF's joints to keep (others locked)")
    model.add_argument("--emit-c", metavar="DIR",
                       help="write the leg's generated C (regressor, M and h, struts) to DIR")
    model.add_argument("--float32", action="store_true",
                       help="with --emit-c: in float, for a board's single-precision FPU")
    model.add_argument("--mjcf", metavar="FILE",
                       help="write the leg as a MuJoCo model to FILE (needs adaptleg[mujoco])")
    model.add_argument("--json", action="store_true",
                       help="the summary as JSON: the numbers a controller or a board needs")
    model.add_argument("--template", action="store_true",
                       help="print a commented leg file (THOR's values) to start yours from")
    model.set_defaults(handler=_command_model)

    report = commands.add_parser(
        "report", help="one HTML page that reproduces the thesis: every scenario, judged and drawn")
    report.add_argument("--out", metavar="DIR",
                        help="report directory (default: runs/report-TIME); report.html in it")
    report.add_argument("--realism", type=_realisms, default=("ideal",), metavar="R[,R]",
                        help="ideal, lab or both (ideal,lab): lab where a scenario has it")
    report.add_argument("--quick", action="store_true",
                        help="a few seconds of each run; no sensitivity table or cross-check")
    report.set_defaults(handler=_command_report)

    exported = commands.add_parser(
        "export", help="a run's (or a sweep's) data as MATLAB .mat, MCAP for Foxglove, or CSV")
    exported.add_argument("run_dir", metavar="DIR", help="a run, sweep or comparison directory")
    exported.add_argument("--format", required=True, choices=("mat", "mcap", "csv"),
                          help="mat (MATLAB v5 struct), mcap (Foxglove), csv (a units row)")
    exported.add_argument("--out", metavar="FILE",
                          help="the file to write (default: DIR/signals.FORMAT or samples.FORMAT)")
    exported.set_defaults(handler=_command_export)

    render = commands.add_parser(
        "render", help="a run's leg moving, through MuJoCo's renderer (needs adaptleg[mujoco])")
    render.add_argument("run_dir", metavar="RUN_DIR", help="a run directory (simulated, hardware)")
    render.add_argument("--out", metavar="FILE",
                        help="FILE.gif (default RUN_DIR/leg.gif) or .mp4; FILE.png with --frame")
    render.add_argument("--frame", metavar="T[,T...]",
                        help="frames at these times [s], side by side (PNG)")
    render.add_argument("--camera", default="side", metavar="NAME", help="the model's camera")
    render.set_defaults(handler=_command_render)

    listing = commands.add_parser("list", help="list the scenarios and their thesis figures")
    listing.set_defaults(handler=_command_list)

    show = commands.add_parser("show", help="print a scenario's resolved configuration (TOML)")
    show.add_argument("name", metavar="NAME")
    show.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a key")
    show.set_defaults(handler=_command_show)

    run = commands.add_parser("run", help="run a scenario and write its run directory")
    run.add_argument("name", metavar="NAME")
    run.add_argument("--out", metavar="DIR", help="run directory (default: runs/NAME-TIME)")
    run.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a key")
    rate = run.add_mutually_exclusive_group()
    rate.add_argument("--ideal", action="store_true", help="controller at the plant rate")
    rate.add_argument("--rate-hz", type=float, metavar="F", help="controller rate [Hz]")
    run.add_argument("--physics", choices=("adaptleg", "mujoco"),
                     help="whose physics moves the leg (mujoco: needs adaptleg[mujoco])")
    run.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    run.add_argument(
        "--batch", metavar="FILE", help="CSV of overrides, one variant per row, run on all cores"
    )
    run.add_argument("--scheduler", type=_scheduler, metavar="ADDRESS", help=SCHEDULER_HELP)
    run.add_argument("--live", nargs="?", const=LIVE_DEFAULT, metavar="HOST:PORT",
                     help=f"then serve the run to a Foxglove viewer at its own pace "
                          f"({LIVE_DEFAULT}; needs adaptleg[foxglove])")  # fmt: skip
    run.set_defaults(handler=_command_run)

    compare = commands.add_parser("compare", help="compare controllers side by side")
    compare.add_argument(
        "name", metavar="NAME",
        help="force: PI, MRAC, ADP-PI (chapter 4); or a scenario: every controller on N draws",
    )  # fmt: skip
    compare.add_argument("--samples", type=int, metavar="N", help="draws (scenario comparisons)")
    compare.add_argument("--seed", type=_non_negative, metavar="S", help="seed of the draws (0)")
    compare.add_argument("--controllers", metavar="A,B", help="a subset (default: all)")
    compare.add_argument("--vary", action="append", metavar="KEY=DIST", help="as for sweep")
    compare.add_argument("--set", action="append", metavar="KEY=VALUE", help="fix a key")
    compare.add_argument("--workers", type=_at_least_one, metavar="W", help="processes (all)")
    compare.add_argument("--scheduler", type=_scheduler, metavar="ADDRESS", help=SCHEDULER_HELP)
    compare.add_argument("--out", metavar="DIR", help="output directory (default: runs/...)")
    compare.add_argument(
        "--duration-s",
        type=float,
        metavar="S",
        help=f"run length (force only; {FORCE_COMPARISON_DURATION_S:g} s)",
    )
    compare.set_defaults(handler=_command_compare)

    sweep = commands.add_parser("sweep", help="run N drawn variants of a scenario (robustness)")
    sweep.add_argument("name", metavar="NAME")
    sweep.add_argument("--samples", type=int, required=True, metavar="N", help="how many")
    sweep.add_argument(
        "--seed", type=_non_negative, default=0, metavar="S", help="seed of the draws"
    )
    sweep.add_argument(
        "--vary", action="append", metavar="KEY=DIST",
        help="uniform(a,b), normal(m,s), integers(a,b), [v1, v2] or a value; overrides a default",
    )  # fmt: skip
    sweep.add_argument("--set", action="append", metavar="KEY=VALUE", help="fix a key")
    sweep.add_argument("--out", metavar="DIR", help="sweep directory (default: runs/NAME-sweep-…)")
    sweep.add_argument("--workers", type=_at_least_one, metavar="W", help="processes (all cores)")
    sweep.add_argument("--scheduler", type=_scheduler, metavar="ADDRESS", help=SCHEDULER_HELP)
    sweep.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    sweep.set_defaults(handler=_command_sweep)

    bench = commands.add_parser("bench", help="time the compiled simulations and steps")
    bench.add_argument("--json", action="store_true", help="one JSON object per case")
    bench.add_argument(
        "--repeats", type=_at_least_one, default=5, metavar="N", help="timed runs per case"
    )
    bench.add_argument("--quick", action="store_true", help="short runs (a smoke test)")
    bench.set_defaults(handler=_command_bench)

    lab = commands.add_parser(
        "lab-sensitivity", help="which lab effect explains which hardware observation (table)")
    lab.add_argument("--out", metavar="FILE", help="write the Markdown table to FILE")
    lab.set_defaults(handler=_command_lab_sensitivity)

    conditioning = commands.add_parser(
        "conditioning-study", help="the load cell's anti-aliasing filter and oversampling, "
        "measured under the lab profile (table)")  # fmt: skip
    conditioning.add_argument("--out", metavar="FILE", help="write the Markdown table to FILE")
    conditioning.set_defaults(handler=_command_conditioning_study)

    from adaptleg.cli.hardware import add_commands
    from adaptleg.cli.identification import add_commands as add_identification

    add_commands(commands)
    add_identification(commands)

    warmup = commands.add_parser("warmup", help="compile every kernel ahead (once per install)")
    warmup.set_defaults(handler=_command_warmup)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    previous = interrupts.install()
    try:
        args = build_parser().parse_args(argv)
        from adaptleg.compiled import compile_notice

        with compile_notice():
            return args.handler(args)
    except AdaptLegError as exc:
        print(f"adaptleg: error: {exc}", file=sys.stderr)
        return EXIT_HARDWARE if isinstance(exc, HardwareError) else EXIT_USER_ERROR
    except KeyboardInterrupt:
        # A progress bar the interrupt cut short leaves its line unfinished (seen in CI): the
        # message starts a line of its own (on a terminal, over the bar).
        start = "\r\033[K" if sys.stderr.isatty() else "\n"
        print(f"{start}adaptleg: {interrupts.what_ended()} (nothing written)", file=sys.stderr)
        interrupts.reported()
        return interrupts.exit_code()
    finally:
        interrupts.restore(previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
