# shellcheck shell=bash
# Sourced by the peer benchmarks (bench/peer-*.sh), with NAME (for messages), HERE and BUILD
# set: the settings they share (SHARED, ROUNDS, SPP, THREADS from the environment), the peer box
# and its reference, gilab's binary, a scratch folder $OUT removed on exit, the timing helpers,
# and the rounds and summary of the scripts that measure each renderer against its own reference.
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

only_cases() { # keeps the CASES whose name (before the first |) matches the expression ONLY
    local c kept=()
    for c in "${CASES[@]}"; do [[ "${c%%|*}" =~ ${ONLY:-.} ]] && kept+=("$c"); done
    CASES=("${kept[@]}")
}

# The rounds of a side-by-side run: each case of CASES, entries
#   name|peer's command (words, its output file written @OUT@)|gilab scene|integrator|spp|
#   peer's reference|gilab's reference|more options for gilab
# rendered by the peer, then by gilab, each timed and measured against its reference. $1 names
# the peer in the lines printed. Fills T_P, T_G (seconds), E_P, E_G (last errors), Q (ratios at
# equal error: error falls as 1/time, so time ratio x error ratio), per case, round by round.
declare -A T_P T_G E_P E_G Q
peer_rounds() {
    local round c name pcmd gscene integ spp pref gref gdefs p g tp tg ep bp eg bg
    for round in $(seq 1 "$ROUNDS"); do
        for c in "${CASES[@]}"; do
            IFS='|' read -r name pcmd gscene integ spp pref gref gdefs <<<"$c"
            p=$OUT/peer.exr g=$OUT/gilab.exr
            rm -f "$p" "$g"
            # shellcheck disable=SC2086 # the command's words
            tp=$(cd "$OUT" && seconds ${pcmd//@OUT@/$p})
            [ -f "$p" ] || { echo "$1 wrote no image for $name" >&2; exit 1; }
            # shellcheck disable=SC2086
            tg=$(seconds "$GILAB" render "$gscene" -D integrator="$integ" -D spp="$spp" $gdefs \
                --allow-unused --threads "$THREADS" -q --no-png -o "$g")
            read -r ep bp <<<"$("$GILAB" diff "$p" "$pref" | awk '{print $2, $6}')"
            read -r eg bg <<<"$("$GILAB" diff "$g" "$gref" | awk '{print $2, $6}')"
            E_P[$name]="$ep (bias $bp)" E_G[$name]="$eg (bias $bg)"
            T_P[$name]+="$tp " T_G[$name]+="$tg "
            Q[$name]+="$(echo "$tp $tg $ep $eg" | awk '{print $1 / $2 * $3 / $4}') "
            printf "round %d  %-16s %s %7.2f s   gilab %7.2f s   speed-up %5.2fx   relMSE %s / %s\n" \
                "$round" "$name" "$1" "$tp" "$tg" "$(echo "$tp $tg" | awk '{print $1 / $2}')" "$ep" "$eg"
        done
    done
}

peer_summary() { # peer name: the table of the rounds
    local c name tp tg speedup
    echo
    echo "summary (wall seconds over the rounds; speed-up = $1's time / gilab's, per round;"
    echo "relMSE against each renderer's reference, the last round's; at equal error = speed-up x"
    echo "$1's relMSE / gilab's, per round)"
    printf "  %-16s %-14s %-14s %-13s %-15s %s\n" case "$1" gilab speed-up "at equal error" \
        "relMSE $1 / gilab"
    for c in "${CASES[@]}"; do
        IFS='|' read -r name _ <<<"$c"
        read -r tp tg speedup <<<"$(time_columns "${T_P[$name]}" "${T_G[$name]}")"
        # shellcheck disable=SC2086 # one number per word
        printf "  %-16s %-14s %-14s %-13s %-15s %s / %s\n" "$name" "$tp" "$tg" "$speedup" \
            "$(range ${Q[$name]})x" "${E_P[$name]}" "${E_G[$name]}"
    done
}
