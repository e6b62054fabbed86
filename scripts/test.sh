#!/usr/bin/env bash
# Sets up, builds, checks formatting, and runs every test (ctest: unit, analytic and
# statistical tests, plus the command-line tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bash scripts/check-format.sh
cd build
ctest --output-on-failure --timeout 900 -j "$(nproc)"
