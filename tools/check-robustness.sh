#!/bin/sh
# The robustness half of the test suite; README command 2 runs it after the Release tests.
#   1. every CTest test under AddressSanitizer + UndefinedBehaviorSanitizer (clang, build-asan/)
#   2. libFuzzer on the scene loader, the OBJ and the PLY reader, the three at once: a fixed
#      seed and a fixed number of executions (about a minute each here), so that a run is
#      repeatable and CI does not fail by chance; GILAB_FUZZ_SEED=random GILAB_FUZZ_SECONDS=600
#      explores instead. A crash fails the run and leaves its input in build-asan/fuzz/findings/
#      (fix it, then keep it in tests/fuzz/regressions/<target>/)
#   3. the parallel film, splat and map code under ThreadSanitizer (build-tsan/)
set -eu
cd "$(dirname "$0")/.."
JOBS=${GILAB_JOBS:-2}
FUZZ_SEED=${GILAB_FUZZ_SEED:-1}
FUZZ_SECONDS=${GILAB_FUZZ_SECONDS:-}
FLAGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DGILAB_BENCH=OFF"

echo "== ASan + UBSan: the whole suite"
CC=clang CXX=clang++ cmake -S . -B build-asan $FLAGS -DGILAB_SANITIZE=address,undefined \
  -DGILAB_FUZZ=ON > /dev/null
cmake --build build-asan -j"$JOBS"
export ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The six heaviest statistical tests (a third of the time under ASan) are left out here: every
# code path they run is run by other tests too; the Release suite runs them.
HEAVY="BdptAnalytic.DeepFurnaceStaysFinite|SharedScenes.PeerBoxPathMatchesMitsubaReference"
HEAVY="$HEAVY|Ir.ConvergesToBdptAsVplsAreAdded|Rsm.FullGatherIsOneBounceTransport"
HEAVY="$HEAVY|Bdpt.BeatsPathAtEqualTimeWhenLightArrivesIndirectly"
HEAVY="$HEAVY|ClampedIr.RemovesEnergyAndCompensationRecoversIt"
# Mitsuba's BSDF scenes: 26 renders at 868 spp (the Release suite runs them; the BSDF code
# they reach is run by BsdfSampling and BsdfProperties here too)
HEAVY="$HEAVY|Scenes/MitsubaBsdfSpheres\..*"
# the VPL family's block z-tests on materials (their code paths: VplMaterials.* here)
HEAVY="$HEAVY|IrMaterials.ConvergesToBdptOnTheGlossyBox|IrMaterials.AgreesWithBdptThroughGlass"
HEAVY="$HEAVY|ClampedIrMaterials.CompensationIsUnbiasedOnTheGlossyBox"
HEAVY="$HEAVY|RsmMaterials.GlossySendersAreOneBounceTransport|IirMaterials.GlossySendersAreOneBounceTransport"
# ptracer against path at five depths (its code: Ptracer.HiddenEmittersAreNotSeen and the
# various_emitters z-test here)
HEAVY="$HEAVY|Ptracer.AgreesWithPathOnTheDiffuseBox"
ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 1200 -E "^($HEAVY)\$"

echo "== libFuzzer"
FUZZ=build-asan/fuzz
rm -rf "$FUZZ"
pids=""
for t in xml obj ply serialized vol; do
  mkdir -p "$FUZZ/corpus/$t" "$FUZZ/findings"
  xargs -a "build-asan/tests/fuzz/seeds_$t.txt" cp -t "$FUZZ/corpus/$t" 2>/dev/null || true
  case $t in xml) runs=300000 ;; obj) runs=140000 ;; ply) runs=100000 ;; serialized) runs=60000 ;;
    vol) runs=60000 ;; esac
  if [ "$FUZZ_SEED" = random ]; then budget="-max_total_time=${FUZZ_SECONDS:-600}"
  else budget="-seed=$FUZZ_SEED -runs=$runs -max_total_time=${FUZZ_SECONDS:-180}"; fi
  build-asan/tests/fuzz/gilab_fuzz_$t "$FUZZ/corpus/$t" $budget \
    -timeout=10 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$FUZZ/findings/$t-" > "$FUZZ/$t.log" 2>&1 &
  pids="$pids $!"
done
failed=0
for p in $pids; do wait "$p" || failed=1; done
for t in xml obj ply serialized vol; do
  echo "$t: $(grep -E '^stat::number_of_executed_units' "$FUZZ/$t.log" | awk '{print $2}') executions," \
    "$(ls "$FUZZ/corpus/$t" | wc -l) corpus inputs"
done
if [ "$failed" -ne 0 ] || [ -n "$(ls "$FUZZ/findings")" ]; then
  for t in xml obj ply; do tail -40 "$FUZZ/$t.log"; done
  echo "libFuzzer found a problem; inputs in $FUZZ/findings" >&2
  exit 1
fi

echo "== TSan: parallel film, splats, maps"
CC=clang CXX=clang++ cmake -S . -B build-tsan $FLAGS -DGILAB_SANITIZE=thread > /dev/null
cmake --build build-tsan -j"$JOBS" --target gilab_parallel_tests gilab_path gilab_bdpt gilab_ir \
  gilab_rsm
TSAN_OPTIONS="halt_on_error=1 suppressions=$(pwd)/tools/tsan.supp" build-tsan/tests/gilab_parallel_tests
echo "robustness checks passed"
