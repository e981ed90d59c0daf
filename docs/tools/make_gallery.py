"""Make the documentation's gallery: the paper's report and its figures, in docs/gallery/.

    python docs/tools/make_gallery.py              # the paper's sizes (a few minutes)
    python docs/tools/make_gallery.py --scale 0.1  # a quick look
    python docs/tools/make_gallery.py --schemes paper best   # the two schemes side by side, in docs/gallery/schemes/

runs ``sph1d paper`` (:func:`sph1d.verify.paper.build_report`) into
docs/gallery/, keeps report.md and the figures (palette PNGs, to keep the
repository small), and writes docs/gallery/index.md: every figure with its
caption, linked to its section of the report.  Rerun it after a change to the
scheme or the figures, and commit what it writes.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GALLERY = Path("docs") / "gallery"  # relative to ROOT, so that the report names no machine's folders
KEEP = ("report.md",)


def shrink(path: Path, colours: int = 128) -> None:
    """Rewrite a PNG with a palette of ``colours`` colours (line art loses nothing visible)."""
    from PIL import Image

    with Image.open(path) as image:
        small = image.convert("RGB").quantize(colours, method=Image.Quantize.MEDIANCUT)
    small.save(path, optimize=True)


def index_page(sections, seconds: float, scale: float, schemes=None) -> str:
    """The gallery page: each figure and its caption, linked to its section of the report."""
    from markdown.extensions.toc import slugify

    options = (f" --scale {scale:g}" if scale != 1 else "") + (f" --schemes {' '.join(schemes)}" if schemes else "")
    up = "../" * (2 if schemes else 1)
    title = (f"# The paper's figures with the schemes {' and '.join(f'`{s}`' for s in schemes)}, side by side"
             if schemes else "# The paper's figures, reproduced")
    lines = [title, "",
             f"Every figure of Zubov & Lebedev as `sph1d paper{options}` draws it "
             f"({seconds:.0f} s on the machine named in the [report](report.md), which holds the numbers, the commands "
             f"and the comments). Made by `python docs/tools/make_gallery.py{options}`; where "
             f"sph1d departs from the paper and why: [Reproducing the paper]({up}reproduction.md).", ""]
    for section in sections:
        anchor = slugify(section.title, "-")
        lines += [f"## {section.title}", ""]
        for figure in section.figures:
            lines += ['<figure markdown="span">', f"  ![{figure.file}]({figure.file}){{ loading=lazy }}",
                      f"  <figcaption>{figure.caption}</figcaption>", "</figure>", ""]
        lines += [f"The numbers: [the report, {section.title}](report.md#{anchor}).", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=1.0, help="multiply every particle count (default 1: the paper's)")
    parser.add_argument("--schemes", nargs="+", metavar="SCHEME",
                        help="the named schemes side by side (sph1d paper --schemes), into docs/gallery/schemes/")
    args = parser.parse_args(argv)
    from sph1d.verify.paper import build_report

    os.chdir(ROOT)
    gallery = GALLERY / "schemes" if args.schemes else GALLERY
    gallery.mkdir(exist_ok=True)
    for old in gallery.iterdir():
        if old.is_file():
            old.unlink()
    sections, seconds = build_report(gallery, scale=args.scale, schemes=args.schemes)
    figures = {figure.file for section in sections for figure in section.figures}
    for path in gallery.iterdir():
        if path.name in figures:
            shrink(path)
        elif path.name not in KEEP and path.is_file():
            path.unlink()
    (gallery / "index.md").write_text(index_page(sections, seconds, args.scale, args.schemes), encoding="utf-8")
    total = sum(p.stat().st_size for p in gallery.iterdir() if p.is_file())
    print(f"wrote {gallery}: {len(figures)} figures, {total / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
