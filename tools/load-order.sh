#!/bin/sh
# Writes MODULE.load-order: the shared libraries MODULE needs, as `ldd` resolves them, in the
# reverse of their load order (a library's dependencies before it, as far as breadth-first order
# allows). gilab opens them in this order before MODULE: see host/src/io/image_io.cpp.
# Without ldd the list is empty, and the module loads as it would anyway.
set -u
module=$1
out="$module.load-order"
{ ldd "$module" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | tac; } > "$out.tmp" || : > "$out.tmp"
mv "$out.tmp" "$out"
