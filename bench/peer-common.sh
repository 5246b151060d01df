# shellcheck shell=bash
# Sourced by the peer benchmarks (bench/peer-*.sh), with NAME (for messages), HERE and BUILD
# set: the settings they share (SHARED, ROUNDS, SPP, THREADS from the environment), the peer box
# and its reference, gilab's binary, a scratch folder $OUT removed on exit, the timing helpers.
SHARED=${SHARED:-$HERE/../shared}
ROUNDS=${ROUNDS:-3}
SPP=${SPP:-64}
THREADS=${THREADS:-$(nproc)}
CBOX=$SHARED/scenes/peer-cbox/cbox.xml
# shellcheck disable=SC2034 # used by the scripts that source this
REF=$SHARED/scenes/peer-cbox/refs/path_maxdepth5_16384spp.exr
if [ ! -f "$CBOX" ]; then
    echo "$NAME: $CBOX not found (../shared is absent); skipped"
    exit 0
fi
GILAB=$BUILD/gilab
[ -x "$GILAB" ] || { echo "$NAME: no $GILAB (build first)" >&2; exit 1; }
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

seconds() { # command... : wall seconds of the command, its output kept in $OUT/log
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >"$OUT/log" 2>&1 || { cat "$OUT/log" >&2; return 1; }
    t1=$(date +%s.%N)
    echo "$t0 $t1" | awk '{printf "%.3f", $2 - $1}'
}

range() { # numbers... : "lowest-highest", two decimals
    printf '%s\n' "$@" | sort -n | awk 'NR==1{lo=$1} {hi=$1} END{printf "%.2f-%.2f", lo, hi}'
}

# "PEER_RANGE GILAB_RANGE SPEEDUP_RANGE" of two lists of per-round seconds (words of $1, $2),
# the speed-up taken round by round: the summary columns of a case
time_columns() {
    local a b ratios i
    read -ra a <<<"$1"
    read -ra b <<<"$2"
    ratios=$(for i in "${!a[@]}"; do echo "${a[$i]} ${b[$i]}" | awk '{print $1 / $2}'; done)
    # shellcheck disable=SC2086 # one number per word
    echo "$(range "${a[@]}") $(range "${b[@]}") $(range $ratios)x"
}
