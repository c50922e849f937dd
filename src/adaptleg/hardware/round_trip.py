"""The host ↔ emulator round trip of a run: from a board's tick sending its position to the
host's relay of it arriving back (what lock-step pacing waits for, measured by the emulator on
the ticks of the run), over a TCP socket to an emulator process, or over the python-can virtual
bus to an emulator thread (python-can's virtual bus lives within one process)."""

from __future__ import annotations

import json
import subprocess
import sys
import threading

from adaptleg.hardware.host import Host
from adaptleg.hardware.transports import open_link
from adaptleg.scenarios import get_scenario


def socket_round_trip(duration_s: float) -> dict[str, float]:
    """p50, p99 [µs] and count, over ``socket://`` to ``adaptleg emulate`` in its own process."""
    overrides = [f"duration_s={duration_s}"]
    emulator = subprocess.Popen(
        [sys.executable, "-m", "adaptleg", "emulate", "squat", "--set", overrides[0]],
        stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert emulator.stdout is not None
        urls = dict(emulator.stdout.readline().strip().split(" board: ") for _ in range(2))
        _run_host(overrides, urls)
        out, _ = emulator.communicate(timeout=60)
    finally:
        if emulator.poll() is None:
            emulator.kill()
    return json.loads(out.strip().splitlines()[-1])["relay_round_trip_us"]


def can_round_trip(duration_s: float) -> dict[str, float]:
    """p50, p99 [µs] and count, over the python-can virtual bus to an emulator thread (the
    thread shares the host's interpreter lock: an upper bound of a separate board's)."""
    from adaptleg.hardware.emulator import Emulator

    overrides = [f"duration_s={duration_s}"]
    bus = {"interface": "virtual", "channel": f"adaptleg-round-trip-{id(overrides)}"}
    emulator = Emulator(get_scenario("squat").check(overrides), can_bus=bus)
    done = threading.Event()
    thread = threading.Thread(target=emulator.serve, args=(lambda _: done.is_set(),))
    thread.start()
    try:
        url = f"can://{bus['interface']}/{bus['channel']}"
        _run_host(overrides, {"knee": url, "ankle": url})
    finally:
        done.set()
        thread.join()
        emulator.close()
    return emulator.report()["relay_round_trip_us"]


def _run_host(overrides: list[str], urls: dict[str, str]) -> None:
    config = get_scenario("squat").check(overrides)
    links = {board: open_link(url, board) for board, url in urls.items()}
    try:
        result = Host(links["knee"], links["ankle"], "squat", config).run(config["duration_s"])
    finally:
        for link in links.values():
            link.close()
    if result.ended != "completed":
        raise RuntimeError(f"the round-trip run ended early: {result.ended}")
