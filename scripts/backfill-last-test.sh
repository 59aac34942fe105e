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
# changes. Runs without a checkpoint (their run directory is gone) are left as they are, and
# counted.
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
[ -x "$fzb" ] || cargo build --release
add_line() { # FILE MEAN
    grep -q '"last_test"' "$1" && return 0
    grep -qE '^  "best_updates": [0-9]+$' "$1" || { echo "$1: no final best_updates line" >&2; return 1; }
    sed -i -E "s/^(  \"best_updates\": [0-9]+)$/\1,\n  \"last_test\": $2/" "$1"
}
for spec in "$@"; do
    name=$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$spec" | head -1)
    done_=0 skipped=0 missing=0
    for id in $("$fzb" experiment plan "$spec" --ids); do
        dir="runs/experiments/$name/$id"
        kept="results/$name/$id"
        summary="$dir/summary.json"
        [ -f "$dir/complete.json" ] && grep -q '"best_updates"' "$summary" 2>/dev/null || { missing=$((missing + 1)); continue; }
        if grep -q '"last_test"' "$summary" && { [ ! -f "$kept/summary.json" ] || grep -q '"last_test"' "$kept/summary.json"; }; then
            skipped=$((skipped + 1))
            continue
        fi
        [ -f "$dir/checkpoint.json" ] || { missing=$((missing + 1)); continue; }
        mean=$(nice -n 5 "$fzb" score "$dir" --last --subset test --format json | grep -o '"mean":[^,}]*' | cut -d: -f2)
        [ -n "$mean" ] || { echo "$id: no mean" >&2; exit 1; }
        add_line "$summary" "$mean"
        [ -f "$kept/summary.json" ] && add_line "$kept/summary.json" "$mean"
        done_=$((done_ + 1))
    done
    echo "$name: $done_ backfilled, $skipped had it, $missing without a complete learn run directory or checkpoint"
done
