#!/usr/bin/env bash
# `gibench slurm` against a real Slurm: starts munged, slurmctld and slurmd for one node (this
# machine) with their state, spool, sockets and logs in a temporary folder, submits a tiny
# matrix, waits for the merge job and compares the merged results with a local run of the
# same matrix (same cells and statuses, bit-identical images). Then: a deleted cell.json is
# the only cell a re-submission runs; a task cancelled mid-cell commits nothing; and with the
# jobs submitted by hand (submit.sh), a failing reference task cancels its cells while the
# merge still runs. The daemons it started are stopped by their pid files on any exit, the
# temporary folder removed. About 50 s here.
# Usage: slurm_test.sh PATH/TO/gibench SOURCE_DIR
# Exit 77 (ctest SKIP_RETURN_CODE) when Slurm or munge is not installed
# (scripts/setup.sh --slurm installs them); needs root, as the daemons run as root.
set -euo pipefail
gibench=$(realpath "$1")
source_dir=$(cd "$2" && pwd)
start_seconds=$SECONDS

for program in munged slurmctld slurmd sbatch squeue scontrol; do
  if ! command -v "$program" >/dev/null; then
    echo "slurm test skipped: $program is not installed (scripts/setup.sh --slurm)"
    exit 77
  fi
done
if [ "$(id -u)" -ne 0 ]; then
  echo "slurm test skipped: starting slurmctld and slurmd needs root"
  exit 77
fi

