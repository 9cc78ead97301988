"""The plan viewer (viewer.html) in a real browser: headless Chromium loads
it from disk, and the tests read back what the page drew."""

import csv
import io
import json
import shutil

import numpy as np
import pytest
from PIL import Image

import coverwalk
from conftest import open_viewer, run_cli

V = "window.coverwalkViewer"
ORANGE = np.array([255, 127, 14])  # subtour legs (viewer.js)


def counts(browser):
    return browser.evaluate(f"{V}.counts()")


def next_frame(browser):
    browser.evaluate("new Promise(r => requestAnimationFrame(() => "
                     "requestAnimationFrame(r)))")


def summary(plan):
    return json.loads((plan / "summary.json").read_text())


def obj_triangles(plan):
    counts = {"inspected": 0, "obstacle": 0}
    group = "inspected"
    for line in (plan / "mesh.obj").read_text().splitlines():
        if line.startswith("g "):
            group = line[2:].strip()
        elif line.startswith("f "):
            counts[group] += 1
    return counts


def walk_rows(plan, mode):
    with open(plan / f"walk_{mode}.csv", newline="") as f:
        return list(csv.DictReader(f))


def orange_pixels(png):
    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    close = np.abs(image - ORANGE).sum(axis=2) < 60
    return int(close.sum()), image


@pytest.mark.parametrize("name", ["sphere_plan", "stern_plan"])
def test_the_page_draws_the_plan_without_errors(request, browser, name):
    plan = request.getfixturevalue(name)
    open_viewer(browser, plan / "viewer.html")
    c = counts(browser)
    s = summary(plan)
    tris = obj_triangles(plan)
    assert c["inspectedTriangles"] == tris["inspected"]
    assert c["obstacleTriangles"] == tris["obstacle"]
    assert c["nodes"] == s["structure"]["nodes"]
    assert c["unobservable"] == len(s["roadmap"]["unobservable"])
    assert c["roadmapEdges"] == s["roadmap"]["graph_edges"]
    assert c["walk"] == "exact"
    assert c["walkVertices"] == s["exact"]["steps_in_path"] + 1
    drawn = dict(c["drawn"])
    del drawn["obstacles"]  # drawn (if empty) whether or not the plan has any
    assert drawn == {"mesh": True, "nodes": True, "roadmap": False,
                     "walk": True, "fan": True}
    assert browser.evaluate(f"{V}.errors") == []
    assert browser.errors == []


def test_toggles_change_what_is_drawn(browser, stern_plan):
    open_viewer(browser, stern_plan / "viewer.html")
    next_frame(browser)
    before = counts(browser)
    browser.evaluate(f"{V}.toggle('mesh')")
    browser.evaluate(f"{V}.toggle('obstacles')")
    next_frame(browser)
    after = counts(browser)
    assert not after["drawn"]["mesh"] and not after["drawn"]["obstacles"]
    assert after["renderedTriangles"] < before["renderedTriangles"]
    browser.evaluate(f"{V}.toggle('roadmap')")
    next_frame(browser)
    with_roadmap = counts(browser)
    assert with_roadmap["drawn"]["roadmap"]
    assert with_roadmap["renderedLines"] > after["renderedLines"]
    # The checkbox follows, and clicking it toggles back.
    assert browser.evaluate("document.getElementById('show-roadmap').checked")
    browser.evaluate("document.getElementById('show-roadmap').click()")
    assert not counts(browser)["drawn"]["roadmap"]


def test_keyboard_shortcuts(browser, sphere_plan):
    open_viewer(browser, sphere_plan / "viewer.html")
    for key, layer in [("m", "mesh"), ("n", "nodes"), ("w", "walk")]:
        for kind in ("keyDown", "keyUp"):
            browser.call("Input.dispatchKeyEvent",
                         {"type": kind, "key": key, "text": key})
        assert not counts(browser)["drawn"][layer], key
    browser.call("Input.dispatchKeyEvent", {"type": "keyDown",
                                            "key": "ArrowRight"})
    assert counts(browser)["step"] == 1


