#!/usr/bin/env python3
"""Draws the figures of a coverwalk result folder.

    plot_results.py DIR [--out FIGDIR] [--summary FILE]

DIR is the output folder of `coverwalk plan` (file names and columns: the
plan contract) or of a sweep (results.csv). The figures go to FIGDIR
(default DIR/figures); the summary is read from FILE (default
DIR/summary.json: `plan` passes its draft, summary.json being written after
the figures):

  structure.png   structure_nodes.csv: the structure nodes, unobservable ones
                  highlighted, equal axis scaling;
  roadmap.png     roadmap_nodes.csv + roadmap_edges.csv (paper, Fig. 4), the
                  structure nodes faint;
  walk.png        walk_approx.csv / walk_exact.csv (or walk.csv), arcs
                  coloured by walk_arcs.csv kind, subtour vs connecting
                  (paper, Fig. 5); approximate and exact side by side;
  coverage.png    coverage.csv: covered fraction against roadmap time, with
                  the 95% and 100% times marked;
  sweep_<p>.png   results.csv: cost and time against each swept parameter p,
                  exact vs approximate, median over seeds with min-max bars
                  (the two modes' bars set apart sideways); failed and
                  missing cells are left out and named on the figure and on
                  stderr.

The obstacle triangles of mesh.obj (group `obstacle`) are drawn, muted grey,
in structure.png, roadmap.png and walk.png; the inspected structure is shown
by its nodes.

Each figure drawn gets one line on stdout saying what it shows, e.g.
"structure.png: 482 structure nodes (0 unobservable), 12 obstacle
triangles" or "sweep_k.png: 3 values of k, 8 of 9 cells (left out: 004
failed)"; then a line listing the files written. A figure whose files are
missing is skipped with a note on stderr. Exit
codes: 0 figures drawn (possibly some skipped); 2 bad input (DIR missing, no
recognisable file, a file that is not in the expected format: the figures
that could be drawn still are); 1 unexpected failure (e.g. no matplotlib).
The PNGs are deterministic: same data, same bytes (no timestamp or software
version in the metadata), and each is written atomically.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2

DPI = 120
# Agg writes "Software: matplotlib version..." unless told not to; no
# timestamp is written for PNG. Together: byte-identical re-runs.
PNG_METADATA = {"Software": None}

STRUCTURE_COLOUR = "#4c72b0"
UNOBSERVABLE_COLOUR = "#d62728"
SUBTOUR_COLOUR = "#1f77b4"
CONNECTING_COLOUR = "#ff7f0e"
OBSTACLE_FACE = "0.62"
OBSTACLE_EDGE = "0.45"
MODE_COLOURS = {"approx": "#ff7f0e", "exact": "#1f77b4"}
# Sideways offset of each mode's error bars [points], so that the approximate
# and exact bars at one x stay apart.
MODE_OFFSETS_PT = {"approx": -4.0, "exact": 4.0}
MODE_LABELS = {"approx": "approximate", "exact": "exact",
               "total": "total (plan run)"}

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    from matplotlib.transforms import ScaledTranslation
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    import numpy as np
except ImportError as e:  # pragma: no cover - environment problem
    sys.stderr.write(
        "error: python3-matplotlib is not installed: "
        "apt-get install python3-matplotlib (%s)\n" % e)
    sys.exit(EXIT_FAILURE)


class InputProblem(Exception):
    """A file that exists but is not in the expected format."""


def note(message):
    sys.stderr.write("note: %s\n" % message)


# ---------------------------------------------------------------- reading


def read_table(path, required, numeric=None):
    """Reads a CSV with a header into a dict column -> list of values.

    `required` columns must be in the header (others are ignored); the ones
    in `numeric` (default: all required ones) are parsed as floats, with
    empty / "null" / "nan" becoming NaN. Raises InputProblem naming the
    file, the line and the column.
    """
    numeric = required if numeric is None else numeric
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = None
        rows = []
        for line_number, row in enumerate(reader, start=1):
            if not row or all(not c.strip() for c in row):
                continue
            if header is None:
                header = [c.strip() for c in row]
                missing = [c for c in required if c not in header]
                if missing:
                    raise InputProblem(
                        "%s, line %d: header '%s' lacks the column(s) %s "
                        "(expected %s)" % (path, line_number, ",".join(header),
                                           ", ".join(missing),
                                           ",".join(required)))
                continue
            if len(row) != len(header):
                raise InputProblem(
                    "%s, line %d: %d fields, expected %d (%s)" %
                    (path, line_number, len(row), len(header),
                     ",".join(header)))
            rows.append((line_number, row))
    if header is None:
        raise InputProblem("%s: empty file, expected a header line" % path)
    table = {c: [] for c in header}
    for line_number, row in rows:
        for column, text in zip(header, row):
            text = text.strip()
            if column in numeric:
                table[column].append(parse_number(path, line_number, column,
                                                  text))
            else:
                table[column].append(text)
    table["_rows"] = len(rows)
    return table


def parse_number(path, line_number, column, text):
    if text == "" or text.lower() in ("null", "nan", "none"):
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputProblem("%s, line %d, column %s: '%s' is not a number" %
                           (path, line_number, column, text)) from None


def read_json(path):
    try:
        with open(path) as f:
            value = json.load(f)
    except json.JSONDecodeError as e:
        raise InputProblem("%s, line %d: not valid JSON (%s)" %
                           (path, e.lineno, e.msg)) from None
    if not isinstance(value, dict):
        raise InputProblem("%s: expected a JSON object at the top" % path)
    return value


def read_obj(path):
    """mesh.obj as SceneObj writes it: `v x y z` lines, then `f a b c` lines
    (1-based) under `g inspected` / `g obstacle`. Returns a dict group ->
    array of triangles (n x 3 x 3 corner coordinates)."""
    vertices = []
    faces = {}
    group = "inspected"
    with open(path) as f:
        for line_number, line in enumerate(f, start=1):
            words = line.split()
            if not words or words[0].startswith("#"):
                continue
            if words[0] == "v":
                try:
                    vertex = [float(w) for w in words[1:4]]
                except ValueError:
                    vertex = []
                if len(vertex) != 3:
                    raise InputProblem("%s, line %d: expected 'v x y z'" %
                                       (path, line_number))
                vertices.append(vertex)
            elif words[0] == "g":
                group = words[1] if len(words) > 1 else "inspected"
            elif words[0] == "f":
                try:
                    corners = [int(w.split("/")[0]) - 1 for w in words[1:]]
                except ValueError:
                    corners = []
                if len(corners) < 3 or min(corners) < 0 or \
                        max(corners) >= len(vertices):
                    raise InputProblem(
                        "%s, line %d: expected 'f a b c' with vertex "
                        "numbers 1 to %d" % (path, line_number, len(vertices)))
                # A polygon becomes a fan of triangles.
                for k in range(1, len(corners) - 1):
                    faces.setdefault(group, []).append(
                        (corners[0], corners[k], corners[k + 1]))
    points = np.asarray(vertices, dtype=float).reshape(-1, 3)
    return {g: points[np.asarray(t, dtype=int)] for g, t in faces.items()}


def lookup(obj, *keys):
    """obj[k1][k2]...; None when any level is missing or not an object."""
    for key in keys:
        if not isinstance(obj, dict) or key not in obj:
            return None
        obj = obj[key]
    return obj


def finite_or_none(value):
    if isinstance(value, (int, float)) and not isinstance(value, bool) and \
            math.isfinite(value):
        return float(value)
    return None


# ---------------------------------------------------------------- drawing


def save(fig, figdir, name):
    """Writes the figure atomically (temp file + rename); returns the name."""
    path = os.path.join(figdir, name)
    temporary = path + ".tmp"
    fig.savefig(temporary, dpi=DPI, format="png", metadata=PNG_METADATA)
    plt.close(fig)
    os.replace(temporary, path)
    return name


def title(name, what):
    return "%s: %s" % (name, what) if name else what


def set_equal_3d(ax, points):
    """Equal scaling on the three axes: a cube around the points' box."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    points = points[np.all(np.isfinite(points), axis=1)]
    if len(points) == 0:
        return
    low, high = points.min(axis=0), points.max(axis=0)
    centre = (low + high) / 2
    half = max(float((high - low).max()) / 2, 1e-9) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")


