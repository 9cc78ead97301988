"""experiments/notebooks/mesh_to_figure.py runs from start to end: a mesh
to a verified exact walk and its figure."""

import subprocess
import sys

from conftest import SOURCE_DIR


def test_the_example_session_runs_and_draws_its_figure(tmp_path):
    script = SOURCE_DIR / "experiments" / "notebooks" / "mesh_to_figure.py"
    result = subprocess.run(
        [sys.executable, str(script), "--out", str(tmp_path),
         "--time-limit", "10"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    verdicts = [l for l in lines if l.startswith(("approx", "exact"))]
    assert len(verdicts) == 2
    assert all("verified True" in l for l in verdicts), verdicts
    png = tmp_path / "walk.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
