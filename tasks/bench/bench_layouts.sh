#!/bin/sh
# bench_layouts.sh -- `make bench-layouts` (part of `make bench`): the measured cost table,
# the instructions of one class-#1 cycle of each shipped layout against the targets of
# issue 9 (<= 15,000 with the exact model as feed-forward, the thesis layout; <= 30,000 with
# both dynamic models in class #1 as well), the worst-case demand `plc check` derives from
# the table, and the emulated X20CP1486 profile of both layouts (the application on the
# twin, at rest after power-on: the profile's net times are the table's costs).
# usage: bench_layouts.sh PLC [SECONDS]
set -eu
PLC=${1:-build/bin/plc}
SECONDS_RUN=${2:-10}
TABLE=tasks/costs.cfg
echo "== cost table $TABLE (make bench-costs rewrites it)"
sed -n '/^\[instructions\]/,$p' "$TABLE"
# The class-#1 programs of a layout, summed from the table: an upper bound of one cycle
# (each program at its own worst case).
class1_sum() {
    awk -v table="$TABLE" '
        BEGIN { while ((getline l < table) > 0) { sub(/#.*/, "", l); if (split(l, w, "=") == 2) {
                    gsub(/ /, "", w[1]); gsub(/ /, "", w[2]); n[w[1]] = w[2] } } }
        /^\[/ { in1 = ($0 ~ /^\[class 1\]/) }
        in1 && /^programs *=/ { sub(/^programs *= */, ""); sub(/#.*/, ""); gsub(/,/, " ")
            for (i = 1; i <= NF; i++) s += n[$i] }
        END { print s + 0 }' "$1"
}
verdict() { [ "$1" -le "$2" ] && echo "within the target" || echo "OVER the target"; }
echo
echo "== one class-#1 cycle (instructions, x86-64 gcc -O2)"
t=$(class1_sum tasks/tasks.cfg)
c=$(class1_sum tasks/tasks-class1.cfg)
echo "thesis layout (tasks.cfg), sum of the class-#1 worst cases: $t (target <= 15000, exact model as feed-forward): $(verdict "$t" 15000)"
echo "both models in class #1 (tasks-class1.cfg), sum of the worst cases: $c (target <= 30000): $(verdict "$c" 30000)"
echo "measured, per test program (the test_main1_twin median: a closed-loop move with the exact model):"
w=$(sed -n 's/^#   main1\/test_main1_twin: \([0-9]*\) .*/\1/p' "$TABLE")
[ -n "$w" ] && echo "measured worst cycle of the closed-loop move with the exact model (test_main1_twin): $w (target <= 15000): $(verdict "$w" 15000)"
# the once-per-event cycles, thesis layout: an error recorded (test_error_handling: drive
# fault, lag error, safe stop, failures, during moves), a parameter set applied with Initial
# asked for it, a warm restart (test_app_params)
for t in test_error_handling test_app_params; do
    w=$(sed -n "s/^#   main1\/$t: \([0-9]*\) .*/\1/p" "$TABLE")
    [ -n "$w" ] && echo "measured worst cycle with events ($t): $w (target <= 15000): $(verdict "$w" 15000)"
done
# every state of the two state machines, the exact model as feed-forward: moves (workspace
# check, refusal, stop), line and circle jogs (the border check, a JOG_SPEED checking two
# stops), the commands and the model choice
for t in test_main1_move test_main1_jog test_main1_commands; do
    w=$(sed -n "s/^#   main1\/$t: \([0-9]*\) .*/\1/p" "$TABLE")
    [ -n "$w" ] && echo "measured worst cycle of the state machines ($t): $w (target <= 15000): $(verdict "$w" 15000)"
done
echo "measured, the application (plc demo under callgrind, make bench-costs):"
sed -n '/^# one class-#1 cycle of the application/,/^$/p' "$TABLE" | sed -n 's/^#   //p' |
    while IFS= read -r l; do
        n=${l#*: }; n=${n%% *}
        case "$l" in *tasks-class1.cfg*) t=30000 ;; *) t=15000 ;; esac
        echo "  $l: $(verdict "$n" "$t") (<= $t)"
    done
echo "(the sums charge every worst case at once: both models, Jacobian1's own rates, Initial, an error entry; tasks/README.md, Measured costs, per state)"
sed -n '/^# one class-#1 cycle (its/,/^$/p' "$TABLE" | sed -n 's/^#   /  /p'
for cfg in tasks/tasks.cfg tasks/tasks-class1.cfg; do
    echo
    echo "== plc check --config $cfg"
    "$PLC" check --config "$cfg" 2>&1 | sed -n '/^worst case/,$p'
done
for cfg in tasks/tasks.cfg tasks/tasks-class1.cfg; do
    echo
    echo "== emulated X20CP1486, $cfg, $SECONDS_RUN s"
    start=$(date +%s.%N)
    rc=0
    "$PLC" run --config "$cfg" --emulate x20cp1486 --duration "$SECONDS_RUN" --quiet || rc=$?
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" -v s="$SECONDS_RUN" -v rc="$rc" 'BEGIN {
        printf "exit %d; %g virtual s in %.2f s host = %.0fx real time\n", rc, s, b - a, s / (b - a) }'
done
