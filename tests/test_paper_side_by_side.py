"""`sph1d paper --schemes A B`: every problem with each named scheme, a column of values and a figure each."""

import csv
import re
import shlex

import pytest

from sph1d.cli import EXIT_BAD_INPUT, main
from sph1d.config import ConfigError
from sph1d.problems import load_config
from sph1d.verify import paper
from sph1d.verify.report import MISSING, Command, Figure, Row, Section, side_by_side, write_html, write_markdown

NAN = re.compile(r"\bnan\b", re.IGNORECASE)


def _section(value, comment, note, figure):
    section = Section("Title", "anchor", commands=[Command(f"sph1d run x --set sph.scheme={value}", 1.0)],
                      notes=["said by both", note], figures=[Figure(figure, "Fig. 1. caption")])
    section.rows = [Row("shared", "1.0", value, comment), Row(f"only {value}", "—", value)]
    return section


def test_side_by_side_puts_each_schemes_value_in_its_column():
    merged = side_by_side([_section("a", "same", "note a", "f_a.png"), _section("b", "other", "note b", "f_b.png")],
                          ["a", "b"])
    assert merged.columns == ("sph1d, a", "sph1d, b")
    assert merged.rows == [Row("shared", "1.0", ("a", "b"), "a: same; b: other"),
                           Row("only a", "—", ("a", MISSING)), Row("only b", "—", (MISSING, "b"))]
    first = Section("T", "t", rows=[Row("run", "—", "stopped")])  # a line new to the table goes where its scheme has it
    second = Section("T", "t", rows=[Row("L1", "—", "0.1"), Row("run", "—", "9 steps"), Row("energy", "—", "1e-6")])
    assert [r.quantity for r in side_by_side([first, second], ["a", "b"]).rows] == ["L1", "run", "energy"]
    assert merged.notes == ["said by both", "a: note a", "b: note b"]
    assert [f.file for f in merged.figures] == ["f_a.png", "f_b.png"] and merged.beside == 2
    assert [c.text for c in merged.commands] == ["sph1d run x --set sph.scheme=a", "sph1d run x --set sph.scheme=b"]
    alone = side_by_side([_section("a", "same", "note a", "f_a.png")], ["a"])  # one named scheme: its name heads
    assert alone.columns == ("sph1d, a",) and alone.beside == 1 and alone.rows[0].sph1d == ("a",)
    same = side_by_side([_section("a", "same", "n", "f.png"), _section("b", "same", "n", "g.png")], ["a", "b"])
    assert same.rows[0].comment == "same"  # a comment all of them make is made once


def test_side_by_side_renders_a_column_per_scheme(tmp_path):
    from sph1d.verify.report import Provenance

    merged = side_by_side([_section("a", "", "n", "f_a.png"), _section("b", "", "n", "f_b.png")], ["a", "b"])
    provenance = Provenance.here("sph1d paper --schemes a b")
    write_markdown(tmp_path / "r.md", "T", "intro", [merged], provenance, 1.0)
    write_html(tmp_path / "r.html", "T", "intro", [merged], provenance, 1.0)
    text, html = (tmp_path / "r.md").read_text(), (tmp_path / "r.html").read_text()
    assert "| quantity | paper | sph1d, a | sph1d, b | comment |" in text and "|---|---|---|---|---|" in text
    assert "| shared | 1.0 | a | b |  |" in text
    assert "<th>sph1d, a</th><th>sph1d, b</th>" in html
    assert re.search(r"<div class='beside'><figure><img src='f_a.png'.*?<img src='f_b.png'", html)


def test_scheme_names_are_checked():
    assert paper.scheme_names(["paper", "best"]) == ("paper", "best")
    with pytest.raises(ConfigError, match="--schemes 'bestt': no such scheme; the schemes are paper, classic"):
        paper.scheme_names(["paper", "bestt"])
    with pytest.raises(ConfigError, match="name each scheme once"):
        paper.scheme_names(["best", "best"])


def test_cli_names_an_unknown_scheme(capsys, tmp_path):
    assert main(["paper", "-o", str(tmp_path / "p"), "--schemes", "paper", "nosuch"]) == EXIT_BAD_INPUT
    assert "--schemes 'nosuch': no such scheme" in capsys.readouterr().err


