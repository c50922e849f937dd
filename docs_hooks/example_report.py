"""A mkdocs hook: the docs site carries an example report, ``example-report.html``.

It is ``adaptleg report --quick`` (a few seconds of every scenario, about half a minute), built
once per mkdocs process (``mkdocs serve`` rebuilds without making it again) and added to the
site as a generated file, so the pages' links to it are checked like any other.
"""

from __future__ import annotations

from functools import cache

from mkdocs.structure.files import File

NAME = "example-report.html"


@cache
def _report_html() -> str:
    from adaptleg.studies.report import build_report
    from adaptleg.studies.report_html import report_html

    return report_html(build_report(("ideal",), quick=True))


def on_files(files, config):
    files.append(File.generated(config, NAME, content=_report_html()))
    return files
