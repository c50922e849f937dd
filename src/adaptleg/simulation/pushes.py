"""Force pulses at the hip (section 3.4): magnitude, direction, start, duration.

Each push is a constant world-frame force F_d on the hip during [start, start + duration); it
enters the plant as J_Hᵀ(q)·F_d (3.81). A push table is an array of rows
[start_s, duration_s, force_x_n, force_y_n].
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.errors import ConfigurationError

_DIRECTIONS = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}


def push_table(magnitude_n: float, duration_s: float, starts_s, directions,
               run_s: float = math.inf) -> np.ndarray:  # fmt: skip
    """Rows [start, duration, F_x, F_y] for pushes of one magnitude along ±x / ±y, in a run
    of ``run_s`` seconds (pushes after its end do not act, and their metrics ignore them).

    Raises:
        ConfigurationError: A direction is not one of +x, -x, +y, -y, the counts differ, a push
            starts before 0, or every push starts after the run's end (the push metrics would
            have nothing to measure).
    """
    starts = list(starts_s)
    directions = list(directions)
    if len(starts) != len(directions):
        raise ConfigurationError(
            f"pushes: {len(starts)} start times but {len(directions)} directions"
        )
    rows = []
    for start, direction in zip(starts, directions):
        if direction not in _DIRECTIONS:
            raise ConfigurationError(
                f"pushes.directions: {direction!r} (allowed: {', '.join(_DIRECTIONS)})"
            )
        ux, uy = _DIRECTIONS[direction]
        rows.append([float(start), float(duration_s), magnitude_n * ux, magnitude_n * uy])
    if not all(math.isfinite(v) for row in rows for v in row) or duration_s <= 0:
        raise ConfigurationError(
            "pushes: start, duration and magnitude must be finite, duration > 0"
        )
    if any(row[0] < 0.0 for row in rows):
        raise ConfigurationError(f"pushes.starts_s = {starts}: a push before the run starts "
                                 "(allowed: starts from 0 s)")  # fmt: skip
    first = min((row[0] for row in rows), default=-math.inf)
    if first >= run_s:
        raise ConfigurationError(
            f"pushes.starts_s: every push starts after the run (the first at {first:g} s, "
            f"duration_s = {run_s:g}): the push metrics would have nothing to measure "
            "(allowed: a run past the first push)"
        )
    return np.array(rows, dtype=float).reshape(-1, 4)


@kernel
def hip_force_at(pushes, t):
    """(F_x, F_y): total push force on the hip at time t [N], world frame."""
    fx = 0.0
    fy = 0.0
    for i in range(pushes.shape[0]):
        if pushes[i, 0] <= t < pushes[i, 0] + pushes[i, 1]:
            fx += pushes[i, 2]
            fy += pushes[i, 3]
    return fx, fy


@kernel
def hip_force_into(out, pushes, t):
    """Total push force on the hip at time t [N], world frame, into ``out`` (2,)."""
    out[0], out[1] = hip_force_at(pushes, t)
