"""The command line: files, columns, summaries, and the other subcommands."""

import csv
import re
import tomllib

import h5py
import pytest

from sph1d.cli import main
from sph1d.io import read_run


def _header(path):
    with open(path) as fh:
        return next(csv.reader(line for line in fh if not line.startswith("#")))


def test_run_writes_the_three_files(tmp_path, capsys):
    assert main(["run", "sod", "-n", "100", "-o", str(tmp_path), "-q"]) == 0
    out = capsys.readouterr().out
    for name in ("sod.h5", "sod.csv", "sod.png"):
        assert (tmp_path / name).stat().st_size > 0
    assert _header(tmp_path / "sod.csv") == ["r", "rho", "u", "p", "e", "m", "h"]
    with open(tmp_path / "sod.csv") as fh:
        rows = list(csv.reader(fh))[1:]
    assert len(rows) == 100 and all(len(row) == 7 for row in rows)
    for word in ("steps", "wall time", "mass change", "energy", "L1(rho)", "exact"):
        assert word in out
    run = read_run(tmp_path / "sod.h5")
    assert run.status == "complete" and run.config.particles.n == 100
    assert run.snapshots[0].t == 0.0 and run.snapshots[-1].t == pytest.approx(0.2)
    with h5py.File(tmp_path / "sod.h5") as fh:
        assert fh.attrs["code_version"]
        assert set(fh["snapshots/000001"]) >= {"position", "velocity", "density", "pressure",
                                                "specific_internal_energy", "mass", "smoothing_length"}


def test_run_without_plot_and_with_overrides(tmp_path, capsys):
    code = main(["run", "sod", "--nu", "1", "-n", "60", "--t-end", "0.05", "--set", "sph.alpha=1.5",
                 "--set", "problem.compare=none", "--no-plot", "-q", "-o", str(tmp_path)])
    assert code == 0
    assert not (tmp_path / "sod_cylindrical.png").exists()
    run = read_run(tmp_path / "sod_cylindrical.h5")
    assert run.config.sph.alpha == 1.5 and run.config.geometry.nu == 1
    assert run.snapshots[-1].t == pytest.approx(0.05)


def test_run_a_toml_file(tmp_path, capsys):
    path = tmp_path / "tube.toml"
    path.write_text(
        '[problem]\nname = "custom"\n[time]\nt_end = 0.1\n[particles]\nn = 80\n'
        "[initial]\nregions = [{r_max = 0.5, density = 1.0, pressure = 1.0}, {r_max = 1.0, density = 0.5, pressure = 0.2}]\n"
    )
    assert main(["run", str(path), "-q", "--no-plot", "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "exact (riemann)" in out  # a planar two-state tube is compared with the exact solution


def test_list_and_show_config(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "sod" in out and "blast" in out
    assert main(["show-config", "blast"]) == 0
    text = capsys.readouterr().out
    data = tomllib.loads(text)
    assert data["problem"]["name"] == "blast" and data["sph"]["xsph"] == 0.5
    assert re.search(r"^alpha = \S+ +# .*linear viscosity coefficient$", text, re.M)  # every key carries its doc


def test_exact_table(tmp_path, capsys):
    target = tmp_path / "exact.csv"
    assert main(["exact", "sod", "--t", "0.2", "-n", "50", "-o", str(target)]) == 0
    assert _header(target) == ["r", "rho", "u", "p", "e"]
    out = capsys.readouterr().out  # the wave positions, also in the file's comment lines
    assert "contact" in out and "p_star" in out
    assert "contact" in target.read_text().split("r,rho,u,p,e")[0]


def test_reference_table(tmp_path, capsys):
    target = tmp_path / "reference.csv"
    assert main(["reference", "sod", "--nu", "2", "-n", "200", "-o", str(target)]) == 0
    assert _header(target) == ["r", "rho", "u", "p", "e"]
    with open(target) as fh:
        assert len(list(csv.reader(line for line in fh if not line.startswith("#")))) == 201
