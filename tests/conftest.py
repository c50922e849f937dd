"""Shared fixtures and strategies of the test suite."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import settings
from hypothesis import strategies as st

from adaptleg import SagittalLeg

# Compiled kernels are built on first call; a per-example deadline would time the compiler.
settings.register_profile("adaptleg", deadline=None, max_examples=60)
settings.load_profile("adaptleg")


def pytest_collection_modifyitems(items):
    """The ``longest`` tests first: under xdist the others then fill its time on the other
    workers, instead of one worker running it alone at the end (one test of ~10 minutes)."""
    items.sort(key=lambda item: item.get_closest_marker("longest") is None)


@pytest.fixture(scope="session")
def thor() -> SagittalLeg:
    """The THOR leg of the thesis, no payload."""
    return SagittalLeg.thor()


@pytest.fixture(scope="session")
def sagittal():
    """The identification of THOR's sagittal URDF (tests/identification: its excitations and
    its identification from logs); skipped without Pinocchio."""
    pytest.importorskip("pinocchio")
    from adaptleg.identification.urdf_identification import urdf_identification
    from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg

    return urdf_identification(UrdfLeg.from_urdf(shipped_leg("thor_sagittal.urdf")))


def finite(low: float, high: float) -> st.SearchStrategy[float]:
    """Finite floats in [low, high]."""
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def vector2(low: float, high: float) -> st.SearchStrategy[np.ndarray]:
    """Shape-(2,) float arrays with entries in [low, high]."""
    return st.tuples(finite(low, high), finite(low, high)).map(np.array)


# Joint angles inside THOR's range ([-45, 45] deg ankle, [-90, 30] deg knee) [rad].
joint_angles = st.tuples(finite(-0.78, 0.78), finite(-1.57, 0.52)).map(np.array)
joint_rates = vector2(-5.0, 5.0)
