#!/usr/bin/env bash
# gilab against pbrt-v4 (CPU) on the peer box and the textured kitchen, side by side in one run.
#
# Usage: bench/peer-pbrt-v4.sh [BUILD_DIR]      (default: build)
# Environment: ROUNDS (default 3), SPP (default 64: the box's), THREADS (default: all cores),
#   KITCHEN_REF_SPP (default 1024), ONLY (a regular expression: only the cases whose name
#   matches), PBRT (default $HOME/peers/src/pbrt-v4/build/pbrt: pbrt-v4 built by hand from its
#   fetched source, outside every repository, as ../shared/peers/README.md asks), SHARED
#   (default ../shared beside the checkout).
#
# Each round renders each scene with pbrt-v4, then with gilab; both are timed as a user runs
# them (wall time of the whole command). The box is scenes/peer/pbrt-v4/ for pbrt-v4 and
# ../shared/scenes/peer-cbox/cbox.xml for gilab, both measured against the box's reference
# (Mitsuba 0.6's path at 16,384 spp) with `gilab diff`. pbrt-v4 renders spectrally, so its
# mean differs from the RGB reference by about one percent: the bias column says how much, and
# at this spp the noise is most of each error. The kitchen is described where it is added.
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

# name|pbrt-v4 scene|gilab scene|gilab integrator|spp|pbrt-v4's reference|gilab's|more for gilab
CASES=(
    "path|$HERE/scenes/peer/pbrt-v4/cbox-path.pbrt|$CBOX|path|$SPP|$REF|$REF|"
    "bdpt|$HERE/scenes/peer/pbrt-v4/cbox-bdpt.pbrt|$CBOX|bdpt|$SPP|$REF|$REF|"
)
# The textured production scene: Bitterli's kitchen made comparable as for Mitsuba 0.6
# (tests/mitsuba06/compare.py: path at depth 8, a constant sky, 350 x 200, 16 spp), and written
# in pbrt-v4's format by bench/mitsuba_to_pbrt.py (its meshes as PLY). The two renderers' models
# of its materials differ (pbrt's coated diffuse is a simulated layer, Mitsuba's rough plastic a
# fitted one), so each is measured against a converged image of its own: KITCHEN_REF_SPP
# samples (default 1024) of each, another seed than the measured renders'.
KITCHEN_DIR=$(python3 -c "import sys; sys.path.insert(0, sys.argv[1]); import compare
k = compare.kitchen(sys.argv[2]); print(k[1] if k else '')" "$HERE/tests/mitsuba06" "$OUT")
if [ -n "$KITCHEN_DIR" ] && [[ "kitchen" =~ ${ONLY:-.} ]]; then
    python3 "$HERE/bench/mitsuba_to_pbrt.py" "$OUT/kitchen-compared.xml" "$OUT/pbrt-kitchen" \
        "$KITCHEN_DIR"
    KREF=${KITCHEN_REF_SPP:-1024}
    "$PBRT" --quiet --nthreads "$THREADS" --spp "$KREF" --seed 1000003 \
        --outfile "$OUT/ref_pbrt_kitchen.exr" "$OUT/pbrt-kitchen/scene.pbrt"
    "$GILAB" render "$OUT/kitchen-compared.xml" -a "$KITCHEN_DIR" -D spp="$KREF" -q \
        --seed 1000003 --no-png -o "$OUT/ref_gilab_kitchen.exr"
    echo "kitchen references ($KREF spp) against each other: $("$GILAB" diff \
        "$OUT/ref_pbrt_kitchen.exr" "$OUT/ref_gilab_kitchen.exr")"
    CASES+=("kitchen|$OUT/pbrt-kitchen/scene.pbrt|$OUT/kitchen-compared.xml|path|16|$OUT/ref_pbrt_kitchen.exr|$OUT/ref_gilab_kitchen.exr|-a $KITCHEN_DIR")
elif [ -z "$KITCHEN_DIR" ]; then
    echo "peer-pbrt-v4: the kitchen is not laid out (tools/layout-external-scenes.sh); its case is skipped"
fi
if [ -n "${ONLY:-}" ]; then
    mapfile -t CASES < <(printf '%s\n' "${CASES[@]}" | grep -E "^[^|]*(${ONLY})[^|]*\|")
fi

declare -A T_P T_G E_P E_G Q
for round in $(seq 1 "$ROUNDS"); do
    for c in "${CASES[@]}"; do
        IFS='|' read -r name pscene gscene integ spp pref gref gdefs <<<"$c"
        p=$OUT/pbrt.exr g=$OUT/gilab.exr
        rm -f "$p" "$g"
        tp=$(seconds "$PBRT" --quiet --nthreads "$THREADS" --spp "$spp" --outfile "$p" "$pscene")
        [ -f "$p" ] || { echo "pbrt-v4 wrote no image for $name" >&2; exit 1; }
        # shellcheck disable=SC2086
        tg=$(seconds "$GILAB" render "$gscene" -D integrator="$integ" -D spp="$spp" $gdefs \
            --allow-unused --threads "$THREADS" -q --no-png -o "$g")
        read -r ep bp <<<"$("$GILAB" diff "$p" "$pref" | awk '{print $2, $6}')"
        read -r eg bg <<<"$("$GILAB" diff "$g" "$gref" | awk '{print $2, $6}')"
        E_P[$name]="$ep (bias $bp)" E_G[$name]="$eg (bias $bg)"
        T_P[$name]+="$tp " T_G[$name]+="$tg "
        # at equal error: error falls as 1/time, so time ratio x error ratio
        Q[$name]+="$(echo "$tp $tg $ep $eg" | awk '{print $1 / $2 * $3 / $4}') "
        printf "round %d  %-8s pbrt-v4 %7.2f s   gilab %7.2f s   speed-up %5.2fx   relMSE %s / %s\n" \
            "$round" "$name" "$tp" "$tg" "$(echo "$tp $tg" | awk '{print $1 / $2}')" "$ep" "$eg"
    done
done

echo
echo "summary (wall seconds over the rounds; speed-up = pbrt-v4's time / gilab's, per round;"
echo "relMSE against each renderer's reference, the last round's; at equal error = speed-up x"
echo "pbrt-v4's relMSE / gilab's, per round)"
printf "  %-8s %-14s %-14s %-13s %-15s %s\n" case pbrt-v4 gilab speed-up "at equal error" \
    "relMSE pbrt-v4 / gilab"
for c in "${CASES[@]}"; do
    IFS='|' read -r name _ <<<"$c"
    read -r tp tg speedup <<<"$(time_columns "${T_P[$name]}" "${T_G[$name]}")"
    # shellcheck disable=SC2086 # one number per word
    printf "  %-8s %-14s %-14s %-13s %-15s %s / %s\n" "$name" "$tp" "$tg" "$speedup" \
        "$(range ${Q[$name]})x" "${E_P[$name]}" "${E_G[$name]}"
done
