"""The library page's composed example as its figures run it (``studies.library_example``)."""

from __future__ import annotations

from pathlib import Path

import pytest

from adaptleg.errors import InvalidInputError
from adaptleg.studies import library_example

PAGE = Path(__file__).resolve().parents[2] / "docs" / "library.md"


def test_the_page_has_one_composed_block_with_the_lines_its_variant_changes():
    block = library_example.composed_block(PAGE)
    assert library_example.FILTERED_READING in block and library_example.DURATION in block


def test_a_page_that_lost_its_block_or_a_changed_line_says_so(tmp_path):
    (tmp_path / "page.md").write_text("```python\nprint(1)\n```\n")
    with pytest.raises(InvalidInputError, match="expected one python block using hybrid_setup"):
        library_example.composed_block(tmp_path / "page.md")
    with pytest.raises(InvalidInputError, match="no longer has 'filtered.step"):
        library_example._changed("x = 1", library_example.FILTERED_READING, "y")
