#!/usr/bin/env bash
# fuzz.sh BUILD SECONDS TARGET... -- one libFuzzer campaign of SECONDS per target, started
# from the committed seeds (tests/fuzz/corpus/<target>) and the inputs of earlier campaigns
# (BUILD/corpus/<target>); prints one line per target: executions, corpus size, findings.
# A finding (BUILD/findings/<target>/crash-*) makes the script exit 1: fix it, then commit
# the input into tests/fuzz/corpus/<target>/ as its regression seed.
set -u
cd "$(dirname "$0")/../.."
build=$1 seconds=$2
shift 2
status=0
for t in "$@"; do
    work="$build/corpus/$t" found="$build/findings/$t" log="$build/fuzz_$t.log"
    mkdir -p "$work" "$found"
    "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 -close_fd_mask=2 \
        -max_len=4096 -timeout=10 -artifact_prefix="$found/" "$work" "tests/fuzz/corpus/$t" \
        > "$log" 2>&1
    rc=$?
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    crashes=$(find "$found" -type f | wc -l)
    printf 'fuzz %-12s %6s s  %12s executions  corpus %5s inputs  findings %s\n' "$t" \
        "$seconds" "${execs:-?}" "$(find "$work" -type f | wc -l)" "$crashes"
    if [ "$rc" -ne 0 ] || [ "$crashes" -gt 0 ]; then
        status=1
        echo "  see $log and $found/"
    fi
done
exit $status
