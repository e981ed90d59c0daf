"""MkDocs hooks of the sph1d documentation site (mkdocs.yml: ``hooks``).

Pages hold directives, HTML comments that are replaced by text generated
from sph1d itself when the site is built, so that a list of names is typed
once (in the registries) and the README's sections are not copied:

    <!-- sph1d:readme Install and run -->   the body of the README's "## Install and run"
    <!-- sph1d:problems -->                 the built-in problems (sph1d.problems.PROBLEMS)
    <!-- sph1d:problem-details -->          each problem: its module's docstring and its own parameters
    <!-- sph1d:schemes -->                  every named scheme and the values it sets (sph1d.schemes)
    <!-- sph1d:names boundaries -->         one registry of sph1d.names, by its configuration key
    <!-- sph1d:config -->                   every configuration key: default and meaning (sph1d.config)
    <!-- sph1d:config sph -->               ... of one section
    <!-- sph1d:help run -->                 the --help of a command of the command line
    <!-- sph1d:help-all -->                 the --help of sph1d and of every command, each under a heading

An unknown directive or README section stops the build.  After that, every
mention of a page of docs/ (``docs/engine.md``, with or without backticks)
outside code becomes a link to that page, and the Sphinx roles of the
docstrings (``:class:`Simulation` ``) are shown as plain code, a target
marked ``~`` by its last name only (``:class:`~sph1d.io.RunFile` `` as ``RunFile``).
"""

from __future__ import annotations

import dataclasses
import io
import posixpath
import re
from contextlib import redirect_stdout
from pathlib import Path

DIRECTIVE = re.compile(r"<!--\s*sph1d:(?P<what>[\w-]+)(?:\s+(?P<arg>[^>]*?))?\s*-->")
MENTION = re.compile(r"(?<!\]\()(?<![\[/\w])(?P<tick>`?)docs/(?P<page>[\w/-]+\.md)(?P=tick)")
ROLES = r":(?:func|class|mod|meth|data|attr|exc|obj):"
ROLE = re.compile(ROLES + r"<code>(?:~(?:[\w.]*\.)?)?")  # a role before code: the role, and the path of a ~ target
ROLE_IN_CODE = re.compile(ROLES + r"`(?:~(?:[\w.]*\.)?)?([^`]*)`")  # a role left inside code (a parameter's type)
ROOT = Path(__file__).resolve().parents[2]


class DirectiveError(ValueError):
    """A directive of a page that cannot be expanded; the message names the page and the directive."""


