"""The first compilation of a cached kernel is announced on stderr, once; nothing else is."""

import importlib.util
import io
import sys

from adaptleg.compiled.notice import MESSAGE, compile_notice


def _fresh_module(tmp_path, name: str, cache: bool):
    """A module with a numba function never compiled before (its own cache directory)."""
    path = tmp_path / f"{name}.py"
    path.write_text(
        "from numba import njit\n"
        f"@njit(cache={cache})\n"
        "def twice(x):\n"
        "    return 2.0 * x\n"
    )
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_first_compile_of_a_cached_kernel_is_announced_once(tmp_path):
    module = _fresh_module(tmp_path, "notice_cached_kernel", cache=True)
    stream = io.StringIO()
    with compile_notice(stream):
        assert module.twice(2.0) == 4.0
        assert module.twice(2) == 4.0  # a second signature: a second compile, no second line
    assert stream.getvalue().splitlines() == [MESSAGE]


def test_uncached_and_loaded_kernels_are_not_announced(tmp_path):
    uncached = _fresh_module(tmp_path, "notice_uncached_kernel", cache=False)
    stream = io.StringIO()
    with compile_notice(stream):
        assert uncached.twice(1.0) == 2.0  # compiled in every process: not "first run only"
    assert stream.getvalue() == ""
