"""Profile figures in the style of the paper: velocity, density, pressure, internal energy.

Every function builds matplotlib Figures through the object API
(:class:`matplotlib.figure.Figure`, not pyplot: nothing is registered in
pyplot's figure manager, so nothing is left open) and returns one, except
:func:`animation`, which writes its frames to a file; the package style
sheet is applied in a context, never globally, and matplotlib is imported
only when a figure is drawn.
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
# Okabe & Ito's colour-blind-safe palette; each curve also has its own marker (or dash), so greyscale reads too
COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9")
MARKERS = ("o", "s", "^", "v", "D", "P")
REFERENCE_DASHES = ("-", "--", "-.", ":")
REFERENCE_HALO = 2.6  # width in points of the white stroke under each reference line (the line itself: 0.9)
BAND = REFERENCE_HALO + 1.8  # width of a run drawn as a line: it shows 0.9 pt on each side of a reference's halo
MARKERS_UP_TO = 2000  # particles drawn as markers up to this many; as a broad line beyond (a band of markers hides the curve)
SINGULAR_RANGE = 1e3  # a solution that runs off to infinity is drawn up to this many times the particles' largest value


@contextmanager
def style():
    """The package style sheet, in a context; yields matplotlib's Figure class."""
    import matplotlib.style
    from matplotlib.figure import Figure

    with resources.as_file(resources.files("sph1d") / "sph1d.mplstyle") as path:
        with matplotlib.style.context(str(path)):
            yield Figure


def _unique(labels) -> list[str]:
    """The labels with repeats hidden from the legend (the same solution at several times is one entry)."""
    return [name if name not in labels[:k] else "_nolegend_" for k, name in enumerate(labels)]


def _draw(ax, states, references, long: str, short: str) -> None:
    """One panel: particles as coloured markers (or lines), the references as black lines above them, each
    with a thin white halo so that it reads across a dense band of dark markers, in colour and in grey."""
    from matplotlib import patheffects

    halo = [patheffects.withStroke(linewidth=REFERENCE_HALO, foreground="white")]
    dash = {}
    for (profile, name), shown in zip(references, _unique([n for _, n in references])):
        style = REFERENCE_DASHES[dash.setdefault(name, len(dash)) % len(REFERENCE_DASHES)]
        ax.plot(profile.position, getattr(profile, long), linestyle=style, color="black", lw=0.9, zorder=4,
                label=shown, path_effects=halo)
    for k, (state, name) in enumerate(states):
        colour, marker = COLOURS[k % len(COLOURS)], MARKERS[k % len(MARKERS)]
        if state.n <= MARKERS_UP_TO:
            ax.plot(state.r, getattr(state, short), linestyle="none", marker=marker, markersize=3.2 if state.n <= 500 else 2.2,
                    markerfacecolor=colour, markeredgecolor=colour, markeredgewidth=0.3, alpha=0.85, zorder=3,
                    label=name)
        else:
            ax.plot(state.r, getattr(state, short), "-", color=colour, lw=BAND, alpha=0.8, zorder=3, label=name)


def _frame(states, references, short: str, long: str):
    """The y-axis of a panel: (bottom, top, scale keywords) holding the particles and the finite reference
    values, or None if there is nothing to hold.

    Where the reference runs far beyond the particles (the internal energy at the centre of a point
    explosion or of a reflected converging shock grows without bound) the axis becomes symmetric-log
    (linear near zero, logarithmic beyond), up to ``SINGULAR_RANGE`` times the particles' largest value,
    so the solution stays in the frame except at its spike.
    """
    import numpy as np

    ours = [np.asarray(getattr(s, short), dtype=float) for s, _ in states]
    theirs = [np.asarray(getattr(p, long), dtype=float) for p, _ in references]
    ours = np.concatenate([v[np.isfinite(v)] for v in ours]) if ours else np.array([])
    theirs = np.concatenate([v[np.isfinite(v)] for v in theirs]) if theirs else np.array([])
    both = np.concatenate([ours, theirs])
    if both.size == 0:
        return None
    lo, hi = float(both.min()), float(both.max())
    if ours.size:
        top = float(np.abs(ours).max())
        if hi > 3.0 * top > 0.0 and float(ours.min()) >= 0.0:
            return 0.0, min(hi, SINGULAR_RANGE * top), {"value": "symlog", "linthresh": 1e-3 * top}
        span = max(float(ours.max() - ours.min()), 1e-300)
        lo, hi = max(lo, float(ours.min()) - 0.5 * span), min(hi, float(ours.max()) + 0.5 * span)
    pad = 0.05 * (hi - lo if hi > lo else max(abs(hi), 1.0))  # a constant field gets a frame around its value
    return lo - pad, hi + pad, {}


def _set_frame(ax, frame) -> None:
    if frame is not None:
        bottom, top, scale = frame
        if scale:
            ax.set_yscale(**scale)
        ax.set_ylim(bottom, top)