def test_the_slider_moves_the_vehicle_and_lights_what_it_observes(
        browser, stern_plan):
    open_viewer(browser, stern_plan / "viewer.html")
    graph = coverwalk.CoverageGraph.load(stern_plan / "graph.cwg")
    rows = walk_rows(stern_plan, "exact")
    for k in (1, len(rows) // 2, len(rows) - 1):
        # As a user drags it: the slider's value, then its input event.
        browser.evaluate(f"(() => {{ const s = document.getElementById('slider');"
                         f" s.value = '{k}'; s.dispatchEvent(new Event('input'));"
                         f" }})()")
        c = counts(browser)
        assert c["step"] == k
        row = rows[k]
        expected = [float(row["x"]), float(row["y"]), float(row["z"])]
        np.testing.assert_allclose(c["vehicle"], expected, rtol=1e-5, atol=1e-4)
        assert c["litNodes"] == len(graph.observations(int(row["arc"])))
    browser.evaluate(f"{V}.setStep(0)")
    assert counts(browser)["litNodes"] == 0


def test_play_advances_along_the_walk(browser, sphere_plan):
    open_viewer(browser, sphere_plan / "viewer.html")
    browser.evaluate(f"{V}.play()")
    browser.wait_until(f"{V}.counts().step >= 3", timeout=30)
    browser.evaluate(f"{V}.pause()")
    assert counts(browser)["step"] >= 3


def test_the_approximate_walk_has_connecting_legs(browser, stern_plan):
    open_viewer(browser, stern_plan / "viewer.html")
    browser.evaluate(f"{V}.selectWalk('approx')")
    c = counts(browser)
    s = summary(stern_plan)["approx"]
    assert c["walk"] == "approx"
    assert c["walkVertices"] == s["steps_in_path"] + 1
    assert c["subtourLegs"] == s["steps_in_subtours"]
    assert c["connectingLegs"] == s["steps_in_path"] - s["steps_in_subtours"]
    assert c["connectingLegs"] > 0  # its subtours are joined by Algorithm 5


def test_the_screenshot_shows_the_walk_in_its_colour(browser, stern_plan):
    open_viewer(browser, stern_plan / "viewer.html")
    browser.evaluate(f"{V}.setVisible('fan', false)")
    # The legend's own orange swatch is not the walk.
    browser.evaluate("document.getElementById('legend').style.display = 'none'")
    next_frame(browser)
    shown, image = orange_pixels(browser.screenshot())
    assert image.std() > 10  # not blank
    assert shown > 200
    browser.evaluate(f"{V}.setVisible('walk', false)")
    next_frame(browser)
    hidden, _ = orange_pixels(browser.screenshot())
    assert hidden == 0


def test_a_copy_of_the_page_alone_loads_with_no_other_request(
        browser, tmp_path, stern_plan):
    copy = tmp_path / "elsewhere" / "viewer.html"
    copy.parent.mkdir()
    shutil.copy(stern_plan / "viewer.html", copy)
    browser.open("about:blank")
    browser.call("Network.enable")
    browser.call("Page.navigate", {"url": copy.resolve().as_uri()})
    browser.wait_for_event("Page.loadEventFired")
    browser.wait_until(f"{V} && {V}.ready")
    requests = [e["params"]["request"]["url"] for e in browser._events
                if e.get("method") == "Network.requestWillBeSent"]
    assert requests == [copy.resolve().as_uri()]
    assert browser.errors == []


def test_the_ship_stern_page_is_small(stern_plan):
    assert (stern_plan / "viewer.html").stat().st_size < 10 * 1024 * 1024


def test_a_sweep_index_links_every_cell_viewer(browser, tmp_path):
    from conftest import SOURCE_DIR
    sweep = SOURCE_DIR / "tests" / "data" / "json_reference" / "tiny_sweep.yaml"
    out = tmp_path / "sweep"
    run_cli("sweep", sweep, "--out", out, "--jobs", "1", "--quiet")
    result = run_cli("view", out)
    assert "2 cell viewers of 2 cells" in result.stdout
    browser.open((out / "index.html").resolve().as_uri())
    links = browser.evaluate(
        "Array.from(document.querySelectorAll('a')).map(a => a.getAttribute('href'))"
        ".filter(h => h.endsWith('viewer.html'))")
    assert links == ["cells/000/viewer.html", "cells/001/viewer.html"]
    rows = browser.evaluate("document.querySelectorAll('tr').length")
    assert rows == 3
    assert "planner.k=10" in browser.evaluate("document.body.textContent")
    open_viewer(browser, out / links[1])
    assert counts(browser)["walkVertices"] > 1
    assert browser.errors == []
