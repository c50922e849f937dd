"""The compile options every kernel shares, and the numba versions they are tested with."""

import pytest


def test_numba_outside_the_tested_range_is_one_clear_line():
    """The installed numba passes; another minor release, or garbage, names the range to install."""
    import numba

    from adaptleg.compiled.kernel import check_numba_version
    from adaptleg.errors import AdaptLegError

    check_numba_version(numba.__version__)
    for version in ("0.67.0", "0.69.0rc1", "1.0", "dev"):
        with pytest.raises(AdaptLegError, match=r"adaptleg needs numba>=0\.68,<0\.69") as info:
            check_numba_version(version)
        assert "\n" not in str(info.value) and version in str(info.value)
