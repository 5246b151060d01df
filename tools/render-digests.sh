#!/bin/sh
# Prints one line per render, "NAME DIGEST": the SHA-256 of the pixels (not of the file, whose
# header may carry times) of every bundled scene and every shared scene with its own integrator,
# and of the bundled Cornell box with every integrator configuration. A refactoring that must
# not change behaviour diffs this output before and after:
#   sh tools/render-digests.sh build > before.txt  ...  sh tools/render-digests.sh build > after.txt
# Renders are small (4 spp, seed 7) and use one thread: ptracer's splats, added by several
# threads in whatever order they arrive, differ in their last bits from run to run (measured:
# 3 digests in 8 two-thread runs of one binary), while one thread always adds them alike. A scene that fails is tried again with path (its
# integrator may be one gilab lacks, or a parameter); one that fails then too prints its exit
# code instead of a digest, so that a change in what loads shows up as well.
set -u
build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${GILAB_SHARED:-$root/../shared}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

render() { # SCENE [gilab render options...]
  scene=$1
  shift
  "$build/gilab" render -q --no-png --spp 4 --seed 7 --threads 1 -o "$out/i.exr" "$@" \
    "$scene" > /dev/null 2>&1
}

digest() { # NAME SCENE [gilab render options...]
  name=$1 scene=$2
  shift 2
  if render "$scene" "$@" ||
      { [ $# -eq 0 ] && render "$scene" --integrator path --allow-unused -D integrator=path &&
        name="$name(path)"; }; then
    PYTHONPATH="$build/python" /usr/bin/python3 -c '
import hashlib, sys, gilab
print(sys.argv[1], hashlib.sha256(gilab.read_image(sys.argv[2]).tobytes()).hexdigest())' \
      "$name" "$out/i.exr"
  else
    echo "$name exit-$?"
  fi
  rm -f "$out/i.exr"
}

for scene in "$root"/scenes/*.xml "$root"/scenes/peer/*.xml; do
  digest "${scene#"$root"/}" "$scene"
done
for config in path bdpt direct ptracer ir clamped_ir vpl rsm ir:visibility=shadowmap \
    ir:visibility=ism ir:gather=lightcuts ir:direct=vpl,quasi_random=true iir; do
  digest "cornell-box/$config" "$root/scenes/cornell-box.xml" --integrator "$config"
done
if [ -d "$shared/scenes" ]; then
  find "$shared/scenes" -name '*.xml' | LC_ALL=C sort | while read -r scene; do
    digest "shared/${scene#"$shared"/scenes/}" "$scene"
  done
else
  echo "# $shared/scenes is absent: shared scenes skipped" >&2
fi
