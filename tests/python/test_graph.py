"""coverwalk.InspectionProblem, build_graph and CoverageGraph: numpy shapes
and dtypes, the .cwg round trip, equality with `coverwalk build-graph` for
the same seed, graphs from arrays."""

import numpy as np
import pytest

import coverwalk
from conftest import SPHERE, run_cli


def test_problem_arrays_have_the_documented_shapes(sphere_problem):
    p = sphere_problem
    n = p.num_nodes
    assert n == 482  # 24 segments x 20 rings + 2 poles (configs/sphere.yaml)
    assert p.nodes.shape == (n, 3) and p.nodes.dtype == np.float64
    assert p.normals.shape == (n, 3) and p.normals.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(p.normals, axis=1), 1.0,
                               atol=1e-12)
    assert p.node_triangles.shape == (n,) and p.node_triangles.dtype == np.int32
    t = p.triangles.shape[0]
    assert p.triangles.shape == (t, 3) and p.triangles.dtype == np.int32
    assert p.vertices.shape[1] == 3
    assert p.triangles.max() < p.vertices.shape[0]
    assert p.inspected.shape == (t,) and p.inspected.dtype == np.bool_
    assert p.inspected.sum() == p.inspected_triangles
    assert p.triangle_parts.shape == (t,)
    assert p.part_names == ["sphere"]
    assert p.start.shape == (4,)
    box = p.cspace
    assert np.all(box["min"] <= p.start[:3]) and np.all(p.start[:3] <= box["max"])


def test_sphere_nodes_lie_on_the_sphere(sphere_problem):
    # configs/sphere.yaml: radius 5 about the origin; nodes are the mesh
    # vertices (spacing 0), the normals point outward.
    r = np.linalg.norm(sphere_problem.nodes, axis=1)
    np.testing.assert_allclose(r, 5.0, rtol=1e-12)
    radial = sphere_problem.nodes / r[:, None]
    assert np.all(np.sum(radial * sphere_problem.normals, axis=1) > 0.9)


