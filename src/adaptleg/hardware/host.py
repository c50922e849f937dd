"""The host of the thesis's MATLAB (sec. 2.2.3), in Python: it checks both boards, configures
them from a scenario, starts them, relays each board's joint angle to the other, logs their
telemetry, and stops them at the end, on a fault, on a lost link or on Ctrl-C — the log up to
that moment kept as a run.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple

from adaptleg.errors import HardwareError
from adaptleg.firmware.board_configs import ankle_board_config, knee_board_config
from adaptleg.firmware.safety_config import ankle_safety_config, knee_safety_config
from adaptleg.hardware.board_link import BoardLink
from adaptleg.hardware.board_settings import board_settings
from adaptleg.hardware.hardware_log import HardwareLog
from adaptleg.hardware.leg_identity import leg_identity
from adaptleg.link.frame import PROTOCOL_VERSION, crc16
from adaptleg.link.messages import (
    BOARDS,
    FAULT_NAMES,
    FAULTS,
    FIRMWARE_VERSION,
    MODE_NAMES,
    RESTART_NAMES,
    RESTARTS,
    STATUS,
    STATUS_NAMES,
)
from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
from adaptleg.simulation.run import Metric, Run

HEARTBEAT_PERIOD_S = 0.02  # well inside the boards' 100 ms timeout
# Without relays a host also beats every 10 of the knee's positions (ticks): an emulator in
# lock-step, faster than the wall clock, paces on them (the relays pace it otherwise).
HEARTBEAT_EVERY_POSITIONS = 10
REPLY_TIMEOUT_S = 2.0
# A board unheard for this long is a link lost: a board answers every tick. An emulator shares
# the host's machine, and a loaded machine can leave its process unscheduled for seconds (a
# test run beside another starved it 2 s), which no wire to a board does: it gets longer.
LINK_TIMEOUT_S = 2.0
EMULATED_LINK_TIMEOUT_S = 10.0
RESEND_AFTER_S = 0.05  # a command whose ack has not come is sent again (a lossy link)
# The stop is sent again until both boards ack it, for at most a reply's timeout: on a loaded
# machine an ack can take longer than a few tenths to be read (0.3 s left boards to their
# watchdogs' damping in a loaded test run); it ends as soon as both have acked.
STOP_WITHIN_S = REPLY_TIMEOUT_S
# Progress: a board runs 1,000 ticks a second of the wall clock; one whose ticks come at under
# 1 % of that (fewer than 50 in 5 s: an emulator held back, a board's loop starved) is running
# no loop the run's figures could describe, though the link is alive. The run ends "stalled".
PROGRESS_WINDOW_S = 5.0
MIN_TICKS_PER_WINDOW = 50
# An emulator's pace is its machine's, not a board's: the bench's round trips on a loaded CI
# machine (the CAN emulator a thread under the host's GIL) ticked under 50 in 5 s and ended a
# run that would have completed. An emulated leg is stalled only when it makes no progress at
# all for as long as its link may be silent.
EMULATED_PROGRESS_WINDOW_S = EMULATED_LINK_TIMEOUT_S
EMULATED_MIN_TICKS_PER_WINDOW = 1
# A link that loses more than 2 % of the frames either way ends the run "link lossy": a wired
# UART link in order loses none (CRC-checked; at a bit error rate of 1e-9 one 600-bit frame in
# 1.7 million), so two in a hundred is a link at fault (a loose cable, a wrong baud, a noisy
# ground), and the log misses as many of the run's samples, the boards as many relays.
LOSSY_LINK_FRACTION = 0.02
# The requests answered by a reply of their own (which, unlike an ack, carries no sequence
# number: kept under the request's name), by the reply's name.
REQUEST_OF_REPLY = {"hello_reply": "hello", "emulation_reply": "emulation"}


def progress_rule(emulated: bool) -> tuple[float, int]:
    """The window of the wall clock [s] and the fewest knee ticks in it of a run not stalled."""
    if emulated:
        return EMULATED_PROGRESS_WINDOW_S, EMULATED_MIN_TICKS_PER_WINDOW
    return PROGRESS_WINDOW_S, MIN_TICKS_PER_WINDOW


class HostError(HardwareError):
    """A board that does not answer, answers wrongly, or reports a fault."""


class HardwareRun(NamedTuple):
    run: Run
    ended: str  # "completed", "fault", "interrupted", "link lost", "stalled", "link lossy"
    faults: list[dict]
    emulated: bool  # the knee board said it is an emulator's (its progress rule is another)


def _config_crc(config, safety) -> int:
    return crc16(bytes(config) + bytes(safety))


class Host:
    """Both boards over their byte streams, for the scenario ``config``."""

    def __init__(self, knee_stream, ankle_stream, name: str, config: dict[str, Any],
                 relay: bool = True) -> None:
        self.name = name
        self.relay = relay  # False: the boards relay their angles to each other (a wire)
        self.config = config
        self.setup = hybrid_setup_from_config(config)
        self.links = {"knee": BoardLink("knee", knee_stream),
                      "ankle": BoardLink("ankle", ankle_stream)}  # fmt: skip
        self.log = HardwareLog(self.setup)
        self._pending: dict[tuple[str, int | str], dict] = {}  # replies by request
        self._last_tick = {"knee": -1, "ankle": -1}
        self._last_heard = {"knee": time.monotonic(), "ankle": time.monotonic()}
        self.emulated = False  # (the knee board's answer to the emulation query, on connect)
        self._knee_positions = 0
        self.notices: list[str] = []  # lines for the user that are not faults

    # --- messages in ---
    def _pump(self) -> None:
        """Read both links: relay positions, log telemetry, keep acks and replies."""
        for name, link in self.links.items():
            for message in link.poll():
                self._last_heard[name] = time.monotonic()
                self._take(name, message.name, message.values)

    def _take(self, board: str, name: str, values: dict) -> None:
        if name == "position":
            if self.relay:
                other = "ankle" if board == "knee" else "knee"
                self.links[other].send("relay", **values)
            elif board == "knee":  # the boards relay: a heartbeat by the boards' clock too
                self._knee_positions += 1
                if self._knee_positions % HEARTBEAT_EVERY_POSITIONS == 0:
                    for link in self.links.values():
                        link.send("heartbeat")
        elif name == "ack":
            self._pending[(board, values["sequence"])] = values
        elif name in REQUEST_OF_REPLY:
            self._pending[(board, REQUEST_OF_REPLY[name])] = values
        elif name == "boot":  # a board that restarts mid-run has lost its run
            if self._last_tick[board] >= 0:
                self.log.faults.append({"board": board, "fault": -1, "tick": 0,
                                        "value": float(values["restart"]), "mode": 0})
        else:
            if name.endswith("_fast"):
                self._last_tick[board] = values["tick"]
            self.log.add(board, name, values)

    def _request(self, board: str, message: str, unknown_ok: bool = False, **fields) -> dict:
        """Send a command until its ack (or its reply) comes; an error when refused, but for
        ``unknown_ok``, an empty reply when the board knows no such message."""
        return self._requests([(board, message, fields)], unknown_ok)[0]

    def _requests(self, requests: list[tuple[str, str, dict]],
                  unknown_ok: bool = False) -> list[dict]:  # fmt: skip
        """``_request`` for several (board, message, fields) at once: all are sent before any
        answer is read, each is sent again until its answer comes; their answers in order."""
        sent = []  # (board, message, fields, sequence, the keys of its answer)
        for board, message, fields in requests:
            sequence = self.links[board].send(message, **fields)
            keys: list[tuple[str, int | str]] = [(board, sequence)]  # its ack
            if message in REQUEST_OF_REPLY.values():
                keys.insert(0, (board, message))  # its reply
            for key in keys:
                self._pending.pop(key, None)
            sent.append((board, message, fields, sequence, keys))
        answers: dict[int, dict] = {}
        start = time.monotonic()
        resent = start
        while time.monotonic() < start + REPLY_TIMEOUT_S:
            waiting = [i for i in range(len(sent)) if i not in answers]
            if time.monotonic() - resent > RESEND_AFTER_S:
                resent = time.monotonic()
                for i in waiting:
                    board, message, fields, sequence, _ = sent[i]
                    self.links[board].repeat(message, sequence, **fields)
            self._pump()
            for i in waiting:
                board, message, _, _, keys = sent[i]
                key = next((k for k in keys if k in self._pending), None)
                if key is not None:
                    answers[i] = self._answer(board, message, self._pending.pop(key), unknown_ok)
            if len(answers) == len(sent):
                return [answers[i] for i in range(len(sent))]
            time.sleep(0.0002)
        board, message = next((b, m) for i, (b, m, *_) in enumerate(sent) if i not in answers)
        raise HostError(f"the {board} board did not answer {message} within {REPLY_TIMEOUT_S} s")

    @staticmethod
    def _answer(board: str, message: str, reply: dict, unknown_ok: bool) -> dict:
        """A request's answer: the reply, {} for an unknown message when that is ok, or an
        error when the board refused it."""
        status = reply.get("status", 0)
        if unknown_ok and status == STATUS["unknown_type"]:
            return {}
        if status != STATUS["ok"]:
            raise HostError(f"the {board} board refused {message}: "
                            f"{STATUS_NAMES.get(status, status)}")  # fmt: skip
        return reply

    def _check_emulated_leg(self) -> None:
        """An emulator's leg must be the run's (``leg_identity``); a board emulates none."""
        emulated = self._request("knee", "emulation", unknown_ok=True)
        self.emulated = bool(emulated)
        if not emulated:
            return
        payload_kg, crc = leg_identity(self.setup, self.config)
        if emulated["payload_kg"] != payload_kg:
            raise HostError(f"the emulator's leg carries {emulated['payload_kg']:.4g} kg, this "
                            f"run's {payload_kg:.4g} kg (payload_lb = "
                            f"{self.config['payload_lb']:g}): start the emulator with the "
                            "run's --set")  # fmt: skip
        if emulated["leg_crc"] != crc:
            raise HostError("the emulator's leg is not this run's (its plant differs: the leg, "
                            "actuator, lab or push settings): start the emulator with the run's "
                            "--set")  # fmt: skip

    # --- the run ---
    def connect(self) -> None:
        """Hello to both: the right boards, protocol and firmware, and the scenario's
        configuration (the CRC of what the board holds against the host's); a board whose
        configuration differs is sent the scenario's gains and trajectory, then checked again.
        Last, an emulator is asked what leg it emulates, which must be the run's (a board
        emulates none)."""
        s = self.setup
        structs = {"knee": (knee_board_config(s), knee_safety_config(s)),
                   "ankle": (ankle_board_config(s), ankle_safety_config(s))}  # fmt: skip
        expected = {board: _config_crc(*pair) for board, pair in structs.items()}
        for board in self.links:
            reply = self._request(board, "hello")
            if reply["board"] != BOARDS[board]:
                raise HostError(f"the {board} link has another board (id {reply['board']})")
            if reply["protocol"] != PROTOCOL_VERSION or reply["firmware"] != FIRMWARE_VERSION:
                raise HostError(
                    f"the {board} board speaks protocol {reply['protocol']}, firmware "
                    f"{reply['firmware']}; this host: {PROTOCOL_VERSION}, {FIRMWARE_VERSION}")
            if reply["restart"] == RESTARTS["watchdog"]:
                self.notices.append(f"adaptleg: the {board} board last started after its "
                                    "watchdog reset it (a tick stalled 10 ms): its last run "
                                    "ended so")  # fmt: skip
            if reply["fault"] != FAULTS["none"]:
                self._request(board, "clear_fault")
            if reply["config_crc"] != expected[board]:
                self._configure(board, structs[board])
                crc = self._request(board, "hello")["config_crc"]
                if crc != expected[board]:
                    raise HostError(
                        f"the {board} board's configuration is not the scenario's beyond what "
                        f"the host can set (CRC {crc:#06x} after its gains and trajectory, "
                        f"expected {expected[board]:#06x}): build its firmware with this "
                        "scenario's header (python -m adaptleg.firmware.config_header)")
        self._check_emulated_leg()  # (last: what the boards hold is theirs to say first)

    def _configure(self, board: str, structs: tuple) -> None:
        """Send the scenario's gains and trajectory (``board_settings``) to an idle board."""
        for message, fields in board_settings(board, *structs):
            self._request(board, message, **fields)

    def start(self) -> None:
        """Start both boards with 1 kHz telemetry, once each knows the other's angle (the
        boards send theirs every tick; the host relays them).

        Both starts are sent before any answer is read, and before the host relays anything
        more: the boards start within the link's latency of each other, not an ack's round
        trip apart (the ankle's PID would run that many ticks on a leg the knee does not yet
        drive), and an emulator in lock-step, which ticks only once the host has relayed its
        boards' last positions, gets both in the same tick (D15): its runs repeat exactly."""
        deadline = time.monotonic() + 0.05
        while time.monotonic() < deadline:
            self._pump()
            time.sleep(0.0005)
        self._requests([(board, "start", {"fast_telemetry": 1}) for board in ("ankle", "knee")])

    def stop(self, within_s: float = STOP_WITHIN_S) -> None:
        """Stop both boards (drives to zero current), sent again until acked or ``within_s``.
        Best effort: a dead link is no error (its board's watchdog then damps the joint)."""
        sent = {}
        for board, link in self.links.items():
            with contextlib.suppress(OSError):
                sent[board] = link.send("stop")
        deadline = time.monotonic() + within_s
        resent = time.monotonic()
        while sent and time.monotonic() < deadline:
            time.sleep(RESEND_AFTER_S / 10)
            with contextlib.suppress(OSError):
                self._pump()
            for board in [b for b in sent if self._pending.pop((b, sent[b]), None) is not None]:
                del sent[board]
            if time.monotonic() - resent > RESEND_AFTER_S:
                resent = time.monotonic()
                for board, sequence in sent.items():
                    with contextlib.suppress(OSError):
                        self.links[board].repeat("stop", sequence)

    def run(self, duration_s: float, progress: Callable[[float], None] | None = None,
            link_timeout_s: float | None = None,
            on_interrupt: Callable[[], None] | None = None,
            on_row: Callable[[list[float]], None] | None = None) -> HardwareRun:
        """Run for ``duration_s`` of the boards' time; the log as a run, however it ended.

        A board unheard for ``link_timeout_s`` ends it "link lost" (default: ``LINK_TIMEOUT_S``,
        ``EMULATED_LINK_TIMEOUT_S`` when the leg is an emulator's).

        ``on_interrupt`` is called first when a KeyboardInterrupt ends the run (the command
        line's ``interrupts.handled``: the boards' stop and the log's save must not be cut
        short by a second one). ``on_row`` is given each row of the log as it is made (a live
        view's), [time_s, *``HARDWARE_COLUMNS``]; it must not wait."""
        samples = math.floor(duration_s / self.setup.timing.controller_period_s + 1e-9) + 1
        ended = "completed"
        last_beat = 0.0
        try:
            self.connect()
            if link_timeout_s is None:
                link_timeout_s = EMULATED_LINK_TIMEOUT_S if self.emulated else LINK_TIMEOUT_S
            window_s, min_ticks = progress_rule(self.emulated)
            self.start()
            window = (time.monotonic(), self._last_tick["knee"])
            shown = 0  # rows given to on_row
            while self._last_tick["knee"] < samples - 1:
                self._pump()
                if on_row is not None:
                    for row in self.log.rows[shown:]:
                        on_row(row)
                    shown = len(self.log.rows)
                now = time.monotonic()
                if now - window[0] >= window_s:
                    if self._last_tick["knee"] - window[1] < min_ticks:
                        ended = "stalled"
                        break
                    window = (now, self._last_tick["knee"])
                if now - last_beat >= HEARTBEAT_PERIOD_S:
                    last_beat = now
                    for link in self.links.values():
                        link.send("heartbeat")
                    if progress:
                        progress((self._last_tick["knee"] + 1) / samples)
                if self.log.faults:
                    ended = "fault"
                    break
                if max(now - t for t in self._last_heard.values()) > link_timeout_s:
                    ended = "link lost"
                    break
                time.sleep(0.0001)
        except KeyboardInterrupt:
            if on_interrupt is not None:
                on_interrupt()
            ended = "interrupted"
        except OSError:
            ended = "link lost"
        finally:
            self.stop()
        self._drain(0.05 if ended != "link lost" else 0.0)
        self.log.keep_ticks(samples)  # a last read may bring a tick more than asked for
        run = self.log.run(self.name, self.config)
        loss = self._link_loss(run)
        run.metrics["link.lost_fraction"] = Metric(loss, "")
        if ended == "completed" and loss > LOSSY_LINK_FRACTION:
            ended = "link lossy"
        run.metrics["hardware.ended"] = Metric(ended, "")
        run.metrics["hardware.faults"] = Metric(len(self.log.faults), "faults")
        run.metrics["hardware.fault_list"] = Metric([fault_line(f) for f in self.log.faults], "")
        return HardwareRun(run, ended, self.log.faults, self.emulated)

    def _link_loss(self, run: Run) -> float:
        """The larger of the fractions lost each way: the knee's ticks without a row of the
        log, and the host's frames a board saw missing (its count wraps at 65,536: the last
        65 s of a longer run)."""
        missing = run.metrics["link.missing_samples"].value
        lost = [missing / max(1, missing + len(run.time_s))]
        for board, link in self.links.items():
            lost.append(run.metrics[f"link.{board}_lost_frames"].value / max(1, link.sent))
        return float(max(lost))

    def _drain(self, seconds: float) -> None:
        """Read what is still arriving (the stop's acks, a last fault) for ``seconds``."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            try:
                self._pump()
            except OSError:
                return
            time.sleep(0.001)


def fault_line(fault: dict) -> str:
    """One line for a board's fault."""
    if fault["fault"] == -1:  # a boot mid-run; its value the cause
        cause = RESTART_NAMES.get(int(fault["value"]), "?").replace("_", " ")
        return f"adaptleg: the {fault['board']} board restarted during the run ({cause})"
    name = FAULT_NAMES.get(fault["fault"], str(fault["fault"]))
    mode = MODE_NAMES.get(fault["mode"], "?")
    mode = "zero current" if mode == "fault" else mode  # what the drives do
    return (f"adaptleg: the {fault['board']} board stopped at tick {fault['tick']}: "
            f"{name.replace('_', ' ')} (value {fault['value']:.4g}); drives: {mode}")

