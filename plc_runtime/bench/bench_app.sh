#!/usr/bin/env bash
# bench_app.sh -- the thesis application (`make bench`, target bench-app-rt; prints figures, not
# a timed test):
#  1. real time on the 2 cores: cyclictest (rt-tests) for SECONDS at class #1's interval
#     (0.4 ms), priority (SCHED_FIFO 90) and CPU (1), then the application's own table
#     (tasks/tasks.cfg: every program, the twin on the non-real-time CPU 0) for SECONDS under
#     plc_rt_run, commanded through the 9.6 move and back home again and again
#     (tests/twin/bench_app_rt.c), with reaction log (a host stall is counted, the run goes
#     on): the motions, its cycle-time violations, the twin's late and skipped bus cycles, and
#     class #1's start latency (the runtime's histogram) against cyclictest's: the run alone on
#     class #1's CPU before, and a second cyclictest at the same time as the application, on
#     CPU 0 (the twin's; a few us of its 0.4 ms taken), so the host's stalls of that minute
#     show in both;
#  2. the closed loop (application + twin) in emulated X20CP1486 time: `plc demo thesis-100
#     --ff exact` and `plc demo tour`, emulated seconds per wall second.
# usage: bench_app.sh PLC_BIN BENCH_APP_RT_BIN [SECONDS]
set -euo pipefail
plc=${1:?usage: bench_app.sh PLC_BIN BENCH_APP_RT_BIN [SECONDS]}
app=${2:?usage: bench_app.sh PLC_BIN BENCH_APP_RT_BIN [SECONDS]}
secs=${3:-${PLC_APP_BENCH_SECONDS:-60}}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One real-time run at a time on this machine (tests/plc_runtime/plc_rt_lock.h).
if command -v flock >/dev/null; then
    exec 9>/tmp/plc_runtime_realtime.lock
    flock 9
fi
if ! command -v cyclictest >/dev/null; then
    echo "bench: cyclictest not found (Debian package rt-tests, mk/debian-packages.txt)" >&2
    exit 1
fi

echo "== the application in real time: ${secs} s cyclictest, then ${secs} s of moves (tasks/tasks.cfg, twin)"
echo "kernel: $(uname -r); $(grep -c ^processor /proc/cpuinfo) CPUs; load average $(cut -d' ' -f1-3 /proc/loadavg)"
cyclictest -p 90 -i 400 -a 1 -t 1 -m -q -D "$secs" -h 1000 > "$tmp/ct.txt" 2>/dev/null
cyclictest -p 90 -i 400 -a 0 -t 1 -m -q -D "$secs" -h 1000 > "$tmp/ct0.txt" 2>/dev/null &
ct0=$!
"$app" "$secs" "$tmp/plc.json" 2> "$tmp/plc.err" || true
wait "$ct0" || true

python3 - "$tmp" "$(cd "$(dirname "$0")" && pwd)" <<'PY'
import json, os, sys
tmp = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from latency_hist import quantile, cyclictest

path = os.path.join(tmp, "plc.json")
if not os.path.exists(path):
    print("bench_app_rt wrote no profile:")
    print(open(os.path.join(tmp, "plc.err")).read())
    sys.exit(1)
d = json.load(open(path))
k = d["classes"][0]
ph = {b: c for b, c in k["histogram_us"]}
if k["histogram_overflow"]:
    ph[1000] = k["histogram_overflow"]
pm = int(k["latency_us"]["max"])
ch, cm = cyclictest(os.path.join(tmp, "ct.txt"))
c0h, c0m = cyclictest(os.path.join(tmp, "ct0.txt"))
io = d.get("io", {})
print("run: %.1f s, class #1 %d cycles, %d cycle-time violations (all classes %d); "
      "twin: %d bus cycles, %d late, %d skipped, host time per bus cycle mean %.1f us, max %.1f us"
      % (d["elapsed_s"], k["cycles"], k["violations"], d["violations"], io.get("bus_cycles", 0),
         io.get("late", 0), io.get("skipped", 0), io.get("cycle_us", {}).get("mean", 0),
         io.get("cycle_us", {}).get("max", 0)))
for c in d["classes"]:
    if c["violations"]:
        print("  class #%d: %d violations of %d cycles" % (c["class"], c["violations"], c["cycles"]))
print("%-32s %9s %10s %8s %10s %8s" % ("start latency", "samples", "median_us", "p99_us", "p99.9_us", "max_us"))
for name, h, m in (("cyclictest", ch, cm), ("plc class#1", ph, pm),
                   ("cyclictest, CPU 0, the same run", c0h, c0m)):
    if h:
        print("%-32s %9d %10d %8d %10d %8d" % (name, sum(h.values()), quantile(h, 0.5),
              quantile(h, 0.99), quantile(h, 0.999), m))
for label, h, m in (("cyclictest before", ch, cm), ("cyclictest the same run", c0h, c0m)):
    if h and ph:
        print("ratio plc/%s: median %.2f, p99.9 %.2f, max %.2f"
              % (label, quantile(ph, 0.5) / max(quantile(h, 0.5), 1),
                 quantile(ph, 0.999) / max(quantile(h, 0.999), 1), pm / max(m, 1)))
print("(1 us bins up to 999 us; 1000 means >= 1 ms)")
PY

echo "== the closed loop (application + twin) in emulated X20CP1486 time"
for move in "thesis-100 --ff exact" "tour"; do
    start=$(date +%s.%N)
    # shellcheck disable=SC2086 # the move and its options as words
    "$plc" demo $move --profile > "$tmp/demo.txt" 2>&1 || true
    end=$(date +%s.%N)
    virt=$(sed -n 's/.*(virtual time), \([0-9.]*\) s virtual.*/\1/p' "$tmp/demo.txt" | head -1)
    ok=$(grep -c '"reached": true' "$tmp/demo.txt" || true)
    all=$(grep -c '"reached"' "$tmp/demo.txt" || true)
    python3 -c "import sys; v, a, b = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]); \
print('plc demo %-22s %.2f s emulated in %.2f s wall: %.1fx real time (%s of %s motions reached)' \
% (sys.argv[1], v, b - a, v / (b - a), sys.argv[5], sys.argv[6]))" \
        "$move" "${virt:-0}" "$start" "$end" "$ok" "$all"
done
