#!/usr/bin/env bash
# The README's first command: install the dependencies, build coverwalk and
# run the main job, `coverwalk plan`, on the bundled examples: the paper's
# sphere (generated) and the ship stern (the bundled real mesh in tests/data:
# running gear inspected, hull an obstacle).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash experiments/scripts/install_deps.sh
cmake --preset release
cmake --build --preset release
# coverwalk on PATH: /usr/local/bin/coverwalk and /usr/local/share/coverwalk/
# (README, Install; COVERWALK_PREFIX=DIR installs under DIR instead).
cmake --install build --prefix "${COVERWALK_PREFIX:-/usr/local}"
echo
echo "== coverwalk mesh-info configs/stern_section.yaml   (a bundled real mesh)"
./build/experiments/coverwalk mesh-info configs/stern_section.yaml
echo
echo "== coverwalk plan configs/sphere.yaml --out build/plan/sphere   (the paper's sphere)"
./build/experiments/coverwalk plan configs/sphere.yaml --out build/plan/sphere --quiet
echo
echo "== coverwalk plan configs/ship_stern.yaml --out build/plan/ship_stern   (exact mode limited to 30 s)"
./build/experiments/coverwalk plan configs/ship_stern.yaml --out build/plan/ship_stern \
  --set solver.time_limit=30 --quiet
echo
echo "== python3 -c 'import coverwalk'   (the Python package in build/coverwalk; README: Python)"
(cd build && python3 -c "import coverwalk; print('coverwalk', coverwalk.__version__, 'from', coverwalk.__file__)")
echo
echo "Results: build/plan/sphere and build/plan/ship_stern (summary.json, walk.csv,"
echo "graph.cwg, PLY/OBJ exports); figures in build/plan/*/figures/*.png; the 3D"
echo "viewer: open build/plan/ship_stern/viewer.html in a browser (README: The 3D viewer)."
echo "coverwalk is installed as ${COVERWALK_PREFIX:-/usr/local}/bin/coverwalk (and is"
echo "build/experiments/coverwalk in the checkout)."
