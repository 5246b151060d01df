#!/usr/bin/env bash
# gilab against Mitsuba 3 (its CPU variants, scalar_rgb and llvm_ad_rgb) on the peer box and the
# textured kitchen, side by side in one run.
#
# Usage: bench/peer-mitsuba3.sh [BUILD_DIR]      (default: build)
# Environment: ROUNDS (default 3), SPP (default 64: the box's), THREADS (default: all cores),
#   KITCHEN_REF_SPP (default 1024), ONLY (a regular expression: only the cases whose name
#   matches), VARIANTS (default "scalar_rgb llvm_ad_rgb"), MITSUBA3 (default
#   $HOME/peers/build/mitsuba3/mitsuba: Mitsuba 3 built by hand from its fetched source, outside
#   every repository, as ../shared/peers/README.md asks), DRJIT_LIBLLVM_PATH (default: the
#   newest of Debian's libLLVM, which Dr.Jit loads at run time), SHARED (default ../shared
#   beside the checkout).
#
# Each round renders each scene with each variant of Mitsuba 3, then with gilab; both are timed
# as a user runs them (wall time of the whole command). Mitsuba 3 has no bdpt: path only. The
# box is scenes/peer/mitsuba3/cbox.xml for Mitsuba 3 and ../shared/scenes/peer-cbox/cbox.xml for
# gilab, both measured against the box's reference (Mitsuba 0.6's path at 16,384 spp). The
# llvm variant compiles its kernels on the first render of a scene and keeps them on disk
# (~/.drjit): one untimed render of each case first, so that the rounds time what a user who
# renders a scene again waits for.
set -euo pipefail

HERE=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(cd "${1:-$HERE/build}" && pwd)
NAME=peer-mitsuba3
# shellcheck source=bench/peer-common.sh
. "$HERE/bench/peer-common.sh"
MITSUBA3=${MITSUBA3:-$HOME/peers/build/mitsuba3/mitsuba}
VARIANTS=${VARIANTS:-scalar_rgb llvm_ad_rgb}

if [ ! -x "$MITSUBA3" ]; then
    echo "peer-mitsuba3: Mitsuba 3 not found at $MITSUBA3 (build it by hand from its fetched" \
        "source, or set MITSUBA3); skipped"
    exit 0
fi
if [ -z "${DRJIT_LIBLLVM_PATH:-}" ]; then
    DRJIT_LIBLLVM_PATH=$(find /usr/lib -maxdepth 2 -name 'libLLVM-[0-9]*.so.1' | sort -V | tail -1)
fi
export DRJIT_LIBLLVM_PATH
echo "peer-mitsuba3: $(date -u +%F), $(lscpu | sed -n 's/^Model name: *//p' | head -1)," \
    "$(nproc) cores, $THREADS threads, $SPP spp, $ROUNDS rounds, LLVM ${DRJIT_LIBLLVM_PATH:-absent}"

# Mitsuba 3's command (its output @OUT@) for a variant, scene and spp, more words after
mitsuba3() { echo "$MITSUBA3 -m $1 -t $THREADS -D spp=$3 -o @OUT@ $2 ${*:4}"; }

