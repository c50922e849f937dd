"""Pictures of a run: its joint angles replayed through MuJoCo's offscreen renderer.

Any run directory with its leg's joint signals (``q_<joint>_rad``: a simulated run's or a
hardware run's) is posed frame by frame on the leg's MuJoCo model: the sagittal leg and payload
of the run's configuration (``models.mjcf_leg.sagittal_spec``), or a URDF leg's skeleton
(``urdf_picture_spec``): the links, the struts between their pivots, the payload. Written as a
GIF or an H.264 MP4 (imageio, its ffmpeg plugin for the MP4), or chosen frames side by side as a
PNG. Rendering needs an OpenGL: offscreen, Debian's OSMesa (``libosmesa6``,
``MUJOCO_GL=osmesa``, which ``models.mjcf_leg`` sets where there is no display).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from adaptleg.config import flatten, parse_toml
from adaptleg.errors import AdaptLegError
from adaptleg.models.payload import KG_PER_LB
from adaptleg.partial_output import new_file

FRAMES_PER_S = 25
SIZE_PX = (320, 240)  # width, height
SAGITTAL_JOINTS = ("ankle", "knee")  # the signals q_ankle_rad, q_knee_rad
FORMATS = (".gif", ".mp4", ".png")


class RunRecord(NamedTuple):
    """What a run directory holds for drawing it: its signals (a pyarrow table), its
    configuration (flat) and the scenario that ran."""

    signals: Any
    config: dict
    scenario: str


def read_run(directory: Path) -> RunRecord:
    """A run directory's signals, configuration and scenario; a one-line error if it is none."""
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(directory / "signals.parquet")
        config = flatten(parse_toml((directory / "config.toml").read_text(encoding="utf-8")))
    except (OSError, ValueError) as error:
        raise AdaptLegError(f"{directory}: not a run directory ({error})") from None
    scenario = (table.schema.metadata or {}).get(b"scenario", b"").decode("utf-8", "replace")
    return RunRecord(table, config, scenario)


def _joint_motion(directory: Path, run: RunRecord, names) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], the joints' angles (n, joints) [rad]) of the signals ``q_<joint>_rad``."""
    table = run.signals
    signals = [f"q_{name}_rad" for name in names]
    missing = [name for name in ("time_s", *signals) if name not in table.column_names]
    if missing:
        raise AdaptLegError(f"{directory}: its signals have no {', '.join(missing)} (a run of "
                            "this leg has them)")  # fmt: skip
    q = np.column_stack([table.column(name).to_numpy() for name in signals])
    return table.column("time_s").to_numpy(), q


def _leg_of(config: dict):
    """The run's leg and payload [kg] (its configuration's ``leg_file`` and payload)."""
    from adaptleg.models.sagittal_leg import SagittalLeg

    payload_kg = float(config.get("payload_kg", 0.0)) + float(config.get("payload_lb", 0.0)) \
        * KG_PER_LB
    leg_file = config.get("leg_file", "")
    leg = SagittalLeg.from_file(leg_file) if leg_file else SagittalLeg.thor()
    return leg.with_payload(payload_kg), payload_kg


def render_run(directory: str | Path, out: str | Path, frames_s: list[float] | None = None,
               camera: str = "side", urdf_leg: tuple[Path, tuple] | None = None) -> Path:
    """The run at ``directory`` as a GIF or MP4 at ``out``, or, with ``frames_s``, the frames at
    those times side by side as a PNG; written whole or not at all. The leg is the sagittal leg
    of its configuration, or ``urdf_leg`` (its URDF and struts) for a run of a URDF leg. A foot
    that stood on the ground is drawn where it started (its pose is not among the signals).
    Returns ``out``."""
    directory, out = Path(directory), Path(out)
    if out.suffix not in FORMATS:
        raise AdaptLegError(f"--out {out}: allowed {', '.join(FORMATS)}")
    if (out.suffix == ".png") != (frames_s is not None):
        raise AdaptLegError(f"--out {out}: a PNG is frames (--frame T[,T...]), a GIF or an MP4 "
                            "the run")  # fmt: skip
    if out.exists() or not out.parent.is_dir():
        raise AdaptLegError(f"--out {out}: exists, or its directory does not")
    run = read_run(directory)
    model = _model_of(run.config, urdf_leg)
    names = [model.joint(i).name for i in range(model.njnt)]
    time_s, q = _joint_motion(directory, run, SAGITTAL_JOINTS if urdf_leg is None else names)
    for t in frames_s or ():
        if not time_s[0] <= t <= time_s[-1]:
            raise AdaptLegError(f"--frame {t:g}: the run is {time_s[0]:g} to {time_s[-1]:g} s")
    times = np.asarray(frames_s) if frames_s is not None else \
        np.arange(time_s[0], time_s[-1] + 1e-9, 1.0 / FRAMES_PER_S)
    poses = np.column_stack([np.interp(times, time_s, q[:, k]) for k in range(q.shape[1])])
    _write(render_poses(model, poses, camera), out)
    return out


def _model_of(config: dict, urdf_leg):
    """The MuJoCo model to draw the run's leg with (its payload drawn where it was carried)."""
    from adaptleg.models.mjcf_leg import sagittal_model, urdf_picture_spec

    if urdf_leg is None:
        leg, payload_kg = _leg_of(config)
        return sagittal_model(leg.parameters, payload_kg)
    urdf, struts = urdf_leg
    payload = (config["payload.link"], np.asarray(config["payload.point_mm"]) / 1e3,
               float(config["payload_kg"]))  # fmt: skip
    return urdf_picture_spec(urdf, struts, list(config["joints"]) or None, payload).compile()


def render_poses(model, poses: np.ndarray, camera: str = "side") -> np.ndarray:
    """Frames (n, height, width, 3) uint8 of ``model`` (its ``side`` camera's) at each pose
    (n, joints) [rad]."""
    from adaptleg.models.mjcf_leg import import_mujoco

    mujoco = import_mujoco()
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
        raise AdaptLegError(f"--camera {camera}: the model has camera 'side'")
    data = mujoco.MjData(model)
    width, height = SIZE_PX
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as error:  # no OpenGL: name what to install
        raise AdaptLegError(f"MuJoCo cannot render here ({error}): install an offscreen OpenGL "
                            "(Debian: apt-get install libosmesa6) and set MUJOCO_GL=osmesa") \
            from None
    try:
        frames = np.empty((len(poses), height, width, 3), dtype=np.uint8)
        for k, pose in enumerate(poses):
            data.qpos[:] = pose
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=camera)
            frames[k] = renderer.render()
    finally:
        renderer.close()
    return frames


def _write(frames: np.ndarray, out: Path) -> None:
    try:
        import imageio.v3 as iio
    except ImportError:
        raise AdaptLegError("writing pictures needs imageio: pip install 'adaptleg[mujoco]'") \
            from None
    with new_file(out, "--out") as partial:
        if out.suffix == ".png":  # the frames side by side
            iio.imwrite(partial, np.concatenate(list(frames), axis=1))
        elif out.suffix == ".mp4":
            iio.imwrite(partial, frames, plugin="FFMPEG", fps=FRAMES_PER_S, codec="libx264")
        else:
            iio.imwrite(partial, frames, duration=1000 / FRAMES_PER_S, loop=0)
