#!/usr/bin/env bash
# The installed SDK end to end: install gilab into a temporary prefix, build the projects of
# examples/ out of tree against that prefix alone (two plugins: CMake package for C++, the
# same package's C interface for C11; and the foreign host, a renderer that loads gilab's
# plugins), render with the plugins through the installed gilab and check their images
# against the analytic values (ambient occlusion 1 everywhere on an open plane, 1/4 on the
# floor of a corner), and run the installed path plugin in the foreign host.
# Usage: check-install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD=$1 SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
mkdir "$WORK/pc"
P=$WORK/prefix
cmake --install "$BUILD" --prefix "$P" >"$WORK/install.log"
# the licence travels with the package, and the SDK headers say which it is
cmp "$SRC/LICENSE" "$P/share/doc/gilab/LICENSE"
for h in "$P"/include/gilab/*; do
    grep -q 'SPDX-License-Identifier: Apache-2.0' "$h" || { echo "$h: no SPDX identifier"; exit 1; }
done
for ex in ao-cpp ao-c foreign-host; do
    cmake -S "$SRC/examples/$ex" -B "$WORK/$ex" -DCMAKE_PREFIX_PATH="$P" \
        -DCMAKE_BUILD_TYPE=Release >"$WORK/$ex.log" 2>&1 || { cat "$WORK/$ex.log"; exit 1; }
    cmake --build "$WORK/$ex" >>"$WORK/$ex.log" 2>&1 || { cat "$WORK/$ex.log"; exit 1; }
done
# pkg-config serves builds without CMake: the C example compiles from its flags alone, and
# exports the two entry points and nothing else.
export PKG_CONFIG_PATH=$P/lib/pkgconfig
cc -std=c11 -shared -fPIC -fvisibility=hidden -I"$(pkg-config --variable=poisondir gilab-sdk)" \
    $(pkg-config --cflags gilab-sdk) "$SRC/examples/ao-c/ao.c" -o "$WORK/pc/gilab_ao_pc.so" \
    -lm -Wl,--no-undefined
exported=$(nm -D --defined-only "$WORK/pc/gilab_ao_pc.so" | awk '$2 == "T" {print $3}' | sort | xargs)
[ "$exported" = "gilab_plugin_api_version gilab_plugin_register" ] ||
    { echo "pkg-config build exports: $exported"; exit 1; }

fail=0
check() { # label expected-mean tolerance exact(1: every pixel equals the mean) stats-line
    local label=$1 want=$2 tol=$3 exact=$4 line=$5
    echo "$label: $line"
    echo "$line" | awk -v w="$want" -v t="$tol" -v e="$exact" '{
        for (c = 3; c <= 5; ++c) if ($c - w > t || w - $c > t) bad = 1
        if (e && ($7 != w || $9 != w)) bad = 1
        if ($11 != 0) bad = 1
        exit bad }' || { echo "  FAILED: expected mean $want within $tol"; fail=1; }
}
GILAB=$P/bin/gilab
# ao_cpp found through GILAB_PLUGIN_PATH, ao_c through --plugin-path
export GILAB_PLUGIN_PATH=$WORK/ao-cpp
for integ in ao_cpp ao_c; do
    "$GILAB" render "$SRC/tests/sdk/plane.xml" -D integrator=$integ --plugin-path "$WORK/ao-c" \
        -q --no-png -o "$WORK/plane-$integ.exr"
    check "$integ, open plane" 1 0 1 "$("$GILAB" stats "$WORK/plane-$integ.exr")"
    # 65,536 Bernoulli(1/4) samples: the mean's standard deviation is 0.0017; 5 of them
    "$GILAB" render "$SRC/tests/sdk/corner.xml" -D integrator=$integ --plugin-path "$WORK/ao-c" \
        -q --no-png -o "$WORK/corner-$integ.exr"
    check "$integ, corner" 0.25 0.0085 0 "$("$GILAB" stats "$WORK/corner-$integ.exr")"
done
# one estimator, one sampler stream: C and C++ render the same image
"$GILAB" diff "$WORK/corner-ao_c.exr" "$WORK/corner-ao_cpp.exr" | grep -q "RMSE 0 " ||
    { echo "ao_c and ao_cpp differ: $("$GILAB" diff "$WORK/corner-ao_c.exr" "$WORK/corner-ao_cpp.exr")"; fail=1; }
# the foreign host, built out of tree, runs the installed path plugin exactly as the one built
# in this tree does (one source file, one plugin binary: byte-identical images)
FOREIGN_IN_TREE=$BUILD/tests/foreign_host/gilab_foreign_host
"$WORK/foreign-host/gilab_foreign_host" "$P/lib/gilab/gilab_path.so" path "$WORK/out.bin" 8 16 4
"$FOREIGN_IN_TREE" "$P/lib/gilab/gilab_path.so" path "$WORK/in.bin" 8 16 4
if cmp -s "$WORK/out.bin" "$WORK/in.bin"; then
    echo "foreign host built against the prefix: the same image as the one built in the tree"
else
    echo "FAILED: the foreign host built against the prefix renders another image"
    fail=1
fi
# the installed Python module (where it was built) finds the installed plugins and image
# module beside it, and an out-of-tree plugin through plugin_path
if ls "$P"/lib/gilab/python/gilab*.so >/dev/null 2>&1; then
    PY=/usr/bin/python3
    [ -x "$PY" ] || PY=python3
    PYTHONPATH=$P/lib/gilab/python "$PY" - "$SRC" "$WORK" <<'PYEOF' || fail=1
import sys, gilab
src, work = sys.argv[1], sys.argv[2]
r = gilab.render(gilab.load(src + "/tests/sdk/plane.xml", defines={"integrator": "ao_cpp"}),
                 plugin_path=[work + "/ao-cpp"])
assert r["image"].min() == 1 and r["image"].max() == 1, r["image"]
assert any(p["name"] == "bdpt" and "/lib/gilab/" in p["library"] for p in gilab.plugins())
gilab.write_display(work + "/plane.png", r["image"])
print("installed Python module: ao_cpp renders the open plane at 1; bdpt from lib/gilab")
PYEOF
fi
# the installed gilab lists both, with the library each came from
"$GILAB" plugins --plugin-path "$WORK/ao-c" | grep -E '^ao_(c|cpp):' || fail=1
exit $fail
