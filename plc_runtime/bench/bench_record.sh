#!/usr/bin/env bash
# bench_record.sh -- what the per-cycle record costs class #1 (not a timed test; prints
# figures, docs/ring.md): 1. real time, class #1 at 0.4 ms without a record of 32 LREAL,
# with one polled and with a consumer woken each cycle, alternating runs in one invocation,
# start latency and cycle time and their ratios; 2. host ns of a class-#1 cycle in a loop,
# and instructions per class-#1 hand-over without and with the record (valgrind callgrind).
# usage: bench_record.sh BENCH_BIN [SECONDS_PER_RUN] [ROUNDS]
set -euo pipefail
bin=${1:?usage: bench_record.sh BENCH_BIN [SECONDS] [ROUNDS]}
secs=${2:-5}
rounds=${3:-4}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin" "$secs" "$rounds"
echo "== host ns of one class-#1 cycle in a loop (latch, program, hand-over; the consumer's"
echo "   reads in the same thread every 1000 cycles), 10^6 cycles"
"$bin" --count 1000000
"$bin" --count 1000000 ring

if ! command -v valgrind >/dev/null; then
    echo "bench_record: valgrind not found: no instruction counts" >&2
    exit 0
fi
k=20000
echo "== instructions per class-#1 hand-over (valgrind --tool=callgrind, $k hand-overs)"
# Inclusive instructions of one function over the run, per hand-over.
per() {   # per FUNCTION VARIANT
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" --toggle-collect="$1" \
        "$bin" --count "$k" $2 > /dev/null 2>&1
    awk -v k="$k" '/^totals:/ { printf "%.1f", $2 / k; exit }' "$tmp/cg.out"
}
end0=$(per plc_class_end "")
end1=$(per plc_class_end ring)
ho0=$(per plc_handover_class1 "")
fill=$(per plc_record_fill ring)
echo "plc_class_end (publish + hand-over to the clients): ${end0} without the record, ${end1} with it"
echo "plc_handover_class1 without a record (count and futex word): ${ho0}"
echo "plc_record_fill, one record of 32 LREAL (256 bytes): ${fill}"
