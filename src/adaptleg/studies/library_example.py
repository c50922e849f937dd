"""The figures docs/library.md prints about its composed example, from that example's own code.

The page's Python block that composes the knee of Fig. 5.9 (``hybrid_setup``) is run as the page
prints it — and once more with the change the page describes (the force loop reading its load
cell without the low-pass filter, for 10 s) — and the knee's angle read from its log.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from adaptleg.errors import InvalidInputError
from adaptleg.studies.figure_format import printed

FILTERED_READING = "filtered.step(s.knee_load_counts(plant.state))"
UNFILTERED_READING = "s.knee_load_counts(plant.state)"
DURATION = "run(duration_s=5.0)"


def composed_block(page: Path) -> str:
    """The page's one Python block that composes the loop from ``adaptleg.hybrid_setup``."""
    blocks = [b for b in re.findall(r"```python\n(.*?)```", page.read_text("utf-8"), flags=re.S)
              if "hybrid_setup" in b]  # fmt: skip
    if len(blocks) != 1:
        raise InvalidInputError(f"{page}: expected one python block using hybrid_setup, found "
                                f"{len(blocks)}")  # fmt: skip
    return blocks[0]


def _changed(block: str, old: str, new: str) -> str:
    if old not in block:
        raise InvalidInputError(f"the composed example no longer has {old!r}: update "
                                "adaptleg.studies.library_example with the page")  # fmt: skip
    return block.replace(old, new)


def knee_angle_deg(block: str) -> np.ndarray:
    """Run the block; the knee's logged angle [deg]."""
    namespace: dict = {}
    exec(compile(block, "docs/library.md", "exec"), namespace)
    return np.degrees(np.asarray(namespace["table"])[:, 1])


def composed_figures(page: Path) -> dict[str, str]:
    """What the page prints: the composed knee at 5 s, the scenario's at 5 s, and without the
    filter the knee's overshoot and its angle at 10 s (each to the digits the page shows)."""
    import adaptleg

    block = composed_block(page)
    composed = knee_angle_deg(block)
    unfiltered = knee_angle_deg(_changed(_changed(block, FILTERED_READING, UNFILTERED_READING),
                                         DURATION, "run(duration_s=10.0)"))  # fmt: skip
    scenario = adaptleg.run("knee-regulation", duration_s=5.0).signals["q_knee_rad"][-1]
    return {
        "composed-at-5s": printed(float(composed[-1]), ".4g"),
        "scenario-at-5s": printed(math.degrees(float(scenario)), ".4g"),
        "unfiltered-overshoot": printed(float(np.min(unfiltered)), ".2g"),
        "unfiltered-at-10s": printed(float(unfiltered[-1]), ".2g"),
    }
