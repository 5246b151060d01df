#!/usr/bin/env bash
# gilab against Mitsuba 0.6 on the same scene files, side by side in one run.
#
# Usage: bench/peer-mitsuba06.sh [BUILD_DIR]      (default: build)
# Environment: ROUNDS (default 3), SPP (default 64), THREADS (default: all cores), REF_SPP
#   (default 2048: the samples of gilab's references for the media cases), KITCHEN_REF_SPP
#   (default 1024: the textured kitchen's), ONLY (a
#   regular expression: only the cases whose name matches, and no thread scaling),
#   MITSUBA_DIST (default $HOME/peers/src/mitsuba/dist, where Mitsuba 0.6 built by hand from
#   its fetched source is looked for; ../shared/peers/README.md), SHARED (default ../shared beside the checkout).
#
# Each round renders every scene with Mitsuba, then with gilab, both as a user runs them (wall
# time of the whole command: start-up, scene load, render, writing the EXR). The images are
# measured against peer-cbox's reference with `gilab diff`, so that the time ratio is one at
# equal error; on the material scenes, which have no reference, gilab's image is measured
# against Mitsuba's (the bias column says whether both rendered the same scene). The media
# cases (scenes/peer/cbox-media.xml: homogeneous fog, heterogeneous smoke) are measured against
# a REF_SPP-sample gilab bdpt render made once at the start, which both renderers' images
# approach (gilab's volpath and bdpt pass Mitsuba 3's media references).
set -euo pipefail

HERE=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$HERE/build}" && pwd)
NAME=peer-mitsuba06
# shellcheck source=bench/peer-common.sh
. "$HERE/bench/peer-common.sh"
REF_SPP=${REF_SPP:-2048}
MTS=${MITSUBA_DIST:-$HOME/peers/src/mitsuba/dist}

if [ ! -x "$MTS/mitsuba" ]; then
    echo "peer-mitsuba06: Mitsuba 0.6 not found at $MTS (build it by hand from its fetched" \
        "source, or set MITSUBA_DIST); skipped"
    exit 0
fi

echo "peer-mitsuba06: $(date -u +%F), $(lscpu | sed -n 's/^Model name: *//p' | head -1)," \
    "$(nproc) cores, $THREADS threads, $SPP spp, $ROUNDS rounds"
echo "gilab $(git -C "$HERE" rev-parse --short HEAD 2>/dev/null || echo '?'), Mitsuba" \
    "$(git -C "$MTS/.." rev-parse --short HEAD 2>/dev/null || echo '?')"
echo "gilab's $("$GILAB" render "$CBOX" --allow-unused --spp 1 -o "$OUT/choice.exr" --no-png 2>&1 |
    grep -o 'ray batches.*')"

