#!/usr/bin/env bash
# bench.sh -- the soft-PLC benchmark (not a timed test; prints figures):
#  1. start latency of our class #1 at 0.4 ms against cyclictest at the same interval,
#     priority (SCHED_FIFO 90) and CPU (1), alternating runs in one invocation;
#  2. emulated X20CP1486 speed: simulated seconds per wall second, Figure 8.1 with empty programs.
# usage: bench.sh PLC_BIN [SECONDS_PER_RUN] [ROUNDS]
set -euo pipefail
plc=${1:?usage: bench.sh PLC_BIN [SECONDS] [ROUNDS]}
secs=${2:-${PLC_BENCH_SECONDS:-5}}
rounds=${3:-${PLC_BENCH_ROUNDS:-4}}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One real-time run at a time on this machine: the plc tests take the same lock
# (tests/plc_runtime/plc_rt_lock.h), so neither disturbs the other's figures.
if command -v flock >/dev/null; then
    exec 9>/tmp/plc_runtime_realtime.lock
    flock 9
fi

if ! command -v cyclictest >/dev/null; then
    echo "bench: cyclictest not found (Debian package rt-tests)" >&2
    exit 1
fi

echo "== start latency, 0.4 ms cycle, SCHED_FIFO 90, CPU 1, ${rounds} x ${secs} s each"
echo "kernel: $(uname -r); $(grep -c ^processor /proc/cpuinfo) CPUs; $(cat /sys/kernel/realtime 2>/dev/null | sed 's/1/PREEMPT_RT/' || true)"
for r in $(seq 1 "$rounds"); do
    cyclictest -p 90 -i 400 -a 1 -t 1 -m -q -D "$secs" -h 1000 > "$tmp/ct$r.txt" 2>/dev/null
    "$plc" run --config "$here/class1.cfg" --duration "$secs" --quiet \
        --profile "$tmp/plc$r.json" > /dev/null 2>&1 || true
done

python3 - "$tmp" "$rounds" "$here" <<'PY'
import json, sys, os
tmp, rounds = sys.argv[1], int(sys.argv[2])
sys.path.insert(0, sys.argv[3])
from latency_hist import quantile, cyclictest

def plc(path):
    d = json.load(open(path))
    k = d["classes"][0]
    hist = {b: c for b, c in k["histogram_us"]}
    if k["histogram_overflow"]:
        hist[1000] = k["histogram_overflow"]
    return hist, int(k["latency_us"]["max"])

tot = {"cyclictest": ({}, 0), "plc": ({}, 0)}
round_max = {"cyclictest": [], "plc": []}
print("%-6s %-12s %9s %10s %8s %10s %8s" % ("round", "tool", "samples", "median_us", "p99_us",
                                            "p99.9_us", "max_us"))
for r in range(1, rounds + 1):
    for name, fn, path in (("cyclictest", cyclictest, "ct%d.txt" % r), ("plc", plc, "plc%d.json" % r)):
        p = os.path.join(tmp, path)
        if not os.path.exists(p):
            print("%-6d %-12s  (no result)" % (r, name)); continue
        hist, mx = fn(p)
        print("%-6d %-12s %9d %10d %8d %10d %8d" % (r, "plc class#1" if name == "plc" else name,
              sum(hist.values()), quantile(hist, 0.5), quantile(hist, 0.99), quantile(hist, 0.999), mx))
        round_max[name].append(mx)
        h, m = tot[name]
        for b, c in hist.items():
            h[b] = h.get(b, 0) + c
        tot[name] = (h, max(m, mx))
(ch, cm), (ph, pm) = tot["cyclictest"], tot["plc"]
if ch and ph:
    cmed, pmed = quantile(ch, 0.5), quantile(ph, 0.5)
    c3, p3 = quantile(ch, 0.999), quantile(ph, 0.999)
    print("all    cyclictest   median %d us, p99.9 %d us, max %d us" % (cmed, c3, cm))
    print("all    plc class#1  median %d us, p99.9 %d us, max %d us" % (pmed, p3, pm))
    print("ratio plc/cyclictest: median %.2f, p99.9 %.2f, max %.2f (goal <= 1.5 at median and max)"
          % (pmed / max(cmed, 1), p3 / max(c3, 1), pm / max(cm, 1)))
    cr, pr = sorted(round_max["cyclictest"]), sorted(round_max["plc"])
    cmr, pmr = cr[(len(cr) - 1) // 2], pr[(len(pr) - 1) // 2]
    print("median of the per-round maxima: cyclictest %d us, plc %d us, ratio %.2f" %
          (cmr, pmr, pmr / max(cmr, 1)))
    print("(histograms have 1 us bins up to 999 us; 1000 means >= 1 ms)")
PY

echo "== emulated X20CP1486 speed, Figure 8.1 table, empty programs (10 us fixed cost each)"
"$plc" run --stub-missing --emulate x20cp1486 --duration 1000 --quiet 2>/dev/null | grep "emulation speed"