def xyz(table, rows=None):
    points = np.column_stack([table["x"], table["y"], table["z"]])
    return points if rows is None else points[rows]


def draw_structure(data, figdir, name):
    nodes = data["structure"]
    points = xyz(nodes)
    observed = np.asarray(nodes["observed"]) != 0
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.scatter(*points[observed].T, s=4, c=STRUCTURE_COLOUR, depthshade=False,
               label="observable (%d)" % observed.sum())
    if (~observed).any():
        ax.scatter(*points[~observed].T, s=30, c=UNOBSERVABLE_COLOUR,
                   marker="x", depthshade=False,
                   label="unobservable (%d)" % (~observed).sum())
    obstacles = draw_obstacles(ax, data)
    set_equal_3d(ax, with_obstacles(points, data))
    ax.set_title(title(name, "%d structure nodes" % len(points)))
    legend(ax, obstacle_legend(obstacles), loc="upper left")
    log("structure.png", "%d structure nodes (%d unobservable), %d obstacle "
        "triangles" % (len(points), (~observed).sum(), obstacles))
    return save(fig, figdir, "structure.png")


def faint_structure(ax, data):
    if data.get("structure") is not None:
        ax.scatter(*xyz(data["structure"]).T, s=1, c="0.6", alpha=0.25,
                   depthshade=False)


