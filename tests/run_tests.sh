#!/usr/bin/env bash
# run_tests.sh -- runs the cmocka program of every tests/*/test_*.c and the pytest suites,
# then prints one closing line "tests: N passed, M failed". Exits non-zero when any test
# failed.
set -u
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
export BUILD
export DELTA_BIN="$PWD/$BUILD/bin/delta"

# The MODEL.md test vectors: the spec's own file beside the repository when it is there,
# else the copy committed with the tests (`make check-vectors`, run by `make test`, keeps the two
# equal), so a clean clone on a machine without ../shared runs every test as well.
if [ -z "${MODEL_VECTORS:-}" ]; then
    if [ -f ../shared/vectors/model-vectors.json ]; then
        MODEL_VECTORS="$(cd .. && pwd)/shared/vectors/model-vectors.json"
    else
        MODEL_VECTORS="$PWD/tests/cli/model-vectors.json"
    fi
fi
export MODEL_VECTORS

passed=0
failed=0
failed_units=()

count_cmocka() {  # $1 = output file
    local p f
    p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test(s)\./\1/p' "$1" | tail -1)
    f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test(s), listed below:/\1/p' "$1" | tail -1)
    passed=$((passed + ${p:-0}))
    failed=$((failed + ${f:-0}))
}

# One program per tests/<area>/test_*.c (tests/tests.mk): taken from the sources, so a
# stale binary of a removed test does not run and a missing one counts as a failure. A
# program that hangs is stopped after TEST_TIMEOUT seconds and fails, so CI never waits
# forever.
TEST_TIMEOUT=${TEST_TIMEOUT:-600}
for src in $(ls tests/*/test_*.c 2>/dev/null | sort); do
    t="$BUILD/${src%.c}"
    echo "== $t"
    out=$(mktemp)
    timeout "$TEST_TIMEOUT" "$t" 2>&1 | tee "$out"
    rc=${PIPESTATUS[0]}
    [ "$rc" -eq 124 ] && echo "run_tests: $t stopped after ${TEST_TIMEOUT} s"
    count_cmocka "$out"
    if [ "$rc" -ne 0 ]; then
        failed_units+=("$t")
        # A crash reports no count: make sure it still counts as a failure.
        grep -q '^\[  FAILED  \]' "$out" || failed=$((failed + 1))
    fi
    rm -f "$out"
done

if ls tests/*/test_*.py >/dev/null 2>&1; then
    echo "== pytest"
    out=$(mktemp)
    .venv/bin/python -m pytest -q tests 2>&1 | tee "$out"
    rc=${PIPESTATUS[0]}
    p=$(grep -Eo '[0-9]+ passed' "$out" | tail -1 | grep -Eo '[0-9]+')
    f=$(grep -Eo '[0-9]+ (failed|error)' "$out" | awk '{s+=$1} END {print s+0}')
    passed=$((passed + ${p:-0}))
    failed=$((failed + ${f:-0}))
    if [ "$rc" -ne 0 ] && [ "$rc" -ne 5 ]; then
        failed_units+=("pytest")
        [ "${f:-0}" -gt 0 ] || failed=$((failed + 1))
    fi
    rm -f "$out"
fi

if [ ${#failed_units[@]} -gt 0 ]; then
    echo "failing: ${failed_units[*]}"
fi
echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ ${#failed_units[@]} -eq 0 ]
