#!/usr/bin/env bash
# The main job on its embedded default: set up, build, then render the default scene
# (scenes/cornell-box.json) with every algorithm that can model it, writing EXR + PNG + JSON
# per algorithm into out/default/. Extra arguments go to `gibench render`
# (for example --spp 256 or --resolution 512x512).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/gibench render --scene scenes/cornell-box.json --algorithm all --spp 64 \
  --output out/default/cornell-box.exr "$@"
echo "Images: out/default/"
