#!/bin/sh
# Lays out public Mitsuba scenes that nobody here wrote, for the real-scene corpus test
# (tests/render/test_external_scenes.cpp) and the side-by-side comparison with Mitsuba 0.6
# (tests/mitsuba06), from git repositories fetched by hand:
#   sh tools/layout-external-scenes.sh GIT_DIR [DEST]
# GIT_DIR: a fetched copy (a bare or normal git directory) of one of
#   mitsuba-renderer/mitsuba-data   Mitsuba 3's test scenes with reference means and variances
#   Tom94/practical-path-guiding    0.5 scenes of Mitsuba 0.6's time: a Cornell box and a
#                                   textured kitchen (Bitterli's, OBJ meshes, JPEG and PNG maps)
# Run it once per repository. DEST: where the tests look, $GILAB_EXTERNAL_SCENES, by default
# $HOME/.cache/gilab/external-scenes. Nothing is committed: the scenes stay outside the
# repository, and the tests skip without them. Files whose objects the fetched copy lacks
# (large meshes) are left out and listed, in DEST/NAME/LEFT_OUT.txt as well.
set -eu
src=${1:?usage: layout-external-scenes.sh GIT_DIR [DEST]}
dest=${2:-${GILAB_EXTERNAL_SCENES:-$HOME/.cache/gilab/external-scenes}}
gitc() { git --git-dir="$src" "$@" 2>/dev/null || git -C "$src" "$@"; }
commit=$(gitc rev-parse HEAD)
if gitc cat-file -e HEAD:tests/scenes 2>/dev/null; then
  name=mitsuba-data repo=mitsuba-renderer/mitsuba-data
  set -- common tests/scenes tests/serialized tests/obj tests/ply docs/scenes/sdfgrid
elif gitc cat-file -e HEAD:scenes/kitchen 2>/dev/null; then
  name=practical-path-guiding repo=Tom94/practical-path-guiding
  set -- scenes
else
  echo "layout-external-scenes: $src is neither mitsuba-data nor practical-path-guiding" >&2
  exit 1
fi
out="$dest/$name"
mkdir -p "$out"
: > "$out/LEFT_OUT.txt"
gitc ls-tree -r HEAD "$@" | while read -r mode type obj path; do
  [ "$type" = blob ] || continue
  case "$path" in *.exr) [ "$name" = practical-path-guiding ] && continue ;; esac # its renders
  mkdir -p "$out/$(dirname "$path")"
  if ! gitc cat-file blob "$obj" > "$out/$path.tmp" 2>/dev/null; then
    rm -f "$out/$path.tmp"
    echo "left out (not in the fetched copy): $path"
    echo "$path" >> "$out/LEFT_OUT.txt"
    continue
  fi
  mv "$out/$path.tmp" "$out/$path"
done
echo "$repo @ $commit" > "$out/PROVENANCE.txt"
echo "laid out in $out"
