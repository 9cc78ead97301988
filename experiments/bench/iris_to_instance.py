#!/usr/bin/env python3
"""Writes an IRIS graph-inspection instance (the Bridge and CRISP benchmarks
of the graph-inspection literature) as a coverwalk-instance file.

An instance is a file prefix X with X_vertex and X_edge (X_conf is not
needed):

  X_vertex   one line per roadmap vertex: index time_vis time_build poi...
             (the POIs seen from that vertex; the two times are ignored)
  X_edge     one line per undirected edge:
             source target checked valid time_fk time_cd cost

Mapping: every edge {u, v} becomes the arcs u->v and v->u with the edge's
cost (the last column); an arc observes the POIs of its head vertex (a
closed walk reaches every vertex it visits by an arc, so the walk sees the
POIs of every vertex on it). Targets are the POIs some vertex sees,
renumbered 0..K-1 in ascending POI id. The depot is vertex 0 (as the
published runs use). By default every edge line is kept, as
ScalableInspectionPlanning's reader does (its published bounds are for those
graphs); --valid-only drops the edges with valid = 0, as robotic-brewing's
reader does.

Usage:
  iris_to_instance.py [--valid-only] PREFIX OUT

Errors (a missing file, a malformed line) name the file and the line and
exit with status 2.
"""

import argparse
import sys

from rpp_to_instance import write_instance


class FormatError(Exception):
    pass


def _rows(path):
    try:
        with open(path) as f:
            lines = f.readlines()
    except OSError as e:
        raise FormatError(f"{path}: cannot read ({e.strerror})") from None
    for number, line in enumerate(lines, start=1):
        fields = line.split()
        if fields:
            yield number, fields


def read_iris(prefix, valid_only):
    vertex_path, edge_path = prefix + "_vertex", prefix + "_edge"
    seen = {}
    for number, fields in _rows(vertex_path):
        try:
            index = int(fields[0])
            pois = [int(p) for p in fields[3:]]
        except ValueError:
            raise FormatError(f"{vertex_path}, line {number}: expected "
                              "integers 'index time time poi...'") from None
        if len(fields) < 3 or index in seen or index < 0:
            raise FormatError(f"{vertex_path}, line {number}: bad or repeated "
                              f"vertex line '{' '.join(fields)}'")
        seen[index] = pois
    n = len(seen)
    if sorted(seen) != list(range(n)):
        raise FormatError(f"{vertex_path}: vertex indices are not 0..{n - 1}")
    edges = []
    for number, fields in _rows(edge_path):
        try:
            u, v, valid = int(fields[0]), int(fields[1]), int(fields[3])
            cost = float(fields[-1])
        except (ValueError, IndexError):
            raise FormatError(f"{edge_path}, line {number}: expected 'source "
                              "target checked valid time time cost'") from None
        for x in (u, v):
            if not 0 <= x < n:
                raise FormatError(f"{edge_path}, line {number}: vertex {x} out "
                                  f"of range [0, {n})")
        if valid_only and valid == 0:
            continue
        edges.append((u, v, cost))
    poi_ids = sorted({p for pois in seen.values() for p in pois})
    target = {p: k for k, p in enumerate(poi_ids)}
    observed = [[target[p] for p in sorted(set(seen[i]))] for i in range(n)]
    arcs = []
    for u, v, cost in edges:
        arcs.append((u, v, cost, observed[v]))
        arcs.append((v, u, cost, observed[u]))
    return n, 0, len(poi_ids), arcs


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--valid-only", action="store_true")
    parser.add_argument("prefix")
    parser.add_argument("out")
    args = parser.parse_args(argv)
    try:
        n, depot, targets, arcs = read_iris(args.prefix, args.valid_only)
    except FormatError as e:
        print(f"iris_to_instance: {e}", file=sys.stderr)
        return 2
    write_instance(args.out, n, depot, targets, arcs,
                   f"converted from {args.prefix} by iris_to_instance.py"
                   f"{' --valid-only' if args.valid_only else ''}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
