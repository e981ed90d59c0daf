"""The figures: one legend entry per curve, the solution drawn above the particles in a white halo, axes that say what they plot."""

import warnings

import numpy as np

from sph1d.plotting import COLOURS, error_figure, profile_figure
from sph1d.state import ParticleState
from sph1d.verify.comparison import Profile


def _state(n: int, t: float = 0.1) -> ParticleState:
    r = np.linspace(0.0, 1.0, n)
    ones = np.ones(n)
    return ParticleState(t, r, 0.1 * r, 2.5 * ones, ones + r, ones, ones, ones / n, 2.0 * ones / n)


def _profile(t: float = 0.1) -> Profile:
    x = np.linspace(0.0, 1.0, 200)
    return Profile(t, x, 1.0 + x, 0.1 * x, np.ones_like(x), 2.5 * np.ones_like(x))


def test_profiles_have_one_legend_entry_per_curve_and_the_solution_on_top():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the constant pressure (P = 1) is framed without matplotlib's singular-limits warning
        fig = profile_figure([(_state(50), "SPH, N = 50"), (_state(4000), "SPH, N = 4000")], [(_profile(), "exact")])
    (legend,) = fig.legends
    assert [text.get_text() for text in legend.get_texts()] == ["exact", "SPH, N = 50", "SPH, N = 4000"]
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        solution, *particles = ax.lines
        assert solution.get_color() == "black" and all(solution.get_zorder() > p.get_zorder() for p in particles)
        (halo,) = solution.get_path_effects()  # a white stroke under the line: it reads across dark markers
        assert halo._gc["foreground"] == "white" and halo._gc["linewidth"] > solution.get_linewidth()
        band = particles[1]  # the 4000 particles, drawn as a line: broader than the halo, so it shows beside it
        assert band.get_marker() == "None" and band.get_linewidth() > halo._gc["linewidth"] + 1.0
        assert [p.get_color() for p in particles] == list(COLOURS[:2])  # each run its own colour


def test_a_solution_per_output_time_is_one_entry_per_time():
    times = (0.05, 0.1)
    fig = profile_figure([(_state(40, t), f"SPH, t = {t}") for t in times], [(_profile(t), f"exact, t = {t}") for t in times],
                         fields=("velocity", "density"))
    labels = [text.get_text() for text in fig.legends[0].get_texts()]
    assert sorted(labels) == sorted([f"exact, t = {t}" for t in times] + [f"SPH, t = {t}" for t in times])
    dashes = {line.get_linestyle() for line in fig.axes[0].lines if line.get_label().startswith("exact")}
    assert len(dashes) == 2  # each time's solution its own dash


def test_the_error_figure_plots_the_spacing_and_names_h():
    fig = error_figure([0.01, 0.005, 0.0025], {"SPH": [0.1, 0.05, 0.026], "muscl": [0.2, 0.12, 0.07]}, h_factor=1.6)
    (ax,) = fig.axes
    assert ax.get_xlabel().startswith("particle spacing Δ") and "h = 1.6Δ" in ax.get_xlabel()
    assert [text.get_text() for text in ax.get_legend().get_texts()] == ["SPH", "muscl", "slope 1"]
    assert "h =" not in error_figure([0.01, 0.005], {"SPH": [0.1, 0.05]}).axes[0].get_xlabel()
