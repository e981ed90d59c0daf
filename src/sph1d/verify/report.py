"""The report of a reproduction: its sections, its provenance, and the Markdown and HTML that show them.

A :class:`Section` is one problem: rows of (quantity, the paper's value,
sph1d's value, a comment where they differ), figures with captions, the
commands that repeat it and the time it took.  :func:`side_by_side` makes
one section of the same section made with several schemes: a column of
sph1d's values for each, their figures beside each other.  :class:`Provenance` says
what made the report: the code version, the machine, the date and the
command.  :func:`write_markdown` and :func:`write_html` render the same
content; neither computes anything.
"""

from __future__ import annotations

import html
import math
import os
import platform
import socket
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import NamedTuple

NOT_RESOLVED = "not resolved"


class Row(NamedTuple):
    """One line of a section's table: ``sph1d`` is one value, or one per column of the section
    (:attr:`Section.columns`)."""

    quantity: str
    paper: str
    sph1d: str | tuple[str, ...]
    comment: str = ""

    def cells(self) -> list[str]:
        """The cells of the line: quantity, paper, each of sph1d's values, comment."""
        values = self.sph1d if isinstance(self.sph1d, tuple) else (self.sph1d,)
        return [self.quantity, self.paper, *values, self.comment]


@dataclass
class Figure:
    """A figure file (relative to the report) and its caption."""

    file: str
    caption: str


@dataclass
class Command:
    """A command that repeats part of a section, and the time that part took in this report: the command's
    whole work (its runs, their solutions, its figure), or what ``note`` says it counts or leaves out."""

    text: str
    seconds: float
    note: str = ""


@dataclass
class Section:
    """One problem of the report."""

    title: str
    anchor: str
    commands: list[Command] = field(default_factory=list)
    rows: list[Row] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0  # the wall time of making the section
    ran_ahead: bool = False  # its runs went to the workers earlier, beside the sections before it
    columns: tuple[str, ...] = ("sph1d",)  # the headers of sph1d's values
    beside: int = 1  # figures side by side in a line (one per scheme)

    def took(self) -> str:
        """The sentence on the section's time."""
        if self.ran_ahead:
            return f"This section took {self.seconds:.0f} s after its runs, which ran beside the sections before it."
        return f"This section took {self.seconds:.0f} s."


MISSING = "—"


def side_by_side(sections: list[Section], columns: list[str]) -> Section:
    """One section of ``sections``, the same section made once for each of ``columns`` (its schemes).

    A quantity measured in any of them is a line, with each one's value in
    its column ("—" where it has none), the paper's value of the first
    that has the line, and their comments (one said once if all say it,
    else each after its column's name).  The commands, notes and figures
    are those of each in turn (a note said by all of them once), the
    figures of the k-th place beside each other.
    """
    rows: dict[str, dict[int, Row]] = {}
    order: list[str] = []  # each section's lines in its order; a line new to the table goes after its predecessor
    for k, section in enumerate(sections):  # there and after the lines of the sections before that this one lacks
        mine = {row.quantity for row in section.rows}
        at = 0
        for row in section.rows:
            if row.quantity not in rows:
                while at < len(order) and order[at] not in mine:
                    at += 1
                order.insert(at, row.quantity)
            at = order.index(row.quantity) + 1
            rows.setdefault(row.quantity, {})[k] = row
    merged = []
    for quantity in order:
        found = rows[quantity]
        comments = [found[k].comment if k in found else "" for k in range(len(sections))]
        if len(set(comments)) == 1:
            comment = comments[0]
        else:
            comment = "; ".join(f"{columns[k]}: {c}" for k, c in enumerate(comments) if c)
        first = found[min(found)]
        merged.append(Row(quantity, first.paper, tuple(found[k].sph1d if k in found else MISSING
                                                       for k in range(len(sections))), comment))
    notes = []
    for k, section in enumerate(sections):
        for note in section.notes:
            shared = all(note in other.notes for other in sections)
            if not shared:
                notes.append(f"{columns[k]}: {note}")
            elif note not in notes:
                notes.append(note)
    places = max(len(section.figures) for section in sections)
    figures = [section.figures[p] for p in range(places) for section in sections if p < len(section.figures)]
    aligned = all(len(section.figures) == places for section in sections)  # else one figure a line
    first = sections[0]
    return Section(first.title, first.anchor, commands=[c for s in sections for c in s.commands], rows=merged,
                   figures=figures, notes=notes, ran_ahead=any(s.ran_ahead for s in sections),
                   columns=tuple(f"sph1d, {name}" for name in columns), beside=len(sections) if aligned else 1)


def number(value: float, spec: str, missing: str = NOT_RESOLVED) -> str:
    """``value`` formatted with ``spec``, or ``missing`` if it is None, NaN or infinite."""
    if value is None or not math.isfinite(value):
        return missing
    return format(value, spec)


def cpu_name() -> str:
    """The processor's model name (from /proc/cpuinfo where there is one), else what platform says."""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


