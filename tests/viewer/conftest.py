"""Fixtures of the viewer's browser tests: plan folders written by the CLI
(`coverwalk plan ... --no-figures --view`) and a headless Chromium
(cdp.Browser). Without Chromium the whole suite exits 77, which CTest
reports as skipped (tests/viewer/CMakeLists.txt)."""

import os
import pathlib
import subprocess

import pytest

import cdp

SOURCE_DIR = pathlib.Path(os.environ.get(
    "COVERWALK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("COVERWALK_BINARY", "coverwalk")


def pytest_sessionstart(session):
    if cdp.find_chromium() is None:
        pytest.exit("no chromium on PATH: the viewer's browser tests need "
                    "Debian's chromium (experiments/scripts/install_deps.sh "
                    "installs it); skipped", returncode=77)


def run_cli(*args):
    result = subprocess.run([CLI, *map(str, args)], capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr
    return result


def plan(tmp_path_factory, name, *extra):
    out = tmp_path_factory.mktemp(name) / "plan"
    run_cli("plan", SOURCE_DIR / "configs" / f"{name}.yaml", "--out", out,
            "--no-figures", "--view", "--quiet", *extra)
    return out


@pytest.fixture(scope="session")
def sphere_plan(tmp_path_factory):
    return plan(tmp_path_factory, "sphere")


@pytest.fixture(scope="session")
def stern_plan(tmp_path_factory):
    # The exact mode is cut to 5 s: the walk is what the viewer shows.
    return plan(tmp_path_factory, "ship_stern", "--set",
                "solver.time_limit=5")


@pytest.fixture
def browser():
    with cdp.Browser(width=1280, height=800) as b:
        yield b


def open_viewer(browser, path):
    browser.open(pathlib.Path(path).resolve().as_uri())
    browser.wait_until("window.coverwalkViewer && window.coverwalkViewer.ready",
                       timeout=60)
    return browser
