#!/usr/bin/env bash
# bench_closed_loop.sh PLC_BIN [ROUNDS] -- the closed loop (the whole application + the twin) on
# the emulated X20CP1486 timeline during the 9.6 moves (`plc demo tour`): emulated seconds per
# host second in the motion windows (CPU of the process and wall, the median of ROUNDS runs),
# then callgrind's instructions per bus cycle in those windows (deterministic, independent of
# the load), with the plant's share, for the twin's ERK and for the former CVODE plant
# (examples/plant-cvode.params). Printed, never asserted: figures of this host.
set -euo pipefail
plc=${1:?usage: bench_closed_loop.sh PLC_BIN [ROUNDS]}
rounds=${2:-3}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

speed() {  # $1 label, $2... extra demo options
    local label=$1
    shift
    for r in $(seq 1 "$rounds"); do
        "$plc" demo tour --speed "$@" > "$tmp/speed.$r.json"
    done
    python3 - "$tmp" "$rounds" "$label" <<'PY'
import json, sys, statistics
tmp, rounds, label = sys.argv[1], int(sys.argv[2]), sys.argv[3]
runs = [[json.loads(l) for l in open(f"{tmp}/speed.{r}.json")] for r in range(1, rounds + 1)]
print(f"closed loop, {label}: emulated s per host s in the motion windows "
      f"(median of {rounds} runs; CPU = this process's CPU time, wall = elapsed)")
cpu_all, wall_all, emu_all = [], [], []
for k, seg in enumerate(runs[0]):
    cpu = statistics.median(run[k]["cpu_s"] for run in runs)
    wall = statistics.median(run[k]["wall_s"] for run in runs)
    cpu_all.append(cpu); wall_all.append(wall); emu_all.append(seg["duration_s"])
    print(f"  {seg['move']:<14} ff {seg['ff']:<6} {seg['duration_s']:7.4f} s emulated: "
          f"{seg['duration_s'] / cpu:6.1f}x CPU  {seg['duration_s'] / wall:6.1f}x wall")
print(f"  {'all moves':<24} {sum(emu_all):7.4f} s emulated: {sum(emu_all) / sum(cpu_all):6.1f}x CPU"
      f"  {sum(emu_all) / sum(wall_all):6.1f}x wall   (the issue asks >= 20x)")
whole = statistics.median(run[0]["run_emulated_per_real"] for run in runs)
print(f"  whole tour (rest phases included) {runs[0][0]['run_emulated_s']:.3f} s emulated: "
      f"{whole:.1f}x wall")
PY
}

instructions() {  # $1 label, $2... extra demo options
    local label=$1
    shift
    valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$tmp/cg.out" \
        "$plc" demo tour --speed "$@" > "$tmp/cg.json" 2> "$tmp/cg.log"
    local total plant cycles
    total=$(callgrind_annotate --inclusive=yes "$tmp/cg.out" 2>/dev/null |
            sed -n 's/^ *\([0-9,]*\) .*PROGRAM TOTALS.*/\1/p' | tr -d ,)
    plant=$(callgrind_annotate --inclusive=yes "$tmp/cg.out" 2>/dev/null |
            sed -n 's/^ *\([0-9,]*\) .*robot_plant.c:plant_step .*/\1/p' | head -1 | tr -d ,)
    cycles=$(python3 -c "import json, sys
print(round(sum(json.loads(l)['duration_s'] for l in open(sys.argv[1])) / 4e-4))" "$tmp/cg.json")
    plant=${plant:-0}
    printf '  %-34s %8d instructions per bus cycle (plant %d, the rest %d; %d bus cycles)\n' \
        "$label" $((total / cycles)) $((plant / cycles)) $(((total - plant) / cycles)) "$cycles"
}

speed "twin ERK (plant.params)"
speed "former CVODE plant (examples/plant-cvode.params)" --plant "$here/examples/plant-cvode.params"
if ! command -v valgrind >/dev/null; then
    echo "closed loop: valgrind not installed: no instruction counts"
    exit 0
fi
echo "closed loop: callgrind, the motion windows of plc demo tour only"
instructions "twin ERK"
instructions "former CVODE plant" --plant "$here/examples/plant-cvode.params"