def test_the_papers_euler_step_takes_the_global_steps_where_the_problem_has_block_steps():
    words = paper.scheme_overrides("blast", "paper", ["particles.n=100"])
    assert words == ["sph.scheme=paper", "time.stepping=global", "particles.n=100"]
    assert load_config("blast", overrides=words).time.integrator == "euler"
    assert paper.scheme_overrides("blast", "best") == ["sph.scheme=best"]  # the leapfrog takes the block steps
    assert paper.scheme_overrides("noh", "paper") == ["sph.scheme=paper"]  # global steps already
    assert paper.scheme_overrides("noh", None, ["a=1"]) == ["a=1"]


def test_a_run_that_goes_bad_is_a_result_with_its_last_state():
    """The paper's scheme tears the planar Sod tube's contact within a few dozen steps (docs/reproduction.md)."""
    config = load_config("sod", overrides=["sph.scheme=paper", "problem.compare=none"])
    stopped = paper.run_or_stop(config)
    assert isinstance(stopped, paper.StoppedRun)
    assert 0.0 < stopped.t < config.time.t_end and stopped.step > 0
    assert stopped.last_state.t <= stopped.t and stopped.last_state.n == config.particles.n
    assert f"t = {stopped.t:.6g}" in stopped.message and stopped.said() == f"stopped: {stopped.message}"
    assert paper.StoppedRun("NaN in rho", 0.25, 7, None).said() == "stopped at t = 0.25, step 7: NaN in rho"
    assert not isinstance(paper.run_or_stop(load_config("sod", n=64, t_end=0.01, overrides=["problem.compare=none"])),
                          paper.StoppedRun)


@pytest.mark.slow
def test_small_side_by_side_report(tmp_path):
    """The paper's scheme beside `best` at a small scale: two columns everywhere, a figure of each scheme beside
    the other's, each command naming its scheme, the runs the paper's scheme cannot finish said so."""
    small_sedov = ["geometry.r_max=5.0", "time.t_end=0.1", "initial.regions=[{r_max=0.1, density=1.0, "
                   "specific_internal_energy=1e7}, {r_max=5.0, density=1.0, specific_internal_energy=0.0}]"]
    sections, seconds = paper.build_report(
        tmp_path, scale=0.04, grid_schemes=("godunov", "lagrange2"), levels=2, workers=2, sedov_floor=500,
        overrides={"sedov": small_sedov, "blast": ["problem.reference_cells=1024"]}, schemes=("paper", "best"))
    text, html = (tmp_path / "report.md").read_text(), (tmp_path / "report.html").read_text()
    assert not NAN.search(text) and not NAN.search(html)
    assert "`python: sph1d.verify.paper.build_report(" in text and "schemes=('paper', 'best')" in text
    assert len(sections) == 6
    stopped = 0
    for section in sections:
        assert section.columns == ("sph1d, paper", "sph1d, best")
        assert all(len(row.sph1d) == 2 for row in section.rows)
        for command in section.commands:
            words = shlex.split(command.text)
            assert words[words.index("--set") + 1] in ("sph.scheme=paper", "sph.scheme=best"), command.text
        for row in section.rows:
            if row.quantity.startswith("run, N = "):
                for value in row.sph1d:
                    assert re.match(r"\d+ steps, |stopped: .*t = ", value), value
                    stopped += value.startswith("stopped")
        files = [f.file for f in section.figures]
        for file in files:
            assert (tmp_path / file).stat().st_size > 0
        if section.anchor != "blast":
            assert section.beside == 2 and len(files) == 2
            assert files[0].endswith("_paper.png") and files[1].endswith("_best.png")
            assert files[0].replace("_paper", "_best") == files[1]
    assert html.count("<div class='beside'>") == 6  # Fig. 1 and the five profile figures
    # the blast waves: a study of each scheme, with the grid schemes measured once; Fig. 2 holds both
    blast = sections[0]
    assert [f.file for f in blast.figures] == ["fig1_blast_paper.png", "fig1_blast_best.png", "fig2_error_vs_h.png"]
    for k, scheme in enumerate(("paper", "best")):
        with open(tmp_path / f"convergence_{scheme}.csv") as fh:
            table = list(csv.DictReader(fh))
        for line in table:
            row = next(r for r in blast.rows if r.quantity == f"L1(ρ), SPH, N = {line['n']}")
            assert row.sph1d[k].startswith(f"{float(line['l1_rho']):.3e} ")
        assert "l1_rho_godunov" in table[0]
    grid = next(r for r in blast.rows if r.quantity.startswith("L1(ρ), godunov"))
    assert grid.sph1d[0] == grid.sph1d[1]  # measured once, against the same reference
    assert stopped >= 1  # the paper's scheme does not finish every problem (docs/reproduction.md)
