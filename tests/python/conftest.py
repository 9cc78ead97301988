"""Shared fixtures of the Python module's tests (run by ctest: see
tests/python/CMakeLists.txt, which puts the build tree's package on
PYTHONPATH and names the CLI binary and the source folder)."""

import os
import pathlib
import subprocess

import pytest

import coverwalk

SOURCE_DIR = pathlib.Path(os.environ.get(
    "COVERWALK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("COVERWALK_BINARY", "coverwalk")
SPHERE = SOURCE_DIR / "configs" / "sphere.yaml"
CUBE_STL = SOURCE_DIR / "tests" / "data" / "cube_ascii.stl"


def run_cli(*args, check=True):
    """The coverwalk command line; returns the CompletedProcess."""
    result = subprocess.run([CLI, *map(str, args)], capture_output=True,
                            text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"coverwalk {' '.join(map(str, args))} exited "
                             f"{result.returncode}:\n{result.stderr}")
    return result


def cli_error(*args):
    """The message of a command line that fails with bad input (exit 2),
    without its "error: " prefix."""
    result = run_cli(*args, check=False)
    assert result.returncode == 2, result.stderr
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("error: "), line
    return line[len("error: "):]


@pytest.fixture(scope="session")
def sphere_config():
    return coverwalk.Config.load(SPHERE)


@pytest.fixture(scope="session")
def sphere_problem(sphere_config):
    return coverwalk.InspectionProblem(sphere_config)


@pytest.fixture(scope="session")
def sphere_graph(sphere_problem):
    return coverwalk.build_graph(sphere_problem, seed=1)
