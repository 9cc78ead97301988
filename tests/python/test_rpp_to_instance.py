"""experiments/bench/rpp_to_instance.py: the literature's rural postman
formats written as coverwalk instances (hand-made files with optima worked
out by hand), and its errors naming the file and the line."""

import subprocess
import sys

import pytest

import coverwalk
from conftest import SOURCE_DIR

SCRIPT = SOURCE_DIR / "experiments" / "bench" / "rpp_to_instance.py"

# A square 1-2-3-4 with the diagonal 1-3: edges 1-2 and 3-4 required. The
# optimal closed walk is the square, 3 + 1 + 2 + 1 = 7 (the diagonal costs
# 10).
UNDIRECTED = """number of vertices :  4
number of required edges  2
1 2 3 0
3 4 2 0
number of non required edges  3
2 3 1 0
4 1 1 0
1 3 10 0
"""

# Arcs 1->2 (required), 2->3, 3->1, 2->1: the optimum is 1->2->3->1 = 7,
# not 1->2->1 = 15. Campos's files carry commas, stray spaces and a DOS
# end-of-file byte.
DIRECTED = "  3\n  2\n  4\n  1\n  1\n1 ,2 ,5 ,1\n2,3, 1,0\n3 ,1 ,1 ,0\n2 ,1 ,10 ,0\n\x1a"


def convert(tmp_path, text, fmt="auto"):
    source = tmp_path / "instance"
    source.write_bytes(text.encode())
    out = tmp_path / "instance.txt"
    result = subprocess.run(
        [sys.executable, SCRIPT, "--format", fmt, source, out],
        capture_output=True, text=True)
    return result, out


@pytest.mark.parametrize("fmt", ["auto", "undirected"])
def test_undirected_edges_become_two_arcs_and_one_target(tmp_path, fmt):
    result, out = convert(tmp_path, UNDIRECTED, fmt)
    assert result.returncode == 0, result.stderr
    graph = coverwalk.CoverageGraph.load(out)
    assert graph.num_arcs == 10
    assert graph.num_targets == 2
    assert graph.depot == 0
    solution = coverwalk.solve(graph, mode="exact")
    assert solution.status == "optimal"
    assert solution.cost == 7


@pytest.mark.parametrize("fmt", ["auto", "directed"])
def test_directed_arcs_stay_one_way(tmp_path, fmt):
    result, out = convert(tmp_path, DIRECTED, fmt)
    assert result.returncode == 0, result.stderr
    graph = coverwalk.CoverageGraph.load(out)
    assert graph.num_arcs == 4
    assert graph.num_targets == 1
    solution = coverwalk.solve(graph, mode="exact")
    assert solution.status == "optimal"
    assert solution.cost == 7


def test_a_malformed_edge_names_the_file_and_line(tmp_path):
    result, _ = convert(tmp_path, UNDIRECTED.replace("3 4 2 0", "3 x 2 0"))
    assert result.returncode == 2
    assert f"{tmp_path / 'instance'}, line 4: expected 3 integers" in \
        result.stderr


def test_a_vertex_out_of_range_is_named(tmp_path):
    result, _ = convert(tmp_path, DIRECTED.replace("2 ,1 ,10", "2 ,9 ,10"))
    assert result.returncode == 2
    assert "line 9: vertex 9 out of range [1, 3]" in result.stderr
