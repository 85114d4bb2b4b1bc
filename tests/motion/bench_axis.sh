#!/usr/bin/env bash
# bench_axis.sh -- instructions per bus cycle of the four Axis programs (their cyclic
# function, callgrind collection toggled on it: set-up, the fake drives and the runtime
# excluded), over CYCLES cycles of a cyclic move on all four axes.
# usage: tests/motion/bench_axis.sh BENCH_BINARY [CYCLES]
set -euo pipefail
bin=$1
cycles=${2:-2500}
log=$(mktemp)
out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect=axis_cyclic \
    "$bin" "$cycles" 2>"$log")
ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$log" | tail -1)
rm -f "$log"
total=$(sed -n 's/^cycles \([0-9]*\)/\1/p' <<<"$out")
[ "$(grep -c 'cyclic_active 1 error 0$' <<<"$out")" = 4 ] ||
    { echo "bench_axis: not every axis followed the move:"; echo "$out"; exit 1; }
printf '%-40s %12s\n' "Axis_00..Axis_03 (4 axes, cyclic move)" "instr/cycle"
printf '%-40s %12d\n' "four Axis programs, one bus cycle" $(( ir / total ))
printf '%-40s %12d\n' "one Axis program" $(( ir / total / 4 ))
