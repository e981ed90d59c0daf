"""Profile figures in the style of the paper: velocity, density, pressure, internal energy.

Every function returns a matplotlib Figure built through the object API
(:class:`matplotlib.figure.Figure`, not pyplot: nothing is registered in
pyplot's figure manager, so nothing is left open); the package style sheet
is applied in a context, never globally, and matplotlib is imported only
when a figure is drawn.
"""

from __future__ import annotations

from contextlib import contextmanager
from importlib import resources
from typing import Sequence

PANELS = (
    ("velocity", "u", "velocity U"),
    ("density", "rho", "density ρ"),
    ("pressure", "p", "pressure P"),
    ("specific_internal_energy", "e", "internal energy E"),
)
LINE_STYLES = ("--", ":", "-.", (0, (5, 1, 1, 1, 1, 1)))


@contextmanager
def style():
    """The package style sheet, in a context; yields matplotlib's Figure class."""
    import matplotlib.style
    from matplotlib.figure import Figure

    with resources.as_file(resources.files("sph1d") / "sph1d.mplstyle") as path:
        with matplotlib.style.context(str(path)):
            yield Figure


def profile_figure(
    states: Sequence[tuple[object, str]],
    references: Sequence[tuple[object, str]] = (),
    *,
    title: str = "",
    xlabel: str = "r",
    fields: Sequence[str] | None = None,
):
    """A 2x2 (or 1x2) figure of profiles.

    ``states``: (particle state, label) pairs drawn as broken lines;
    ``references``: (profile with standard field names, label) pairs drawn
    as solid black lines, one legend entry per label (the solution at
    several times is one label).  ``fields`` limits the panels (e.g.
    velocity, density).
    """
    panels = [p for p in PANELS if fields is None or p[0] in fields]
    with style() as Figure:
        rows = 1 if len(panels) <= 2 else 2
        cols = 2 if len(panels) > 1 else 1
        fig = Figure(figsize=(8.0, 3.3 * rows))
        axes = fig.subplots(rows, cols, squeeze=False)
        reference_labels = [name if name not in [n for _, n in references[:k]] else "_nolegend_"
                            for k, (_, name) in enumerate(references)]
        for ax, (long, short, label) in zip(axes.flat, panels):
            for (profile, _), name in zip(references, reference_labels):
                ax.plot(profile.position, getattr(profile, long), "-", color="black", lw=1.0, label=name)
            for k, (state, name) in enumerate(states):
                ax.plot(state.r, getattr(state, short), linestyle=LINE_STYLES[k % len(LINE_STYLES)],
                        color="black" if k % 2 == 0 else "0.4", marker="." if len(states) == 1 else None,
                        markersize=2.5, lw=0.9, label=name)
            _limit_to_particles(ax, [getattr(state, short) for state, _ in states])
            ax.set_xlabel(xlabel)
            ax.set_ylabel(label)
        for ax in list(axes.flat)[len(panels):]:
            ax.set_visible(False)
        axes.flat[0].legend(loc="best")
        if title:
            fig.suptitle(title)
        fig.tight_layout()
        return fig


def _limit_to_particles(ax, values) -> None:
    """Keep the y-range on the particles when a reference runs off to infinity (Sedov's E at r = 0)."""
    import numpy as np

    finite = np.concatenate([np.asarray(v)[np.isfinite(v)] for v in values]) if values else np.array([])
    if finite.size == 0:
        return
    lo, hi = float(finite.min()), float(finite.max())
    span = max(hi - lo, 1e-300)
    bottom, top = ax.get_ylim()
    if top > hi + 2.0 * span or bottom < lo - 2.0 * span:
        ax.set_ylim(max(bottom, lo - 0.1 * span), min(top, hi + 0.1 * span))


def error_figure(h, errors: dict[str, Sequence[float]], *, title: str = "", ylabel: str = "L1 error of ρ"):
    """Log-log error against the spacing h, one line per method."""
    markers = ("o", "s", "^", "v", "D", "x", "+", "*")
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    with style() as Figure:
        fig = Figure(figsize=(5.0, 4.0))
        ax = fig.subplots()
        for k, (name, values) in enumerate(errors.items()):
            ax.loglog(h, values, marker=markers[k % len(markers)], linestyle="-" if k == 0 else "--",
                      color="black" if k == 0 else "0.4", label=name)
        ax.set_xlabel("h")
        ax.set_ylabel(ylabel)
        # h spans a decade or two: a tick at every measured h (log minor labels overlap)
        ax.xaxis.set_major_locator(FixedLocator(h))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:.3g}"))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.legend(loc="best")
        if title:
            ax.set_title(title)
        fig.tight_layout()
        return fig
