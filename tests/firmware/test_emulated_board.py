"""The firmware cross-built for the Cortex-M4F runs under QEMU (mps2-an386, semihosting) and
computes, bit for bit, what its host build computes on the same recorded inputs."""

import os
import shutil
import subprocess

import pytest

from adaptleg.firmware.host_library import firmware_directory, make
from adaptleg.link.messages import BOARDS, FAULTS, MODES
from adaptleg.link.stream import FrameReader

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
    assert _readme_cell("1 kHz: load-cell filter") == f"{figures['instructions per 1 kHz tick']:,}"
    assert _readme_cell("100 Hz: the 1 kHz tick") == f"{worst:,}"


def _readme_cell(row: str, column: int = 1) -> str:
    """A cell of the firmware README's table row that starts with ``row``."""
    text = (firmware_directory() / "README.md").read_text("utf-8")
    line = next(line for line in text.splitlines() if line.startswith(f"| {row}"))
    return [cell.strip() for cell in line.strip("|").split("|")][column]


def test_the_whole_program_tick_in_its_worst_case_fits_15_percent_of_the_period():
    """The knee board's whole tick (target/program_cost.c: projection active, v_K on, 1 kHz
    telemetry, both relays, the bytes through the UART's ring) under -icount: every running
    tick within 15 % of the 80,000-cycle period, the start within a quarter; the README's
    table is these figures."""
    _tools_or_skip()
    make("target")
    run = subprocess.run(
        ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-semihosting", "-icount",
         "shift=4", "-kernel", str(firmware_directory() / "build/target/program_cost.elf")],
        capture_output=True, text=True, timeout=300, check=True,
    )  # fmt: skip
    figures = {line.split(":")[0]: int(line.split(":")[1]) for line in run.stdout.splitlines()}
    assert figures["mode"] == MODES["running"] and figures["running ticks"] >= 990
    period = 80_000
    assert 0 < figures["mean tick"] < figures["worst tick"] <= 0.15 * period
    assert figures["first tick"] <= 0.25 * period
    for row, key in (("running, mean", "mean tick"), ("running, worst", "worst tick"),
                     ("the start", "first tick")):
        assert _readme_cell(row) == f"{figures[key]:,}", row
        assert _readme_cell(row, 2) == f"{figures[key] / period:.1%}".replace("%", " %"), row


def _sizes() -> dict[str, tuple[int, int]]:
    """(flash, RAM) in bytes of each target image, from ``arm-none-eabi-size``."""
    report = make("target")
    sizes = {}
    for line in report.splitlines()[1:]:
        text, data, bss, *_, name = line.split()
        sizes[name.rsplit("/", 1)[-1]] = (int(text) + int(data), int(data) + int(bss))
    return sizes


# The emulated core's time from its instruction count, not the host's clock: a program's tick
# then takes the same time however loaded the machine (its overrun check reads the SysTick).
# 16 ns per instruction: 62,500 in a 1 ms tick, fewer than the 80,000 cycles of the real core.
VIRTUAL_TIME = ("-icount", "shift=4")


def _run_program(board: str) -> tuple[dict[str, str], list]:
    """The board's program on the emulated core with the QEMU HAL's scripted host: its report,
    and the frames it sent, decoded by the Python codec."""
    run = subprocess.run(
        ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-semihosting", *VIRTUAL_TIME,
         "-kernel", str(firmware_directory() / f"build/target/{board}_board.elf")],
        capture_output=True, timeout=120, check=True,
    )  # fmt: skip
    frames, _, report = run.stdout.partition(b"\n--- report ---\n")
    lines = dict(line.split(": ") for line in report.decode().splitlines())
    return lines, FrameReader().feed(frames)


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_each_boards_program_runs_its_ticks_on_the_emulated_core(board):
    """Start-up, the generated configuration, the link (the QEMU HAL's scripted host says hello,
    relays both joints every tick and starts the run at tick 2) and the 1 ms tick loop, on the
    Cortex-M4F; the frames it sends decode in Python; the image fits 256 KB flash / 32 KB RAM.

    The scripted world is constant: the ankle's PID holds its currents and runs 999 ticks; the
    knee's load cell does not follow its drive, so its force loop winds the current to the limit
    and the safety layer stops the run after 20 ticks there (current_limit, fault mode)."""
    _tools_or_skip()
    flash, ram = _sizes()[f"{board}_board.elf"]
    assert flash <= 256 * 1024 and ram <= 32 * 1024 - 4096  # room for the stack
    report, frames = _run_program(board)
    names = [f.name for f in frames]
    assert names[0] == "boot" and frames[0].values["board"] == BOARDS[board]
    assert names.count("hello_reply") == 1 and "ack" in names
    assert report["program ticks"] == "1000"
    assert all(value == "0" for key, value in report.items() if "faults" in key)
    slow = [f.values for f in frames if f.name.endswith("_slow")]
    if board == "ankle":
        assert report["run ticks"] == "999" and report["mode"] == str(MODES["running"])
        assert names.count("position") == 1000 and slow[-1]["mode"] == MODES["running"]
    else:
        assert report["run ticks"] == "20" and report["mode"] == str(MODES["fault"])
        fault = next(f.values for f in frames if f.name == "fault")
        # started in the program's tick 1: its 20th tick at the limit is tick 20
        assert fault["fault"] == FAULTS["current_limit"] and fault["tick"] == 20
        assert slow[-1]["fault"] == FAULTS["current_limit"]


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_each_boards_tm4c123_image_builds_and_fits(board):
    """The real board's image (its register-level HAL; built, not run here) links without
    semihosting and fits the TM4C123 with room to spare: an eighth of its 256 KB flash, a
    quarter of its 32 KB RAM (the UARTs' rings are 2 KB of it)."""
    _tools_or_skip()
    flash, ram = _sizes()[f"{board}_board_tm4c123.elf"]
    assert 0 < flash <= 32 * 1024 and 0 < ram <= 8 * 1024