# The textured production scene: Bitterli's kitchen made comparable as for Mitsuba 0.6
# (tests/mitsuba06/compare.py: path at depth 8, a constant sky, 350 x 200, 16 spp). Mitsuba 3
# reads the 0.5 file itself; four of its settings it refuses, and they go: the banner (0.6's
# alone), the roughconductors' extEta of 1 (its default), trilinear filtering (Mitsuba 3
# filters bitmaps bilinearly, as gilab does) and gamma 1 (Mitsuba 3's raw). A seed for the
# sampler, so that its reference is independent of the measured renders. The kitchen's
# reference is each renderer's own, at KITCHEN_REF_SPP samples.
KITCHEN_DIR=$(python3 -c "import sys; sys.path.insert(0, sys.argv[1]); import compare
k = compare.kitchen(sys.argv[2]); print(k[1] if k else '')" "$HERE/tests/mitsuba06" "$OUT")
KITCHEN3=$OUT/kitchen-mitsuba3.xml
if [ -n "$KITCHEN_DIR" ]; then
    # shellcheck disable=SC2016 # $spp and $seed are the scene's, written as they are
    sed -e '/name="banner"/d' -e '/<float name="extEta" value="1" \/>/d' \
        -e 's/name="filterType" value="trilinear"/name="filterType" value="bilinear"/' \
        -e 's|<float name="gamma" value="1.0" />|<boolean name="raw" value="true"/>|' \
        -e 's|<default name="spp" value="64"/>|&\n\t<default name="seed" value="0"/>|' \
        -e 's|<integer name="sampleCount" value="\$spp" />|&\n\t\t\t<integer name="seed" value="\$seed"/>|' \
        "$OUT/kitchen-compared.xml" >"$KITCHEN3"
else
    echo "peer-mitsuba3: the kitchen is not laid out (tools/layout-external-scenes.sh); its case is skipped"
fi

CASES=()
for v in $VARIANTS; do
    if ! "$MITSUBA3" --help 2>&1 | grep -qw "$v"; then
        echo "peer-mitsuba3: this build has no variant $v; skipped"
        continue
    fi
    # name|Mitsuba 3's command|gilab scene|gilab integrator|spp|Mitsuba 3's reference|gilab's|more for gilab
    CASES+=("path, $v|$(mitsuba3 "$v" "$HERE/scenes/peer/mitsuba3/cbox.xml" "$SPP")|$CBOX|path|$SPP|$REF|$REF|")
    [ -n "$KITCHEN_DIR" ] && CASES+=("kitchen, $v|$(mitsuba3 "$v" "$KITCHEN3" 16 -a "$KITCHEN_DIR")|$OUT/kitchen-compared.xml|path|16|$OUT/ref_m3_kitchen.exr|$OUT/ref_gilab_kitchen.exr|-a $KITCHEN_DIR")
done
only_cases
[ "${#CASES[@]}" -gt 0 ] || { echo "peer-mitsuba3: no case to run"; exit 0; }

if printf '%s\n' "${CASES[@]}" | grep -q "^kitchen"; then
    KREF=${KITCHEN_REF_SPP:-1024}
    # the reference by the llvm variant where it is run (it renders many samples fastest):
    # both variants render the same model, as their errors against it show
    ref_variant=llvm_ad_rgb
    [[ " $VARIANTS " == *" llvm_ad_rgb "* ]] || ref_variant=${VARIANTS%% *}
    refcmd=$(mitsuba3 "$ref_variant" "$KITCHEN3" "$KREF" -a "$KITCHEN_DIR" -D seed=1000003)
    # shellcheck disable=SC2086 # the command's words
    (cd "$OUT" && ${refcmd//@OUT@/$OUT/ref_m3_kitchen.exr} >"$OUT/log" 2>&1) ||
        { cat "$OUT/log" >&2; exit 1; }
    "$GILAB" render "$OUT/kitchen-compared.xml" -a "$KITCHEN_DIR" -D spp="$KREF" -q \
        --seed 1000003 --no-png -o "$OUT/ref_gilab_kitchen.exr"
    echo "kitchen references ($KREF spp) against each other: $("$GILAB" diff \
        "$OUT/ref_m3_kitchen.exr" "$OUT/ref_gilab_kitchen.exr")"
fi
# the untimed first renders: Dr.Jit's kernels compiled and cached
for c in "${CASES[@]}"; do
    IFS='|' read -r _ pcmd _ <<<"$c"
    # shellcheck disable=SC2086 # the command's words
    (cd "$OUT" && ${pcmd//@OUT@/$OUT/warm.exr} >"$OUT/log" 2>&1) || { cat "$OUT/log" >&2; exit 1; }
done

peer_rounds "Mitsuba 3"
peer_summary "Mitsuba 3"