MEDIA=$HERE/scenes/peer/cbox-media.xml
python3 "$HERE/tools/make-smoke-vol.py" "$OUT/smoke.vol"
FOG="-D medium=fog"
SMOKE="-D medium=smoke -D density=$OUT/smoke.vol"
# name|scene file|integrator|reference (empty: Mitsuba's image is the reference; "gilab:N": gilab's
# reference N, fog, smoke or kitchen, rendered below)|spp (empty: $SPP; vpl: its VPL count, at
# Mitsuba's other parameters)|more options for both renderers|more for Mitsuba alone
CASES=(
    "path|$CBOX|path|$REF|||"
    "bdpt|$CBOX|bdpt|$REF|||"
    "path rough conductor|$HERE/scenes/peer/cbox-rough-conductor.xml|path||||"
    "path glass sphere|$HERE/scenes/peer/cbox-glass-sphere.xml|path||||"
    "vpl, 1024 VPLs|$CBOX|vpl|$REF|1024||"
    "vpl, 4096 VPLs|$CBOX|vpl|$REF|4096||"
    "volpath, fog|$MEDIA|volpath|gilab:fog||$FOG|"
    "bdpt, fog|$MEDIA|bdpt|gilab:fog||$FOG|"
    "volpath, smoke|$MEDIA|volpath|gilab:smoke||$SMOKE|"
    "bdpt, smoke|$MEDIA|bdpt|gilab:smoke||$SMOKE|-D method=simpson"
)
# The textured production scene: Bitterli's kitchen (a 0.5 file, OBJ meshes, JPEG and PNG
# textures with trilinear filtering, bump maps), where tools/layout-external-scenes.sh has laid
# it out, made comparable as tests/mitsuba06/compare.py makes it (path at depth 8, a constant
# sky for its sunsky, 350 x 200); measured against a KITCHEN_REF_SPP-sample gilab path render.
KITCHEN_DIR=$(python3 -c "import sys; sys.path.insert(0, sys.argv[1]); import compare
k = compare.kitchen(sys.argv[2]); print(k[1] if k else '')" "$HERE/tests/mitsuba06" "$OUT")
if [ -n "$KITCHEN_DIR" ]; then
    CASES+=("path, textured kitchen|$OUT/kitchen-compared.xml|path|gilab:kitchen|16|-a $KITCHEN_DIR|")
else
    echo "peer-mitsuba06: the kitchen is not laid out (tools/layout-external-scenes.sh); its case is skipped"
fi
# Mitsuba's vpl renders with OpenGL: under xvfb-run where there is no display
GL_WRAP=()
if [ -z "${DISPLAY:-}" ]; then
    if command -v xvfb-run >/dev/null; then
        GL_WRAP=(xvfb-run -a)
    else
        echo "peer-mitsuba06: no display and no xvfb-run (Debian: xvfb): the vpl cases are skipped"
        CASES=("${CASES[@]:0:4}" "${CASES[@]:6}")
    fi
fi
if [ -n "${ONLY:-}" ]; then
    kept=()
    for c in "${CASES[@]}"; do [[ "${c%%|*}" =~ $ONLY ]] && kept+=("$c"); done
    CASES=("${kept[@]}")
fi

# the references rendered by gilab, once: the media cases' by bdpt at REF_SPP samples, the
# kitchen's by path at KITCHEN_REF_SPP
for m in fog smoke kitchen; do
    if printf '%s\n' "${CASES[@]}" | grep -q "|gilab:$m|"; then
        scene=$MEDIA integ=bdpt spp=$REF_SPP defs=$FOG
        [ $m = smoke ] && defs=$SMOKE
        [ $m = kitchen ] && scene=$OUT/kitchen-compared.xml integ=path \
            spp=${KITCHEN_REF_SPP:-1024} defs="-a $KITCHEN_DIR"
        # shellcheck disable=SC2086
        # another seed than the measured renders': a reference that shares their first
        # samples is correlated with them and understates their error (by 15 % at 1024 spp)
        "$GILAB" render "$scene" -D integrator=$integ -D spp="$spp" $defs --allow-unused -q \
            --seed 1000003 --no-png -o "$OUT/ref_$m.exr"
    fi
done

declare -A T_MTS T_GL ERR_MTS ERR_GL
for round in $(seq 1 "$ROUNDS"); do
    for c in "${CASES[@]}"; do
        IFS='|' read -r name scene integ ref spp defs mts_defs <<<"$c"
        [[ "$ref" == gilab:* ]] && ref=$OUT/ref_${ref#gilab:}.exr
        spp=${spp:-$SPP}
        wrap=()
        [ "$integ" = vpl ] && wrap=("${GL_WRAP[@]}")
        m=$OUT/mts.exr g=$OUT/gilab.exr
        rm -f "$m" "$g"
        # shellcheck disable=SC2086
        tm=$(cd "$OUT" && LD_LIBRARY_PATH=$MTS seconds "${wrap[@]}" "$MTS/mitsuba" -q \
            -p "$THREADS" -D integrator="$integ" -D spp="$spp" $defs $mts_defs -o "$m" "$scene")
        [ -f "$m" ] || { echo "Mitsuba wrote no image for $name" >&2; exit 1; }
        # shellcheck disable=SC2086
        tg=$(seconds "$GILAB" render "$scene" -D integrator="$integ" -D spp="$spp" $defs \
            --allow-unused --threads "$THREADS" -q --no-png -o "$g")
        if [ -n "$ref" ]; then
            em=$("$GILAB" diff "$m" "$ref" | awk '{print $2}')
            eg=$("$GILAB" diff "$g" "$ref" | awk '{print $2}')
        else
            em="-"
            eg=$("$GILAB" diff "$g" "$m" | awk '{print $2 " (bias " $6 ")"}')
        fi
        T_MTS[$name]+="$tm " T_GL[$name]+="$tg "
        ERR_MTS[$name]=$em ERR_GL[$name]=$eg
        printf "round %d  %-22s Mitsuba %7.2f s   gilab %7.2f s   speed-up %5.2fx\n" \
            "$round" "$name" "$tm" "$tg" "$(echo "$tm $tg" | awk '{print $1 / $2}')"
    done
done

echo
echo "summary (wall seconds over the rounds; speed-up = Mitsuba's time / gilab's, per round)"
printf "  %-22s %-16s %-16s %-13s %s\n" case Mitsuba gilab speed-up "relMSE Mitsuba / gilab"
for c in "${CASES[@]}"; do
    IFS='|' read -r name _ _ ref _ _ _ <<<"$c"
    read -r tm tg speedup <<<"$(time_columns "${T_MTS[$name]}" "${T_GL[$name]}")"
    printf "  %-22s %-16s %-16s %-13s %s / %s\n" "$name" "$tm" "$tg" "$speedup" \
        "${ERR_MTS[$name]}" "${ERR_GL[$name]}"
done

[ -n "${ONLY:-}" ] && exit 0
echo
echo "thread scaling (peer-cbox, $SPP spp; render seconds as each renderer reports them, without"
echo "start-up; gilab's image module loaded before its render, not on a core beside it, so that"
echo "the 1-thread render does not get the loading free on the idle core).  $THREADS processes:"
echo "$THREADS independent 1-thread gilab renders at once, their combined throughput against one"
echo "alone (what this machine's cores give gilab's code when all are busy)."
render_seconds() { # integrator threads output
    GILAB_RENDER_TIME_ALONE=1 "$GILAB" render "$CBOX" -D integrator="$1" -D spp="$SPP" --allow-unused --threads "$2" \
        --no-png -o "$3" 2>&1 | sed -n 's/.* spp in \([0-9.]*\) s.*/\1/p'
}
mitsuba_seconds() { # integrator threads
    (cd "$OUT" && LD_LIBRARY_PATH=$MTS "$MTS/mitsuba" -p "$2" -D integrator="$1" -D spp="$SPP" \
        -o "$OUT/mt.exr" "$CBOX" 2>&1 | sed -n 's/.*Render time: \([0-9.]*\)s.*/\1/p' | tail -1)
}
ceiling() { # integrator: N x (one alone) / (mean of N at once)
    local alone together i
    alone=$(render_seconds "$1" 1 "$OUT/c0.exr")
    for i in $(seq 1 "$THREADS"); do render_seconds "$1" 1 "$OUT/c$i.exr" >"$OUT/c$i.t" & done
    wait
    together=$(cat "$OUT"/c[1-9]*.t | awk '{s += $1} END {print s / NR}')
    echo "$alone $together" | awk -v n="$THREADS" '{print n * $1 / $2}'
}
for integ in path bdpt; do
    for round in $(seq 1 "$ROUNDS"); do
        t1=$(render_seconds $integ 1 "$OUT/t.exr")
        tn=$(render_seconds $integ "$THREADS" "$OUT/t.exr")
        m1=$(mitsuba_seconds $integ 1)
        mn=$(mitsuba_seconds $integ "$THREADS")
        cap=$(ceiling $integ)
        printf "  %-5s round %d  gilab %6.2f / %6.2f s = %.2fx   Mitsuba %6.2f / %6.2f s = %.2fx   %d processes %.2fx\n" \
            "$integ" "$round" "$t1" "$tn" "$(echo "$t1 $tn" | awk '{print $1 / $2}')" "$m1" "$mn" \
            "$(echo "$m1 $mn" | awk '{print $1 / $2}')" "$THREADS" "$cap"
    done
done

if [ -x "$BUILD/bench/gilab_bench" ]; then
    echo
    echo "ray queries against raw Embree, for the next machine (gilab_bench)"
    "$BUILD/bench/gilab_bench" | sed 's/^/  /'
fi
