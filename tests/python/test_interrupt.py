"""Ctrl-C during a long call: the search stops at its next safe point and
coverwalk.Interrupted (a KeyboardInterrupt) carries the best walk so far."""

import os
import signal
import threading
import time

import pytest

import coverwalk


def sigint_after(seconds):
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


@pytest.fixture(scope="module")
def slow_graph():
    # The instance of the C++ stop test (restricted_search_test.cc): the
    # exact mode needs ~30 s to prove it on this class of machine.
    return coverwalk.CoverageGraph.random_geometric(
        5, nodes=400, targets=2000, neighbours=8, size_z=15.0)


def test_sigint_stops_the_exact_solve_with_its_walk(slow_graph):
    timer = sigint_after(3.0)
    start = time.monotonic()
    try:
        with pytest.raises(coverwalk.Interrupted) as stopped:
            coverwalk.solve(slow_graph, mode="exact", time_limit=600,
                            ip1_stage_node_limit=1)
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert elapsed < 120.0  # stopped, not run to its 600 s limit
    result = stopped.value.result
    assert isinstance(stopped.value, KeyboardInterrupt)
    assert result.summary["search"]["status"] == "interrupted"
    assert result.has_walk and result.status == "feasible"
    assert result.bound < result.cost and 0.0 < result.gap < 1.0
    assert len(result.walk) > 0


def test_after_an_interrupt_the_next_call_runs_normally(slow_graph):
    timer = sigint_after(1.0)
    try:
        with pytest.raises(KeyboardInterrupt):
            coverwalk.solve(slow_graph, mode="approx", time_limit=600)
    finally:
        timer.cancel()
    square = coverwalk.CoverageGraph.from_arrays(
        [0, 1], [1, 0], [1.0, 1.0], [0, 1, 1], [0])
    s = coverwalk.solve(square, mode="exact")
    assert s.status == "optimal" and s.cost == 2.0


def test_sigint_during_plan_keeps_the_verified_walk_and_its_folder(tmp_path):
    # The ship stern is not solved within seconds (README: Status): the
    # stop comes in the approximate mode's IP (1) or in the exact search;
    # the stages after the one it stops are skipped.
    from conftest import SOURCE_DIR
    out = tmp_path / "stern"
    timer = sigint_after(4.0)
    try:
        with pytest.raises(coverwalk.Interrupted) as stopped:
            coverwalk.plan(SOURCE_DIR / "configs" / "ship_stern.yaml",
                           out=out, **{"solver.time_limit": 300})
    finally:
        timer.cancel()
    result = stopped.value.result
    assert result.summary["status"] == "interrupted"
    assert result.summary["stopped_by"] == "SIGINT"
    ran = [s for s in (result.approx, result.exact) if s is not None]
    assert ran and all(s.has_walk and s.verification.verified for s in ran)
    assert result.summary["approx"]["status"] == result.approx.status
    assert (out / "summary.json").is_file() and (out / "walk.csv").is_file()
