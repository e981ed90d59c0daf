"""The documentation site: every page of the nav exists, every link and image of the sources and of the
built site resolves, and the site builds with no warning (mkdocs build --strict)."""

import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
sys.path.insert(0, str(DOCS / "tools"))
import site_hooks  # noqa: E402

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
EXTERNAL = ("http:", "https:", "mailto:", "data:", "javascript:")


def source_pages():
    return sorted(p for p in DOCS.rglob("*.md") if "tools" not in p.relative_to(DOCS).parts)


def outside_code(text: str) -> str:
    """The Markdown text without fenced code blocks and inline code."""
    text = re.sub(r"^(```|~~~).*?^\1", "", text, flags=re.S | re.M)
    return re.sub(r"`[^`\n]*`", "", text)


def test_every_page_of_the_nav_exists():
    import yaml

    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())

    def pages(entries):
        for entry in entries:
            value = next(iter(entry.values())) if isinstance(entry, dict) else entry
            yield from pages(value) if isinstance(value, list) else [value]

    listed = list(pages(config["nav"]))
    assert len(listed) > 20
    missing = [page for page in listed if not (DOCS / page).is_file()]
    assert not missing, missing


def test_every_link_of_the_sources_resolves():
    """Relative links and images of every Markdown page name files that exist (fragments: in the built site)."""
    broken = []
    for page in source_pages():
        for target in LINK.findall(outside_code(page.read_text(encoding="utf-8"))):
            if target.startswith(EXTERNAL) or target.startswith("#"):
                continue
            path = unquote(target.split("#", 1)[0])
            if not (page.parent / path).exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken


def test_every_directive_expands():
    """The generated parts of the pages (README sections, tables from the registries, --help) exist."""
    found = 0
    for page in source_pages():
        for match in site_hooks.DIRECTIVE.finditer(page.read_text(encoding="utf-8")):
            text = site_hooks.expand(match["what"], match["arg"])
            assert len(text.strip()) > 20, (page, match[0])
            found += 1
    assert found >= 15
    with pytest.raises(site_hooks.DirectiveError, match="no section 'Nothing'"):
        site_hooks.expand("readme", "Nothing")
    with pytest.raises(site_hooks.DirectiveError, match="unknown directive sph1d:nothing"):
        site_hooks.expand("nothing", None)


def test_generated_tables_name_every_registry_entry():
    from sph1d import schemes
    from sph1d.config import Config
    from sph1d.problems import PROBLEMS

    problems, every_key, scheme_table = site_hooks.problems_table(), site_hooks.config_reference(), site_hooks.schemes_table()
    assert all(f"`{name}`" in problems for name in PROBLEMS)
    assert all(f"`{key}`" in scheme_table for key in schemes.VALUES[schemes.DEFAULT])
    config = Config()
    for section in vars(config):
        for key in vars(getattr(config, section)):
            if key != "params":
                assert f"`{section}.{key}`" in every_key, f"{section}.{key}"


def test_mentions_of_pages_become_links():
    pages = {"engine.md", "speed.md"}
    text = "see docs/engine.md and `docs/speed.md`, not docs/none.md\n    docs/engine.md in code"
    linked = site_hooks.link_mentions(text, "guide/schemes.md", pages)
    assert "[docs/engine.md](../engine.md)" in linked and "[`docs/speed.md`](../speed.md)" in linked
    assert "not docs/none.md" in linked and linked.endswith("\n    docs/engine.md in code")
    assert site_hooks.on_page_content("a :class:<code>Profile</code> :func:x", None, None, None) == "a <code>Profile</code> :func:x"
    shown = site_hooks.on_page_content("a :class:<code>~sph1d.io.RunFile</code>, <code>list of :class:`~a.Region`</code>, "
                                       "<code>~/.cache</code>", None, None, None)
    assert shown == "a <code>RunFile</code>, <code>list of Region</code>, <code>~/.cache</code>"  # ~: the last name


class _Page(HTMLParser):
    """The ids of a page, and the URLs of its links, images and resources."""

    def __init__(self):
        super().__init__()
        self.ids, self.urls = set(), []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.add(attrs["id"])
        if tag == "a" and attrs.get("name"):
            self.ids.add(attrs["name"])
        for name in ("href", "src"):
            if attrs.get(name):
                self.urls.append((tag, attrs[name]))


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    build = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
                           cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert build.returncode == 0, build.stderr[-4000:]
    assert "WARNING" not in build.stderr, build.stderr[-4000:]
    return out


def test_site_builds_strict_and_every_internal_link_resolves(site):
    pages = {path: _parse(path) for path in site.rglob("*.html")}
    assert len(pages) > 25
    broken = []
    for path, page in pages.items():
        for tag, url in page.urls:
            parts = urlsplit(url)
            if parts.scheme or url.startswith("//"):
                continue  # external: not opened (no network)
            if not parts.path:
                target = path
            elif parts.path.startswith("/"):  # the 404 page links from the site's root
                target = site / unquote(parts.path).lstrip("/")
            else:
                target = (path.parent / unquote(parts.path)).resolve()
            if target.is_dir() or parts.path.endswith("/"):
                target = target / "index.html"
            if not target.is_file():
                broken.append(f"{path.relative_to(site)}: <{tag}> {url}")
                continue
            if parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else _parse(target).ids
                if unquote(parts.fragment) not in ids:
                    broken.append(f"{path.relative_to(site)}: <{tag}> {url} (no such anchor)")
    assert not broken, "\n".join(broken[:40])


def test_site_holds_the_generated_and_the_physics_pages(site):
    configuration = (site / "guide" / "configuration" / "index.html").read_text(encoding="utf-8")
    assert "sph.scheme" in configuration and "time.integrator" in configuration
    for page in ("engine", "reproduction", "exact_sedov", "homothermal", "reference", "speed"):
        assert (site / page / "index.html").is_file(), page
    api = (site / "api" / "simulation" / "index.html").read_text(encoding="utf-8")
    assert "Simulation" in api and "compare" in api  # rendered from the docstrings
    gallery = _parse(site / "gallery" / "index.html")
    images = [url for tag, url in gallery.urls if tag == "img" and url.endswith(".png")]
    assert len(images) >= 7