@dataclass
class Provenance:
    """What made a report: code version, machine, date and command."""

    command: str
    version: str
    host: str
    cpu: str
    cores: int
    system: str
    python: str
    libraries: str
    date: str

    @classmethod
    def here(cls, command: str) -> "Provenance":
        """The provenance of a report made now, on this machine, by ``command``."""
        import numba
        import numpy

        from sph1d._version import __version__

        return cls(command=command, version=__version__, host=socket.gethostname(), cpu=cpu_name(),
                   cores=os.cpu_count() or 1, system=f"{platform.system()} {platform.release()}",
                   python=platform.python_version(), libraries=f"numpy {numpy.__version__}, numba {numba.__version__}",
                   date=datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"))

    def lines(self, seconds: float) -> list[tuple[str, str]]:
        """(label, value) pairs, in the order shown."""
        return [("command", self.command), ("sph1d", self.version), ("machine", f"{self.host}: {self.cpu}, {self.cores} cores"),
                ("system", f"{self.system}, Python {self.python}, {self.libraries}"), ("date", self.date),
                ("total time", f"{seconds:.0f} s")]


def _reproduce(section: Section) -> str:
    return "; ".join(f"`{c.text}` ({c.seconds:.0f} s here{', ' + c.note if c.note else ''})" for c in section.commands)


def write_markdown(path: Path, title: str, intro: str, sections: list[Section], provenance: Provenance, seconds: float) -> None:
    """The report as Markdown (figures by relative path)."""
    lines = [f"# {title}", "", intro, ""]
    lines += [f"- **{label}**: " + (f"`{value}`" if label == "command" else value) for label, value in provenance.lines(seconds)]
    lines.append("")
    for s in sections:
        header = ["quantity", "paper", *s.columns, "comment"]
        lines += [f"## {s.title}", "", f"Reproduce: {_reproduce(s)}. {s.took()}", "",
                  "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row.cells()) + " |" for row in s.rows]
        lines.append("")
        for note in s.notes:
            lines += [note, ""]
        for figure in s.figures:
            lines += [f"![{figure.caption}]({figure.file})", "", f"*{figure.caption}*", ""]
    path.write_text("\n".join(lines), encoding="utf-8")


STYLE = """
body{font-family:Georgia,serif;max-width:62em;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}
h1{font-size:1.7em}h2{margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;vertical-align:top}
th{background:#eee;text-align:left}td:last-child{color:#555;font-size:.92em}
table.provenance td:first-child{font-weight:bold;white-space:nowrap}
code{font-size:.92em;background:#f3f3f3;padding:0 3px}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}
div.beside{display:flex;gap:1em}div.beside figure{flex:1;min-width:0}
figcaption{font-size:.95em;color:#333;margin-top:.3em}
nav li{margin:.1em 0}
"""


def write_html(path: Path, title: str, intro: str, sections: list[Section], provenance: Provenance, seconds: float) -> None:
    """The report as one HTML page (figures by relative path)."""
    e = html.escape

    def code(text: str) -> str:  # `x` spans of the Markdown text as <code>
        parts = e(text).split("`")
        return "".join(f"<code>{p}</code>" if k % 2 else p for k, p in enumerate(parts))

    parts = ["<!doctype html><html lang='en'><head><meta charset='utf-8'>",
             f"<title>{e(title)}</title><style>{STYLE}</style></head><body>", f"<h1>{e(title)}</h1>", f"<p>{code(intro)}</p>",
             "<table class='provenance'>"]
    parts += [f"<tr><td>{e(label)}</td><td>{'<code>' + e(value) + '</code>' if label == 'command' else e(value)}</td></tr>"
              for label, value in provenance.lines(seconds)]
    parts.append("</table><nav><ol>")
    parts += [f"<li><a href='#{s.anchor}'>{e(s.title)}</a></li>" for s in sections]
    parts.append("</ol></nav>")
    for s in sections:
        parts.append(f"<h2 id='{s.anchor}'>{e(s.title)}</h2>")
        parts.append(f"<p>Reproduce: {code(_reproduce(s))}. {e(s.took())}</p>")
        header = ["quantity", "paper", *s.columns, "comment"]
        parts.append("<table><tr>" + "".join(f"<th>{e(cell)}</th>" for cell in header) + "</tr>")
        parts += ["<tr>" + "".join(f"<td>{code(cell)}</td>" for cell in row.cells()) + "</tr>" for row in s.rows]
        parts.append("</table>")
        parts += [f"<p>{code(note)}</p>" for note in s.notes]
        figures = [f"<figure><img src='{e(f.file)}' alt='{e(f.caption)}'><figcaption>{code(f.caption)}</figcaption></figure>"
                   for f in s.figures]
        if s.beside > 1:  # the schemes' figures of one place in a line
            lines = [figures[k:k + s.beside] for k in range(0, len(figures), s.beside)]
            figures = ["<div class='beside'>" + "".join(line) + "</div>" if len(line) > 1 else line[0] for line in lines]
        parts += figures
    parts.append("</body></html>")
    path.write_text("\n".join(parts), encoding="utf-8")