def obstacle_triangles(data):
    """The obstacle triangles of mesh.obj (n x 3 x 3), or None."""
    mesh = data.get("mesh")
    if mesh is None or len(mesh.get("obstacle", [])) == 0:
        return None
    return mesh["obstacle"]


def draw_obstacles(ax, data):
    """The obstacle triangles, muted; returns how many were drawn."""
    triangles = obstacle_triangles(data)
    if triangles is None:
        return 0
    ax.add_collection3d(Poly3DCollection(
        triangles, facecolors=OBSTACLE_FACE, edgecolors=OBSTACLE_EDGE,
        linewidths=0.2, alpha=0.25))
    return len(triangles)


def obstacle_legend(count):
    """A legend entry for the obstacle triangles (a collection in a 3D axes
    has no usable legend handle of its own)."""
    if count == 0:
        return []
    return [Patch(facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE,
                  alpha=0.5, label="obstacle (%d triangles)" % count)]


def with_obstacles(points, data):
    """`points` plus the obstacle corners, for the axis limits."""
    triangles = obstacle_triangles(data)
    if triangles is None:
        return points
    return np.vstack([points, triangles.reshape(-1, 3)])


def legend(ax, extra, **kwargs):
    handles, _ = ax.get_legend_handles_labels()
    handles = handles + extra
    if handles:
        ax.legend(handles=handles, **kwargs)


def log(figure, what):
    print("%s: %s" % (figure, what))


def node_positions(table):
    """Dict node id -> (x, y, z)."""
    return {int(n): p for n, p in zip(table["node"], xyz(table))}


def draw_roadmap(data, figdir, name):
    nodes = data["roadmap_nodes"]
    points = xyz(nodes)
    position = node_positions(nodes)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    faint_structure(ax, data)
    edges = data.get("roadmap_edges")
    pairs = []
    if edges is not None:
        # Arcs come in both directions; an edge is drawn once.
        seen = set()
        for tail, head in zip(edges["tail"], edges["head"]):
            key = (min(int(tail), int(head)), max(int(tail), int(head)))
            if key in seen or key[0] not in position or key[1] not in position:
                continue
            seen.add(key)
            pairs.append((position[key[0]], position[key[1]]))
        if pairs:
            ax.add_collection3d(Line3DCollection(pairs, colors="0.35",
                                                 linewidths=0.5, alpha=0.6))
    ax.scatter(*points.T, s=12, c="k", depthshade=False,
               label="%d roadmap nodes" % len(points))
    obstacles = draw_obstacles(ax, data)
    everything = points
    if data.get("structure") is not None:
        everything = np.vstack([points, xyz(data["structure"])])
    set_equal_3d(ax, with_obstacles(everything, data))
    what = "roadmap, %d nodes" % len(points)
    if edges is not None:
        what += ", %d edges" % len(pairs)
    ax.set_title(title(name, what))
    if obstacles:
        legend(ax, obstacle_legend(obstacles), loc="upper left")
    log("roadmap.png", "%d roadmap nodes, %d edges, %d obstacle triangles" %
        (len(points), len(pairs), obstacles))
    return save(fig, figdir, "roadmap.png")


