#!/usr/bin/env bash
# gilab against pbrt-v4 (CPU) on the peer box, side by side in one run.
#
# Usage: bench/peer-pbrt-v4.sh [BUILD_DIR]      (default: build)
# Environment: ROUNDS (default 3), SPP (default 64), THREADS (default: all cores), PBRT (default
#   $HOME/peers/src/pbrt-v4/build/pbrt: pbrt-v4 built by hand from its fetched source, outside
#   every repository, as ../shared/peers/README.md asks), SHARED (default ../shared beside the
#   checkout).
#
# Each round renders the box with pbrt-v4 (scenes/peer/pbrt-v4/, the same scene in pbrt's
# format), then gilab renders ../shared/scenes/peer-cbox/cbox.xml itself; both are timed as a
# user runs them (wall time of the whole command) and measured against the box's reference
# (Mitsuba 0.6's path at 16,384 spp) with `gilab diff`. pbrt-v4 renders spectrally, so its
# mean differs from the RGB reference by about one percent: the bias column says how much, and
# at this spp the noise is most of each error.
set -euo pipefail

HERE=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$HERE/build}" && pwd)
NAME=peer-pbrt-v4
# shellcheck source=bench/peer-common.sh
. "$HERE/bench/peer-common.sh"
PBRT=${PBRT:-$HOME/peers/src/pbrt-v4/build/pbrt}

if [ ! -x "$PBRT" ]; then
    echo "peer-pbrt-v4: pbrt-v4 not found at $PBRT (build it by hand from its fetched source," \
        "or set PBRT); skipped"
    exit 0
fi
echo "peer-pbrt-v4: $(date -u +%F), $(lscpu | sed -n 's/^Model name: *//p' | head -1)," \
    "$(nproc) cores, $THREADS threads, $SPP spp, $ROUNDS rounds"

# name|pbrt-v4 scene|gilab integrator
CASES=(
    "path|$HERE/scenes/peer/pbrt-v4/cbox-path.pbrt|path"
    "bdpt|$HERE/scenes/peer/pbrt-v4/cbox-bdpt.pbrt|bdpt"
)
declare -A T_P T_G E_P E_G
for round in $(seq 1 "$ROUNDS"); do
    for c in "${CASES[@]}"; do
        IFS='|' read -r name scene integ <<<"$c"
        p=$OUT/pbrt.exr g=$OUT/gilab.exr
        rm -f "$p" "$g"
        tp=$(seconds "$PBRT" --quiet --nthreads "$THREADS" --spp "$SPP" --outfile "$p" "$scene")
        [ -f "$p" ] || { echo "pbrt-v4 wrote no image for $name" >&2; exit 1; }
        tg=$(seconds "$GILAB" render "$CBOX" -D integrator="$integ" -D spp="$SPP" --allow-unused \
            --threads "$THREADS" -q --no-png -o "$g")
        E_P[$name]=$("$GILAB" diff "$p" "$REF" | awk '{print $2 " (bias " $6 ")"}')
        E_G[$name]=$("$GILAB" diff "$g" "$REF" | awk '{print $2 " (bias " $6 ")"}')
        T_P[$name]+="$tp " T_G[$name]+="$tg "
        printf "round %d  %-6s pbrt-v4 %7.2f s   gilab %7.2f s   speed-up %5.2fx\n" \
            "$round" "$name" "$tp" "$tg" "$(echo "$tp $tg" | awk '{print $1 / $2}')"
    done
done

echo
echo "summary (wall seconds over the rounds; speed-up = pbrt-v4's time / gilab's, per round;"
echo "relMSE against the reference, the last round's)"
printf "  %-6s %-14s %-14s %-13s %s\n" case pbrt-v4 gilab speed-up "relMSE pbrt-v4 / gilab"
for c in "${CASES[@]}"; do
    IFS='|' read -r name _ _ <<<"$c"
    read -r tp tg speedup <<<"$(time_columns "${T_P[$name]}" "${T_G[$name]}")"
    printf "  %-6s %-14s %-14s %-13s %s / %s\n" "$name" "$tp" "$tg" "$speedup" "${E_P[$name]}" \
        "${E_G[$name]}"
done
