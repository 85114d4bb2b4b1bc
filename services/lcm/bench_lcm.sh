#!/usr/bin/env bash
# bench_lcm.sh -- what recording every class-#1 cycle over LCM costs (not a timed test; prints
# figures, docs/recording.md): 1. real time, the shipped table for SECONDS without and with
# `--record` (alternating, ROUNDS each), class #1's start latency and cycle time and their
# ratios, the log checked (every cycle, in order, no gap) and its size per minute;
# 2. instructions per class-#1 cycle without and with the recorder (valgrind callgrind).
# usage: bench_lcm.sh PLC TYPES_DIR [SECONDS] [ROUNDS]
set -euo pipefail
plc=${1:?usage: bench_lcm.sh PLC TYPES_DIR [SECONDS] [ROUNDS]}
types=${2:?usage: bench_lcm.sh PLC TYPES_DIR [SECONDS] [ROUNDS]}
secs=${3:-60}
rounds=${4:-1}
py=${PYTHON:-.venv/bin/python}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export PLC_CONSOLE_SOCKET=$tmp/console.sock

echo "== real time, tasks/tasks.cfg, $secs s per run, $rounds round(s)"
# --reaction log: a host stall of this machine (a violation) is counted, the run goes on;
# exit status 2 (the run had violations) is a figure here, not a failure.
run() {
    local rc=0
    "$plc" run --duration "$secs" --quiet --reaction log "$@" > /dev/null 2>> "$tmp/err" || rc=$?
    [ "$rc" -eq 0 ] || [ "$rc" -eq 2 ] || { cat "$tmp/err" >&2; exit 1; }
}
for r in $(seq 1 "$rounds"); do
    run --profile "$tmp/off$r.json"
    run --profile "$tmp/on$r.json" --record "$tmp/on$r.lcmlog"
done
grep "service 'lcm'" "$tmp/err" || true
PYTHONPATH=$types "$py" - "$tmp" "$rounds" "$secs" <<'PY'
import json, os, statistics, sys
import lcm
from plc_lcm import cycle_t
tmp, rounds, secs = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
def class1(path):
    c = json.load(open(path))["classes"][0]
    p99 = c["latency_p99_us"]   # null: past the profile's histogram (1 ms)
    return (c["cycles"], c["latency_us"]["mean"], p99 if p99 is not None else float("nan"),
            c["latency_us"]["max"],
            c["run_us"]["mean"], c["violations"])
rows = {"off": [], "on": []}
for r in range(1, rounds + 1):
    for v in rows:
        rows[v].append(class1(os.path.join(tmp, "%s%d.json" % (v, r))))
    log = os.path.join(tmp, "on%d.lcmlog" % r)
    nums, gaps = [], 0
    for ev in lcm.EventLog(log, "r"):
        if ev.channel == "PLC_CYCLE":
            nums.append(cycle_t.decode(ev.data).cycle)
        elif ev.channel == "PLC_GAP":
            gaps += 1
    inorder = nums == list(range(nums[0], nums[0] + len(nums)))
    cycles = rows["on"][-1][0]
    size = os.path.getsize(log)
    print("round %d: log of %d cycles (class #1 ran %d), in order: %s, gap messages: %d; "
          "%.1f MB, %.1f MB per minute; violations without / with: %d / %d"
          % (r, len(nums), cycles, inorder, gaps, size / 1e6, size / 1e6 * 60 / secs,
             rows["off"][-1][5], rows["on"][-1][5]))
med = {v: [statistics.median(x[i] for x in rows[v]) for i in range(5)] for v in rows}
print("class #1 at 0.4 ms        latency mean   p99     max      cycle time mean")
for v, name in (("off", "without recording"), ("on", "with --record")):
    m = med[v]
    print("%-24s %8.2f us %5.0f us %8.1f us %8.2f us" % (name, m[1], m[2], m[3], m[4]))
print("ratio with / without     %8.2f    %5.2f    %8.2f    %8.2f" % tuple(
    med["on"][i] / med["off"][i] for i in (1, 2, 3, 4)))
PY

if ! command -v valgrind >/dev/null; then
    echo "bench_lcm: valgrind not found: no instruction counts" >&2
    exit 0
fi
k=5000
echo "== instructions per class-#1 cycle (valgrind --tool=callgrind, emulated, $k class-#1 cycles)"
per() {   # per FUNCTION[,FUNCTION...] [plc run options...]: inclusive instructions per class-#1 cycle
    local toggles=()
    IFS=, read -ra fs <<< "$1"
    for f in "${fs[@]}"; do toggles+=(--toggle-collect="$f"); done
    shift
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "${toggles[@]}" \
        "$plc" run --emulate x20cp1486 --cycles "$k" --quiet "$@" > /dev/null 2>&1
    awk -v k="$k" '/^totals:/ { printf "%.1f", $2 / k; exit }' "$tmp/cg.out"
}
end0=$(per plc_class_end)
end1=$(per plc_class_end --record "$tmp/cg.lcmlog")
cyc=plc_class_begin,plc_class_run_program,plc_class_end
job0=$(per $cyc)
job1=$(per $cyc --record "$tmp/cg.lcmlog")
poll=$(per recorder_poll --record "$tmp/cg.lcmlog")
awk -v a="$end0" -v b="$end1" -v c="$job0" -v d="$job1" -v p="$poll" 'BEGIN {
    printf "plc_class_end (publish, hand-over, the record): %s without, %s with: ratio %.2f\n", a, b, b / a
    printf "the cyclic work (plc_class_begin + the programs + plc_class_end, every class): %s without, %s with: ratio %.3f\n", c, d, d / c
    printf "the recorder between the cycles (recorder_poll: read, encode, write; not class #1): %s\n", p }'
