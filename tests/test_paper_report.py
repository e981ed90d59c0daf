"""The paper's report: captions, provenance, the paper's numbers, true commands, and no NaN at small scale."""

import math
import re
import shlex
from types import SimpleNamespace

import numpy as np
import pytest

import sph1d
from sph1d.state import ParticleState
from sph1d.verify import paper
from sph1d.verify.paper import PAPER, build_report
from sph1d.verify.report import NOT_RESOLVED, number

NAN = re.compile(r"\bnan\b", re.I)


def test_number_says_not_resolved_for_what_is_not_a_number():
    assert number(0.2004, ".3f") == "0.200"
    assert number(float("nan"), ".3f") == NOT_RESOLVED
    assert number(float("inf"), ".1f", "none") == "none"


def test_an_unresolved_shock_is_said_so_not_printed_as_nan():
    """Noh at a size where no particle reaches half the exact post-shock density."""
    config = sph1d.load_config("noh", n=20)
    r = np.linspace(0.025, 0.975, 20)
    state = ParticleState(0.6, r, -np.ones(20), np.zeros(20), np.full(20, 10.0), np.zeros(20), np.ones(20),
                          np.full(20, 0.05), np.full(20, 0.1))
    simulation = SimpleNamespace(compare=lambda s: None)
    rows = paper.noh_rows([(config, simulation, SimpleNamespace(final=state))])
    assert len(rows) == 1
    assert not NAN.search(" ".join(rows[0]))
    assert rows[0].sph1d.startswith(NOT_RESOLVED) and "ρ ≤ 32" in rows[0].comment


def test_noh_on_spherals_measure_beside_its_value():
    """The run at Spheral's size (100 shells, the default scheme) against the exact density written out here:
    64 behind the shock at r = 0.2, (1 + 0.6 / r)^2 ahead of it."""
    config = sph1d.load_config("noh", nu=2, n=100)
    simulation = sph1d.Simulation(config)
    result = simulation.run()
    rows = paper.spheral_noh_rows([], [(config, simulation, result)])
    r, rho = result.final.r, result.final.rho
    exact = np.where(r < 0.2, 64.0, (1.0 + 0.6 / r) ** 2)
    width = np.gradient(r)
    inside = (r >= 0.05) & (r <= 0.35)
    expected = np.sum(np.abs(rho - exact)[inside] * width[inside]) / np.sum(width[inside])
    assert len(rows) == 1 and rows[0].sph1d == f"{expected:.3g}"
    assert rows[0].paper == "LLNL Spheral: 2.69 (not in the paper)"
    assert ("times Spheral's" in rows[0].comment) == (expected > 2.69)
    other = paper.spheral_noh_rows([(config, simulation, result)], [(sph1d.load_config("noh", n=20), simulation, result)])
    assert "not comparable" in other[0].comment and other[1].paper == "—" and other[1].sph1d == f"{expected:.3g}"


def test_particles_per_cell_at_equal_error():
    # a grid scheme with half the error of SPH at every N: SPH needs twice the particles
    ratios = paper._particles_per_cell([250, 500, 1000], [0.1, 0.05, 0.025], [0.05, 0.025, 0.0125])
    assert math.isnan(ratios[0])  # 0.1 is above every error the grid scheme measured
    assert ratios[1:] == pytest.approx([2.0, 2.0])


