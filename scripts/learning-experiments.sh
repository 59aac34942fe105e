#!/usr/bin/env bash
# The runs behind docs/learning.md: CA-GS 2-D with composite RL (levels full and small),
# monolithic and modular RL, on all ten folds. Composite: seeds 1-4 (40 runs per level, as the
# seed's experiments), 200,000 updates, a snapshot every 100; monolithic and modular: seeds 1
# and 2 (MONO_SEEDS; 20 runs each), 10,000,000 updates, a snapshot every 100,000.
# Runs go to runs/learning/ (two at a time); `fzb report runs/learning/*` summarises them.
# A killed script resumes where it stopped: finished runs are skipped, others resume.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
FZB=${FZB:-target/release/fzb}
OUT=${OUT:-runs/learning}
JOBS=${JOBS:-2}
mkdir -p "$OUT"
jobs=()
for fold in 0 1 2 3 4 5 6 7 8 9; do
  for level in full small; do
    for seed in 1 2 3 4; do
      jobs+=("composite $level $fold $seed 200000 100")
    done
  done
done
for seed in ${MONO_SEEDS:-1 2}; do
  for fold in 0 1 2 3 4 5 6 7 8 9; do
    jobs+=("monolithic full $fold $seed 10000000 100000")
    jobs+=("modular full $fold $seed 10000000 100000")
  done
done
run() {
  read -r method level fold seed updates every <<<"$1"
  local name="$method"
  [ "$method" = composite ] && name="$method-$level"
  local dir="$OUT/$name-f$fold-s$seed"
  [ -f "$dir/summary.json" ] && return 0
  local resume=()
  [ -f "$dir/checkpoint.json" ] && resume=(--resume)
  "$FZB" learn examples/ca_gs.fzb --behavior ca_gs --level "$level" --task ca-gs-2d \
    --method "$method" --fold "$fold" --seed "$seed" --updates "$updates" --every "$every" \
    --out "$dir" "${resume[@]}" >"$dir.log" 2>&1
  tail -n 1 "$dir.log"
}
export -f run
export FZB OUT
printf '%s\n' "${jobs[@]}" | xargs -P "$JOBS" -I{} bash -c 'run "{}"'
