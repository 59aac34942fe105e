"""pyfuzzylite's side of the speed comparison (run by scripts/bench-peers.sh).

    python bench_peers.py ENGINE.fll DATA.fld

Evaluates every row of DATA.fld through pyfuzzylite, row by row (scalar, as an embedded
controller calls an engine) and all rows at once (pyfuzzylite's numpy vectorisation), repeated,
and prints one JSON line: median nanoseconds per evaluation of both modes, the rows, and the
largest difference of the outputs from the file's (a check that both engines compute the same).
"""

import json
import math
import sys
import time

import fuzzylite as fl
import numpy as np


def main() -> None:
    engine_path, fld_path = sys.argv[1], sys.argv[2]
    engine = fl.FllImporter().from_file(engine_path)
    with open(fld_path) as f:
        header = f.readline().split()
        rows = np.array([[float(x) for x in line.split()] for line in f if line.strip()])
    inputs = [header.index(v.name) for v in engine.input_variables]
    outputs = [(i, header.index(v.name)) for i, v in enumerate(engine.output_variables) if v.name in header]
    # Takagi-Sugeno outputs of hybrid engines are evaluated too; only their time counts.

    def scalar_pass() -> float:
        worst = 0.0
        for row in rows:
            for k, c in enumerate(inputs):
                engine.input_variables[k].value = row[c]
            engine.process()
            for i, c in outputs:
                y, e = float(np.asarray(engine.output_variables[i].value).reshape(-1)[-1]), row[c]
                if not (math.isnan(y) and math.isnan(e)):
                    worst = max(worst, abs(y - e))
        return worst

    def vector_pass() -> None:
        for k, c in enumerate(inputs):
            engine.input_variables[k].value = rows[:, c]
        engine.process()

    def median_ns(run, repeats: int) -> float:
        samples = []
        for _ in range(repeats):
            t = time.perf_counter()
            run()
            samples.append((time.perf_counter() - t) * 1e9 / len(rows))
        samples.sort()
        return samples[len(samples) // 2]

    worst = scalar_pass()  # warm-up and check
    scalar = median_ns(scalar_pass, 5)
    vector_pass()
    vector = median_ns(vector_pass, 15)
    print(json.dumps({
        "engine": engine_path,
        "rows": len(rows),
        "pyfuzzylite": fl.__version__,
        "scalar_ns_per_eval_median": round(scalar, 1),
        "vectorized_ns_per_eval_median": round(vector, 1),
        "max_difference_from_fld": worst,
    }))


if __name__ == "__main__":
    main()
