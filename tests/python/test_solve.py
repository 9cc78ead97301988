"""coverwalk.solve and coverwalk.verify: equality with `coverwalk solve` on
the same graph, the walk's arrays, instance files, option errors with the
CLI's messages, and the verifier's verdicts."""

import csv
import json

import numpy as np
import pytest

import coverwalk
from conftest import cli_error, run_cli


def walk_csv_arcs(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["arc"] == "-1"  # row 0 is q0
    return [int(r["arc"]) for r in rows[1:]]


@pytest.fixture(scope="module")
def sphere_file(tmp_path_factory, sphere_graph):
    path = tmp_path_factory.mktemp("graph") / "sphere.cwg"
    sphere_graph.save(path)
    return path


@pytest.mark.parametrize("mode", ["approx", "exact"])
def test_solve_equals_the_cli(tmp_path, sphere_graph, sphere_file, mode):
    run_cli("solve", sphere_file, "--out", tmp_path, "--mode", mode, "--quiet")
    summary = json.loads((tmp_path / "summary.json").read_text())[mode]
    s = coverwalk.solve(sphere_graph, mode=mode)
    assert s.mode == mode
    assert s.status == summary["status"] == "optimal"
    assert s.cost == summary["cost"]
    assert s.bound == summary["bound"]
    np.testing.assert_array_equal(s.walk,
                                  walk_csv_arcs(tmp_path / f"walk_{mode}.csv"))
    # The summary block is the CLI's, but for its times.
    mine = s.summary
    for key in ("mode", "lp", "status", "cost", "bound", "subtours",
                "steps_in_path", "covered_targets", "observable_targets"):
        assert mine[key] == summary[key], key


def test_the_walk_is_closed_and_its_waypoints_follow_it(sphere_graph):
    s = coverwalk.solve(sphere_graph, mode="approx")
    g = sphere_graph
    assert s.walk.dtype == np.int32 and s.has_walk
    assert g.tail[s.walk[0]] == g.depot and g.head[s.walk[-1]] == g.depot
    np.testing.assert_array_equal(g.head[s.walk[:-1]], g.tail[s.walk[1:]])
    assert s.cost == pytest.approx(g.cost[s.walk].sum(), rel=1e-12)
    w = s.waypoints
    assert w.shape == (len(s.walk) + 1, 4) and w.dtype == np.float64
    np.testing.assert_array_equal(w[0], g.nodes[g.depot])
    np.testing.assert_array_equal(w[1:], g.nodes[g.head[s.walk]])
    assert s.connecting.shape == s.walk.shape
    assert s.gap == pytest.approx(0.0, abs=1e-12) and s.bound <= s.cost


def test_exact_from_the_approximate_incumbent(sphere_graph):
    approx = coverwalk.solve(sphere_graph, mode="approx")
    exact = coverwalk.solve(sphere_graph, mode="exact", incumbent=approx)
    assert exact.status == "optimal" and exact.cost <= approx.cost
    with pytest.raises(coverwalk.InputError, match="approximate solution"):
        coverwalk.solve(sphere_graph, mode="exact", incumbent=exact)


def test_a_graph_path_or_an_instance_file(tmp_path, sphere_file):
    from_path = coverwalk.solve(str(sphere_file), mode="approx")
    assert from_path.status == "optimal"
    instance = tmp_path / "square.txt"
    instance.write_text(
        "coverwalk-instance 1\nnodes 3\ndepot 0\ntargets 2\narcs 4\n"
        "0 1 2 1 0\n1 0 2 0\n0 2 5 1 1\n2 0 5 0\n")
    s = coverwalk.solve(instance, mode="exact")
    assert s.status == "optimal" and s.cost == 14.0


@pytest.mark.parametrize("kwargs,flag", [
    ({"lp": "cplex"}, ["--lp", "cplex"]),
    ({"time_limit": 0}, ["--time-limit", "0"]),
    ({"gap": 1.5}, ["--gap", "1.5"]),
])
def test_bad_options_give_the_cli_messages(sphere_graph, sphere_file,
                                           tmp_path, kwargs, flag):
    with pytest.raises(coverwalk.InputError) as error:
        coverwalk.solve(sphere_graph, **kwargs)
    assert str(error.value) == cli_error("solve", sphere_file, "--out",
                                         tmp_path, *flag)


def test_solver_options_are_checked_like_set(sphere_graph, sphere_file,
                                             tmp_path):
    with pytest.raises(coverwalk.InputError) as error:
        coverwalk.solve(sphere_graph, parity_cutz=False)
    assert str(error.value) == cli_error("solve", sphere_file, "--out",
                                         tmp_path, "--set",
                                         "solver.parity_cutz=false")
    s = coverwalk.solve(sphere_graph, parity_cuts=False, cgl_cuts=False)
    assert s.status == "optimal"


def test_a_bad_mode_is_refused(sphere_graph):
    with pytest.raises(coverwalk.InputError, match="accepted: exact, approx"):
        coverwalk.solve(sphere_graph, mode="best")


def test_verify_passes_the_solved_walk(sphere_problem, sphere_graph):
    s = coverwalk.solve(sphere_graph, mode="exact")
    report = coverwalk.verify(sphere_problem, sphere_graph, s)
    assert report.verified and report.status == "verified"
    assert report.covered_targets == report.observable_targets == 482
    assert report.collision_arcs == 0 and report.problems == []
    assert report.length == pytest.approx(s.cost, rel=1e-9)
    assert "verified" in report.report()


def test_verify_finds_a_broken_walk(sphere_problem, sphere_graph):
    s = coverwalk.solve(sphere_graph, mode="exact")
    broken = np.delete(s.walk, len(s.walk) // 2)
    report = coverwalk.verify(sphere_problem, sphere_graph, broken)
    assert not report.verified
    assert report.breaks >= 1 and report.num_problems >= 1
    bad_ids = np.array([0, sphere_graph.num_arcs + 5], dtype=np.int32)
    report = coverwalk.verify(sphere_problem, sphere_graph, bad_ids)
    assert not report.verified and report.invalid_arc_ids == 1


def test_verify_refuses_a_graph_of_another_problem(sphere_problem):
    graph = coverwalk.CoverageGraph.random_geometric(1, nodes=20, targets=30,
                                                     neighbours=4)
    with pytest.raises(coverwalk.InputError, match="num_targets"):
        coverwalk.verify(sphere_problem, graph, np.array([], dtype=np.int32))
