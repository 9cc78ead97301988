"""`cmake --install` puts the package where the prefix's Python finds it,
and the installed copy works on its own (no build tree on PYTHONPATH)."""

import os
import subprocess
import sys
import sysconfig

import pytest


def test_installed_package_imports_and_solves(tmp_path):
    cmake = os.environ.get("COVERWALK_CMAKE_COMMAND")
    build = os.environ.get("COVERWALK_BUILD_DIR")
    if not cmake or not build:
        pytest.skip("COVERWALK_CMAKE_COMMAND / COVERWALK_BUILD_DIR not set "
                    "(run through ctest)")
    prefix = tmp_path / "prefix"
    install = subprocess.run([cmake, "--install", build, "--prefix",
                              str(prefix)], capture_output=True, text=True)
    assert install.returncode == 0, install.stderr
    version = sysconfig.get_python_version()
    site = prefix / "lib" / f"python{version}" / "dist-packages"
    assert (site / "coverwalk" / "__init__.py").is_file()
    code = ("import coverwalk, sys; "
            "g = coverwalk.CoverageGraph.from_arrays([0, 1], [1, 0], "
            "[1.5, 2.5], [0, 1, 1], [0]); "
            "s = coverwalk.solve(g); "
            "print(coverwalk.__file__); print(s.status, s.cost)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    run = subprocess.run([sys.executable, "-c", code], capture_output=True,
                         text=True, env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    where, verdict = run.stdout.splitlines()
    assert where.startswith(str(site))
    assert verdict == "optimal 4.0"
