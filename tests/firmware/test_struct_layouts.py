"""Every ctypes mirror of a firmware struct has C's layout: size, and each field's offset and
size, as the C compiler lays them out from the headers (a drift would read the wrong floats)."""

import ctypes
import shutil
import subprocess

import pytest

from adaptleg.firmware import bindings, safety_config
from adaptleg.firmware.host_library import firmware_directory

pytestmark = pytest.mark.skipif(shutil.which("cc") is None, reason="needs a C compiler")

MIRRORS = [
    value for module in (bindings, safety_config) for value in vars(module).values()
    if isinstance(value, type) and issubclass(value, ctypes.Structure) and hasattr(value, "c_type")
]  # fmt: skip


def _probe_source(mirrors) -> str:
    """C that prints ``type size``, then ``type.field offset size`` for every mirrored field."""
    firmware = firmware_directory()
    headers = sorted(p.name for p in (firmware / "include").glob("*.h"))
    lines = [f'#include "{h}"' for h in [*headers, "al_hal_host.h"]]
    lines += ["#include <stddef.h>", "#include <stdio.h>", "int main(void) {"]
    for mirror in mirrors:
        c = mirror.c_type
        lines.append(f'    printf("{c} %zu\\n", sizeof({c}));')
        for name, *_ in mirror._fields_:
            lines.append(f'    printf("{c}.{name} %zu %zu\\n", offsetof({c}, {name}), '
                         f"sizeof((({c} *)0)->{name}));")
    lines += ["    return 0;", "}"]
    return "\n".join(lines) + "\n"


def _c_layouts(tmp_path, mirrors) -> dict[str, tuple[int, ...]]:
    firmware = firmware_directory()
    source = tmp_path / "layouts.c"
    source.write_text(_probe_source(mirrors))
    binary = tmp_path / "layouts"
    includes = [f"-I{firmware / d}" for d in ("include", "generated", "hal")]
    subprocess.run(["cc", "-std=c99", *includes, "-o", str(binary), str(source)], check=True,
                   capture_output=True, text=True)  # fmt: skip
    output = subprocess.run([str(binary)], check=True, capture_output=True, text=True).stdout
    return {key: tuple(int(v) for v in values)
            for key, *values in (line.split() for line in output.splitlines())}  # fmt: skip


def _ctypes_layouts(mirrors) -> dict[str, tuple[int, ...]]:
    layouts = {}
    for mirror in mirrors:
        layouts[mirror.c_type] = (ctypes.sizeof(mirror),)
        for name, *_ in mirror._fields_:
            field = getattr(mirror, name)
            layouts[f"{mirror.c_type}.{name}"] = (field.offset, field.size)
    return layouts


def test_every_mirror_has_the_layout_of_its_c_struct(tmp_path):
    assert len(MIRRORS) >= 17  # every struct the host and the board-in-the-loop pass to C
    assert _ctypes_layouts(MIRRORS) == _c_layouts(tmp_path, MIRRORS)


def test_a_drifted_mirror_is_found(tmp_path):
    """Two fields swapped in a copy of a mirror: the same names, another layout."""
    fields = list(bindings.CKneeState._fields_)
    fields[1], fields[3] = fields[3], fields[1]
    drifted = type("Drifted", (ctypes.Structure,), {"c_type": "al_knee_state",
                                                    "_fields_": fields})  # fmt: skip
    assert _ctypes_layouts([drifted]) != _c_layouts(tmp_path, [drifted])
