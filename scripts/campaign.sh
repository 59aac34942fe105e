#!/usr/bin/env bash
# Runs experiment specs one after the other, each resumable: `fzb experiment run SPEC --all
# --skip-completed`, JOBS runs at a time, one thread each, niced. A killed or interrupted
# campaign picks up where it stopped when started again (docs/results.md).
#
#   scripts/campaign.sh [-j JOBS] [-b FZB] [-m REGEX] [-f] SPEC…
#   scripts/campaign.sh -j 2 experiments/ca-gs-2d-rl.toml experiments/flocking-ca-2d-rl.toml
#   scripts/campaign.sh -m -s1$ experiments/ca-gs-3d-rl.toml   # only seed 1: one run per fold
#   scripts/campaign.sh -f experiments/flocking-2d-ge.toml      # every condition of fold 0 first
#
# -m runs only the plan's runs whose id matches the extended REGEX (`xargs -P JOBS` over
# `fzb experiment plan SPEC --ids`); without it every run (`--all`). -f runs them fold by fold
# (then seed by seed, then in plan order; ids end in `-fFOLD-sSEED`), so a campaign stopped
# early leaves whole folds: every condition of them, which the paired tests need.
# FZB defaults to target/release/fzb (built first when missing); pass a copy of the binary with
# -b to keep a long campaign on one build while the checkout moves on. With CAMPAIGN_COMMIT=1,
# each spec's finished results (results/NAME, small files only) are committed when it ends.
# The CPU time of every run is in its complete.json; `fzb experiment report` sums it.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=1
fzb=target/release/fzb
match=""
by_fold=0
while getopts "j:b:m:f" o; do
    case "$o" in
        j) jobs="$OPTARG" ;;
        b) fzb="$OPTARG" ;;
        m) match="$OPTARG" ;;
        f) by_fold=1 ;;
        *) echo "usage: scripts/campaign.sh [-j JOBS] [-b FZB] [-m REGEX] [-f] SPEC…" >&2; exit 2 ;;
    esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "usage: scripts/campaign.sh [-j JOBS] [-b FZB] [-m REGEX] [-f] SPEC…" >&2; exit 2; }
# The plan's ids, fold by fold when asked (stable: plan order within a fold and seed).
fold_major() {
    if [ "$by_fold" = 1 ]; then
        awk 'match($0, /-f[0-9]+-s[0-9]+$/) { split(substr($0, RSTART + 2), a, "-s");
             printf "%d %d %d %s\n", a[1], a[2], NR, $0 }' | sort -n -k1,1 -k2,2 -k3,3 | cut -d" " -f4
    else
        cat
    fi
}
[ -x "$fzb" ] || cargo build --release
failed=0
for spec in "$@"; do
    name=$(sed -n 's/^name *= *"\(.*\)"/\1/p' "$spec" | head -1)
    echo "$(date -u +%H:%M:%S) $name: start"
    if [ -n "$match" ] || [ "$by_fold" = 1 ]; then
        "$fzb" experiment plan "$spec" --ids | grep -E -- "${match:-.}" | fold_major \
            | xargs -P "$jobs" -I{} nice -n 5 "$fzb" experiment run "$spec" --id {} --skip-completed --threads 1 \
            || failed=1
    elif ! nice -n 5 "$fzb" experiment run "$spec" --all --jobs "$jobs" --skip-completed --threads 1; then
        failed=1
    fi
    echo "$(date -u +%H:%M:%S) $name: end"
    if [ "${CAMPAIGN_COMMIT:-0}" = 1 ] && [ -d "results/$name" ]; then
        git add "results/$name"
        git commit -q -m "results: $name ($(find "results/$name" -name complete.json | wc -l) finished runs)" \
            -- "results/$name" || true
    fi
done
exit $failed