def walk_kinds(data, mode, steps):
    """The kind of each walk step (1..) of `mode` from walk_arcs.csv."""
    arcs = data.get("walk_arcs")
    if arcs is None:
        return None
    kinds = {}
    for m, step, kind in zip(arcs["mode"], arcs["step"], arcs["kind"]):
        if m == mode:
            kinds[int(step)] = kind
    if not kinds:
        return None
    return [kinds.get(int(s), "subtour") for s in steps]


def draw_walk(data, figdir, name):
    walks = data["walks"]  # list of (mode, table), approx first
    fig = plt.figure(figsize=(6.5 * len(walks), 6))
    summary = data.get("summary") or {}
    drawn = []
    for index, (mode, walk) in enumerate(walks):
        ax = fig.add_subplot(1, len(walks), index + 1, projection="3d")
        faint_structure(ax, data)
        obstacles = draw_obstacles(ax, data)
        points = xyz(walk)
        steps = walk["step"]
        kinds = walk_kinds(data, mode, steps[1:])
        segments = [(points[i - 1], points[i]) for i in range(1, len(points))]
        if kinds is None:
            kinds = ["subtour"] * len(segments)
        for kind, colour, label in (("subtour", SUBTOUR_COLOUR, "subtour arcs"),
                                    ("connecting", CONNECTING_COLOUR,
                                     "connecting arcs")):
            chosen = [s for s, k in zip(segments, kinds) if k == kind]
            if chosen:
                ax.add_collection3d(Line3DCollection(chosen, colors=colour,
                                                     linewidths=1.4,
                                                     label="%s (%d)" %
                                                     (label, len(chosen))))
        ax.scatter(*points[1:].T, s=8, c="k", depthshade=False)
        ax.scatter(*points[0], s=120, c="#2ca02c", marker="*",
                   depthshade=False, label="depot", zorder=10)
        everything = points
        if data.get("structure") is not None:
            everything = np.vstack([points, xyz(data["structure"])])
        set_equal_3d(ax, with_obstacles(everything, data))
        cost = walk["length_m"][-1] if len(walk["length_m"]) else math.nan
        what = "%s walk: %.1f m, %d steps" % (MODE_LABELS.get(mode, mode),
                                              cost, len(segments))
        subtours = lookup(summary, mode, "subtours")
        if isinstance(subtours, int):
            what += ", %d subtour%s" % (subtours, "" if subtours == 1 else "s")
        ax.set_title(title(name, what), fontsize=10)
        legend(ax, obstacle_legend(obstacles), loc="upper left",
               fontsize=8)
        drawn.append("%s %d steps" % (mode, len(segments)))
    fig.tight_layout()
    log("walk.png", "%s, %d obstacle triangles" % (", ".join(drawn),
                                                    obstacles))
    return save(fig, figdir, "walk.png")


def first_time_at(seconds, fraction, level):
    for t, f in zip(seconds, fraction):
        if math.isfinite(f) and f >= level - 1e-12:
            return t
    return None