def _table(header: list[str], rows: list[list[str]]) -> str:
    def cell(text) -> str:
        return str(text).replace("|", "\\|").replace("\n", " ")

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def readme_section(title: str) -> str:
    """The body of the README's level-2 section ``title`` (without its heading)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    parts = re.split(r"^## +(.+?)\s*$", text, flags=re.M)
    sections = dict(zip(parts[1::2], parts[2::2]))
    if title not in sections:
        raise DirectiveError(f"README.md has no section {title!r}; its sections: {', '.join(sections)}")
    return sections[title].lstrip("\n").rstrip() + "\n"


def problems_table() -> str:
    from sph1d.problems import PROBLEMS

    rows = [[f"`{name}`", ", ".join(map(str, module.GEOMETRIES)), module.DESCRIPTION] for name, module in PROBLEMS.items()]
    return _table(["problem", "ν (first: default)", "what it is"], rows)


def problem_details() -> str:
    import inspect

    from sph1d.problems import PROBLEMS

    blocks = []
    for name, module in PROBLEMS.items():
        text = [f"### `{name}`", "", f"*{module.DESCRIPTION}* — geometries ν = {', '.join(map(str, module.GEOMETRIES))}.", "",
                inspect.getdoc(module), ""]
        if module.PARAMETERS:
            text.append(_table(["own key", "default", "meaning"],
                               [[f"`problem.{key}`", f"`{p.default}`", p.doc] for key, p in module.PARAMETERS.items()]))
        blocks.append("\n".join(text))
    return "\n".join(blocks)


def schemes_table() -> str:
    from sph1d import names, schemes

    rows = [[f"`{key}`"] + [f"`{schemes.VALUES[name][key]}`" for name in names.SCHEMES] for key in schemes.VALUES[schemes.DEFAULT]]
    listing = "".join(f"- `{name}`{' (the default)' if name == schemes.DEFAULT else ''}: {doc}\n"
                      for name, doc in names.SCHEMES.items())
    return listing + "\n" + _table(["field"] + [f"`{name}`" for name in names.SCHEMES], rows)


def names_table(key: str) -> str:
    from sph1d import names

    registries = {value.key: value for value in vars(names).values() if isinstance(value, names.Names)}
    if key not in registries:
        raise DirectiveError(f"no registry of sph1d.names has the key {key!r}; keys: {', '.join(registries)}")
    return _table(["name", "meaning"], [[f"`{name}`", doc] for name, doc in registries[key].items()])


def config_reference(section: str | None = None) -> str:
    from sph1d.config import Config, _toml_value

    config = Config()
    blocks = []
    for section_field in dataclasses.fields(Config):
        if section and section_field.name != section:
            continue
        rows = []
        for f in dataclasses.fields(getattr(config, section_field.name)):
            if f.name == "params":
                continue
            value = getattr(getattr(config, section_field.name), f.name)
            default = "[" + ", ".join(_toml_value(v) for v in value) + "]" if f.name == "regions" else _toml_value(value)
            rows.append([f"`{section_field.name}.{f.name}`", f"`{default}`", f.metadata["doc"]])
        blocks.append((f"### `[{section_field.name}]`\n\n" if not section else "") + _table(["key", "default", "meaning"], rows))
    if not blocks:
        raise DirectiveError(f"the configuration has no section {section!r}")
    return "\n".join(blocks)


def command_help(command: str) -> str:
    from sph1d.cli import build_parser

    parser = build_parser()
    argv = [command, "--help"] if command != "sph1d" else ["--help"]
    out = io.StringIO()
    with redirect_stdout(out):
        try:
            parser.parse_args(argv)
        except SystemExit as stop:  # argparse ends --help by exiting; 0 is the help printed
            if stop.code not in (0, None):
                raise DirectiveError(f"sph1d has no command {command!r}") from None
    text = re.sub(r"^usage: [\w.-]+", "usage: sph1d", out.getvalue(), flags=re.M)
    return "```text\n" + text.rstrip() + "\n```\n"


def all_help() -> str:
    import argparse

    from sph1d.cli import build_parser

    parser = build_parser()
    commands = [name for action in parser._actions if isinstance(action, argparse._SubParsersAction)
                for name in action.choices]
    blocks = ["### `sph1d`\n\n" + command_help("sph1d")]
    blocks += [f"### `sph1d {name}`\n\n" + command_help(name) for name in commands]
    return "\n".join(blocks)


def expand(what: str, arg: str | None) -> str:
    """The text of one directive."""
    arg = (arg or "").strip() or None
    makers = {
        "readme": lambda: readme_section(arg),
        "problems": problems_table,
        "problem-details": problem_details,
        "schemes": schemes_table,
        "names": lambda: names_table(arg),
        "config": lambda: config_reference(arg),
        "help": lambda: command_help(arg or "sph1d"),
        "help-all": all_help,
    }
    if what not in makers:
        raise DirectiveError(f"unknown directive sph1d:{what}; known: {', '.join(makers)}")
    if what in ("readme", "names") and not arg:
        raise DirectiveError(f"sph1d:{what} needs an argument")
    return makers[what]()


def link_mentions(markdown: str, src_uri: str, pages: set[str]) -> str:
    """Turn each mention of docs/PAGE.md outside code blocks into a link relative to ``src_uri``."""
    here = posixpath.dirname(src_uri)
    out, fenced = [], False
    for line in markdown.split("\n"):
        if line.lstrip().startswith(("```", "~~~")):
            fenced = not fenced
        if fenced or line.startswith(("    ", "\t")):
            out.append(line)
            continue

        def link(match: re.Match) -> str:
            page = match["page"]
            if page not in pages:
                return match[0]
            return f"[{match[0]}]({posixpath.relpath(page, here or '.')})"

        out.append(MENTION.sub(link, line))
    return "\n".join(out)


def on_page_markdown(markdown: str, page, config, files) -> str:
    def replace(match: re.Match) -> str:
        try:
            return expand(match["what"], match["arg"])
        except DirectiveError as err:
            raise DirectiveError(f"{page.file.src_uri}: {err}") from None

    markdown = DIRECTIVE.sub(replace, markdown)
    pages = {f.src_uri for f in files if f.src_uri.endswith(".md")}
    return link_mentions(markdown, page.file.src_uri, pages)


def on_page_content(html: str, page, config, files) -> str:
    return ROLE_IN_CODE.sub(r"\1", ROLE.sub("<code>", html))