def test_small_scale_report(tmp_path):
    """A small report: every figure has a caption, the provenance is there, the paper's numbers stand in its
    column, each command repeats what ran, and nothing reads nan."""
    small_sedov = ["geometry.r_max=5.0", "time.t_end=0.1", "initial.regions=[{r_max=0.1, density=1.0, "
                   "specific_internal_energy=1e7}, {r_max=5.0, density=1.0, specific_internal_energy=0.0}]"]
    sections, seconds = build_report(tmp_path, scale=0.04, grid_schemes=("godunov", "lagrange2"), levels=2,
                                     overrides={"sedov": small_sedov, "blast": ["problem.reference_cells=1024"]},
                                     sedov_floor=500, workers=2)
    assert len(sections) == 6
    text = (tmp_path / "report.md").read_text()
    html = (tmp_path / "report.html").read_text()
    assert not NAN.search(text) and not NAN.search(html)
    # provenance: the version, the machine, the date, the command (here the Python call, since the arguments are not the CLI's)
    for label in ("command", "sph1d", "machine", "system", "date", "total time"):
        assert f"- **{label}**: " in text and f"<td>{label}</td>" in html
    assert f"- **sph1d**: {sph1d.__version__}" in text
    assert re.search(r"- \*\*date\*\*: 20\d\d-\d\d-\d\d \d\d:\d\d UTC", text)
    assert "`python: sph1d.verify.paper.build_report(" in text and "levels=2" in text
    # captions: one per figure, numbered as the paper's, in both renderings
    figures = [f for s in sections for f in s.figures]
    assert len(figures) == 7
    for figure in figures:
        assert figure.caption.startswith("Fig. ") and len(figure.caption) > 80
        assert f"*{figure.caption}*" in text and (tmp_path / figure.file).stat().st_size > 0
    assert html.count("<figcaption>") == 7
    # the paper's column: its numbers where it prints one
    for needle in ("| 1.6 % |", "| 0.5958; 0.7895 |", "| 0.87–0.98 |", "| 100 |", "| 2–4 |", "| -0.4; 0 |",
                   "| LLNL Spheral: 2.69 (not in the paper) |"):
        assert needle in text, needle
    assert f"{PAPER['orders'][0]:.2f} (N = 250 → 500)" in text  # scaled: the paper's sizes beside its order
    # each command repeats a run of the report: its -n is the N of a run row, its time measured here, the whole
    # command's (the SPH steps, the solution, the figure) or said to be less; a section's time holds its
    # commands' unless its runs ran ahead, beside the study of the first (two workers here)
    assert [section.ran_ahead for section in sections] == [False] + [True] * 5
    for section in sections:
        assert section.commands and section.seconds > 0.0
        assert sum(c.seconds for c in section.commands) <= (seconds if section.ran_ahead else section.seconds)
        assert section.took() in text
        runs = [c for c in section.commands if shlex.split(c.text)[1] == "run"]
        for command in section.commands:
            words = shlex.split(command.text)
            said = f"`{command.text}` ({command.seconds:.0f} s here" + (f", {command.note}" if command.note else "") + ")"
            assert words[0] == "sph1d" and said in text
            if words[1] == "run":
                n = words[words.index("-n") + 1]
                row = next((row for row in section.rows if row.quantity == f"run, N = {n}"), None)
                assert row is not None, (command.text, section.rows)
                printed = re.search(r"steps, ([0-9.]+) s", row.sph1d).group(1)
                rounding = 0.5 * 10.0 ** -len(printed.partition(".")[2])  # the row prints the steps' time rounded
                assert command.seconds >= float(printed) - rounding  # the SPH steps, their solution and figure
                assert ("its figure left out" in command.note) == (len(runs) > 1), command.note
    assert sum(s.seconds for s in sections) <= seconds
    blast = sections[0]
    assert shlex.split(blast.commands[0].text)[2:] == ["blast", "--n0", "20", "--levels", "2", "--grid-schemes", "godunov",
                                                       "lagrange2", "--set", "problem.reference_cells=1024"]


def test_a_shock_far_from_the_exact_one_is_commented():
    assert paper._shock_comment(0.2004, 0.2, 32.0, 0.002) == ""
    assert paper._shock_comment(0.21, 0.2, 32.0, 0.002) == "5.0 initial particle spacings from the exact position"
    assert paper._shock_comment(float("nan"), 0.2, 32.0, 0.002) == f"{NOT_RESOLVED} (ρ ≤ 32 everywhere)"
