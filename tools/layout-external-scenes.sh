#!/bin/sh
# Lays out public Mitsuba scenes that nobody here wrote, for the real-scene corpus test
# (tests/render/test_external_scenes.cpp), from git repositories fetched by hand:
#   sh tools/layout-external-scenes.sh GIT_DIR [DEST]
# GIT_DIR: a fetched copy of mitsuba-renderer/mitsuba-data (a bare or normal git directory).
# DEST: where the tests look, $GILAB_EXTERNAL_SCENES, by default $HOME/.cache/gilab/external-scenes.
# Nothing is committed: the scenes stay outside the repository, and the tests skip without them.
# Files whose objects the fetched copy lacks (large meshes) are left out and listed.
set -eu
src=${1:?usage: layout-external-scenes.sh GIT_DIR [DEST]}
dest=${2:-${GILAB_EXTERNAL_SCENES:-$HOME/.cache/gilab/external-scenes}}
commit=$(git --git-dir="$src" rev-parse HEAD 2>/dev/null || git -C "$src" rev-parse HEAD)
gitc() { git --git-dir="$src" "$@" 2>/dev/null || git -C "$src" "$@"; }
out="$dest/mitsuba-data"
mkdir -p "$out"
gitc ls-tree -r HEAD common tests/scenes tests/serialized tests/obj tests/ply docs/scenes/sdfgrid | while read -r mode type obj path; do
  [ "$type" = blob ] || continue
  mkdir -p "$out/$(dirname "$path")"
  if ! gitc cat-file blob "$obj" > "$out/$path.tmp" 2>/dev/null; then
    rm -f "$out/$path.tmp"
    echo "left out (not in the fetched copy): $path"
    continue
  fi
  mv "$out/$path.tmp" "$out/$path"
done
echo "mitsuba-renderer/mitsuba-data @ $commit" > "$out/PROVENANCE.txt"
echo "laid out in $out"
