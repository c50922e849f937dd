"""The report (``studies.report.Report``) as one self-contained HTML page.

Everything is inside the file: the figures as base64 PNG data, the style in the head, no script
and no link to load, so the page opens offline and can be mailed. Markdown parts (the design
notes, the tables) go through Python-Markdown when it is installed (the docs extra has it) and
are shown as preformatted text otherwise.
"""

from __future__ import annotations

import base64
import datetime
import html
import math
from pathlib import Path

from adaptleg.studies.report import Report, Section

STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #1d1d1f; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 14px; }
th, td { border: 1px solid #d0d0d0; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
.pass { color: #17702b; font-weight: 600; } .fail { color: #b3261e; font-weight: 600; }
.none { color: #666; }
figure { margin: 0.6em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { color: #555; font-size: 13px; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; white-space: pre-wrap; }
.meta { color: #555; }
"""


def _markdown(text: str) -> str:
    try:
        import markdown
    except ImportError:
        return f"<pre>{html.escape(text)}</pre>"
    return markdown.markdown(text, extensions=["tables"])


def _png(data: bytes, caption: str) -> str:
    encoded = base64.b64encode(data).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{encoded}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")  # fmt: skip


def _verdict(passed: bool | None) -> str:
    if passed is None:
        return '<span class="none">no criterion in the thesis</span>'
    return '<span class="pass">meets it</span>' if passed else '<span class="fail">misses it</span>'


def _value(value) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return "—" if math.isnan(value) else f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        return ", ".join(_value(v) for v in value)
    return html.escape(str(value))


def _summary(sections: tuple[Section, ...]) -> str:
    rows = "".join(
        f'<tr><td><a href="#{s.anchor}">{html.escape(s.scenario)}</a></td><td>{s.realism}</td>'
        f"<td>{html.escape(s.thesis)}</td><td>{_verdict(s.passed)}</td></tr>" for s in sections
    )
    return ("<table><tr><th>scenario</th><th>realism</th><th>thesis</th>"
            f"<th>against the thesis's criterion</th></tr>{rows}</table>")  # fmt: skip


def _section(s: Section) -> str:
    judged = "".join(
        f"<tr><td>{html.escape(v.metric)}</td><td>≤ {v.bound:g} {html.escape(v.unit)}</td>"
        f"<td>{v.value:.4g}</td><td>{_verdict(v.holds)}</td></tr>" for v in s.verdicts
    )
    thesis_rows = "".join(
        f"<tr><td>{html.escape(key)}</td><td>{_value(m.value)} {html.escape(m.unit)}</td>"
        f"<td>{html.escape(m.thesis)}</td></tr>"
        for key, m in s.metrics.items() if m.thesis
    )
    every = "".join(f"<tr><td>{html.escape(k)}</td><td>{_value(m.value)}</td>"
                    f"<td>{html.escape(m.unit)}</td></tr>" for k, m in s.metrics.items())
    figures = "".join(_png(data, f"{s.scenario} ({s.realism}): {name}")
                      for name, data in s.figures.items())  # fmt: skip
    overrides = " ".join(s.overrides) or "its defaults"
    criteria = (f"<table><tr><th>criterion</th><th>bound</th><th>ours</th><th></th></tr>{judged}"
                "</table>") if judged else ""  # fmt: skip
    reported = (f"<table><tr><th>metric</th><th>ours</th><th>thesis</th></tr>{thesis_rows}"
                "</table>") if thesis_rows else ""  # fmt: skip
    return f"""
<section id="{s.anchor}">
<h3>{html.escape(s.scenario)} — {s.realism}</h3>
<p>{html.escape(s.description)} <span class="meta">[{html.escape(s.thesis)}; run with
{html.escape(overrides)}; {s.seconds:.1f} s]</span></p>
<p>Against the thesis's criterion: {_verdict(s.passed)}</p>
{criteria}
{reported}
<details><summary>every metric</summary><table>{every}</table></details>
{figures}
</section>"""


def _lab_profile(report: Report) -> str:
    rows = ""
    for name, reasoning, values in report.lab_profile:
        shown = ", ".join(f"{k} = {v}" for k, v in values)
        rows += (f"<tr><td>{html.escape(name)}</td><td>{html.escape(shown)}</td>"
                 f"<td>{html.escape(reasoning)}</td></tr>")  # fmt: skip
    return f"<table><tr><th>effect</th><th>values</th><th>reasoning</th></tr>{rows}</table>"


def report_html(report: Report) -> str:
    """The page: the summary, every section, the assumptions, the errata and decisions, the
    sensitivity table, MuJoCo's cross-check and pictures, the versions and the machine."""
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    versions = ", ".join(f"{k} {v}" for k, v in report.versions.items())
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in report.notes)
    pictures = "".join(_png(data, caption) for caption, data in report.pictures.items())
    assumed = ", ".join(report.assumed_leg_keys) or "none"
    parts = [
        f"<h1>adaptleg: the thesis reproduced</h1><p class=\"meta\">{when}; {report.machine}; "
        f"{versions}; wall time {report.wall_time_s:.0f} s{'; quick' if report.quick else ''}"
        f"</p>",
        f"<ul>{notes}</ul>" if notes else "",
        "<h2 id=\"summary\">Every scenario against the thesis</h2>", _summary(report.sections),
        "<h2 id=\"scenarios\">The scenarios</h2>", *(_section(s) for s in report.sections),
        "<h2 id=\"assumptions\">What is assumed</h2>",
        f"<p>The leg's values the thesis does not give (THOR's leg file): {html.escape(assumed)}."
        "</p><p>The lab profile (<code>realism = \"lab\"</code>), each value with its reasoning:"
        "</p>", _lab_profile(report),
    ]
    if report.sensitivity:
        parts += ["<h2 id=\"sensitivity\">Which bench effect explains which observation</h2>",
                  _markdown(report.sensitivity)]
    if report.cross_check or pictures:
        parts += ["<h2 id=\"mujoco\">MuJoCo, a second physics</h2>",
                  _markdown(report.cross_check) if report.cross_check else "", pictures]
    if report.design_notes:
        parts += ["<h2 id=\"design\">The thesis's errata and our decisions</h2>",
                  _markdown(report.design_notes)]
    body = "\n".join(parts)
    return (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>adaptleg report</title><style>{STYLE}</style></head>\n<body>\n{body}\n"
            "</body></html>\n")  # fmt: skip


def write_report(report: Report, directory: str | Path) -> Path:
    """``report.html`` in ``directory``, written whole or not at all."""
    from adaptleg.simulation.run_directory import atomic_directory

    with atomic_directory(directory) as partial:
        (partial / "report.html").write_text(report_html(report), encoding="utf-8")
    return Path(directory) / "report.html"
