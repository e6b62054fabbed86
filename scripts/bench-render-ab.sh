#!/usr/bin/env bash
# Compares the path tracer's samples per second of two gibench binaries by alternating
# renders (A, B, A, B, ...), so both see the same drift in this shared machine's load;
# prints each pair's rates (render phase only: time_seconds.render of the result JSON) and
# their ratio B / A.
#
#   scripts/bench-render-ab.sh OLD_GIBENCH NEW_GIBENCH [ROUNDS] [SPP] [SCENES] [THREADS]
#
# ROUNDS defaults to 4, SPP to 128 (at 128×128), SCENES (comma-separated names under
# scenes/) to glass-table,glossy-plates,cornell-box, THREADS to 2. Keep the old binary by
# copying it before rebuilding: cp build/gibench /tmp/gibench_old && cmake --build build
set -euo pipefail
if (($# < 2)); then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
old=$1 new=$2 rounds=${3:-4} spp=${4:-128}
scenes=${5:-glass-table,glossy-plates,cornell-box} threads=${6:-2}
for binary in "$old" "$new"; do
  [[ -x $binary ]] || { echo "bench-render-ab: $binary is not an executable" >&2; exit 2; }
done
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rate() {  # M samples/s of one render: binary, scene
  "$1" render --scene "scenes/$2.json" --algorithm path --spp "$spp" --resolution 128x128 \
    --threads "$threads" --no-progress -o "$work/image.exr" >/dev/null
  python3 -c "import json, sys; d = json.load(open(sys.argv[1]));
print('%.4f' % (128 * 128 * int(sys.argv[2]) / d['time_seconds']['render'] / 1e6))" \
    "$work/image.json" "$spp"
}
for ((round = 1; round <= rounds; ++round)); do
  for scene in ${scenes//,/ }; do
    a=$(rate "$old" "$scene")
    b=$(rate "$new" "$scene")
    echo "round $round $scene: old $a new $b M samples/s, new/old $(python3 -c "print('%.3f' % ($b / $a))")"
  done
done
