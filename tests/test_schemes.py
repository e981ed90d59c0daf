"""Named schemes: one name sets a whole set of fields; a field set beside it or later wins; files reproduce runs."""

import copy

import pytest

import sph1d
from sph1d import names, schemes
from sph1d.cli import EXIT_BAD_INPUT, main
from sph1d.config import (
    SCHEME_FIELDS, Config, ConfigError, SPHSection, TimeSection, apply_overrides, check_schemes, from_toml_text,
    to_toml, validate,
)
from sph1d.problems import PROBLEMS, check, default_config


def _value(config, dotted):
    section, key = dotted.split(".")
    return getattr(getattr(config, section), key)


def _resolved(config):
    return {dotted: _value(config, dotted) for dotted in SCHEME_FIELDS}


def test_the_registry_and_the_mappings_agree():
    assert list(schemes.VALUES) == list(names.SCHEMES)
    assert schemes.DEFAULT in names.SCHEMES
    check_schemes(schemes.VALUES)
    for name, mapping in schemes.VALUES.items():
        assert list(mapping) == list(SCHEME_FIELDS)  # the same fields, in the same order (the table of `list --schemes`)
        config = apply_overrides(Config(), [f"sph.scheme={name}"])
        for dotted, value in mapping.items():  # set through config's own typed assignment: same value, same type
            assert _value(config, dotted) == value and type(_value(config, dotted)) is type(value)


def test_every_scheme_validates_on_every_problem_and_geometry():
    for problem, module in PROBLEMS.items():
        for nu in module.GEOMETRIES:
            for name in names.SCHEMES:
                check(apply_overrides(default_config(problem, nu), [f"sph.scheme={name}"]))


@pytest.mark.parametrize("change,message", [
    (lambda values: values.pop("best"), r"not implemented \['best'\]"),
    (lambda values: values.update(extra=dict(values["classic"])), r"not named \['extra'\]"),
    (lambda values: values["paper"].pop("sph.eta"), r"missing \['sph.eta'\]"),
    (lambda values: values["paper"].update({"sph.alfa": 1.0}), r"extra \['sph.alfa'\]"),
    (lambda values: values["paper"].update({"sph.kernel": "gauss"}), "sph.kernel = 'gauss' is not one of"),
    (lambda values: values["paper"].update({"sph.alpha": 1}), "sph.alpha = 1 must be written as 1.0"),
], ids=["unimplemented", "unnamed", "missing", "extra", "bad-choice", "int-for-float"])
def test_a_broken_mapping_is_refused(change, message):
    values = copy.deepcopy(schemes.VALUES)
    change(values)
    with pytest.raises(RuntimeError, match=message):
        check_schemes(values)


def test_paper_resolves_to_the_papers_choices():
    config = sph1d.load_config("noh", nu=2, overrides=["sph.scheme=paper"])
    assert _resolved(config) == schemes.VALUES["paper"]
    # what the paper states (docs/reproduction.md): its formulation, the switch at 2h, eq. (2), explicit Euler
    assert (config.sph.formulation, config.sph.axis_factor, config.sph.density, config.time.integrator) == \
        ("paper", 2.0, "continuity", "euler")
    assert config.sph.scheme == "paper"


def test_best_is_the_schema_default_field_by_field():
    sph, time = SPHSection(), TimeSection()
    assert sph.scheme == schemes.DEFAULT == "best"
    for dotted, value in schemes.VALUES["best"].items():
        section, key = dotted.split(".")
        default = getattr({"sph": sph, "time": time}[section], key)
        assert default == value and type(default) is type(value), dotted
    assert sph1d.load_config("sod", nu=2) == sph1d.load_config("sod", nu=2, overrides=["sph.scheme=best"])


def test_no_problem_sets_a_field_of_a_scheme():
    schema = _resolved(Config())
    for problem, module in PROBLEMS.items():
        for nu in module.GEOMETRIES:
            config = default_config(problem, nu)
            assert config.sph.scheme == schemes.DEFAULT and _resolved(config) == schema, (problem, nu)


@pytest.mark.parametrize("name", list(names.SCHEMES))
def test_a_problems_own_choices_outside_the_scheme_stay(name):
    assert sph1d.load_config("blast", overrides=[f"sph.scheme={name}"]).sph.xsph == 0.5
    assert sph1d.load_config("sedov", overrides=[f"sph.scheme={name}"]).time.stepping == "block"


@pytest.mark.parametrize("overrides", [["sph.alpha=2", "sph.scheme=paper"], ["sph.scheme=paper", "sph.alpha=2"]])
def test_a_field_set_beside_the_scheme_wins_in_either_order(overrides):
    config = sph1d.load_config("sod", overrides=overrides)
    assert config.sph.alpha == 2.0
    assert _resolved(config) == {**schemes.VALUES["paper"], "sph.alpha": 2.0}


def test_n_and_t_end_are_kept_and_a_later_layer_without_scheme_keeps_its_fields():
    config = sph1d.load_config("sod", n=64, t_end=0.05, overrides=["sph.scheme=paper"])
    assert (config.particles.n, config.time.t_end, config.time.integrator) == (64, 0.05, "euler")
    assert _resolved(apply_overrides(config, ["particles.n=128"])) == schemes.VALUES["paper"]


