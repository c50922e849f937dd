"""The tables of docs/protocol.md, written from the message table (``messages``) so that the
document cannot drift from the codecs: ``python -m adaptleg.link.protocol_tables`` rewrites its
"Messages" and "Gains" sections, and a test checks that the checked-in document is current."""

from __future__ import annotations

import math
from pathlib import Path

from adaptleg.link.messages import FAULTS, GAINS, MESSAGES, MODES, STATUS

DOCUMENT = Path(__file__).resolve().parents[3] / "docs" / "protocol.md"  # in a source checkout


def messages_section() -> str:
    """The "Messages" section: every message, then the modes, faults and ack statuses."""
    lines = ["## Messages", "",
             "| code | message | sender | payload bytes | fields (type, unit) | meaning |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for m in MESSAGES:
        fields = ", ".join(f"{f.name} ({f.code}, {f.unit})" for f in m.fields) or "—"
        lines.append(f"| {m.code:#04x} | `{m.name}` | {m.sender} | {m.payload_bytes} | {fields} "
                     f"| {m.meaning} |")  # fmt: skip
    lines += ["", _enumeration("Modes", MODES), _enumeration("Faults", FAULTS),
              _enumeration("Ack status", STATUS), ""]  # fmt: skip
    return "\n".join(lines)


def _bound(value: float) -> str:
    """A range's end as the document prints it (π for a joint's)."""
    if abs(value) == math.inf:
        return "∞" if value > 0 else "−∞"
    if abs(value) == math.pi:
        return "π" if value > 0 else "−π"
    return f"{value:g}".replace("-", "−")


def gains_section() -> str:
    """The "Gains" section: what ``set_gain`` can set."""
    lines = ["## Gains (`set_gain`)", "",
             "A value outside its range, or one that breaks a relation (the knee's `force.kp` "
             "above its schedule's bound k_p,max; a joint minimum at or above its maximum), is "
             "refused with `bad_value` and not written.", "",
             "| id | gain | board | unit | accepted |", "|---|---|---|---|---|"]  # fmt: skip
    lines += [f"| {g.gain_id} | `{g.name}` | {g.board} | {g.unit} | "
              f"{_bound(g.minimum)} to {_bound(g.maximum)} |" for g in GAINS]  # fmt: skip
    return "\n".join([*lines, ""])


def _enumeration(title: str, values: dict[str, int]) -> str:
    return f"{title}: " + ", ".join(f"{name} = {code}" for name, code in values.items()) + "."


def rewritten(document: str) -> str:
    """``document`` with its Messages and Gains sections (up to the next "## ") rewritten."""
    for section in (messages_section(), gains_section()):
        heading = section.split("\n", 1)[0]
        start = document.index(heading + "\n")
        end = document.index("\n## ", start + len(heading)) + 1
        document = document[:start] + section + "\n" + document[end:]
    return document


if __name__ == "__main__":
    DOCUMENT.write_text(rewritten(DOCUMENT.read_text()))
    print(f"wrote {DOCUMENT}")
