"""The HTML report: one self-contained file (inline CSS, JS and SVG, no network).

Rendered from the Jinja2 templates in `seecer/report/templates/` with
autoescaping on, so every name from a plan or an environment is escaped. The
timeline grid is SVG: its geometry (cell positions) is computed here, the
template only draws it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from jinja2 import Environment, PackageLoader, select_autoescape

from seecer.report.view import Grid, ReportView

CELL_W = 30
CELL_H = 20
HEAD_H = 58  # the timepoint numbers and the event markers above the grid (no event names)
SIN_40 = 0.643  # event names are drawn at 40 degrees above the markers
CHAR_W = 7.2
MAX_LABEL = 48  # characters of a fluent name drawn (the full name is the tooltip)


@dataclass
class Layout:
    """Pixel geometry of one grid."""

    label_w: int
    width: int
    height: int
    cell_w: int = CELL_W
    cell_h: int = CELL_H
    head_h: int = HEAD_H

    def x(self, i: int) -> float:
        return self.label_w + i * self.cell_w

    def y(self, r: int) -> float:
        return self.head_h + r * self.cell_h


def layout(grid: Grid) -> Layout:
    longest = max((len(r.name) for r in grid.rows), default=8)
    label_w = int(min(longest, MAX_LABEL) * CHAR_W) + 16
    event_chars = min(max((len(e.text) for e in grid.events), default=0), MAX_LABEL)
    rise = int(event_chars * CHAR_W * SIN_40)
    head_h = HEAD_H + rise
    run = int(event_chars * CHAR_W * 0.766)  # the last event name's reach to the right
    width = label_w + max(1, len(grid.times)) * CELL_W + max(8, run - CELL_W)
    height = head_h + max(1, len(grid.rows)) * CELL_H + 8
    return Layout(label_w, width, height, head_h=head_h)


def _short(name: str) -> str:
    return name if len(name) <= MAX_LABEL else name[: MAX_LABEL - 1] + "\u2026"


def _environment() -> Environment:
    env = Environment(
        loader=PackageLoader("seecer.report", "templates"),
        autoescape=select_autoescape(["html", "j2"], default=True),
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.globals.update(layout=layout, short=_short)
    return env


def render_html(view: ReportView) -> str:
    """The report of `view` as one HTML document."""
    template = _environment().get_template("report.html.j2")
    return template.render(r=view)


def write_html(view: ReportView, target: str, stdout: Any = None) -> None:
    """Write the report to `target` (`-`: to `stdout`)."""
    import sys

    text = render_html(view)
    if target == "-":
        (stdout or sys.stdout).write(text)
        return
    with open(target, "w", encoding="utf-8") as fh:
        fh.write(text)


def render(out: Any) -> str | None:
    """The HTML document of a command's output (`seecer.report.formats.Output`);
    None for an output without a report view (an error, an inconsistency)."""
    return None if out.make_view is None else render_html(out.view())
