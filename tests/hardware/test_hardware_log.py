"""The host's log of the boards' telemetry does not depend on how the two links' messages
interleave: a host reads one link and then the other, and on a loaded machine a link's messages
arrive in bursts. (With 64 ticks kept, a burst of a tenth of a second made rows from the knee's
older relayed angle, and a run's log depended on the machine's load.)"""

from __future__ import annotations

import pytest

from adaptleg.hardware.hardware_log import HardwareLog
from adaptleg.hardware.host import Host
from adaptleg.scenarios import get_scenario
from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
from emulator_process import EmulatorProcess

OVERRIDES = ["duration_s=1"]
BURST_TICKS = 300


@pytest.fixture(scope="module")
def telemetry() -> list[tuple[str, str, dict]]:
    """(board, message, values) of a 1 s squat over sockets, in the order the host took them."""
    taken: list[tuple[str, str, dict]] = []
    original = HardwareLog.add

    def recording(self, board, name, values):
        taken.append((board, name, dict(values)))
        original(self, board, name, values)

    config = get_scenario("squat").check(OVERRIDES)
    emulator = EmulatorProcess(OVERRIDES)
    try:
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(HardwareLog, "add", recording)
            host = Host(emulator.streams["knee"], emulator.streams["ankle"], "squat", config)
            assert host.run(1.0).ended == "completed"
            assert host.emulated  # (its silence may last longer: EMULATED_LINK_TIMEOUT_S)
    finally:
        emulator.kill()
    return taken


def _rows(messages) -> list[list[float]]:
    log = HardwareLog(hybrid_setup_from_config(get_scenario("squat").check(OVERRIDES)))
    for message in messages:
        log.add(*message)
    log.keep_ticks(1001)
    return log.rows


def _in_bursts(messages, first: str) -> list[tuple[str, str, dict]]:
    """Each board's messages in their order, ``first``'s of each ``BURST_TICKS`` ticks taken
    before the other board's of the same ticks."""
    window = {}
    for message in messages:
        window.setdefault(message[2]["tick"] // BURST_TICKS, []).append(message)
    ordered = []
    for _, chunk in sorted(window.items()):
        ordered += [m for m in chunk if m[0] == first] + [m for m in chunk if m[0] != first]
    return ordered


@pytest.mark.slow
@pytest.mark.parametrize("first", ["knee", "ankle"])
def test_rows_do_not_depend_on_how_the_links_interleave(telemetry, first):
    boards = {board for board, _, _ in telemetry}
    assert boards == {"knee", "ankle"} and len(telemetry) > 2000
    rows = _rows(telemetry)
    assert len(rows) == 1001
    assert _rows(_in_bursts(telemetry, first)) == rows
