#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds gibench in Release into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release
cmake --build build --parallel "$(nproc)"
