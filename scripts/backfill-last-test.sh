#!/usr/bin/env bash
# Records the last snapshot's test reward (`last_test`) in the summaries of RL runs that
# finished before fzb recorded it, from the networks their run directories still keep.
#
#   scripts/backfill-last-test.sh [-b FZB] SPEC…
#
# For each planned run of a spec whose run directory (runs/experiments/NAME/ID) is complete, is
# an `fzb learn` run, keeps its checkpoint.json and has no `last_test` yet, it runs
# `fzb score DIR --last --subset test --format json` (the networks at the end of the run, on
# the fold's test environments: the computation `fzb learn` now does at its end) and adds
# `"last_test": MEAN` after `"best_updates"` in the run's summary.json and in its copy under
# results/NAME/ID, the line a run of today's fzb writes there. Nothing else in the files
# changes. Before that it checks that today's fzb still reproduces the run: `fzb score DIR
# --subset test` must give the summary's `test` exactly, and the results/ copy must record the
# same `test` and `best_updates`; a run that fails either is left alone and counted. Runs without
# a checkpoint (their run directory is gone) are left as they are, and counted.
set -euo pipefail
cd "$(dirname "$0")/.."
fzb=target/release/fzb
while getopts "b:" o; do
    case "$o" in
        b) fzb="$OPTARG" ;;
        *) echo "usage: scripts/backfill-last-test.sh [-b FZB] SPEC…" >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "usage: scripts/backfill-last-test.sh [-b FZB] SPEC…" >&2; exit 2; }
if [ "$fzb" = target/release/fzb ]; then
    cargo build --release
elif [ ! -x "$fzb" ]; then
    echo "$fzb: not an executable" >&2
    exit 2
fi
# The value of a summary's top-level field, as written.
field() { sed -n -E "s/^  \"$2\": ([^,]*),?$/\1/p" "$1"; }
# A run's mean test reward as `fzb score DIR ARGS…` prints it.
mean_of() { nice -n 5 "$fzb" score "$@" --subset test --format json | grep -o '"mean":[^,}]*' | cut -d: -f2; }
add_line() { # FILE MEAN
    grep -q '"last_test"' "$1" && return 0
    grep -qE '^  "best_updates": [0-9]+$' "$1" || { echo "$1: no final best_updates line" >&2; return 1; }
    sed -i -E "s/^(  \"best_updates\": [0-9]+)$/\1,\n  \"last_test\": $2/" "$1"
}
status=0
for spec in "$@"; do
    name=$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$spec" | head -1)
    [ -n "$name" ] || { echo "$spec: no name" >&2; exit 1; }
    ids=$("$fzb" experiment plan "$spec" --ids)
    done_=0 skipped=0 missing=0 refused=0
    for id in $ids; do
        dir="runs/experiments/$name/$id"
        kept="results/$name/$id"
        summary="$dir/summary.json"
        [ -f "$dir/complete.json" ] && grep -q '"best_updates"' "$summary" 2>/dev/null || { missing=$((missing + 1)); continue; }
        if grep -q '"last_test"' "$summary" && { [ ! -f "$kept/summary.json" ] || grep -q '"last_test"' "$kept/summary.json"; }; then
            skipped=$((skipped + 1))
            continue
        fi
        [ -f "$dir/checkpoint.json" ] || { missing=$((missing + 1)); continue; }
        if [ -f "$kept/summary.json" ] && { [ "$(field "$kept/summary.json" test)" != "$(field "$summary" test)" ] \
            || [ "$(field "$kept/summary.json" best_updates)" != "$(field "$summary" best_updates)" ]; }; then
            echo "$id: results/ copy records another run; left alone" >&2
            refused=$((refused + 1))
            continue
        fi
        best=$(mean_of "$dir") || best=""
        if [ -z "$best" ] || [ "$best" != "$(field "$summary" test)" ]; then
            echo "$id: fzb scores its best of run ${best:-(failed)}, its summary says $(field "$summary" test); left alone" >&2
            refused=$((refused + 1))
            continue
        fi
        mean=$(mean_of "$dir" --last) || mean=""
        [ -n "$mean" ] || { echo "$id: scoring the last networks failed; left alone" >&2; refused=$((refused + 1)); continue; }
        add_line "$summary" "$mean"
        [ -f "$kept/summary.json" ] && add_line "$kept/summary.json" "$mean"
        done_=$((done_ + 1))
    done
    echo "$name: $done_ backfilled, $skipped had it, $missing without a complete learn run directory or checkpoint, $refused refused"
    [ "$refused" = 0 ] || status=1
done
exit $status
