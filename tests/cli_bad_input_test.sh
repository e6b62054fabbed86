#!/usr/bin/env bash
# Bad input for every gibench command (render, reference, matrix, merge, algorithms, scenes,
# stress): missing files, files that cannot be read, folders where files are expected,
# malformed and truncated JSON and EXR, absurd values. Each must give a clear message on
# stderr, exit code 2, no hang (every run has a 20 s timeout) and no output files.
#
# Tests run as root, for whom `chmod 000` does not make a file unreadable; "cannot be read"
# is tested with a dangling symlink, a FIFO with no writer (opening it would block forever)
# and a folder in the file's place.
# Usage: cli_bad_input_test.sh PATH/TO/gibench SOURCE_DIR
set -uo pipefail
gibench=$1
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
scenes=$source_dir/scenes

# expect_2 NAME MESSAGE-FRAGMENT ARGS...: exit code 2, the fragment on stderr, no output.
expect_2() {
  local name=$1 fragment=$2
  shift 2
  rm -rf "$work/out"
  mkdir -p "$work/out"
  timeout 20 "$gibench" "$@" >"$work/stdout" 2>"$work/stderr"
  local status=$?
  local problem=""
  [ "$status" -eq 2 ] || problem="exit $status (want 2)"
  grep -qF -- "$fragment" "$work/stderr" || problem="$problem; stderr lacks '$fragment'"
  [ -z "$(ls -A "$work/out")" ] || problem="$problem; left $(ls -A "$work/out" | tr '\n' ' ')"
  if [ -z "$problem" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $name: $problem"
    sed 's/^/  stderr: /' "$work/stderr" | head -3
  fi
}

# Inputs.
fixtures=$work/fixtures
mkdir -p "$fixtures/a-folder.json" "$fixtures/empty-folder"
ln -s "$fixtures/nowhere.json" "$fixtures/dangling.json"
mkfifo "$fixtures/fifo.json"
head -c 200 "$scenes/furnace.json" >"$fixtures/truncated.json"
printf '{"format": 1, "camera": {"position": [0, 0, 0],}}' >"$fixtures/malformed.json"
printf '' >"$fixtures/empty.json"
head -c 900 "$scenes/mitsuba/cornell-box.xml" >"$fixtures/truncated.xml"
printf '<scene version="3.0.0">\n  <shape type="cylinder"/>\n</scene>\n' >"$fixtures/cylinder.xml"
printf 'Shape "sphere"\n' >"$fixtures/scene.pbrt"
cp "$scenes/meshes/torus.obj" "$fixtures/bare.obj"
printf 'not an exr file at all' >"$fixtures/garbage.exr"
head -c 300 "$source_dir/tests/fuzz/corpus/scene_loader/furnace.json" >/dev/null
touch "$fixtures/a-file"

render=(render --algorithm path --spp 1 --output "$work/out/r.exr")
f=$scenes/furnace.json

# Misspelt commands and options: named, with the nearest spelling.
expect_2 "unknown command" "unknown command 'rendr' (did you mean 'render'?)" rendr --scene "$f"
expect_2 "unknown command lists the commands" "the commands are render, reference, matrix" mtrix
expect_2 "misspelt option" "gibench render: unknown option '--scen' (did you mean '--scene'?)" \
  "${render[@]}" --scen "$f"
expect_2 "misspelt option with =" "unknown option '--resolutoin' (did you mean '--resolution'?)" \
  "${render[@]}" --scene "$f" --resolutoin=8x8
expect_2 "misspelt top-level flag" "unknown option '--verison' (did you mean '--version'?)" --verison

# render: scene files
expect_2 "render missing scene" "no-such.json" "${render[@]}" --scene "$fixtures/no-such.json"
expect_2 "render scene is a folder" "a-folder.json" "${render[@]}" --scene "$fixtures/a-folder.json"
expect_2 "render dangling symlink" "dangling.json" "${render[@]}" --scene "$fixtures/dangling.json"
expect_2 "render FIFO scene" "fifo.json" "${render[@]}" --scene "$fixtures/fifo.json"
expect_2 "render truncated JSON" "truncated.json" "${render[@]}" --scene "$fixtures/truncated.json"
expect_2 "render malformed JSON" "1:48" "${render[@]}" --scene "$fixtures/malformed.json"
# Mitsuba XML scenes (docs/scene-format.md, "Mitsuba 3 XML scenes") and formats refused by name.
expect_2 "render truncated XML" "truncated.xml: " "${render[@]}" --scene "$fixtures/truncated.xml"
expect_2 "render unsupported XML shape" "cylinder.xml: 2:3: <shape type=\"cylinder\">: unsupported shape type" \
  "${render[@]}" --scene "$fixtures/cylinder.xml"
expect_2 "render a pbrt scene" "cannot load pbrt scenes; supported: gibench's JSON format (.json" \
  "${render[@]}" --scene "$fixtures/scene.pbrt"
expect_2 "render a bare OBJ" "cannot load bare Wavefront OBJ scenes" "${render[@]}" --scene "$fixtures/bare.obj"
expect_2 "render empty file" "empty.json" "${render[@]}" --scene "$fixtures/empty.json"
# render: absurd values
expect_2 "render negative spp" "--spp" render --scene "$f" --algorithm path --spp -1 --output "$work/out/r.exr"
expect_2 "render zero spp" "--spp" render --scene "$f" --algorithm path --spp 0 --output "$work/out/r.exr"
expect_2 "render huge spp" "--spp" render --scene "$f" --algorithm path --spp 1e30 --output "$work/out/r.exr"
expect_2 "render negative time" "--time" render --scene "$f" --algorithm path --time -1 --output "$work/out/r.exr"
expect_2 "render negative threads" "--threads" "${render[@]}" --scene "$f" --threads -1
expect_2 "render huge resolution" "--resolution" "${render[@]}" --scene "$f" --resolution 100000x100000
expect_2 "render zero resolution" "--resolution" "${render[@]}" --scene "$f" --resolution 0x16
expect_2 "render bad resolution" "--resolution" "${render[@]}" --scene "$f" --resolution 16by16
expect_2 "render unknown algorithm" "unknown algorithm" render --scene "$f" --algorithm nosuch --spp 1 --output "$work/out/r.exr"
expect_2 "render bad setting" "max_bounces" "${render[@]}" --scene "$f" --set max_bounces=-5
expect_2 "render setting not a number" "max_bounces" "${render[@]}" --scene "$f" --set max_bounces=lots
expect_2 "render no budget" "budget" render --scene "$f" --algorithm path --output "$work/out/r.exr"
expect_2 "render output is a folder" "out" render --scene "$f" --algorithm path --spp 1 --output "$work/out"
# An output that cannot be written is refused before the render, naming the folder.
expect_2 "render output not writable" "--out: /proc: cannot write into the folder" \
  render --scene "$f" --algorithm path --spp 1 --out /proc/r.exr
expect_2 "render output under a file" "--out: $fixtures/a-file: exists and is not a folder" \
  render --scene "$f" --algorithm path --spp 1 --out "$fixtures/a-file/r.exr"
expect_2 "render huge exposure" "--exposure" "${render[@]}" --scene "$f" --exposure 1000

# reference
store=$work/out/store
reference=(reference --spp 4 --resolution 8x8 --store "$store")
expect_2 "reference missing scene" "no-such.json" "${reference[@]}" --scene "$fixtures/no-such.json"
expect_2 "reference scene is a folder" "a-folder.json" "${reference[@]}" --scene "$fixtures/a-folder.json"
expect_2 "reference truncated JSON" "truncated.json" "${reference[@]}" --scene "$fixtures/truncated.json"
expect_2 "reference zero spp" "--spp" "${reference[@]}" --scene "$f" --spp 0
expect_2 "reference negative threads" "--threads" "${reference[@]}" --scene "$f" --threads -2
expect_2 "reference huge resolution" "--resolution" "${reference[@]}" --scene "$f" --resolution 20000x20000
expect_2 "reference missing external EXR" "no-such.exr" "${reference[@]}" --scene "$f" --external "$fixtures/no-such.exr"
expect_2 "reference garbage external EXR" "garbage.exr" "${reference[@]}" --scene "$f" --external "$fixtures/garbage.exr"
expect_2 "reference external is a folder" "empty-folder" "${reference[@]}" --scene "$f" --external "$fixtures/empty-folder"
expect_2 "reference store is a file" "a-file" reference --scene "$f" --spp 4 --resolution 8x8 --store "$fixtures/a-file"

# matrix
matrix=(matrix --out "$work/out/m" --store "$store")
expect_2 "matrix missing config" "no-such.json" "${matrix[@]}" --config "$fixtures/no-such.json"
expect_2 "matrix config is a folder" "a-folder.json" "${matrix[@]}" --config "$fixtures/a-folder.json"
expect_2 "matrix config FIFO" "fifo.json" "${matrix[@]}" --config "$fixtures/fifo.json"
expect_2 "matrix truncated config" "truncated.json" "${matrix[@]}" --config "$fixtures/truncated.json"
expect_2 "matrix malformed config" "malformed.json" "${matrix[@]}" --config "$fixtures/malformed.json"
expect_2 "matrix bad shard" "--shard" "${matrix[@]}" --shard 5/4
expect_2 "matrix shard not a fraction" "--shard" "${matrix[@]}" --shard half
expect_2 "matrix negative threads" "--threads" "${matrix[@]}" --threads -1
expect_2 "matrix watchdog negative" "--watchdog: -1: expected a factor of at least 2" \
  "${matrix[@]}" --watchdog -1
expect_2 "matrix watchdog below 2" "--watchdog: 1.5: expected a factor of at least 2" \
  "${matrix[@]}" --watchdog 1.5
expect_2 "matrix watchdog not a number" "--watchdog: ten: expected a factor" "${matrix[@]}" --watchdog ten
expect_2 "matrix watchdog nan" "--watchdog: nan: expected a factor" "${matrix[@]}" --watchdog nan
expect_2 "matrix watchdog seconds zero" "--watchdog-seconds: 0: expected a number of seconds above 0" \
  "${matrix[@]}" --watchdog-seconds 0
expect_2 "matrix watchdog seconds infinite" "--watchdog-seconds: inf: expected a number of seconds" \
  "${matrix[@]}" --watchdog-seconds inf
expect_2 "matrix watchdog seconds with a unit" "--watchdog-seconds: 30s: expected a number" \
  "${matrix[@]}" --watchdog-seconds 30s
expect_2 "matrix out is a file" "a-file" matrix --out "$fixtures/a-file" --store "$store" --shard 0/1000

# merge
mkdir -p "$fixtures/shard-truncated"
head -c 100 "$scenes/furnace.json" >"$fixtures/shard-truncated/results.json"
expect_2 "merge missing shard" "no-such-shard" merge "$fixtures/no-such-shard" --out "$work/out/merged"
expect_2 "merge empty shard folder" "empty-folder" merge "$fixtures/empty-folder" --out "$work/out/merged"
expect_2 "merge truncated results" "shard-truncated" merge "$fixtures/shard-truncated" --out "$work/out/merged"
expect_2 "merge shard is a file" "a-file" merge "$fixtures/a-file" --out "$work/out/merged"
expect_2 "merge without --out" "--out" merge "$fixtures/empty-folder"

# algorithms, scenes
expect_2 "algorithms extra argument" "extra" algorithms extra
expect_2 "scenes missing folder" "no-such-folder" scenes "$fixtures/no-such-folder"
expect_2 "scenes folder is a file" "a-file" scenes "$fixtures/a-file"

# stress
expect_2 "stress unknown algorithm" "unknown algorithm" stress --algorithm nosuch --out "$work/out/s"
expect_2 "stress unknown case" "unknown stress case" stress --case nosuch --out "$work/out/s"
expect_2 "stress out is a file" "not a folder" stress --case far-away-1e11 --out "$fixtures/a-file"
expect_2 "stress bad seed" "--seed" stress --seed -3 --out "$work/out/s"

echo "cli bad input: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
