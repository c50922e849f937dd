"""``adaptleg render``: a run's joint angles through MuJoCo's offscreen renderer (OSMesa)."""

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest

import adaptleg
from adaptleg.cli import main

ROOT = Path(__file__).resolve().parents[2]


def _imageio():
    if os.environ.get("CI"):
        import imageio.v3 as iio  # CI installs the dev extra and OSMesa (.ci/run)

        return iio
    if importlib.util.find_spec("mujoco") is None:
        pytest.skip("needs adaptleg[mujoco]")
    return pytest.importorskip("imageio.v3")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    run = adaptleg.run("sagittal-tracking", duration_s=0.5)
    return run.save(tmp_path_factory.mktemp("runs") / "tracking", plots=False)


def test_a_run_renders_as_a_gif_of_the_leg_moving(run_dir, capsys):
    from adaptleg.analysis.leg_video import FRAMES_PER_S, SIZE_PX

    iio = _imageio()
    out = run_dir / "leg.gif"
    assert main(["render", str(run_dir)]) == 0
    assert str(out) in capsys.readouterr().out
    frames = iio.imread(out)
    width, height = SIZE_PX
    assert frames.shape[0] == round(0.5 * FRAMES_PER_S) + 1  # 0 to 0.5 s at 25 frames a second
    assert frames.shape[1:3] == (height, width)
    moved = np.abs(frames[-1].astype(int) - frames[0].astype(int)).sum(axis=-1) > 30
    assert 20 < moved.sum() < 0.5 * width * height  # the leg's pixels moved, not the scene


def test_a_run_renders_as_an_mp4(run_dir):
    from adaptleg.analysis.leg_video import FRAMES_PER_S

    iio = _imageio()
    out = run_dir / "leg.mp4"
    assert main(["render", str(run_dir), "--out", str(out)]) == 0
    frames = iio.imread(out, plugin="FFMPEG")
    assert frames.shape == (round(0.5 * FRAMES_PER_S) + 1, 240, 320, 3)


def test_frames_side_by_side_as_a_png(run_dir):
    iio = _imageio()
    out = run_dir / "strip.png"
    assert main(["render", str(run_dir), "--frame", "0,0.25,0.5", "--out", str(out)]) == 0
    image = iio.imread(out)
    assert image.shape[:2] == (240, 3 * 320) and image.std() > 10  # pictures, not a blank
    first, last = image[:, :320].astype(int), image[:, 640:].astype(int)
    assert (np.abs(last - first).sum(axis=-1) > 30).sum() > 20  # the leg moved between them


@pytest.mark.parametrize("argv, says", [
    (["--out", "x.mp3"], "allowed .gif, .mp4, .png"),
    (["--out", "x.png"], "a PNG is frames"),
    (["--frame", "0.1,x", "--out", "x.png"], "times in seconds"),
    (["--frame", "9", "--out", "late.png"], "the run is 0 to"),
    (["--camera", "top", "--out", "top.gif"], "--camera top"),
    (["--out", "there.gif"], "exists"),
])  # fmt: skip
def test_bad_input_exits_2_with_one_line_and_writes_nothing(run_dir, capsys, argv, says):
    _imageio()
    (run_dir / "there.gif").touch(exist_ok=True)  # a file there already
    before = sorted(p.name for p in run_dir.iterdir())
    argv = [str(run_dir / a) if a.endswith((".mp3", ".png", ".gif")) else a for a in argv]
    assert main(["render", str(run_dir), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0]
    assert sorted(p.name for p in run_dir.iterdir()) == before


def test_a_directory_that_is_no_run_exits_2(tmp_path, capsys):
    assert main(["render", str(tmp_path)]) == 2
    assert "not a run directory" in capsys.readouterr().err


def test_a_urdf_legs_run_renders_its_skeleton_moving(tmp_path):
    """urdf-tracking's 6-joint leg, 0.5 s: the GIF has the run's frames, and the leg (drawn
    from its URDF's joints, with its struts) moves between the first and the last."""
    pytest.importorskip("pinocchio")
    from adaptleg.analysis.leg_video import FRAMES_PER_S, SIZE_PX

    iio = _imageio()
    run_dir = adaptleg.run("urdf-tracking", duration_s=0.5).save(tmp_path / "six", plots=False)
    out = tmp_path / "six.gif"
    assert main(["render", str(run_dir), "--out", str(out)]) == 0
    frames = iio.imread(out)
    width, height = SIZE_PX
    assert frames.shape[:3] == (round(0.5 * FRAMES_PER_S) + 1, height, width)
    assert frames[0].std() > 10  # a picture, not a blank
    moved = np.abs(frames[-1].astype(int) - frames[0].astype(int)).sum(axis=-1) > 30
    assert 20 < moved.sum() < 0.5 * width * height


def test_a_urdf_run_of_a_scenario_without_a_leg_of_its_own_is_refused(tmp_path, capsys):
    """A URDF run directory whose scenario is unknown and whose urdf_file is empty: which leg
    it ran cannot be told, and render says so in one line."""
    pytest.importorskip("pinocchio")
    import pyarrow.parquet as pq

    _imageio()
    run_dir = adaptleg.run("urdf-tracking", duration_s=0.1).save(tmp_path / "six", plots=False)
    table = pq.read_table(run_dir / "signals.parquet")
    metadata = {**table.schema.metadata, b"scenario": b"my-own-leg"}
    pq.write_table(table.replace_schema_metadata(metadata), run_dir / "signals.parquet")
    assert main(["render", str(run_dir)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'my-own-leg' has no leg of its own" in err[0]
    assert not (run_dir / "leg.gif").exists()


README_PICTURES = {  # docs/images/...: (scenario, overrides, frame times)
    "squat_70lb_frames.png": ("squat", {"payload_lb": 70.0}, "0,5,10,15"),
    "regulation_push_frames.png": ("sagittal-regulation-push", {}, "1.9,2.1,2.3,2.6"),
}


@pytest.mark.slow
@pytest.mark.parametrize("picture", sorted(README_PICTURES))
def test_the_readmes_pictures_are_what_render_draws(picture, tmp_path):
    """Each picture the README shows, rendered again from a fresh run: the same image, within
    a grey level on average (the software rasterizer may round a pixel differently)."""
    iio = _imageio()
    scenario, overrides, frames = README_PICTURES[picture]
    run_dir = adaptleg.run(scenario, **overrides).save(tmp_path / "run", plots=False)
    out = tmp_path / picture
    assert main(["render", str(run_dir), "--frame", frames, "--out", str(out)]) == 0
    shown = iio.imread(ROOT / "docs" / "images" / picture).astype(float)
    drawn = iio.imread(out).astype(float)
    assert shown.shape == drawn.shape and np.abs(shown - drawn).mean() < 1.0