def test_graph_arrays_are_consistent_csr(sphere_graph):
    g = sphere_graph
    m, a = g.num_nodes, g.num_arcs
    assert g.nodes.shape == (m, 4) and g.nodes.dtype == np.float64
    for name, dtype in [("tail", np.int32), ("head", np.int32),
                        ("cost", np.float64), ("yaw", np.float64)]:
        column = getattr(g, name)
        assert column.shape == (a,) and column.dtype == dtype, name
    offsets, ids = g.observation_offsets, g.observation_ids
    assert offsets.dtype == np.int64 and offsets.shape == (a + 1,)
    assert ids.dtype == np.int32 and offsets[0] == 0 and offsets[-1] == len(ids)
    for arc in (0, a // 2, a - 1):
        np.testing.assert_array_equal(g.observations(arc),
                                      ids[offsets[arc]:offsets[arc + 1]])
    # Arc costs are the Euclidean lengths of the moves.
    p = g.nodes[:, :3]
    np.testing.assert_allclose(g.cost, np.linalg.norm(p[g.head] - p[g.tail],
                                                      axis=1), rtol=1e-12)
    with pytest.raises(IndexError):
        g.observations(a)


def test_roadmap_report_says_complete(sphere_graph):
    r = sphere_graph.roadmap
    assert r["status"] == "complete"
    assert r["coverage"] == 1.0
    assert r["trace"][-1]["coverage"] == 1.0
    assert sphere_graph.unobservable == []


def test_build_graph_equals_the_cli_for_the_same_seed(tmp_path, sphere_problem):
    cli_file = tmp_path / "cli.cwg"
    run_cli("build-graph", SPHERE, "--out", cli_file, "--seed", 3, "--quiet")
    cli = coverwalk.CoverageGraph.load(cli_file)
    py = coverwalk.build_graph(sphere_problem, seed=3)
    for name in ("nodes", "tail", "head", "cost", "yaw",
                 "observation_offsets", "observation_ids"):
        np.testing.assert_array_equal(getattr(py, name), getattr(cli, name),
                                      err_msg=name)
    assert py.depot == cli.depot and py.num_targets == cli.num_targets
    assert py.metadata == cli.metadata
    py_file = tmp_path / "py.cwg"
    py.save(py_file)
    assert py_file.read_bytes() == cli_file.read_bytes()


def test_seeds_give_different_roadmaps(sphere_problem, sphere_graph):
    other = coverwalk.build_graph(sphere_problem, seed=2)
    assert other.nodes.shape != sphere_graph.nodes.shape or \
        not np.array_equal(other.nodes, sphere_graph.nodes)


def test_save_and_load_round_trip(tmp_path, sphere_graph):
    path = tmp_path / "g.cwg"
    sphere_graph.save(str(path))
    back = coverwalk.CoverageGraph.load(path)
    for name in ("nodes", "cost", "observation_ids"):
        np.testing.assert_array_equal(getattr(back, name),
                                      getattr(sphere_graph, name))
    assert back.roadmap is None  # a loaded graph has no build report


def test_a_corrupt_graph_file_is_an_input_error_naming_it(tmp_path):
    path = tmp_path / "bad.cwg"
    path.write_bytes(b"CWGRAPH\0garbage")
    with pytest.raises(coverwalk.InputError, match="bad.cwg"):
        coverwalk.CoverageGraph.load(path)


def test_progress_is_called_after_every_batch(sphere_problem):
    points = []
    graph = coverwalk.build_graph(sphere_problem, progress=points.append)
    assert len(points) == len(graph.roadmap["trace"]) > 0
    coverage = [p["coverage"] for p in points]
    assert coverage == sorted(coverage) and coverage[-1] == 1.0
    assert points[-1]["nodes"] == graph.num_nodes


def test_an_exception_in_progress_stops_the_build_and_propagates(sphere_problem):
    calls = []

    def fail(point):
        calls.append(point)
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        coverwalk.build_graph(sphere_problem, progress=fail)
    assert len(calls) == 1


def test_bad_threads_are_refused(sphere_problem):
    with pytest.raises(coverwalk.InputError, match="threads"):
        coverwalk.build_graph(sphere_problem, threads=-1)


def square():
    """A 4-cycle 0 -> 1 -> 2 -> 3 -> 0 (cost 1 each) with the reverse arcs
    (cost 3 each); targets 0..3, target k seen by the forward arc k and the
    reverse arc into node k."""
    tail = [0, 1, 2, 3, 1, 2, 3, 0]
    head = [1, 2, 3, 0, 0, 1, 2, 3]
    cost = [1, 1, 1, 1, 3, 3, 3, 3]
    sets = [[0], [1], [2], [3], [0], [1], [2], [3]]
    offsets = np.cumsum([0] + [len(s) for s in sets])
    ids = np.concatenate(sets)
    return tail, head, cost, offsets, ids


def test_from_arrays_solves_to_the_known_optimum():
    graph = coverwalk.CoverageGraph.from_arrays(*square())
    assert (graph.num_nodes, graph.num_arcs, graph.num_targets) == (4, 8, 4)
    exact = coverwalk.solve(graph, mode="exact")
    assert exact.status == "optimal"
    assert exact.cost == 4.0 and exact.bound == 4.0
    np.testing.assert_array_equal(exact.walk, [0, 1, 2, 3])


def test_from_arrays_refuses_a_negative_cost_naming_the_arc():
    tail, head, cost, offsets, ids = square()
    cost[5] = -2.0
    with pytest.raises(coverwalk.InputError, match="arc 5"):
        coverwalk.CoverageGraph.from_arrays(tail, head, cost, offsets, ids)


def test_from_arrays_refuses_mismatched_columns():
    tail, head, cost, offsets, ids = square()
    with pytest.raises(coverwalk.InputError, match="one entry per arc"):
        coverwalk.CoverageGraph.from_arrays(tail, head[:-1], cost, offsets, ids)


def test_random_geometric_matches_its_size():
    g = coverwalk.CoverageGraph.random_geometric(1, nodes=60, targets=100,
                                                 neighbours=5)
    assert g.num_nodes == 60 and g.num_targets == 100
    assert g.num_arcs > 0
