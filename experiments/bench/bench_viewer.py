#!/usr/bin/env python3
"""Viewer load time and frame rates in headless Chromium (software WebGL),
for BENCHMARKS.md "Viewer":

    PYTHONPATH=build python3 experiments/bench/bench_viewer.py PLAN_DIR ...

For each plan folder's viewer.html (a fresh browser each): the page size,
the time from navigation to the first frame drawn (performance.now() at the
viewer's ready flag), and the frames per second while the camera orbits for
5 s (requestAnimationFrame callbacks counted by the page), first with the
page's interactive resolution (0.6 of the pixel ratio while moving), then at
full resolution; the baseline in the same browser is the same page with
every layer hidden, so the ratio "plan fps / empty fps" is what the plan's
geometry costs on this machine at this moment.
"""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] /
                       "tests" / "viewer"))
import cdp  # noqa: E402

V = "window.coverwalkViewer"


def measure(path, seconds=5.0):
    with cdp.Browser(width=1280, height=800) as b:
        b.open(pathlib.Path(path).resolve().as_uri(), timeout=120)
        b.wait_until(f"{V} && {V}.ready", timeout=120)
        ready_ms = b.evaluate(f"{V}.readyMs")
        ms = int(seconds * 1000)
        interactive = b.evaluate(f"{V}.measureFps({ms})", timeout=120)
        full = b.evaluate(f"{V}.measureFps({ms}, true)", timeout=120)
        for layer in ("mesh", "obstacles", "nodes", "walk", "fan"):
            b.evaluate(f"{V}.setVisible('{layer}', false)")
        empty = b.evaluate(f"{V}.measureFps({ms}, true)", timeout=120)
        c = b.evaluate(f"{V}.counts()")
        assert b.errors == [], b.errors
    return ready_ms, interactive, full, empty, c


def main(argv):
    print("| plan | page | triangles | nodes | ready | fps orbit "
          "(interactive) | fps orbit (full res) | fps empty | full / empty |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for d in argv:
        page = pathlib.Path(d) / "viewer.html"
        ready, interactive, full, empty, c = measure(page)
        tris = c["inspectedTriangles"] + c["obstacleTriangles"]
        print(f"| {pathlib.Path(d).name} | {page.stat().st_size / 1e6:.1f} MB"
              f" | {tris:,} | {c['nodes']:,} | {ready / 1000:.2f} s"
              f" | {interactive:.1f} | {full:.1f} | {empty:.1f}"
              f" | {full / empty:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
