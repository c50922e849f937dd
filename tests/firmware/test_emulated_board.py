"""The firmware cross-built for the Cortex-M4F runs under QEMU (mps2-an386, semihosting) and
computes, bit for bit, what its host build computes on the same recorded inputs."""

import os
import shutil
import subprocess

import pytest

from adaptleg.firmware.host_library import firmware_directory

TOOLS = ("arm-none-eabi-gcc", "qemu-system-arm", "make")


def _tools_or_skip():
    missing = [tool for tool in TOOLS if shutil.which(tool) is None]
    if missing and not os.environ.get("CI"):
        pytest.skip(f"needs {', '.join(missing)} (Debian: gcc-arm-none-eabi, qemu-system-arm)")
    assert not missing, f"CI must have {missing} (.ci/run installs them)"


def test_cortex_m4_build_computes_the_host_builds_bits():
    _tools_or_skip()
    directory = firmware_directory()
    build = subprocess.run(["make", "-s", "-C", str(directory), "host", "target"],
                           capture_output=True, text=True, check=True)  # fmt: skip
    assert "vectors.elf" in build.stdout  # the size report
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
    subprocess.run(["make", "-s", "-C", str(directory), "target"], capture_output=True,
                   check=True)  # fmt: skip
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
