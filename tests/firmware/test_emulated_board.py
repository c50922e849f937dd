"""The firmware cross-built for the Cortex-M4F runs under QEMU (mps2-an386, semihosting) and
computes, bit for bit, what its host build computes on the same recorded inputs."""

import os
import shutil
import subprocess

import pytest

from adaptleg.firmware.host_library import firmware_directory, make

TOOLS = ("arm-none-eabi-gcc", "qemu-system-arm", "make")


def _tools_or_skip():
    missing = [tool for tool in TOOLS if shutil.which(tool) is None]
    if missing and not os.environ.get("CI"):
        pytest.skip(f"needs {', '.join(missing)} (Debian: gcc-arm-none-eabi, qemu-system-arm)")
    assert not missing, f"CI must have {missing} (.ci/run installs them)"


def test_cortex_m4_build_computes_the_host_builds_bits():
    _tools_or_skip()
    directory = firmware_directory()
    assert "vectors.elf" in make("host", "target")  # the size report
    emulated = subprocess.run(
        ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-semihosting",
         "-kernel", str(directory / "build/target/vectors.elf")],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    host = subprocess.run([str(directory / "build/host/vectors")], capture_output=True,
                          text=True, check=True)  # fmt: skip
    lines = emulated.stdout.splitlines()
    assert len(lines) == 14_000
    assert lines == host.stdout.splitlines()


def test_the_knee_boards_worst_tick_is_within_a_tenth_of_its_period():
    """Instructions per tick under QEMU's instruction counting (calibrated on 4,000 nops): the
    100 Hz tick (with the 1 kHz one) must fit 10 % of 1 ms at 80 MHz, 8,000 cycles, with room
    for the FPU's 14-cycle divisions (fewer than 10 of them per tick)."""
    _tools_or_skip()
    directory = firmware_directory()
    make("target")
    run = subprocess.run(
        ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-semihosting", "-icount",
         "shift=0", "-kernel", str(directory / "build/target/tick_cost.elf")],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    figures = {line.rsplit(":", 1)[0]: int(line.rsplit(":", 1)[1]) for line in
               run.stdout.splitlines()}  # fmt: skip
    assert abs(figures["calibration, 4000 nops and a call"] - 4004) <= 40
    worst = figures["instructions per 100 Hz tick (with the 1 kHz one)"]
    assert 0 < figures["instructions per 1 kHz tick"] < worst <= 8_000 - 10 * 14


def _sizes() -> dict[str, tuple[int, int]]:
    """(flash, RAM) in bytes of each target image, from ``arm-none-eabi-size``."""
    report = make("target")
    sizes = {}
    for line in report.splitlines()[1:]:
        text, data, bss, *_, name = line.split()
        sizes[name.rsplit("/", 1)[-1]] = (int(text) + int(data), int(data) + int(bss))
    return sizes


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_each_boards_program_runs_its_ticks_on_the_emulated_core(board):
    """Start-up, the generated configuration and the 1 ms tick loop, on the Cortex-M4F: 1,000
    ticks without a fault, and the image fits the TM4C123's 256 KB flash and 32 KB RAM."""
    _tools_or_skip()
    flash, ram = _sizes()[f"{board}_board.elf"]
    assert flash <= 256 * 1024 and ram <= 32 * 1024 - 4096  # room for the stack
    run = subprocess.run(
        ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-semihosting", "-kernel",
         str(firmware_directory() / f"build/target/{board}_board.elf")],
        capture_output=True, text=True, timeout=120, check=True,
    )  # fmt: skip
    report = dict(line.split(": ") for line in run.stdout.splitlines())
    assert report["ticks"] == "1000"
    assert all(value == "0" for key, value in report.items() if "faults" in key)


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_each_boards_tm4c123_image_builds_and_fits(board):
    """The real board's image (its register-level HAL; built, not run here) links without
    semihosting and fits the TM4C123 with room to spare."""
    _tools_or_skip()
    flash, ram = _sizes()[f"{board}_board_tm4c123.elf"]
    assert 0 < flash <= 16 * 1024 and 0 < ram <= 4 * 1024
