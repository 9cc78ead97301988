#!/usr/bin/env bash
# The README's first command: install the dependencies, build coverwalk and
# run the main job on the bundled examples.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash experiments/scripts/install_deps.sh
cmake --preset release
cmake --build --preset release
echo
echo "== coverwalk mesh-info configs/sphere.yaml --spacing 0   (the paper's sphere)"
./build/experiments/coverwalk mesh-info configs/sphere.yaml --spacing 0
echo
echo "== coverwalk mesh-info configs/stern_section.yaml   (a bundled real mesh)"
./build/experiments/coverwalk mesh-info configs/stern_section.yaml
echo
echo "== coverwalk build-graph configs/ship_stern.yaml --out build/ship_stern.cwg   (roadmap to full coverage)"
./build/experiments/coverwalk build-graph configs/ship_stern.yaml --out build/ship_stern.cwg
