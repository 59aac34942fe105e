#!/usr/bin/env bash
# Speed of fzb against pyfuzzylite 8.0.6 (fuzzylite's Python engine, from PyPI) on the same FLL
# engines and FLD inputs, in one run. Installs pyfuzzylite into a local venv on first use.
#
#   scripts/bench-peers.sh [ENGINE.fll DATA.fld ...]
#
# Default engines: the shared reference tipper (resolution 200, fuzzylite 6's C++ example),
# the pyfuzzylite tipper (resolution 1000), SimpleDimmer and Laundry. Prints per engine the median
# ns per evaluation and evaluations per second of fzb, of pyfuzzylite row by row and
# pyfuzzylite vectorised over all rows, and the ratios. Timings are medians of repeated passes
# over all rows of the FLD file; expect noise on a busy machine.
set -euo pipefail
cd "$(dirname "$0")/.."
REF="${FZB_REFERENCE:-../shared/reference}"
VENV="${FZB_PEERS_VENV:-target/peers/venv}"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/python" -c "import fuzzylite" 2>/dev/null || "$VENV/bin/pip" install --quiet "pyfuzzylite==8.0.6"
cargo bench --bench peers --no-run --quiet 2>/dev/null || cargo bench --bench peers --no-run

if [ "$#" -eq 0 ]; then
    F="$REF/fuzzylite/examples/mamdani"
    P="$REF/fuzzylite/pyfuzzylite/fuzzylite/examples/mamdani"
    set -- "$F/matlab/tipper.fll" "$F/matlab/tipper.fld" \
           "$P/matlab/tipper.fll" "$P/matlab/tipper.fld" \
           "$F/SimpleDimmer.fll" "$F/SimpleDimmer.fld" \
           "$F/Laundry.fll" "$F/Laundry.fld"
fi

printf '%-34s %12s %12s %14s %8s %14s %8s\n' "engine" "fzb ns/eval" "fzb eval/s" "pyfl ns/eval" "ratio" "pyfl vec ns" "ratio"
while [ "$#" -ge 2 ]; do
    engine="$1" data="$2"
    shift 2
    fzb=$(cargo bench --quiet --bench peers -- "$engine" "$data" 2>/dev/null)
    py=$("$VENV/bin/python" scripts/bench_peers.py "$engine" "$data")
    "$VENV/bin/python" - "$fzb" "$py" <<'PY'
import json, sys, os
f, p = json.loads(sys.argv[1]), json.loads(sys.argv[2])
parts = f["engine"].split("/")
name = ("pyfuzzylite:" if "pyfuzzylite" in parts else "fuzzylite:") + "/".join(parts[-2:])
fz = f["ns_per_eval_median"]
s, v = p["scalar_ns_per_eval_median"], p["vectorized_ns_per_eval_median"]
print(f"{name:<34} {fz:>12.1f} {1e9 / fz:>12.0f} {s:>14.1f} {s / fz:>7.0f}x {v:>14.1f} {v / fz:>7.1f}x")
PY
done
