#!/usr/bin/env bash
# `cmake --install` into a fresh prefix, then the installed binary, run from another folder,
# finds its shipped scenes, pins and check suite beside itself (harness/shipped_data.h).
# Usage: install_test.sh BUILD_DIR
set -uo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/cli_checks.sh"

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1
install_status=$?
check "cmake --install succeeds" [ "$install_status" -eq 0 ]
check "the binary is installed" [ -x "$work/prefix/bin/gibench" ]
check "the scenes are installed" [ -s "$work/prefix/share/gibench/scenes/cornell-box.json" ]
check "the pins are installed" [ -s "$work/prefix/share/gibench/scenes/references/furnace-16x16/reference.exr" ]
check "the docs are installed" [ -s "$work/prefix/share/doc/gibench/algorithms.md" ]
mkdir -p "$work/elsewhere"
cd "$work/elsewhere"
"$work/prefix/bin/gibench" scenes >"$work/scenes.txt" 2>&1
scenes_status=$?
check "installed gibench scenes exits 0" [ "$scenes_status" -eq 0 ]
check "installed gibench lists its own scenes" grep -q "$work/prefix/share/gibench/scenes/cornell-box.json" "$work/scenes.txt"
"$work/prefix/bin/gibench" check --case path-furnace --out "$work/check" >"$work/check.txt" 2>&1
check_status=$?
check "installed gibench check runs the installed suite" [ "$check_status" -eq 0 ]
check "... against the installed pins" grep -q "default: 1 case" "$work/check.txt"
echo "install: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
