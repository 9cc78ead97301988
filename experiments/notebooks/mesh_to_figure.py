#!/usr/bin/env python3
"""A coverwalk session in Python, from a mesh file to a figure.

    PYTHONPATH=build python3 experiments/notebooks/mesh_to_figure.py \
        [MESH] [--out DIR]

MESH defaults to the bundled 1 m cube (tests/data/cube_ascii.stl), scaled
to 4 m (--scale) so that the vehicle fits around it.
Loads the mesh as a config with overrides, builds the roadmap with a
progress callback, solves the approximate and the exact walk, verifies
both, and draws the structure nodes coloured by the step that first
observes them with the exact walk over them (DIR/walk.png). The same runs
as a notebook, cell by cell; tests/python/test_notebook.py executes it.
"""

import argparse
import pathlib
import sys

import numpy as np

import coverwalk

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_MESH = HERE.parents[1] / "tests/data/cube_ascii.stl"


def first_observed_step(graph, solution, num_nodes):
    """Per structure node, the index of the first walk arc that observes it
    (-1 for nodes the walk does not observe)."""
    first = np.full(num_nodes, -1, dtype=np.int64)
    for step, arc in enumerate(solution.walk):
        seen = graph.observations(arc)
        new = seen[first[seen] < 0]
        first[new] = step
    return first


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default=str(DEFAULT_MESH))
    parser.add_argument("--out", default="mesh_to_figure")
    parser.add_argument("--scale", type=float, default=4.0,
                        help="file units to metres (default 4: the 1 m cube)")
    parser.add_argument("--time-limit", type=float, default=20.0)
    args = parser.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    # 1. The experiment: a bare mesh, as `coverwalk plan MESH --set ...`.
    config = coverwalk.Config.from_mesh(args.mesh, **{"structure.spacing": 0.5})
    config.set("structure.parts[0].scale", args.scale)
    config.set("sonar.max_range", 8)
    problem = coverwalk.InspectionProblem(config)
    print(problem)

    # 2. The roadmap, with a progress line per second of build time.
    last = [-1.0]

    def progress(point):
        if point["seconds"] - last[0] >= 1.0:
            last[0] = point["seconds"]
            print(f"  roadmap {100 * point['coverage']:5.1f}% covered, "
                  f"{point['nodes']} nodes", file=sys.stderr)

    graph = coverwalk.build_graph(problem, seed=1, progress=progress)
    print(graph, graph.roadmap["status"])

    # 3. The paper's approximate walk, then the exact one from it.
    approx = coverwalk.solve(graph, mode="approx", time_limit=args.time_limit)
    exact = coverwalk.solve(graph, mode="exact", incumbent=approx,
                            time_limit=args.time_limit)
    for s in (approx, exact):
        report = coverwalk.verify(problem, graph, s)
        print(f"{s.mode:6s} {s.status:8s} cost {s.cost:8.2f} m  bound "
              f"{s.bound:8.2f}  gap {100 * s.gap:5.2f}%  verified "
              f"{report.verified} ({report.covered_targets}/"
              f"{report.observable_targets})")

    # 4. The figure: nodes coloured by when the exact walk first sees them.
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first = first_observed_step(graph, exact, problem.num_nodes)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    seen = first >= 0
    nodes = problem.nodes
    points = ax.scatter(*nodes[seen].T, c=first[seen], cmap="viridis", s=4)
    if (~seen).any():
        ax.scatter(*nodes[~seen].T, c="red", s=8, label="not observed")
        ax.legend()
    w = exact.waypoints
    ax.plot(w[:, 0], w[:, 1], w[:, 2], color="tab:orange", lw=1.0)
    ax.set_title(f"exact walk {exact.cost:.1f} m, gap {100 * exact.gap:.2f}%")
    fig.colorbar(points, label="walk step first observing the node",
                 shrink=0.7)
    figure = out / "walk.png"
    fig.savefig(figure, dpi=120)
    print(f"figure written to {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
