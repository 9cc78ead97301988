"""experiments/bench/iris_to_instance.py: an IRIS graph-inspection instance
(X_vertex, X_edge) as a coverwalk instance, on a hand-made triangle whose
optima are worked out by hand, and its errors naming the file and line."""

import subprocess
import sys

import pytest

import coverwalk
from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "experiments" / "bench" / "iris_to_instance.py"

# Vertex 0 sees POI 5, vertex 1 nothing, vertex 2 POI 7. Edges 0-1 and 1-2
# cost 1; 0-2 costs 1 but failed its collision check (valid = 0). With
# every edge the optimum is 0-2-0 = 2; without the invalid one 0-1-2-1-0 = 4.
VERTEX = "0 1.5 2.5 5 \n1 1.0 1.0 \n2 0.5 0.5 7 \n"
EDGE = "0 1 1 1 0 0 1 \n1 2 0 1 0 0 1 \n0 2 0 0 0 0 1 \n"


def convert(tmp_path, *flags, vertex=VERTEX, edge=EDGE):
    (tmp_path / "tri_vertex").write_text(vertex)
    (tmp_path / "tri_edge").write_text(edge)
    out = tmp_path / "tri.txt"
    result = subprocess.run(
        [sys.executable, SCRIPT, *flags, tmp_path / "tri", out],
        capture_output=True, text=True)
    return result, out


@pytest.mark.parametrize("flags,arcs,optimum",
                         [((), 6, 2.0), (("--valid-only",), 4, 4.0)])
def test_the_triangles_optimum(tmp_path, flags, arcs, optimum):
    result, out = convert(tmp_path, *flags)
    assert result.returncode == 0, result.stderr
    graph = coverwalk.CoverageGraph.load(out)
    assert graph.num_arcs == arcs
    assert graph.num_targets == 2  # POIs 5 and 7, renumbered 0 and 1
    assert graph.depot == 0
    solution = coverwalk.solve(graph, mode="exact")
    assert solution.status == "optimal"
    assert solution.cost == optimum


def test_a_vertex_out_of_range_names_the_edge_line(tmp_path):
    result, _ = convert(tmp_path, edge=EDGE.replace("1 2 0 1", "1 9 0 1"))
    assert result.returncode == 2
    assert "tri_edge, line 2: vertex 9 out of range [0, 3)" in result.stderr


def test_a_missing_file_is_named(tmp_path):
    result = subprocess.run(
        [sys.executable, SCRIPT, tmp_path / "none", tmp_path / "o.txt"],
        capture_output=True, text=True)
    assert result.returncode == 2
    assert "none_vertex: cannot read" in result.stderr
