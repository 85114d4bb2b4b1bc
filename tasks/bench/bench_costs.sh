#!/bin/sh
# bench_costs.sh -- measures the worst-case instructions of one cycle of every cyclic program
# of the application (callgrind: collection toggled on each program's cyclic function and a
# dump after every call, so each dump holds exactly one call) over the test programs whose
# inputs reach every branch: the move / jog / command / error state machines of Main1, the
# closed loop on the twin, the parameter set, and the model programs (DynModel2 at CONITER).
# Writes the cost table (default tasks/costs.cfg) that the task tables read with cost_table.
# usage: bench_costs.sh BUILD_DIR [OUT]
set -eu
BUILD=${1:-build}
OUT=${2:-tasks/costs.cfg}
command -v valgrind >/dev/null || { echo "bench_costs: valgrind not installed" >&2; exit 1; }
# cyclic function -> program(s) it is (Axis.c: one function, four instances)
# NeWmoving / NewDynamic are one tail call into model_program_cyclic (their own functions
# cost nothing to callgrind): that is measured, and a call that ran dynmodel1_cycle /
# dynmodel2_cycle is the model's; one that ran neither (idle, restart) counts for both.
# It is measured in a pass of its own: toggled together with the others its dumps came out
# empty (callgrind 3.19 and the tail call).
FNS="main1_cyclic axis_cyclic jac_cyclic initial_cyclic eh_cyclic check_cyclic"
MODEL_FNS="model_program_cyclic"
TESTS="main1/test_main1_move main1/test_main1_jog main1/test_main1_commands main1/test_error_handling
main1/test_app_params main1/test_main1_twin models/test_model_programs"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/bench_costs.XXXXXX")
trap 'rm -rf "$TMP"' EXIT INT TERM
: > "$TMP/all"
: > "$TMP/cycles"
measure() { # TEST FUNCTIONS...
    t=$1; shift
    args=""
    for f in "$@"; do args="$args --toggle-collect=$f --dump-after=$f"; done
    bin="$BUILD/tests/$t"
    [ -x "$bin" ] || { echo "bench_costs: $bin not built" >&2; exit 1; }
    mkdir "$TMP/d"
    start=$(date +%s)
    # shellcheck disable=SC2086
    if valgrind --tool=callgrind $args --callgrind-out-file="$TMP/d/cg.%p" "$bin" \
        > "$TMP/log" 2>&1; then st=ok; else st="exit $?"; fi
    # one "FN N" line per call, in call order (cg.PID.K, K the dump's number): the trigger
    # names the function, summary is its instructions
    (cd "$TMP/d" && ls | sort -t. -k3,3n | xargs awk '
        FNR == 1 { flush() }
        /^desc: Trigger: --dump-after=/ { sub(/^desc: Trigger: --dump-after=/, ""); fn = $0 }
        /^summary:/ { ir = $2 }
        /dynmodel1_cycle/ { dm = 1 }
        /dynmodel2_cycle/ { dm = 2 }
        function flush() {
            if (fn == "model_program_cyclic") {
                if (dm != 2) print "dm1_cyclic", ir
                if (dm != 1) print "dm2_cyclic", ir
            } else if (fn != "") print fn, ir
            fn = ""; dm = 0; ir = 0
        }
        END { flush() }') > "$TMP/calls"
    n=$(wc -l < "$TMP/calls")
    # one class-#1 cycle: the class-#1 programs' calls from one Main1 call to the next
    c1=$(awk '$1 == "main1_cyclic" { if (s) print s; s = 0 }
              $1 != "dm1_cyclic" && $1 != "dm2_cyclic" && $1 != "check_cyclic" { s += $2 }
              END { if (s) print s }' "$TMP/calls" | sort -n | awk '{ a[NR] = $1 }
              END { k = int(NR * 0.99); if (k < 1) k = 1
                    if (NR) printf "%d (median %d, p99 %d, of %d cycles)", a[NR], a[int((NR + 1) / 2)], a[k], NR
                    else printf "-" }')
    echo "bench_costs: $t: $n program cycles measured ($st, $(( $(date +%s) - start )) s)," \
         "class-#1 cycle max $c1" >&2
    [ "$c1" = - ] || echo "$t: $c1" >> "$TMP/cycles"
    sed "s|\$| $t|" "$TMP/calls" >> "$TMP/all"
    rm -rf "$TMP/d"
}
for t in $TESTS; do
    # shellcheck disable=SC2086
    measure "$t" $FNS
done
measure models/test_model_programs $MODEL_FNS

# One class-#1 cycle of the application itself: `plc demo` (power-on, homing, the move,
# 0.1 s at rest) in a shipped layout, under callgrind. Pass 1: the class-#1 programs but the
# models; pass 2 (a layout with the models in class #1): model_program_cyclic alone, whose
# calls are then two per class-#1 cycle, in order (the run is deterministic), added to
# their cycle. Not charged to the table: the programs' maxima come from the tests above.
dumps() { # DIR: one "FN IR" line per dump, in call order
    (cd "$1" && ls | sort -t. -k3,3n | xargs awk '
        FNR == 1 { flush() }
        /^desc: Trigger: --dump-after=/ { sub(/^desc: Trigger: --dump-after=/, ""); fn = $0 }
        /^summary:/ { ir = $2 }
        function flush() { if (fn != "") print fn, ir; fn = ""; ir = 0 }
        END { flush() }')
}
measure_app() { # CONFIG MOVE FF
    cfg=$1 move=$2 ff=$3
    start=$(date +%s)
    args=""
    for f in main1_cyclic axis_cyclic jac_cyclic initial_cyclic eh_cyclic; do
        args="$args --toggle-collect=$f --dump-after=$f"
    done
    mkdir "$TMP/d"
    # shellcheck disable=SC2086
    valgrind --tool=callgrind $args --callgrind-out-file="$TMP/d/cg.%p" "$BUILD/bin/plc" demo \
        "$move" --ff "$ff" --config "$cfg" > "$TMP/log" 2>&1 || echo "bench_costs: plc demo $move exit $?" >&2
    dumps "$TMP/d" > "$TMP/app1"
    rm -rf "$TMP/d"
    : > "$TMP/app2"
    if sed -n '/^\[class 1\]/,/^\[/p' "$cfg" | grep -q '^programs.*NeWmoving'; then
        mkdir "$TMP/d"
        valgrind --tool=callgrind --toggle-collect=model_program_cyclic \
            --dump-after=model_program_cyclic --callgrind-out-file="$TMP/d/cg.%p" \
            "$BUILD/bin/plc" demo "$move" --ff "$ff" --config "$cfg" > "$TMP/log" 2>&1 || true
        dumps "$TMP/d" > "$TMP/app2"
        rm -rf "$TMP/d"
    fi
    r=$(awk 'FILENAME == ARGV[1] { dm[FNR] = $2; next }
             $1 == "main1_cyclic" { if (n) print s, m; s = 0; m = 0; n++ }
             { s += $2; if ($1 == "main1_cyclic") m = $2 }
             $1 == "main1_cyclic" && (2 * n) in dm { s += dm[2 * n - 1] + dm[2 * n] }
             END { if (n) print s, m }' "$TMP/app2" "$TMP/app1" | sort -n | awk '
             { a[NR] = $1; mm[NR] = $2 }
             END { k = int(NR * 0.99); if (k < 1) k = 1
                   if (NR) printf "%d (Main1 %d in it; median %d, p99 %d, of %d cycles)", a[NR], mm[NR], a[int((NR + 1) / 2)], a[k], NR
                   else printf "-" }')
    echo "bench_costs: plc demo $move --ff $ff --config $cfg: class-#1 cycle max $r ($(( $(date +%s) - start )) s)" >&2
    echo "plc demo $move --ff $ff --config $cfg: $r" >> "$TMP/appcycles"
}
: > "$TMP/appcycles"
measure_app tasks/tasks.cfg thesis-100 exact
measure_app tasks/tasks-class1.cfg thesis-80 dm
awk -v out="$OUT" -v cyc="$TMP/cycles" -v app="$TMP/appcycles" -v tests="$(echo $TESTS)" -v vg="$(valgrind --version)" -v cc="$(${CC:-cc} --version | head -1)" '
    { if (!($1 in max) || $2 > max[$1]) { max[$1] = $2; where[$1] = $3 } n[$1]++ }
    END {
        split("main1_cyclic Main1|axis_cyclic Axis_00 Axis_01 Axis_02 Axis_03|jac_cyclic Jacobian1|initial_cyclic Initial|eh_cyclic ErrorHandling|dm1_cyclic NeWmoving|dm2_cyclic NewDynamic|check_cyclic ParamCheck", map, "|")
        print "# costs.cfg -- the measured cost table of the robot application (written by" > out
        print "# `make bench-costs`, tasks/bench/bench_costs.sh; do not edit by hand): per program the" > out
        print "# maximum callgrind instructions (Ir) of one cycle of its cyclic function, PLC API calls" > out
        print "# included, over every call in the test programs below (x86-64, gcc -O2 -g). The task" > out
        print "# tables read it with `[system] cost_table = costs.cfg`; the emulated X20CP1486 cost of a" > out
        print "# program is instructions x ns_per_instruction (plc_runtime/README.md, Measured costs)." > out
        print "# measured with " vg ", " cc > out
        print "# inputs: " tests > out
        print "" > out
        print "# one class-#1 cycle (its programs from one Main1 call to the next), max; the cycles of" > out
        print "# events: errors recorded in test_error_handling, parameter sets in test_app_params:" > out
        while ((getline l < cyc) > 0) print "#   " l > out
        print "" > out
        print "# one class-#1 cycle of the application (plc demo: power-on, homing, the move, rest):" > out
        while ((getline l < app) > 0) print "#   " l > out
        print "" > out
        print "[instructions]" > out
        printf "%-13s = %-8d # init only: no cyclic function, nothing runs per cycle\n", "AxisConfig", 0 > out
        for (i = 1; i in map; i++) {
            k = split(map[i], w, " ")
            if (!(w[1] in max)) { print "bench_costs: " w[1] " never ran" > "/dev/stderr"; bad = 1; continue }
            for (j = 2; j <= k; j++)
                printf "%-13s = %-8d # %s: worst of %d cycles, in %s\n", w[j], max[w[1]], w[1], n[w[1]], where[w[1]] > out
        }
        exit bad
    }' "$TMP/all"
echo "bench_costs: wrote $OUT" >&2
cat "$OUT"
