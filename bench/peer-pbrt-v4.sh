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

# pbrt-v4's command (its output @OUT@) for a scene and spp
pbrt() { echo "$PBRT --quiet --nthreads $THREADS --spp $2 --outfile @OUT@ $1"; }
# name|pbrt-v4's command|gilab scene|gilab integrator|spp|pbrt-v4's reference|gilab's|more for gilab
CASES=(
    "path|$(pbrt "$HERE/scenes/peer/pbrt-v4/cbox-path.pbrt" "$SPP")|$CBOX|path|$SPP|$REF|$REF|"
    "bdpt|$(pbrt "$HERE/scenes/peer/pbrt-v4/cbox-bdpt.pbrt" "$SPP")|$CBOX|bdpt|$SPP|$REF|$REF|"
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
    CASES+=("kitchen|$(pbrt "$OUT/pbrt-kitchen/scene.pbrt" 16)|$OUT/kitchen-compared.xml|path|16|$OUT/ref_pbrt_kitchen.exr|$OUT/ref_gilab_kitchen.exr|-a $KITCHEN_DIR")
elif [ -z "$KITCHEN_DIR" ]; then
    echo "peer-pbrt-v4: the kitchen is not laid out (tools/layout-external-scenes.sh); its case is skipped"
fi
only_cases

peer_rounds pbrt-v4
peer_summary pbrt-v4