def draw_coverage(data, figdir, name):
    trace = data["coverage"]
    seconds = trace["seconds"]
    fraction = trace["fraction"]
    summary = data.get("summary") or {}
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.step(seconds, [100 * f for f in fraction], where="post", color="k",
            label="covered structure nodes")
    for level, key, colour in ((0.95, "seconds_to_95", "#ff7f0e"),
                               (1.0, "seconds_to_100", "#2ca02c")):
        # summary.json's null means "never"; without the key, the trace decides.
        roadmap = lookup(summary, "roadmap")
        if isinstance(roadmap, dict) and key in roadmap:
            at = finite_or_none(roadmap[key])
        else:
            at = first_time_at(seconds, fraction, level)
        ax.axhline(100 * level, color=colour, linestyle=":", linewidth=0.8)
        if at is not None:
            ax.axvline(at, color=colour, linestyle="--",
                       label="%g%% at %.3g s" % (100 * level, at))
        else:
            ax.plot([], [], color=colour, linestyle="--",
                    label="%g%% never reached" % (100 * level))
    ax.set_xlabel("roadmap time [s]")
    ax.set_ylabel("coverage [%]")
    ax.set_ylim(0, 102)
    ax.set_xlim(left=0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right")
    ax.set_title(title(name, "coverage during roadmap growth"))
    fig.tight_layout()
    log("coverage.png", "%d trace points" % len(seconds))
    return save(fig, figdir, "coverage.png")


# ---------------------------------------------------------------- sweeps


def as_number(text):
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def safe_file_part(text):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "param"


def draw_sweeps(data, figdir, name):
    path, header, rows = data["sweep"]
    # The sweep writer's rows: id,<parameters...>,status,... (id names the
    # cell, it is not a parameter).
    parameters = [p for p in header[:header.index("status")]
                  if p not in ("id", "cell")]
    # Failed and missing cells have no results; other statuses count. The
    # ones left out are named, on stderr and on every sweep figure.
    left_out = [r for r in rows if r["status"] in ("failed", "missing")]
    rows = [r for r in rows if r["status"] not in ("failed", "missing")]
    if not rows:
        raise InputProblem("%s: no cell with results (every status is "
                           "failed or missing)" % path)
    left_out_text = describe_left_out(left_out, parameters)
    if left_out:
        note("sweep figures leave out %s" % left_out_text)
    replicate = [p for p in parameters if p in ("seed", "seeds", "run")]
    swept = [p for p in parameters
             if p not in replicate and len({r[p] for r in rows}) > 1]
    if not swept:
        # A one-cell sweep still gets a figure for its first parameter.
        swept = [p for p in parameters if p not in replicate][:1]
    cost_columns = [(m, c) for m, c in (("approx", "approx_cost"),
                                        ("exact", "exact_cost"))
                    if c in header]
    time_columns = [(m, c) for m, c in (("approx", "approx_seconds"),
                                        ("exact", "exact_seconds"))
                    if c in header]
    if not time_columns:
        time_columns = [("total", c) for c in header
                        if c.endswith("seconds") and c not in parameters][:1]
    if not cost_columns and not time_columns:
        raise InputProblem(
            "%s: no cost or time column (approx_cost, exact_cost, "
            "*_seconds) in the header '%s'" % (path, ",".join(header)))
    written = []
    for parameter in swept:
        values = []
        for r in rows:
            if r[parameter] not in values:
                values.append(r[parameter])
        numbers = [as_number(v) for v in values]
        numeric = all(n is not None for n in numbers)
        if numeric:
            values = [v for _, v in sorted(zip(numbers, values))]
            positions = sorted(numbers)
        else:
            positions = list(range(len(values)))
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
        series = set()
        for ax, columns, ylabel in ((axes[0], cost_columns, "cost [m]"),
                                    (axes[1], time_columns, "time [s]")):
            for mode, column in columns:
                xs, medians, lows, highs = [], [], [], []
                for x, value in zip(positions, values):
                    ys = [as_number(r[column]) for r in rows
                          if r[parameter] == value]
                    ys = [y for y in ys if y is not None]
                    if not ys:
                        continue
                    median = float(np.median(ys))
                    xs.append(x)
                    medians.append(median)
                    lows.append(median - min(ys))
                    highs.append(max(ys) - median)
                if not xs:
                    continue
                # Offset in points, not data units: the bars stay apart
                # whatever the axis range or scale.
                shift = ScaledTranslation(
                    MODE_OFFSETS_PT.get(mode, 0.0) / 72.0, 0,
                    fig.dpi_scale_trans)
                ax.errorbar(xs, medians, yerr=[lows, highs], marker="o",
                            capsize=3, color=MODE_COLOURS.get(mode, "k"),
                            label=MODE_LABELS.get(mode, column),
                            transform=ax.transData + shift)
                series.add(mode)
            ax.set_xlabel(parameter)
            ax.set_ylabel(ylabel)
            if not numeric:
                ax.set_xticks(positions)
                ax.set_xticklabels(values, rotation=30, ha="right")
            ax.grid(True, alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend()
        others = [p for p in swept if p != parameter]
        spread = "median and min-max over %s" % (
            " and ".join((replicate or ["cells"]) + others))
        fig.suptitle(title(name, "sweep of %s (%s)" % (parameter, spread)),
                     fontsize=11)
        if left_out:
            fig.text(0.5, 0.01, "left out: " + left_out_text, ha="center",
                     va="bottom", fontsize=8, color=UNOBSERVABLE_COLOUR,
                     wrap=True)
            fig.tight_layout(rect=(0, 0.05, 1, 1))
        else:
            fig.tight_layout()
        figure = "sweep_%s.png" % safe_file_part(parameter)
        offsets = ", ".join("%s %+g pt" % (m, MODE_OFFSETS_PT[m])
                            for m in ("approx", "exact") if m in series)
        log(figure, "%d values of %s, %d of %d cells%s%s" % (
            len(values), parameter, len(rows), len(rows) + len(left_out),
            " (bars offset: %s)" % offsets if offsets else "",
            " (left out: %s)" % left_out_text if left_out else ""))
        written.append(save(fig, figdir, figure))
    return written


def describe_left_out(cells, parameters):
    """'2 cells: 004 failed (k=10, seed=2), 007 missing (k=20, seed=1)'."""
    if not cells:
        return ""
    parts = []
    for r in cells:
        values = ", ".join("%s=%s" % (p, r[p]) for p in parameters
                           if p not in ("id", "cell"))
        cell = r.get("id") or r.get("cell") or "?"
        parts.append("%s %s%s" % (cell, r["status"],
                                  " (%s)" % values if values else ""))
    return "%d cell%s: %s" % (len(cells), "" if len(cells) == 1 else "s",
                              ", ".join(parts))


def read_sweep(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        lines = [(n, r) for n, r in enumerate(reader, start=1)
                 if r and any(c.strip() for c in r)]
    if not lines:
        raise InputProblem("%s: empty file, expected a header line" % path)
    header = [c.strip() for c in lines[0][1]]
    if "status" not in header:
        raise InputProblem(
            "%s, line %d: header '%s' has no 'status' column (the parameter "
            "columns are those before it)" % (path, lines[0][0],
                                              ",".join(header)))
    rows = []
    for line_number, row in lines[1:]:
        if len(row) != len(header):
            raise InputProblem("%s, line %d: %d fields, expected %d (%s)" %
                               (path, line_number, len(row), len(header),
                                ",".join(header)))
        rows.append({c: v.strip() for c, v in zip(header, row)})
    return header, rows


# ---------------------------------------------------------------- main

WALK_COLUMNS = ["step", "arc", "x", "y", "z", "yaw_deg", "pitch_deg",
                "length_m"]


def main(argv):
    parser = argparse.ArgumentParser(
        description="Draws the figures of a coverwalk result folder.")
    parser.add_argument("dir", help="result folder (coverwalk plan, or a "
                        "sweep folder with results.csv)")
    parser.add_argument("--out", help="figure folder (default DIR/figures)")
    parser.add_argument("--summary", help="the run's summary (default "
                        "DIR/summary.json)")
    args = parser.parse_args(argv)

    folder = args.dir
    if not os.path.isdir(folder):
        sys.stderr.write("error: %s: no such folder\n" % folder)
        return EXIT_BAD_INPUT
    figdir = args.out or os.path.join(folder, "figures")

    def file(name):
        path = os.path.join(folder, name)
        return path if os.path.isfile(path) else None

    problems = []
    data = {}

    def load(key, name, reader):
        path = name if os.path.isabs(name) else file(name)
        if path is None or not os.path.isfile(path):
            return False
        try:
            data[key] = reader(path)
            return True
        except InputProblem as e:
            problems.append(str(e))
        except (OSError, UnicodeDecodeError) as e:
            problems.append("%s: cannot read (%s)" % (path, e))
        return False

    if args.summary and not os.path.isfile(args.summary):
        problems.append("%s: no such summary file (--summary)" % args.summary)
    load("summary", os.path.abspath(args.summary) if args.summary
         else "summary.json", read_json)
    load("mesh", "mesh.obj", read_obj)
    load("structure", "structure_nodes.csv",
         lambda p: read_table(p, ["node", "x", "y", "z", "observed"]))
    load("roadmap_nodes", "roadmap_nodes.csv",
         lambda p: read_table(p, ["node", "x", "y", "z"]))
    load("roadmap_edges", "roadmap_edges.csv",
         lambda p: read_table(p, ["arc", "tail", "head"]))
    load("walk_arcs", "walk_arcs.csv",
         lambda p: read_table(p, ["mode", "step", "arc", "tail", "head",
                                  "kind"], ["step", "arc", "tail", "head"]))
    load("coverage", "coverage.csv",
         lambda p: read_table(p, ["seconds", "fraction"]))
    load("sweep", "results.csv", lambda p: (p,) + read_sweep(p))
    walks = []
    for mode in ("approx", "exact"):
        key = "walk_" + mode
        if load(key, key + ".csv", lambda p: read_table(p, WALK_COLUMNS)):
            walks.append((mode, data[key]))
    if not walks and load("walk", "walk.csv",
                          lambda p: read_table(p, WALK_COLUMNS)):
        walks.append(("walk", data["walk"]))
    walks = [(m, w) for m, w in walks if w["_rows"] > 0]
    if walks:
        data["walks"] = walks

    name = lookup(data.get("summary"), "name")
    if (not isinstance(name, str) or not name) and "sweep" in data:
        names = sorted({r.get("name", "") for r in data["sweep"][2]} - {""})
        name = names[0] if len(names) == 1 else None
    if not isinstance(name, str) or not name:
        name = os.path.basename(os.path.normpath(folder))

    figures = [
        ("structure.png", ["structure"], "structure_nodes.csv", draw_structure),
        ("roadmap.png", ["roadmap_nodes"], "roadmap_nodes.csv", draw_roadmap),
        ("walk.png", ["walks"], "walk_approx.csv / walk_exact.csv / walk.csv",
         draw_walk),
        ("coverage.png", ["coverage"], "coverage.csv", draw_coverage),
        ("sweep_<param>.png", ["sweep"], "results.csv", draw_sweeps),
    ]
    drawable = [f for f in figures if all(k in data for k in f[1])]
    if not drawable:
        for p in problems:
            sys.stderr.write("error: %s\n" % p)
        sys.stderr.write(
            "error: %s: no recognisable result files (expected some of "
            "structure_nodes.csv, roadmap_nodes.csv, walk_*.csv, "
            "coverage.csv, results.csv)\n" % folder)
        return EXIT_BAD_INPUT
    try:
        os.makedirs(figdir, exist_ok=True)
    except OSError as e:
        sys.stderr.write("error: %s: cannot create the figure folder (%s)\n" %
                         (figdir, e))
        return EXIT_BAD_INPUT

    written = []
    for figure, keys, files, draw in figures:
        if figure == "sweep_<param>.png" and "sweep" not in data:
            continue  # a plan folder is not a sweep: nothing to note
        if figure != "sweep_<param>.png" and "sweep" in data and \
                not any(k in data for k in keys):
            continue  # a sweep folder has no per-run files: nothing to note
        if not all(k in data for k in keys):
            note("%s skipped: no %s in %s" % (figure, files, folder))
            continue
        if figure == "roadmap.png" and "roadmap_edges" not in data:
            note("roadmap.png: no roadmap_edges.csv, nodes only")
        if figure == "walk.png" and "walk_arcs" not in data:
            note("walk.png: no walk_arcs.csv, arcs not split by kind")
        try:
            result = draw(data, figdir, name)
        except InputProblem as e:
            problems.append(str(e))
            continue
        written.extend(result if isinstance(result, list) else [result])

    for p in problems:
        sys.stderr.write("error: %s\n" % p)
    if written:
        print("figures written to %s: %s" % (figdir, ", ".join(written)))
    return EXIT_BAD_INPUT if problems else EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
