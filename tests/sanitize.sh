#!/usr/bin/env bash
# sanitize.sh -- runs the given cmocka programs (the ThreadSanitizer builds of
# tests/sanitize.mk) one after the other and prints "tsan: N passed, M failed"; exits
# non-zero when any test failed or any program ended with a sanitizer report or a crash.
set -u
cd "$(dirname "$0")/.."
export BUILD=${BUILD:-build}
passed=0
failed=0
bad=()
for t in "$@"; do
    echo "== $t"
    out=$(mktemp)
    timeout "${TEST_TIMEOUT:-600}" "$t" 2>&1 | tee "$out"
    rc=${PIPESTATUS[0]}
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test(s)\./\1/p' "$out" | tail -1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test(s), listed below:/\1/p' "$out" | tail -1)
    passed=$((passed + ${p:-0}))
    failed=$((failed + ${f:-0}))
    if [ "$rc" -ne 0 ] || grep -q 'ThreadSanitizer\|runtime error:' "$out"; then
        bad+=("$t")
        [ "${f:-0}" -gt 0 ] || failed=$((failed + 1))
    fi
    rm -f "$out"
done
[ ${#bad[@]} -eq 0 ] || echo "failing: ${bad[*]}"
echo "tsan: $passed passed, $failed failed"
[ ${#bad[@]} -eq 0 ]