def _symbols(image: str) -> dict[str, int]:
    listing = subprocess.run(["arm-none-eabi-nm", str(firmware_directory() / image)],
                             capture_output=True, text=True, check=True).stdout  # fmt: skip
    return {parts[2]: int(parts[0], 16) for parts in map(str.split, listing.splitlines())
            if len(parts) == 3}  # fmt: skip


def _vectors(image: str, count: int) -> list[int]:
    """The first ``count`` words of an image's vector table (its .vectors section)."""
    dump = subprocess.run(["arm-none-eabi-objdump", "-s", "-j", ".vectors",
                           str(firmware_directory() / image)],
                          capture_output=True, text=True, check=True).stdout  # fmt: skip
    words = [w for line in dump.splitlines()[4:] for w in line.split()[1:5] if len(w) == 8]
    return [int.from_bytes(bytes.fromhex(w), "little") for w in words[:count]]


def test_the_uarts_interrupts_reach_the_tm4c123_hals_handlers():
    """Vectors 21 and 22 (UART0 and UART1, interrupts 5 and 6 of the TM4C123) are the HAL's
    handlers on the real board's image, and the fault handler (drives off) on the emulated
    board's, which has no UART interrupt to take."""
    _tools_or_skip()
    make("target")
    real = _symbols("build/target/knee_board_tm4c123.elf")
    vectors = _vectors("build/target/knee_board_tm4c123.elf", 23)
    assert vectors[21] & ~1 == real["al_hal_uart0_interrupt"] & ~1
    assert vectors[22] & ~1 == real["al_hal_uart1_interrupt"] & ~1
    assert vectors[2] & ~1 == real["al_fault_handler"] & ~1  # NMI: the watchdog's warning
    emulated = _symbols("build/target/knee_board.elf")
    assert {v & ~1 for v in _vectors("build/target/knee_board.elf", 23)[21:23]} == {
        emulated["al_fault_handler"] & ~1}


def test_a_fault_on_the_core_cuts_the_drive():
    """The knee board's program on the emulated core, an undefined instruction forced into its
    tick 10 while it drives: the fault handler leaves the emulated PWM at zero and ends the run
    with its code."""
    _tools_or_skip()
    make("target")
    run = subprocess.run(
        ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-semihosting", *VIRTUAL_TIME,
         "-kernel", str(firmware_directory() / "build/target/knee_board_fault.elf")],
        capture_output=True, timeout=120,
    )  # fmt: skip
    assert run.returncode == 99
    _, _, report = run.stdout.partition(b"\n--- report ---\n")
    lines = dict(line.split(": ") for line in report.decode().splitlines())
    assert lines["fault tick"] == "10"
    assert float(lines["duty when cut"]) > 0.0 and float(lines["duty after"]) == 0.0


def _size_text(size_bytes: int) -> str:
    """A size as the firmware README prints it: bytes below 1 KB, else KB to one decimal."""
    return f"{size_bytes} B" if size_bytes < 1024 else f"{size_bytes / 1024:.1f} KB"


README_IMAGES = {  # the README's row: the image
    "knee board, TM4C123 HAL": "knee_board_tm4c123.elf",
    "ankle board, TM4C123 HAL": "ankle_board_tm4c123.elf",
    "knee board, emulated board's HAL": "knee_board.elf",
    "ankle board, emulated board's HAL": "ankle_board.elf",
}


def test_the_readmes_image_sizes_are_the_images():
    """Each row of the firmware README's size table is ``arm-none-eabi-size`` of its image."""
    _tools_or_skip()
    sizes = _sizes()
    text = (firmware_directory() / "README.md").read_text("utf-8")
    for row, image in README_IMAGES.items():
        flash, ram = sizes[image]
        line = next(line for line in text.splitlines() if line.startswith(f"| {row} |"))
        cells = [cell.strip() for cell in line.strip("|").split("|")]
        stale = f"firmware/README.md's sizes are stale: {row} is {_size_text(flash)} flash, " \
                f"{_size_text(ram)} RAM"
        assert cells[1].split(" of ")[0] == _size_text(flash), stale
        assert cells[2].split(" of ")[0] == _size_text(ram), stale
