"""coverwalk.plan: the experiment of `coverwalk plan` as objects, with and
without its folder, equal to the command line's for the same seed."""

import json

import numpy as np
import pytest

import coverwalk
from conftest import SPHERE, cli_error, run_cli


@pytest.fixture(scope="module")
def cli_plan(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "plan"
    run_cli("plan", SPHERE, "--out", out, "--seed", 2, "--no-figures",
            "--quiet")
    return out


def test_plan_writes_the_folder_the_cli_writes(tmp_path, cli_plan):
    out = tmp_path / "py"
    result = coverwalk.plan(SPHERE, out=out, seed=2)
    assert result.out == str(out)
    cli_summary = json.loads((cli_plan / "summary.json").read_text())
    summary = json.loads((out / "summary.json").read_text())
    assert result.summary == summary
    assert summary["files"] == cli_summary["files"]
    for mode in ("approx", "exact"):
        for key in ("status", "cost", "bound", "gap", "steps_in_path",
                    "verification"):
            assert summary[mode][key] == cli_summary[mode][key], (mode, key)
    for name in ("walk_exact.csv", "walk_approx.csv", "walk_arcs.csv",
                 "structure_nodes.csv", "roadmap_nodes.csv", "config.yaml"):
        py_text = (out / name).read_text()
        cli_text = (cli_plan / name).read_text()
        if name == "config.yaml":  # its comment names the command
            py_text = py_text.split("\nseed:", 1)[1]
            cli_text = cli_text.split("\nseed:", 1)[1]
        assert py_text == cli_text, name
    assert (out / "graph.cwg").read_bytes() == \
        (cli_plan / "graph.cwg").read_bytes()


def test_plan_objects_match_the_folder(tmp_path):
    result = coverwalk.plan(SPHERE, out=tmp_path / "p", seed=2, view=True)
    assert result.viewer == f"viewer in {tmp_path / 'p' / 'viewer.html'}"
    assert "viewer.html" in result.summary["files"]
    exact, approx = result.exact, result.approx
    assert exact.status == "optimal" and approx.status == "optimal"
    assert exact.cost <= approx.cost
    assert exact.verification.verified and approx.verification.verified
    assert result.graph.num_nodes == result.summary["roadmap"]["graph_nodes"]
    assert result.graph.roadmap["status"] == "complete"
    assert result.problem.num_nodes == 482
    assert result.summary["exact"]["cost"] == exact.cost
    graph = coverwalk.CoverageGraph.load(tmp_path / "p" / "graph.cwg")
    np.testing.assert_array_equal(graph.cost, result.graph.cost)
    report = coverwalk.verify(result.problem, result.graph, exact)
    assert report.verified


def test_plan_without_a_folder_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = coverwalk.plan(SPHERE, mode="approx", seed=2)
    assert result.out == "" and list(tmp_path.iterdir()) == []
    assert result.summary["files"] == []
    assert result.exact is None and result.approx.status == "optimal"
    assert result.figures == "figures skipped: no output folder"


def test_plan_takes_a_config_and_overrides(tmp_path):
    config = coverwalk.Config.load(SPHERE).set("planner.k", 6)
    result = coverwalk.plan(config, mode="approx", seed=2,
                            **{"sonar.max_range": 9})
    assert result.summary["overrides"] == ["planner.k=6", "sonar.max_range=9"]
    assert result.approx.verification.verified


def test_plan_errors_are_the_cli_messages(tmp_path):
    with pytest.raises(coverwalk.InputError) as error:
        coverwalk.plan(SPHERE, out=tmp_path / "x", mode="fast")
    assert str(error.value) == cli_error("plan", SPHERE, "--out",
                                         tmp_path / "x", "--mode", "fast")
    with pytest.raises(coverwalk.InputError) as error:
        coverwalk.plan(tmp_path / "missing.stl", out=tmp_path / "y")
    assert str(error.value) == cli_error("plan", tmp_path / "missing.stl",
                                         "--out", tmp_path / "y")
    assert not (tmp_path / "x").exists() and not (tmp_path / "y").exists()
