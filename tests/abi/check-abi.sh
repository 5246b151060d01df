#!/usr/bin/env bash
# The plugin interface's ABI against the committed baseline (gilab_api.abi, written by
# libabigail's abidw from probe.c compiled with debug information). A change that breaks
# plugins built for the baseline's version fails: a member moved, removed or retyped, a
# function pointer's signature changed, an enum value renumbered. Members appended at the end
# of gl_host_api or gl_integrator_desc pass: that is how the interface
# grows. abidiff's report is read for that (its suppression property for insertions at the
# end also hid members that moved, in libabigail 2.2). The script also shows both cases on
# edited copies of the header.
# Usage: check-abi.sh SOURCE_DIR            compare (exit 77 when abigail-tools is missing)
#        check-abi.sh SOURCE_DIR --update   write a new baseline (after a version bump only)
set -euo pipefail
SRC=$1
HERE=$SRC/tests/abi
HEADER=$SRC/plugin/sdk/include/gilab/gilab_api.h
if ! command -v abidw >/dev/null || ! command -v abidiff >/dev/null; then
    echo "check-abi: abidw/abidiff not found (Debian package abigail-tools); skipped"
    exit 77
fi
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

abi_of() { # include-dir output.abi
    cc -std=c11 -g -O0 -shared -fPIC -I"$1" "$HERE/probe.c" -o "$WORK/libgilab_abi_probe.so"
    abidw --no-corpus-path --no-comp-dir-path --out-file "$2" "$WORK/libgilab_abi_probe.so"
}
# Compatible: no change, or only members inserted after the old end of the two growable
# tables (no other type changed, no member moved, retyped or removed). Report in $WORK/report.
against_baseline() { # abi file
    local status=0
    abidiff "$HERE/gilab_api.abi" "$1" >"$WORK/report" 2>&1 || status=$?
    [ "$status" -eq 0 ] && return 0
    [ "$status" -eq 4 ] || return 1 # 1, 2: abidiff failed; 8: incompatible change
    awk '
        /underlying type / {
            if (match($0, /underlying type .(struct|union|enum) [A-Za-z0-9_]+/)) {
                split(substr($0, RSTART, RLENGTH), w, " ")
                if (w[4] != "gl_host_api" && w[4] != "gl_integrator_desc") bad = 1
            } else bad = 1
        }
        /type size changed from/ { for (i = 1; i <= NF; ++i) if ($i == "from") old = $(i + 1) }
        /data member insertion/ { inserting = 1; next }
        inserting && /at offset/ {
            for (i = 1; i <= NF; ++i) if ($i == "offset" && $(i + 1) + 0 < old + 0) bad = 1
            next
        }
        /enumerator (change|deletion)/ { bad = 1 } # new enumerators are compatible
        # "no data member change (N filtered)": a member points to a table that grew
        /data member change|data member deletion|offset changed|type of |name of |changed from/ {
            if ($0 !~ /type size changed from/ && $0 !~ /no data member change/) bad = 1
        }
        { inserting = 0 }
        END { exit bad }' "$WORK/report"
}
if [ "${2:-}" = "--update" ]; then
    abi_of "$SRC/plugin/sdk/include" "$HERE/gilab_api.abi"
    echo "check-abi: wrote $HERE/gilab_api.abi"
    exit 0
fi

fail=0
# 1. The header as it is.
abi_of "$SRC/plugin/sdk/include" "$WORK/now.abi"
if against_baseline "$WORK/now.abi"; then
    echo "check-abi: gilab_api.h is compatible with the baseline"
else
    echo "check-abi: FAILED: gilab_api.h breaks plugins built for the baseline:"
    cat "$WORK/report"
    fail=1
fi

# 2. Edited copies: what must pass and what must not.
edited() { # name expectation(pass|break) awk-program
    local dir=$WORK/$1/gilab
    mkdir -p "$dir"
    awk "$3" "$HEADER" >"$dir/gilab_api.h"
    if cmp -s "$HEADER" "$dir/gilab_api.h"; then
        echo "check-abi: FAILED: the edit '$1' changed nothing"
        fail=1
        return
    fi
    abi_of "$WORK/$1" "$WORK/$1.abi"
    local got=break
    against_baseline "$WORK/$1.abi" && got=pass
    if [ "$got" = "$2" ]; then
        echo "check-abi: $1: $got, as it must"
    else
        echo "check-abi: FAILED: $1 should $2 but got $got:"
        cat "$WORK/report"
        fail=1
    fi
}
edited "entry-appended-to-gl_host_api" pass \
    '/^} gl_host_api;/ { print "    void (*future_entry)(void* ctx);" } { print }'
edited "entry-appended-to-gl_integrator_desc" pass \
    '/^} gl_integrator_desc;/ { print "    int (*future_hook)(void* self);" } { print }'
edited "entry-inserted-before-the-end" break \
    '{ print } /^typedef struct gl_host_api/ { t = 1 } t && /void\* ctx;/ { print "    int (*early)(void* ctx);"; t = 0 }'
edited "two-entries-swapped" break \
    '/int \(\*intersect\)\(void\* ctx/ { held = $0; next } { print } /int \(\*occluded\)\(void\* ctx/ { print held }'
edited "signature-changed" break \
    '{ sub(/float \(\*bsdf_pdf\)\(void\* ctx, const gl_hit\* hit, gl_vec3 wo, gl_vec3 wi\)/, "float (*bsdf_pdf)(void* ctx, const gl_hit* hit, gl_vec3 wo, gl_vec3 wi, int mode)"); print }'
edited "member-appended-to-gl_hit" break \
    '/^} gl_hit;/ { print "    float future;" } { print }'
edited "enum-renumbered" break \
    '{ sub(/GL_BSDF_DELTA = 4u/, "GL_BSDF_DELTA = 16u"); print }'
edited "enumerator-added" pass \
    '{ sub(/GL_CANCELLED = 2 };/, "GL_CANCELLED = 2, GL_FUTURE = 3 };"); print }'
exit $fail
