#!/usr/bin/env bash
# bench_twin.sh BENCH -- the twin's cost per bus cycle: host time of every scenario, then
# callgrind's instructions of twin_bus_cycle per bus cycle (2500 cycles = 1 s per scenario).
set -eu
bench=$1
"$bench"
if ! command -v valgrind >/dev/null; then
    echo "twin: valgrind not installed: no instruction counts"
    exit 0
fi
cycles=2500
out=$(mktemp -d)
echo "twin: instructions per bus cycle (callgrind, twin_bus_cycle inclusive, $cycles cycles)"
for s in hold hold-no-coulomb sine; do
    valgrind --tool=callgrind --callgrind-out-file="$out/cg.$s" --toggle-collect=twin_bus_cycle \
        "$bench" "$s" "$cycles" >/dev/null 2>"$out/log.$s"
    ir=$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$out/cg.$s")
    [ -n "$ir" ] || ir=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$out/cg.$s")
    printf '  %-16s %12d instructions per bus cycle\n' "$s" $((ir / cycles))
done
rm -rf "$out"
