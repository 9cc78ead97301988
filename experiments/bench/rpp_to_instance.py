#!/usr/bin/env python3
"""Writes rural postman benchmark files as coverwalk-instance files.

Two formats of the arc-routing literature are read:

  undirected  (Christofides et al. 1981 P01-P24, Corberan & Sanchis 1994
              ALBAIDA A/B, as distributed with the PRPP instances):
                  number of vertices :  n
                  number of required edges  r
                  u v cost benefit        (r lines)
                  number of non required edges  m
                  u v cost benefit        (m lines)
              Vertices are 1-based. Each edge {u, v} becomes the arcs u->v and
              v->u of cost `cost` (the benefit is ignored: this is the RPP
              reading); each required edge is one target seen by both arcs.
  directed    (Campos's DRPP set, P80-10-*): line 1 vertices, line 2 vertices
              on required arcs, line 3 arcs, line 4 required components,
              line 5 their sizes, then one arc per line "tail , head , cost ,
              status" (status 1 = required). Stray spaces, commas and a DOS
              end-of-file byte (0x1a) are tolerated. Each arc is one arc of
              the instance and each required arc one target seen by it alone.

The depot is the first vertex of the first required edge (arc): for the RPP
this loses nothing, since the walk must pass there anyway.

Usage:
  rpp_to_instance.py --format undirected|directed IN OUT
  rpp_to_instance.py --format auto IN... --out-dir DIR   (one OUT per IN,
      named IN's file name + ".txt"; auto picks directed when line 1 is a
      bare integer)

Errors (a missing file, a malformed line) name the file and the line and
exit with status 2.
"""

import argparse
import os
import re
import sys


class FormatError(Exception):
    pass


def _ints(path, line_no, text, count):
    fields = [f for f in re.split(r"[\s,]+", text.strip()) if f]
    if len(fields) < count:
        raise FormatError(
            f"{path}, line {line_no}: expected {count} integers, found "
            f"'{text.strip()}'")
    try:
        return [int(f) for f in fields[:count]]
    except ValueError:
        raise FormatError(
            f"{path}, line {line_no}: expected {count} integers, found "
            f"'{text.strip()}'") from None


def _lines(path):
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise FormatError(f"{path}: cannot read ({e.strerror})") from None
    text = raw.replace(b"\x1a", b"").decode("utf-8", errors="replace")
    return [(i + 1, l) for i, l in enumerate(text.splitlines()) if l.strip()]


def _last_int(path, entry, what):
    line_no, text = entry
    m = re.search(r"(-?\d+)\s*$", text)
    if not m:
        raise FormatError(f"{path}, line {line_no}: expected {what}, found "
                          f"'{text.strip()}'")
    return int(m.group(1))


def _take(path, lines, index, what):
    if index >= len(lines):
        raise FormatError(f"{path}: ends before {what}")
    return lines[index]


def read_undirected(path):
    lines = _lines(path)
    n = _last_int(path, _take(path, lines, 0, "the vertex count"),
                  "the number of vertices")
    r = _last_int(path, _take(path, lines, 1, "the required-edge count"),
                  "the number of required edges")
    edges = []
    for i in range(r):
        line_no, text = _take(path, lines, 2 + i, f"required edge {i + 1}")
        edges.append((line_no, *_ints(path, line_no, text, 3), True))
    m = _last_int(path, _take(path, lines, 2 + r, "the non-required count"),
                  "the number of non-required edges")
    for i in range(m):
        line_no, text = _take(path, lines, 3 + r + i,
                              f"non-required edge {i + 1}")
        edges.append((line_no, *_ints(path, line_no, text, 3), False))
    arcs = []
    target = 0
    for line_no, u, v, cost, required in edges:
        for x in (u, v):
            if not 1 <= x <= n:
                raise FormatError(
                    f"{path}, line {line_no}: vertex {x} out of range [1, {n}]")
        seen = [target] if required else []
        arcs.append((u - 1, v - 1, cost, seen))
        arcs.append((v - 1, u - 1, cost, seen))
        target += required
    if target == 0:
        raise FormatError(f"{path}: no required edge")
    depot = arcs[0][0]
    return n, depot, target, arcs


def read_directed(path):
    lines = _lines(path)
    n = _ints(path, *_take(path, lines, 0, "the vertex count"), 1)[0]
    num_arcs = _ints(path, *_take(path, lines, 2, "the arc count"), 1)[0]
    arcs = []
    target = 0
    depot = None
    for i in range(num_arcs):
        line_no, text = _take(path, lines, 5 + i, f"arc {i + 1}")
        tail, head, cost, status = _ints(path, line_no, text, 4)
        for x in (tail, head):
            if not 1 <= x <= n:
                raise FormatError(
                    f"{path}, line {line_no}: vertex {x} out of range [1, {n}]")
        seen = []
        if status == 1:
            seen = [target]
            target += 1
            if depot is None:
                depot = tail - 1
        arcs.append((tail - 1, head - 1, cost, seen))
    if depot is None:
        raise FormatError(f"{path}: no required arc")
    return n, depot, target, arcs


def write_instance(out, n, depot, targets, arcs, comment):
    """Writes a coverwalk-instance file (solvers/coverage_instance.h): arcs
    are (tail, head, cost, [target ids]); `comment` goes on line 2. Also
    used by iris_to_instance.py."""
    with open(out, "w") as f:
        f.write("coverwalk-instance 1\n")
        f.write(f"# {comment}\n")
        f.write(f"nodes {n}\ndepot {depot}\ntargets {targets}\n")
        f.write(f"arcs {len(arcs)}\n")
        for tail, head, cost, seen in arcs:
            f.write(f"{tail} {head} {cost!r} {len(seen)}"
                    f"{''.join(' ' + str(t) for t in seen)}\n")


def detect(path):
    lines = _lines(path)
    if lines and re.fullmatch(r"\s*\d+\s*", lines[0][1]):
        return "directed"
    return "undirected"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--format", choices=["undirected", "directed", "auto"],
                        required=True)
    parser.add_argument("--out-dir")
    parser.add_argument("files", nargs="+")
    args = parser.parse_args(argv)
    if args.out_dir is None:
        if len(args.files) != 2:
            parser.error("give IN OUT, or IN... with --out-dir DIR")
        pairs = [(args.files[0], args.files[1])]
    else:
        os.makedirs(args.out_dir, exist_ok=True)
        pairs = [(f, os.path.join(args.out_dir, os.path.basename(f) + ".txt"))
                 for f in args.files]
    try:
        for source, out in pairs:
            kind = detect(source) if args.format == "auto" else args.format
            reader = read_directed if kind == "directed" else read_undirected
            write_instance(out, *reader(source),
                           f"converted from {os.path.basename(source)} by "
                           "rpp_to_instance.py")
    except FormatError as e:
        print(f"rpp_to_instance: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
