"""The leg file's guide (``models.leg_file_guide``): a meaning for every key the loader knows."""

from adaptleg.models.leg_file_guide import SECTIONS, TOP_LEVEL, leg_file_keys
from adaptleg.models.parameter_file import TOP_LEVEL_KEYS, leg_file_sections


def test_every_key_the_loader_reads_has_a_meaning_and_no_meaning_names_no_key():
    sections = leg_file_sections()
    assert set(SECTIONS) == set(sections)
    for name, fields in sections.items():
        assert set(SECTIONS[name][1]) == {f.key for f in fields}, name
    assert set(TOP_LEVEL) == set(TOP_LEVEL_KEYS)
    keys = leg_file_keys()
    assert len(keys) == len(TOP_LEVEL_KEYS) + sum(len(f) for f in sections.values())
    assert all(k.meaning and k.allowed for k in keys)