def test_in_a_file_the_fields_win_over_its_scheme_in_any_section_order(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('[problem]\nname = "sod"\n[time]\nintegrator = "rk2"\n[sph]\nscheme = "paper"\nalpha = 1.5\n')
    config = sph1d.load_config(str(path))
    assert (config.sph.scheme, config.time.integrator, config.sph.alpha) == ("paper", "rk2", 1.5)
    assert config.sph.formulation == "paper" and config.sph.density == "continuity"
    # the command line is a later layer: its fields win over the file's scheme ...
    assert sph1d.load_config(str(path), overrides=["sph.density=summation"]).sph.density == "summation"
    # ... and its scheme over the file's fields, so that a file holding every field (show-config, a run) can take another
    other = sph1d.load_config(str(path), overrides=["sph.scheme=classic", "sph.eta=0.2"])
    assert _resolved(other) == {**schemes.VALUES["classic"], "sph.eta": 0.2}


def test_the_written_config_reproduces_the_run_even_if_the_scheme_changes_later(tmp_path, monkeypatch):
    config = sph1d.load_config("noh", nu=2, overrides=["sph.scheme=paper", "sph.alpha=2"])
    for comments in (True, False):
        assert from_toml_text(to_toml(config, comments=comments)) == config
    path = tmp_path / "noh.toml"
    path.write_text(to_toml(config))
    monkeypatch.setitem(schemes.VALUES, "paper", {**schemes.VALUES["paper"], "sph.beta": 9.0})
    again = sph1d.load_config(str(path))
    assert again == config and again.sph.beta == 2.0  # every resolved field is in the file


def test_an_unknown_scheme_names_the_field_the_value_and_the_known_ones(tmp_path):
    with pytest.raises(ConfigError, match=r"sph.scheme = 'papr' is not one of 'paper', 'classic', 'best'"):
        sph1d.load_config("sod", overrides=["sph.scheme=papr"])
    path = tmp_path / "bad.toml"
    path.write_text('[problem]\nname = "sod"\n[sph]\nscheme = "papr"\n')
    with pytest.raises(ConfigError, match=r"sph.scheme = 'papr' is not one of"):
        sph1d.load_config(str(path))
    config = Config()
    config.sph.scheme = "papr"  # by assignment: caught before a run
    with pytest.raises(ConfigError, match=r"sph.scheme = 'papr' is not one of paper, classic, best, sharp or implosion"):
        validate(config)


def test_assigning_the_name_changes_only_the_name():
    config = sph1d.load_config("sod")
    config.sph.scheme = "paper"
    assert _resolved(config) == schemes.VALUES["best"]
    assert _resolved(apply_overrides(config, ["sph.scheme=paper"])) == schemes.VALUES["paper"]


def test_show_config_resolves_a_scheme_and_says_where_each_field_comes_from(capsys):
    assert main(["show-config", "noh", "--nu", "2", "--set", "sph.alpha=2", "--set", "sph.scheme=paper"]) == 0
    text = capsys.readouterr().out
    assert from_toml_text(text) == sph1d.load_config("noh", nu=2, overrides=["sph.scheme=paper", "sph.alpha=2"])
    lines = {line.split(" =")[0]: line for line in text.splitlines() if " = " in line}
    assert '# [from scheme "paper"] formulation:' in lines["formulation"]
    assert '# [from scheme "paper"] time integrator:' in lines["integrator"]
    assert '# [overrides scheme "paper": 1.0] linear viscosity' in lines["alpha"]
    assert "[from scheme" not in lines["xsph"] and "[from scheme" not in lines["courant"]
    for name, doc in names.SCHEMES.items():
        assert f"{name} ({doc})" in lines["scheme"]


@pytest.mark.parametrize("argv,message", [
    (["show-config", "noh", "--set", "sph.scheme=papr"], "sph.scheme = 'papr' is not one of"),
    (["show-config", "noh", "--set", "sph.scheme"], "expected section.key=value"),
    (["show-config", "noh", "--set", "sph.scheme=1"], "sph.scheme = 1: expected a string"),
    (["show-config", "noh", "-n", "5"], "particles.n = 5 is too few"),
    (["show-config", "nohh"], "unknown problem 'nohh'"),
])
def test_show_config_answers_bad_input_in_one_line(argv, message, capsys):
    assert main(argv) == EXIT_BAD_INPUT
    captured = capsys.readouterr()
    assert captured.out == "" and message in captured.err and len(captured.err.strip().splitlines()) == 1


def test_list_schemes_prints_each_scheme_and_its_values(capsys):
    assert main(["list", "--schemes"]) == 0
    out = capsys.readouterr().out
    described = [line.split(None, 1) for line in out.splitlines()[1:len(names.SCHEMES) + 1]]
    assert described == [[name, doc] for name, doc in names.SCHEMES.items()]
    rows = {line.split()[0]: line.split()[1:] for line in out.splitlines()[len(names.SCHEMES) + 2:] if line.strip()}
    assert rows["field"] == list(names.SCHEMES)
    for dotted in SCHEME_FIELDS:
        assert rows[dotted] == [str(schemes.VALUES[name][dotted]) for name in names.SCHEMES]


def test_a_short_run_of_the_paper_scheme_uses_its_choices():
    # equal masses: with uniform spacing the continuity equation (2) tears Sod's contact apart (docs/engine.md §3)
    config = sph1d.load_config("sod", n=60, overrides=["sph.scheme=paper", "time.t_end=0.02", "particles.spacing=equal-mass"])
    simulation = sph1d.Simulation(config)
    result = simulation.run()
    assert result.final.t == 0.02 and result.steps > 0
    record = simulation.scheme.record
    assert simulation.integrator.name == "euler" and not simulation.scheme.summation
    assert record.formulation == names.FORMULATIONS.code("paper") and record.axis_factor == 2.0
