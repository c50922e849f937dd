"""Base parameters of a regressor: the combinations of the parameters that the joint torques
depend on at all. A column-pivoted QR of the regressor stacked over random states gives their
number (the rank r), which columns are independent (the first r pivots) and how the others fold
into them: with Y·P = Q·[R11 R12], Y_b = Y[:, independent] and

    π_b = π_independent + R11⁻¹·R12·π_dependent,    Y_b·π_b = Y·π.

For THOR's 2-DOF sagittal leg this finds the 6 of the hand derivation (3.38).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import scipy.linalg

RANK_TOLERANCE = 1e-9  # relative to the largest |R_ii|


class BaseParameters(NamedTuple):
    independent: np.ndarray  # column indices of Y kept, in pivot order
    dependent: np.ndarray  # the other columns
    folding: np.ndarray  # R11⁻¹·R12, shape (r, columns − r)

    @property
    def count(self) -> int:
        return len(self.independent)

    def of(self, parameters: np.ndarray) -> np.ndarray:
        """π_b from the full parameters π."""
        return parameters[self.independent] + self.folding @ parameters[self.dependent]

    def regressor(self, full: np.ndarray) -> np.ndarray:
        """Y_b from the full regressor Y (rows: joints, or stacked samples)."""
        return full[..., self.independent]

    def names(self, names: list[str]) -> list[str]:
        """Each base parameter's leading column (what the others fold into)."""
        return [names[i] for i in self.independent]


def stacked_regressor(regressor: Callable[[np.random.Generator], np.ndarray], samples: int,
                      seed: int = 0) -> np.ndarray:
    """``samples`` regressors at random states, stacked (regressor(rng) draws one state)."""
    rng = np.random.default_rng(seed)
    return np.vstack([regressor(rng) for _ in range(samples)])


def base_parameters(stacked: np.ndarray, tolerance: float = RANK_TOLERANCE) -> BaseParameters:
    """The base parameters of the stacked regressor (pivoted QR)."""
    _, r, pivots = scipy.linalg.qr(stacked, mode="economic", pivoting=True)  # pyright: ignore
    diagonal = np.abs(np.diag(r))
    rank = int(np.sum(diagonal > tolerance * diagonal[0])) if diagonal.size else 0
    folding = scipy.linalg.solve_triangular(r[:rank, :rank], r[:rank, rank:])
    folding[np.abs(folding) < 1e-12] = 0.0
    return BaseParameters(pivots[:rank], pivots[rank:], folding)
