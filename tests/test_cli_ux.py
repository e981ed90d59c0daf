"""The command line around a run: inspect and plot its file, flags, tables with comments, progress."""

import csv
import re
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest
from PIL import Image

import sph1d
from sph1d._version import __version__
from sph1d.cli import main


def _rows(path_or_text):
    text = path_or_text.read_text() if hasattr(path_or_text, "read_text") else path_or_text
    comments = [line for line in text.splitlines() if line.startswith("#")]
    rows = list(csv.reader(line for line in text.splitlines() if not line.startswith("#")))
    return comments, rows


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """A planar Sod run of 60 particles with two output times and one thread, run once for the module."""
    out = tmp_path_factory.mktemp("run")
    code = main(["run", "sod", "-n", "60", "--outputs", "0.05,0.1", "--threads", "1", "--no-plot", "-q", "-o", str(out)])
    assert code == 0
    return out / "sod.h5"


def test_version_flag(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["-V"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"sph1d {__version__}"


def test_outputs_and_threads_reach_the_configuration(tiny_run):
    run = sph1d.read_run(tiny_run)
    assert run.config.time.outputs == [0.05, 0.1]
    assert run.config.engine.threads == 1
    assert [s.t for s in run.snapshots] == pytest.approx([0.0, 0.05, 0.1, 0.2])
    assert run.steps[0] == 0 and all(np.diff(run.steps) > 0)


def test_a_bad_outputs_list_is_bad_input(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["run", "sod", "--outputs", "0.1,x"])
    assert stop.value.code == 2
    assert "comma-separated list of times" in capsys.readouterr().err


def test_info_describes_the_run(tiny_run, capsys):
    assert main(["info", str(tiny_run)]) == 0
    out = capsys.readouterr().out
    assert "problem sod" in out and "status       complete" in out
    assert "60 (uniform)" in out
    for t in ("0.05", "0.1", "0.2"):
        assert f"t = {t}" in out
    assert "mass change  0.000e+00" in out
    energy = float(out.split("energy       ")[1].split()[0])
    run = sph1d.read_run(tiny_run)
    first, last = run.snapshots[0], run.snapshots[-1]
    assert energy == pytest.approx((last.total_energy() - first.total_energy()) / first.total_energy(), rel=1e-3)
    assert main(["info", str(tiny_run), "--config"]) == 0
    text = capsys.readouterr().out
    assert sph1d.config.from_toml_text(text).particles.n == 60  # a file to run again


def test_plot_draws_the_run_against_its_solution(tiny_run, capsys):
    assert main(["plot", str(tiny_run), "--time", "0.05", "--time", "0.2"]) == 0
    target = tiny_run.with_suffix(".plot.png")  # beside the run's file by default
    assert str(target) in capsys.readouterr().out
    with Image.open(target) as image:
        assert image.size[0] > 600 and image.size[1] > 400


@pytest.mark.slow  # four frames drawn: too long for the default suite
def test_plot_animates_every_snapshot(tiny_run, tmp_path):
    target = tmp_path / "sod.gif"
    assert main(["plot", str(tiny_run), "--animate", str(target)]) == 0
    with Image.open(target) as image:
        assert image.n_frames == 4  # t = 0, 0.05, 0.1, 0.2


def test_run_given_a_run_file_points_to_info_and_plot(tiny_run, tmp_path, capsys):
    copy = tmp_path / "renamed.toml"
    copy.write_bytes(tiny_run.read_bytes())  # an HDF5 file, whatever its name
    for source in (tiny_run, copy):
        assert main(["run", str(source), "-o", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert "is a run's output file (HDF5)" in err and f"sph1d info {source}" in err and "sph1d plot" in err
    assert main(["info", str(tmp_path / "missing.h5")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_the_time_in_all_counts_from_the_start_of_the_process(tiny_run, tmp_path):
    begun = time.monotonic()  # before the interpreter starts: "in all" cannot be longer than this clock says
    out = subprocess.run([sys.executable, "-m", "sph1d", "run", "sod", "-n", "60", "--threads", "1", "--no-plot", "-q",
                          "-o", str(tmp_path)], capture_output=True, text=True, check=True).stdout
    outside = time.monotonic() - begun
    line = next(line for line in out.splitlines() if line.lstrip().startswith("wall time"))
    steps, total, listed = re.fullmatch(r"\s*wall time\s+(\S+) s of SPH steps; (\S+) s in all \((.*)\)", line).groups()
    parts = {name: float(seconds) for name, seconds in re.findall(r"([a-z -]+?) (-?[0-9.]+) s(?:, |$)", listed)}
    assert list(parts)[0] == "start-up" and parts["start-up"] > 0.0  # an interpreter does not start in no time
    assert all(seconds >= 0.0 for seconds in parts.values()), line
    assert float(steps) + sum(parts.values()) <= float(total) + 0.05 * len(parts)  # each part rounded to 0.1 s
    assert float(total) <= outside + 0.01  # the process's start is read in ticks of 10 ms


def test_exact_takes_t_end_and_prints_the_waves_on_stdout(tmp_path, capsys):
    target = tmp_path / "exact.csv"
    assert main(["exact", "sod", "--t-end", "0.2", "-n", "50", "-o", str(target)]) == 0
    out = capsys.readouterr().out
    contact = float(out.split("contact")[1].split("r =")[1].split()[0])
    assert contact == pytest.approx(0.6854905, abs=1e-6)  # Toro's test 1 at t = 0.2, from x0 = 0.5
    comments, rows = _rows(target)
    assert any("contact" in line for line in comments)
    assert rows[0] == ["r", "rho", "u", "p", "e"] and len(rows) == 51
    assert main(["exact", "sod", "--t", "0.2", "-n", "50"]) == 0  # --t still works, the table to stdout
    comments_stdout, rows_stdout = _rows(capsys.readouterr().out)
    assert rows_stdout == rows and comments_stdout == comments


def test_the_sedov_table_leaves_out_the_infinite_centre_and_says_so(capsys):
    assert main(["exact", "sedov", "-n", "11"]) == 0
    comments, rows = _rows(capsys.readouterr().out)
    values = np.array(rows[1:], dtype=float)
    assert len(values) == 10 and values[0, 0] > 0.0 and np.all(np.isfinite(values))
    assert any("omitted" in line and "r = 0 " in line and "inf" in line for line in comments)


def test_reference_on_stdout_carries_its_header_comment(capsys):
    assert main(["reference", "sod", "-n", "64"]) == 0
    comments, rows = _rows(capsys.readouterr().out)
    assert comments and "64 cells" in comments[0]
    assert rows[0] == ["r", "rho", "u", "p", "e"] and len(rows) == 65


def test_converge_table_keeps_its_first_columns_and_adds_the_rest(tmp_path, capsys):
    assert main(["converge", "sod", "--n0", "20", "--levels", "2", "--grid-schemes", "godunov", "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "grid schemes at the same N" in out and "godunov" in out
    with open(tmp_path / "convergence.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0])[:3] == ["n", "l1_rho", "order"]
    assert list(rows[0])[3:] == ["spacing", "steps", "wall_s", "energy_imbalance", "l1_rho_godunov", "order_godunov"]
    assert [int(r["n"]) for r in rows] == [20, 40]
    assert float(rows[0]["spacing"]) == pytest.approx(1 / 20)
    assert int(rows[1]["steps"]) > int(rows[0]["steps"]) > 0
    first, second = (float(r["l1_rho_godunov"]) for r in rows)
    assert float(rows[0]["order_godunov"]) == pytest.approx(np.log2(first / second), abs=1e-4)
    assert rows[1]["order"] == rows[1]["order_godunov"] == ""


def test_help_has_examples_and_positional_help(capsys):
    with pytest.raises(SystemExit):
        main(["run", "-h"])
    text = capsys.readouterr().out
    assert "examples:" in text and "sph1d run sod --nu 2" in text
    assert "a built-in problem (sph1d list) or a TOML file" in text


def test_the_block_step_bar_ends_at_its_total_with_the_run_s_step_count(monkeypatch):
    """Block steps report substeps and time in batches: the bar never passes 100 % and its count is the run's."""
    from sph1d import progress

    monkeypatch.setattr(progress, "interactive", lambda stream=None: True)
    config = sph1d.load_config("blast", n=200, t_end=0.004, overrides=["problem.compare=none"])
    assert config.time.stepping == "block"
    bar = progress.RunBar(config.time.t_start, config.time.t_end, watch=None)
    seen = []

    def step(state, dt, count):
        bar.step(state, dt, count)
        seen.append((bar.bar.n, count))

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a TqdmWarning (a fraction clamped to [0, 1]) fails the test
        result = sph1d.Simulation(config).run(on_step=step)
        assert all(n <= bar.total for n, _ in seen)
        assert seen[-1][1] == result.steps and bar.steps == result.steps
        assert bar.bar.format_dict["n"] == pytest.approx(bar.total)
        bar.close(result.steps)


def test_a_compile_is_announced_once_and_timed(capsys):
    """numba's compile event comes only on a cache miss: a function compiled here is one."""
    import numba

    from sph1d.progress import CompileWatch

    @numba.njit
    def twice(x):
        return 2.0 * x

    ended = []
    with CompileWatch() as watch:
        watch.add_listener(ended.append)
        assert twice(1.5) == 3.0
        assert twice(2.5) == 5.0  # compiled already: no second event
    assert watch.count == 1 and watch.seconds > 0.0 and ended == [watch.seconds]
    err = capsys.readouterr().err
    assert err.count("compiling") == 1 and "twice" in err and "cached afterwards" in err
