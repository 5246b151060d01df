#!/usr/bin/env bash
# gilab under mpirun on this machine: 2 ranks x 1 thread against 1 x 1 and 1 x 2 threads, and
# what the merges cost per megapixel (docs/distributed.md, docs/benchmarks.md).
#
# Usage: bench/mpi-scaling.sh [BUILD_DIR]      (default: build)
# Environment: ROUNDS (default 3), RES (default 256), PATH_SPP (default 128), BDPT_SPP (32),
#   BIG (the film side for the merge cost, default 2048).
#
# The rounds interleave the three set-ups, each timed as a user runs it (wall time of the whole
# command, mpirun's start-up included), so that a slower minute of the machine is shared.
set -euo pipefail

HERE=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$HERE/build}" && pwd)
ROUNDS=${ROUNDS:-3}
RES=${RES:-256}
PATH_SPP=${PATH_SPP:-128}
BDPT_SPP=${BDPT_SPP:-32}
BIG=${BIG:-2048}
GILAB=$BUILD/gilab
BOX=$HERE/scenes/cornell-box.xml
MPIRUN=$(command -v mpirun || true)
if [ -z "$MPIRUN" ]; then
    echo "mpi-scaling: mpirun not found (apt-get install openmpi-bin libopenmpi-dev); skipped"
    exit 0
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

now() { date +%s.%N; }
calc() { awk "BEGIN { print $* }"; }
# seconds of one command
timed() {
    local t0 t1
    t0=$(now)
    "$@" > "$OUT/log" 2>&1 || { cat "$OUT/log" >&2; exit 1; }
    t1=$(now)
    calc "$t1 - $t0"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
echo "Open MPI: $(mpirun --version | head -1)"
echo
printf "%-6s %-22s %10s %10s %10s\n" case setup "median s" "min s" "speed-up"
for integ in path bdpt; do
    spp=$PATH_SPP
    [ "$integ" = bdpt ] && spp=$BDPT_SPP
    args=(render "$BOX" -D res="$RES" --spp "$spp" --integrator "$integ" -q --no-png)
    : > "$OUT/t11"; : > "$OUT/t12"; : > "$OUT/t21"
    for _ in $(seq "$ROUNDS"); do
        timed "$GILAB" "${args[@]}" --threads 1 -o "$OUT/a.exr" >> "$OUT/t11"
        timed "$GILAB" "${args[@]}" --threads 2 -o "$OUT/b.exr" >> "$OUT/t12"
        timed "$MPIRUN" --oversubscribe --bind-to none -np 2 "$GILAB" "${args[@]}" --threads 1 \
            -o "$OUT/c.exr" >> "$OUT/t21"
    done
    base=$(median < "$OUT/t11")
    for s in 11 12 21; do
        m=$(median < "$OUT/t$s")
        lo=$(sort -g "$OUT/t$s" | head -1)
        case $s in 11) name="1 rank x 1 thread" ;; 12) name="1 rank x 2 threads" ;; 21) name="2 ranks x 1 thread" ;; esac
        printf "%-6s %-22s %10.2f %10.2f %9.2fx\n" "$integ" "$name" "$m" "$lo" "$(calc "$base / $m")"
    done
    t12=$(median < "$OUT/t12"); t21=$(median < "$OUT/t21")
    printf "%-6s 2 ranks x 1 thread against 1 rank x 2 threads: %.2fx\n" "$integ" "$(calc "$t12 / $t21")"
done

echo
mp=$(calc "$BIG * $BIG / 1000000")
printf "Merges at %sx%s (%.2f MP), 2 ranks:\n" "$BIG" "$BIG" "$mp"
passes=4 # --spp 4: passes of 1 spp
for run in "path" "bdpt" "bdpt --variance"; do
    # shellcheck disable=SC2086
    set -- $run
    "$MPIRUN" --oversubscribe --bind-to none -np 2 "$GILAB" render "$BOX" -D res="$BIG" --spp 4 \
        --threads 1 --integrator "$1":max_depth=3 ${2:-} --no-png -o "$OUT/big.exr" > "$OUT/log" 2>&1
    stat() { grep -o "$1 = [0-9.e+-]*" "$OUT/log" | awk '{print $3}'; }
    final=$(stat mpi_final_merge_seconds)
    pass=$(stat mpi_pass_end_seconds)
    wait=$(stat mpi_wait_seconds)
    printf "  %-15s final merge %.3f s (%.3f s/MP); pass ends %.3f s each (%.3f s/MP); waiting %.2f s\n" \
        "$run" "$final" "$(calc "$final / $mp")" "$(calc "$pass / $passes")" \
        "$(calc "$pass / $passes / $mp")" "$wait"
done
"$GILAB" render "$BOX" -D res="$BIG" --spp 4 --threads 1 --integrator bdpt:max_depth=3 --no-png \
    -o "$OUT/big1.exr" > "$OUT/log" 2>&1
echo "  (one process, one thread, renders the same bdpt film in $(grep -o '[0-9.]* s, [0-9.]* Mrays' "$OUT/log" | cut -d' ' -f1) s)"
