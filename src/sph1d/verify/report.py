"""The report of a reproduction: its sections, its provenance, and the Markdown and HTML that show them.

A :class:`Section` is one problem: rows of (quantity, the paper's value,
sph1d's value, a comment where they differ), figures with captions, the
commands that repeat it and the time it took.  :class:`Provenance` says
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
    """One line of a section's table."""

    quantity: str
    paper: str
    sph1d: str
    comment: str = ""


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

    def took(self) -> str:
        """The sentence on the section's time."""
        if self.ran_ahead:
            return f"This section took {self.seconds:.0f} s after its runs, which ran beside the sections before it."
        return f"This section took {self.seconds:.0f} s."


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
        lines += [f"## {s.title}", "", f"Reproduce: {_reproduce(s)}. {s.took()}", "",
                  "| quantity | paper | sph1d | comment |", "|---|---|---|---|"]
        lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in s.rows]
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
th{background:#eee;text-align:left}td:nth-child(4){color:#555;font-size:.92em}
table.provenance td:first-child{font-weight:bold;white-space:nowrap}
code{font-size:.92em;background:#f3f3f3;padding:0 3px}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}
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
        parts.append("<table><tr><th>quantity</th><th>paper</th><th>sph1d</th><th>comment</th></tr>")
        parts += ["<tr>" + "".join(f"<td>{code(cell)}</td>" for cell in row) + "</tr>" for row in s.rows]
        parts.append("</table>")
        parts += [f"<p>{code(note)}</p>" for note in s.notes]
        parts += [f"<figure><img src='{e(f.file)}' alt='{e(f.caption)}'><figcaption>{code(f.caption)}</figcaption></figure>"
                  for f in s.figures]
    parts.append("</body></html>")
    path.write_text("\n".join(parts), encoding="utf-8")
