"""The identification of THOR's sagittal URDF, shared by this folder's tests."""

import pytest


@pytest.fixture(scope="module")
def sagittal():
    pytest.importorskip("pinocchio")
    from adaptleg.identification.urdf_identification import urdf_identification
    from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg

    return urdf_identification(UrdfLeg.from_urdf(shipped_leg("thor_sagittal.urdf")))
