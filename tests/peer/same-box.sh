#!/usr/bin/env bash
# The peer box in Mitsuba 3's format (scenes/peer/mitsuba3/cbox.xml, which bench/peer-mitsuba3.sh
# gives Mitsuba 3) is the scene of ../shared/scenes/peer-cbox/cbox.xml, which gilab renders in
# the same benchmark: gilab renders the two files to the same pixels, to the bit.
# Usage: same-box.sh GILAB SOURCE_DIR; exits 77 (skipped) where ../shared is absent.
set -euo pipefail
gilab=$1 src=$2
box=$src/../shared/scenes/peer-cbox/cbox.xml
[ -f "$box" ] || { echo "$box not found (../shared is absent): skipped"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# the 0.6 file's vpl-only parameters are what the Mitsuba 3 file leaves out
"$gilab" render "$box" -D spp=8 -D res=64 --allow-unused --seed 7 -q --no-png -o "$out/a.exr" 2>/dev/null
"$gilab" render "$src/scenes/peer/mitsuba3/cbox.xml" -D spp=8 -D res=64 --seed 7 -q --no-png \
    -o "$out/b.exr"
diff=$("$gilab" diff "$out/a.exr" "$out/b.exr")
echo "$diff"
[[ "$diff" == "relMSE 0 "* ]]