def profile_figure(
    states: Sequence[tuple[object, str]],
    references: Sequence[tuple[object, str]] = (),
    *,
    title: str = "",
    xlabel: str = "r",
    fields: Sequence[str] | None = None,
):
    """A 2x2 (or 1x2) figure of profiles.

    ``states``: (particle state, label) pairs, each with its own colour and
    marker (a line beyond ``MARKERS_UP_TO`` particles); ``references``:
    (profile with standard field names, label) pairs drawn as black lines
    above the particles, one dash style and one legend entry per label.
    The legend sits below the panels, on no data.  ``fields`` limits the
    panels (e.g. velocity, density).
    """
    panels = [p for p in PANELS if fields is None or p[0] in fields]
    with style() as Figure:
        rows = 1 if len(panels) <= 2 else 2
        cols = 2 if len(panels) > 1 else 1
        fig = Figure(figsize=(8.0, 3.0 * rows + 0.6), layout="constrained")
        axes = fig.subplots(rows, cols, squeeze=False)
        for ax, (long, short, label) in zip(axes.flat, panels):
            _draw(ax, states, references, long, short)
            _set_frame(ax, _frame(states, references, short, long))
            ax.set_xlabel(xlabel)
            ax.set_ylabel(label)
        for ax in list(axes.flat)[len(panels):]:
            ax.set_visible(False)
        handles, labels = axes.flat[0].get_legend_handles_labels()
        if handles:
            columns = min(len(handles), 3)
            solutions = len(handles) - len(states)  # drawn first, one entry per label
            if 1 < solutions == len(states):  # a solution per output time: a column per time, the solution above
                columns = solutions
                order = [k for pair in zip(range(solutions), range(solutions, len(handles))) for k in pair]
                handles, labels = [handles[k] for k in order], [labels[k] for k in order]
            fig.legend(handles, labels, loc="outside lower center", ncols=columns, markerscale=2.0)
        if title:
            fig.suptitle(title)
        return fig


def animation(target, states, profiles=(), *, particle_label: str = "SPH", reference_label: str = "",
              title: str = "", xlabel: str = "r", fps: float = 5.0):
    """Write an animation of ``states`` (each against the profile at its time, if given) to ``target``:
    ``.gif`` through Pillow, ``.mp4`` through ffmpeg (matplotlib's writers); the axes keep one range
    over all frames."""
    from pathlib import Path

    import matplotlib
    from matplotlib import animation as writers

    from sph1d.config import ConfigError

    target = Path(target)
    suffix = target.suffix.lower()
    if suffix == ".gif":
        writer = writers.PillowWriter(fps=fps)
    elif suffix == ".mp4":
        if not writers.writers.is_available("ffmpeg"):
            raise ConfigError(f"{target}: an MP4 needs ffmpeg on the PATH (not found); a .gif needs only Pillow")
        writer = writers.FFMpegWriter(fps=fps)
    else:
        raise ConfigError(f"{target}: the animation's file name must end in .gif or .mp4")
    profiles = list(profiles)
    pairs = [(p, reference_label) for p in profiles]
    with style() as Figure:
        fig = Figure(figsize=(8.0, 6.6), layout="constrained")
        axes = fig.subplots(2, 2)
        every = [(s, particle_label) for s in states]
        frames = [_frame(every, pairs, short, long) for long, short, _ in PANELS]
        xmin = min(float(s.r.min()) for s in states)
        xmax = max(float(s.r.max()) for s in states)
        first = [(states[0], particle_label)]
        for ax, (long, short, label), frame in zip(axes.flat, PANELS, frames):
            _draw(ax, first, pairs[:1], long, short)
            ax.set_xlim(xmin, xmax)
            _set_frame(ax, frame)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(label)
        handles, labels = axes.flat[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncols=2)
        heading = fig.suptitle("")
        # frames of one size, each drawn once: no tight bounding box (it measures by drawing, and may vary)
        with writer.saving(fig, str(target), dpi=100), matplotlib.rc_context({"savefig.bbox": "standard"}):
            for k, state in enumerate(states):
                for ax, (long, short, _) in zip(axes.flat, PANELS):  # the lines of frame 0, moved
                    if pairs:
                        ax.lines[0].set_data(profiles[k].position, getattr(profiles[k], long))
                    ax.lines[-1].set_data(state.r, getattr(state, short))
                heading.set_text(f"{title}, t = {state.t:g}" if title else f"t = {state.t:g}")
                writer.grab_frame()
                fig.set_layout_engine("none")  # laid out once, at the first frame
    return target


def error_figure(h, errors: dict[str, Sequence[float]], *, title: str = "", ylabel: str = "L1 error of ρ",
                 h_factor: float | None = None):
    """Log-log error against the spacing (``h``: the particle spacing, or cell width, of each level), one
    line per method: SPH first (black, solid), the others in colour, each with its own marker and dash;
    a dotted line of slope 1 for reference.  ``h_factor`` (the runs' ``sph.h_factor``) is named in the
    x label as the smoothing length's multiple of the spacing."""
    import textwrap

    import numpy as np
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    dashes = ("--", "-.", (0, (5, 1, 1, 1, 1, 1)), (0, (3, 1, 1, 1)))  # the dotted line is the slope guide
    with style() as Figure:
        fig = Figure(figsize=(5.4, 4.4), layout="constrained")
        ax = fig.subplots()
        for k, (name, values) in enumerate(errors.items()):
            if k == 0:
                ax.loglog(h, values, marker="o", linestyle="-", color="black", lw=1.6, label=name, zorder=4)
            else:
                ax.loglog(h, values, marker=MARKERS[k % len(MARKERS)], linestyle=dashes[(k - 1) % len(dashes)],
                          color=COLOURS[(k - 1) % len(COLOURS)], label=name)
        first = np.asarray(next(iter(errors.values())), dtype=float) if errors else np.array([])
        if first.size and np.all(np.isfinite(first)):
            spacing = np.asarray(h, dtype=float)
            ax.loglog(spacing, first[0] * spacing / spacing[0], ":", color="0.5", lw=1.0, label="slope 1")
        ax.set_xlabel("particle spacing Δ = (r_max − r_min)/N" + (f"   (h = {h_factor:g}Δ)" if h_factor else ""))
        ax.set_ylabel(ylabel)
        # the spacing spans a decade or two: a tick at every measured value (log minor labels overlap)
        ax.xaxis.set_major_locator(FixedLocator(h))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:.3g}"))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.legend(loc="best")
        if title:
            fig.suptitle("\n".join(textwrap.wrap(title, 60)), fontsize=10)
        return fig
