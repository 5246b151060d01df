#!/bin/sh
# The packaged add-on as a user installs it: cmake --install into a fresh prefix, the zip put in
# by Blender's own add-on installer, enabled, and rendering through the installed module; then,
# with that module moved away, the add-on says where it looked and renders nothing.
#   check-zip.sh BUILD_DIR SOURCE_DIR          (exit 77: Blender is not installed)
set -eu
build=$1 src=$2
command -v blender > /dev/null || { echo "blender is not installed: skipped"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > /dev/null
zip="$tmp/prefix/share/gilab/gilab_blender.zip"
# Blender exits 1 after a render that reported an error, as the second run's must: the
# script's last line says whether all it checked held.
run() {
  env -u GILAB_PYTHONPATH BLENDER_USER_SCRIPTS="$tmp/scripts" \
    blender -b --factory-startup --python "$src/tests/blender/zip_check.py" -- "$zip" "$@" \
    > "$tmp/log" 2>&1 || true
  grep -q "^zip_check: $1 ok" "$tmp/log" || { cat "$tmp/log"; exit 1; }
}
run renders "$tmp/out.exr"
mv "$tmp/prefix/lib/gilab/python" "$tmp/moved"
run refuses "$tmp/prefix/lib/gilab/python"
echo "the installed add-on renders through the installed module, and names it when it is missing"