work=$(mktemp -d /tmp/gibench-slurm.XXXXXX)
chmod 755 "$work"
# The shared output folder's name holds a space, a quote and a percent sign: the scripts must
# quote every path (shell and #SBATCH lines) and escape Slurm's log file patterns.
out="$work/out 100% it's"
cleanup() {
  local status=$?
  # Daemons stop by the pid files they wrote (never by name: other Slurm or munge instances
  # on this machine are not ours). slurmd first, so no job step outlives it.
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munged.pid"; do
    [ -s "$pid_file" ] || continue
    local pid
    pid=$(cat "$pid_file")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$status" -ne 0 ] && [ -d "$work" ]; then
    echo "slurm test failed (exit $status); daemon and job logs:"
    tail -n 20 "$work"/*.log "$out"/slurm/logs/* 2>/dev/null || true
  fi
  rm -rf "$work"
  echo "slurm test: $((SECONDS - start_seconds)) s"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  echo "FAIL: $*"
  exit 1
}

# munge: its own key copy, socket and pid file, so a system munged (if any) is untouched.
# The key is the package's if readable, otherwise a fresh one (mungekey, or 1 KiB from
# /dev/urandom as the munge documentation allows).
if [ -r /etc/munge/munge.key ]; then
  cp /etc/munge/munge.key "$work/munge.key"
elif command -v mungekey >/dev/null; then
  mungekey --create --keyfile="$work/munge.key"
else
  dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
fi
chmod 600 "$work/munge.key"
mkdir -m 700 "$work/munge"
munged --key-file="$work/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge.seed" \
  --force

node=$(hostname -s)
# Ports away from Slurm's defaults (6817, 6818): a cluster daemon on this machine keeps its.
base_port=$((17000 + RANDOM % 2000))
mkdir -p "$work/state" "$work/spool"
export SLURM_CONF=$work/slurm.conf
# One node, this machine, named as slurmd names itself (hostname -s) and reached over the
# loopback address, so the test needs no resolvable host name; 2 CPUs, no cgroups.
cat >"$SLURM_CONF" <<CONF
ClusterName=gibench-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$base_port
SlurmdPort=$((base_port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
MinJobAge=600
SlurmdTimeout=60
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -c -i
slurmd -c

for _ in $(seq 1 100); do
  scontrol show node "$node" 2>/dev/null | grep -qE "State=(IDLE|MIXED|ALLOCATED)" && break
  sleep 0.2
done
scontrol show node "$node" | grep -qE "State=(IDLE|MIXED|ALLOCATED)" ||
  fail "the node did not come up: $(scontrol show node "$node" 2>&1 | grep State)"
echo "slurm up after $((SECONDS - start_seconds)) s"

# The tiny matrix: 2 scenes at 16x16, path and whitted, sample budgets only (images are then
# deterministic per seed), 2 seeds, 32-sample references.
scenes=$source_dir/scenes
cat >"$work/matrix.json" <<JSON
{"format": 1, "name": "slurm-test",
 "scenes": ["$scenes/furnace.json", "$scenes/cornell-box.json"],
 "resolution": [16, 16], "algorithms": [{"name": "path"}, {"name": "whitted"}],
 "budgets": [{"samples": 2}, {"samples": 4}], "seeds": [1, 2], "reference": {"samples": 32}}
JSON
cells=16

"$gibench" matrix --config "$work/matrix.json" --out "$work/local" --store "$work/local-store" \
  >"$work/local.log" 2>&1 || fail "the local run failed: $(tail -n 5 "$work/local.log")"

wait_for_job() {  # JOB_ID: until slurmctld no longer lists it as pending or running
  local job=$1
  for _ in $(seq 1 600); do
    local state
    state=$(scontrol show job "$job" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n 1)
    case "$state" in
      JobState=PENDING | JobState=RUNNING | JobState=CONFIGURING | JobState=COMPLETING | "") ;;
      *)
        echo "$state"
        return 0
        ;;
    esac
    sleep 0.5
  done
  fail "job $job did not finish in 5 minutes"
}
job_id() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$@"; }

"$gibench" slurm --config "$work/matrix.json" --out "$out" --store "$work/store" \
  --max-parallel 2 --submit >"$work/submit.log" 2>&1 ||
  fail "gibench slurm --submit failed: $(cat "$work/submit.log")"
cat "$work/submit.log"
grep -q "16 cells, 16 to run (0 committed), 2 references to build" "$work/submit.log" ||
  fail "unexpected plan"
merge_job=$(job_id "$out/slurm/jobs.json" merge)
state=$(wait_for_job "$merge_job")
[ "$state" = "JobState=COMPLETED" ] || fail "merge job ended $state"
echo "merge job done after $((SECONDS - start_seconds)) s"
for role in references cells; do
  state=$(wait_for_job "$(job_id "$out/slurm/jobs.json" "$role")")
  [ "$state" = "JobState=COMPLETED" ] || fail "$role job ended $state"
done
[ "$(wc -l <"$out/slurm/manifest.txt")" -eq "$cells" ] || fail "manifest is not one line per cell"
[ -s "$out/slurm/logs/cells-$(job_id "$out/slurm/jobs.json" cells)_0.out" ] ||
  fail "no log of cell task 0 in $out/slurm/logs"
[ "$(find "$work/store/references" -name provenance.json | wc -l)" -eq 2 ] ||
  fail "the reference array did not build the two references"

compare() {  # compares the merged distributed results with the local run
  python3 - "$work/local" "$out" "$cells" <<'PY'
import filecmp, json, os, struct, sys

def exr_without_date(path):
    """The EXR's bytes less its capDate header attribute (OpenImageIO stamps the writing
    time): header attributes are name, NUL, type, NUL, int32 size, value; an empty name ends them."""
    data = open(path, "rb").read()
    at, kept = 8, [data[:8]]
    while data[at] != 0:
        name_end = data.index(b"\0", at)
        type_end = data.index(b"\0", name_end + 1)
        size = struct.unpack_from("<i", data, type_end + 1)[0]
        end = type_end + 5 + size
        if data[at:name_end] != b"capDate":
            kept.append(data[at:end])
        at = end
    kept.append(data[at:])
    return b"".join(kept)


local_dir, slurm_dir, cells = sys.argv[1], sys.argv[2], int(sys.argv[3])
a, b = (json.load(open(os.path.join(d, "results.json"))) for d in (local_dir, slurm_dir))
assert b["complete"] and b["cells_finished"] == cells, (b["complete"], b["cells_finished"])
assert [c["id"] for c in a["cells"]] == [c["id"] for c in b["cells"]]
assert b["summary"] == a["summary"], (a["summary"], b["summary"])
identical = 0
for x, y in zip(a["cells"], b["cells"]):
    assert x["status"] == y["status"], (x["id"], x["status"], y["status"])
    assert y["host"] and y["cpu"], y["id"]
    if x["status"] != "ok":
        continue
    assert x["passes"] == y["passes"] and x["final_metrics"] == y["final_metrics"], x["id"]
    exr = (os.path.join(d, c["images"]["exr"]) for d, c in ((local_dir, x), (slurm_dir, y)))
    assert exr_without_date(next(exr)) == exr_without_date(next(exr)), x["id"]
    assert filecmp.cmp(os.path.join(local_dir, x["images"]["png"]),
                       os.path.join(slurm_dir, y["images"]["png"]), shallow=False), x["id"]
    identical += 1
for scene, derived in b["derived"].items():
    assert derived["machines"]["mixed_cpus"] is False, scene
    assert derived["equal_samples"] == a["derived"][scene]["equal_samples"], scene
print(f"compare: {len(b['cells'])} cells match the local run, {identical} with identical images")
PY
}
compare || fail "the distributed results differ from the local run"

# A task that died leaves no cell.json; re-submitting runs exactly the missing cells (here
# one), skips the references already stored, and the merge gives the same results again.
victim=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['cells'][5]['id'])" \
  "$out/results.json")
rm "$out/cells/$victim/cell.json"
"$gibench" slurm --config "$work/matrix.json" --out "$out" --store "$work/store" \
  --submit >"$work/resubmit.log" 2>&1 || fail "re-submission failed: $(cat "$work/resubmit.log")"
cat "$work/resubmit.log"
grep -q "16 cells, 1 to run (15 committed), 0 references to build" "$work/resubmit.log" ||
  fail "re-submission does not plan exactly the missing cell"
grep -q "^#SBATCH --array=5$" "$out/slurm/cells.sbatch" || fail "cell array is not just task 5"
[ ! -e "$out/slurm/references.sbatch" ] || fail "a stale references script was left"
state=$(wait_for_job "$(job_id "$out/slurm/jobs.json" merge)")
[ "$state" = "JobState=COMPLETED" ] || fail "second merge job ended $state"
compare || fail "the re-submitted run differs from the local run"

# A task cancelled mid-cell (what preemption or a time limit does) commits nothing: the cell
# has no cell.json, the merge job still runs, writes results that say they are incomplete and
# ends FAILED (merge exits 1 when cells are missing), and the next plan lists the cell as
# missing. The reference is the one stored above, so no reference job.
cat >"$work/long.json" <<JSON
{"format": 1, "name": "slurm-cancel", "scenes": ["$scenes/furnace.json"],
 "resolution": [16, 16], "algorithms": [{"name": "path"}],
 "budgets": [{"samples": 100000000}], "seeds": [1], "reference": {"samples": 32}}
JSON
"$gibench" slurm --config "$work/long.json" --out "$work/long" --store "$work/store" --submit \
  >"$work/long.log" 2>&1 || fail "submitting the long cell failed: $(cat "$work/long.log")"
grep -q "1 cells, 1 to run (0 committed), 0 references to build" "$work/long.log" ||
  fail "the long matrix should reuse the stored reference"
long_cells=$(job_id "$work/long/slurm/jobs.json" cells)
for _ in $(seq 1 100); do
  scontrol show job "$long_cells" | grep -q "JobState=RUNNING" && break
  sleep 0.2
done
sleep 1
scancel "$long_cells"
state=$(wait_for_job "$(job_id "$work/long/slurm/jobs.json" merge)")
[ "$state" = "JobState=FAILED" ] || fail "merge after a cancelled cell ended $state"
grep -q "1 cell is missing" "$work/long/slurm/logs/"merge-*.out ||
  fail "the merge log does not say a cell is missing"
[ -z "$(find "$work/long/cells" -name cell.json 2>/dev/null)" ] || fail "a cancelled task left a cell.json"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert not r['complete'] and r['cells_finished'] == 0" \
  "$work/long/results.json" || fail "results of a cancelled run should say incomplete"
"$gibench" slurm --config "$work/long.json" --out "$work/long" --store "$work/store" \
  >"$work/long2.log" 2>&1 || fail "planning after the cancel failed"
grep -q "1 cells, 1 to run (0 committed)" "$work/long2.log" || fail "the cancelled cell is not planned again"

# Submitted by hand with submit.sh, and a reference task fails: the cells that depend on it
# are cancelled rather than left pending, and the merge job still runs (and fails: every cell
# is missing).
sed 's/"samples": 32}/"samples": 8}/' "$work/long.json" >"$work/broken-ref.json"
"$gibench" slurm --config "$work/broken-ref.json" --out "$work/broken" --store "$work/store" \
  >"$work/broken.log" 2>&1 || fail "writing the scripts failed: $(cat "$work/broken.log")"
echo "exit 3" >"$work/broken/slurm/references.txt"
bash "$work/broken/slurm/submit.sh" >"$work/broken-submit.log" 2>&1 ||
  fail "submit.sh failed: $(cat "$work/broken-submit.log")"
read -r broken_refs broken_cells broken_merge < <(sed -n \
  's/^submitted: references job \([0-9]*\), cells job \([0-9]*\), merge job \([0-9]*\)$/\1 \2 \3/p' \
  "$work/broken-submit.log")
[ -n "$broken_merge" ] || fail "submit.sh printed no job ids: $(cat "$work/broken-submit.log")"
state=$(wait_for_job "$broken_merge")
[ "$state" = "JobState=FAILED" ] || fail "merge after a failed reference ended $state"
[ -s "$work/broken/results.json" ] || fail "the merge after a failed reference wrote no results"
[ "$(wait_for_job "$broken_refs")" = "JobState=FAILED" ] || fail "the reference job did not fail"
[ "$(wait_for_job "$broken_cells")" = "JobState=CANCELLED" ] || fail "the cells were not cancelled"

echo "slurm test passed"
