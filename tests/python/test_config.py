"""coverwalk.Config: loading, overrides and their errors, which are the
command line's (--set) messages."""

import pytest

import coverwalk
from conftest import CUBE_STL, SPHERE, cli_error


def test_load_reads_the_seed_and_resolves_every_value():
    config = coverwalk.Config.load(SPHERE)
    assert config.input == str(SPHERE)
    assert config.overrides == []
    assert config.seed == 1
    assert "planner:" in config.yaml and "k: 10" in config.yaml


def test_overrides_are_set_texts_in_order():
    config = coverwalk.Config.load(SPHERE, seed=7)
    config.set("planner.k", 20).set("planner.require_new_coverage", False)
    config.set("sonar.max_range", 9.5)
    assert config.overrides == ["seed=7", "planner.k=20",
                                "planner.require_new_coverage=false",
                                "sonar.max_range=9.5"]
    assert config.seed == 7
    assert "k: 20" in config.yaml
    assert "max_range: 9.5" in config.yaml


def test_from_mesh_takes_nested_keys_as_keywords():
    config = coverwalk.Config.from_mesh(CUBE_STL, sonar__max_range=8,
                                        **{"structure.spacing": 0.25})
    assert config.overrides == ["sonar.max_range=8", "structure.spacing=0.25"]
    assert "max_range: 8" in config.yaml
    assert "spacing: 0.25" in config.yaml


def test_lists_become_yaml_sequences():
    config = coverwalk.Config.load(SPHERE)
    config.set("structure.parts[0].translate", [1, 2.5, 0])
    assert config.overrides[-1] == "structure.parts[0].translate=[1, 2.5, 0]"


def test_a_misspelt_key_gives_the_cli_message_and_changes_nothing():
    config = coverwalk.Config.load(SPHERE)
    with pytest.raises(coverwalk.InputError) as error:
        config.set("planner.kk", 3)
    assert str(error.value) == cli_error("build-graph", SPHERE, "--out", "unused.cwg",
                                         "--set", "planner.kk=3")
    assert "did you mean 'k'" in str(error.value)
    assert config.overrides == []


def test_an_out_of_range_value_gives_the_cli_message():
    config = coverwalk.Config.load(SPHERE)
    with pytest.raises(coverwalk.InputError) as error:
        config.set("sonar.field_of_view_deg", 200)
    assert str(error.value) == cli_error("build-graph", SPHERE, "--out", "unused.cwg",
                                         "--set", "sonar.field_of_view_deg=200")


def test_input_error_is_a_value_error():
    assert issubclass(coverwalk.InputError, ValueError)


def test_a_missing_config_names_the_file():
    with pytest.raises(coverwalk.InputError, match="no_such.yaml"):
        coverwalk.Config.load("no_such.yaml")


def test_load_refuses_a_mesh_and_from_mesh_a_config():
    with pytest.raises(coverwalk.InputError, match="Config.from_mesh"):
        coverwalk.Config.load(CUBE_STL)
    with pytest.raises(coverwalk.InputError, match="Config.load"):
        coverwalk.Config.from_mesh(SPHERE)


def test_values_that_are_not_config_values_are_refused():
    config = coverwalk.Config.load(SPHERE)
    with pytest.raises(coverwalk.InputError, match="planner.k: a dict"):
        config.set("planner.k", {"a": 1})
    with pytest.raises(coverwalk.InputError, match="not a finite number"):
        config.set("sonar.max_range", float("nan"))
