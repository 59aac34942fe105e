"""Writes tests/interop_oracle.rs: synthetic FLL engines and what pyfuzzylite 8.0.6 computes.

    target/peers/venv/bin/python scripts/flat_oracle.py > tests/interop_oracle.rs

The engines exercise what the reference examples do not: every activation method, the other
norms, every defuzzifier, hedges (in antecedents and consequents), defaults, locks, disabled
blocks and variables, two blocks on one output, chaining. Each is evaluated on a grid of inputs
in order (so `lock-previous` sees the previous row).
"""

import math

import fuzzylite as fl
import numpy as np

BASE_INPUTS = """InputVariable: a
  enabled: true
  range: 0.000 1.000
  lock-range: true
  term: low Triangle 0.000 0.000 0.600
  term: mid Triangle 0.200 0.500 0.800
  term: high Trapezoid 0.400 0.900 1.000 1.000
InputVariable: b
  enabled: true
  range: -1.000 1.000
  lock-range: false
  term: neg Ramp 0.200 -1.000
  term: zero Gaussian 0.000 0.300
  term: pos Sigmoid 0.300 8.000
"""

def output(name, aggregation="Maximum", defuzzifier="Centroid 100", default="nan", extra=""):
    return f"""OutputVariable: {name}
  enabled: true
  range: 0.000 10.000
  lock-range: false
  aggregation: {aggregation}
  defuzzifier: {defuzzifier}
  default: {default}
  lock-previous: false
{extra}  term: small Triangle 0.000 2.000 5.000
  term: medium Trapezoid 2.000 4.000 6.000 8.000
  term: large Discrete 5.000 0.000 8.000 1.000 10.000 0.700
"""

RULES = """  rule: if a is low and b is neg then y is small
  rule: if a is mid or b is zero then y is medium
  rule: if a is high and b is pos then y is large
  rule: if a is very high then y is large with 0.6
  rule: if b is somewhat zero and a is not low then y is medium with 0.8
"""

def block(activation="General", conjunction="Minimum", disjunction="Maximum", implication="Minimum", rules=RULES, name="rules", enabled="true"):
    return f"""RuleBlock: {name}
  enabled: {enabled}
  conjunction: {conjunction}
  disjunction: {disjunction}
  implication: {implication}
  activation: {activation}
{rules}"""

def engine(name, outputs, blocks):
    return f"Engine: {name}\n" + BASE_INPUTS + outputs + blocks

ENGINES = {}
for act in ["General", "First 2 0.1", "Last 2 0.2", "Highest 2", "Lowest 2", "Proportional", "Threshold >= 0.3", "Threshold < 0.5"]:
    ENGINES["activation_" + act.split()[0].lower() + ("_lt" if "<" in act else "")] = engine("act", output("y"), block(activation=act))
for agg, imp in [("AlgebraicSum", "AlgebraicProduct"), ("BoundedSum", "BoundedDifference"), ("UnboundedSum", "AlgebraicProduct"),
                 ("NormalizedSum", "Minimum"), ("EinsteinSum", "EinsteinProduct"), ("HamacherSum", "HamacherProduct"),
                 ("DrasticSum", "DrasticProduct"), ("NilpotentMaximum", "NilpotentMinimum")]:
    ENGINES["norms_" + agg.lower()] = engine("norms", output("y", aggregation=agg), block(conjunction="AlgebraicProduct", disjunction="AlgebraicSum", implication=imp))
for d in ["Bisector 100", "MeanOfMaximum 100", "SmallestOfMaximum 100", "LargestOfMaximum 100", "Centroid 37"]:
    ENGINES["defuzzifier_" + d.split()[0].lower()] = engine("defuzz", output("y", defuzzifier=d), block())
HEDGED = """  rule: if a is extremely low then y is very small
  rule: if a is seldom mid or b is not zero then y is somewhat medium
  rule: if b is any then y is not large
  rule: if a is very not high then y is extremely large with 0.5
"""
ENGINES["hedges"] = engine("hedges", output("y"), block(rules=HEDGED))
ENGINES["default_and_locks"] = engine("locks", output("y", default="3.5").replace("lock-range: false", "lock-range: true"), block(rules="  rule: if a is high and b is pos then y is large\n"))
ENGINES["lock_previous"] = engine("prev", output("y").replace("lock-previous: false", "lock-previous: true"), block(rules="  rule: if a is high and b is pos then y is large\n  rule: if a is low then y is small\n"))
TWO = """  rule: if a is low then y is small
  rule: if a is high then y is large and z is large
"""
TWO_B = """  rule: if b is neg then y is medium
  rule: if b is pos then z is small with 0.7
"""
ENGINES["two_blocks"] = engine("two", output("y") + output("z", aggregation="AlgebraicSum"),
                               block(rules=TWO) + block(rules=TWO_B, implication="AlgebraicProduct", name="second"))
ENGINES["disabled_parts"] = engine("disabled", output("y") + output("z").replace("enabled: true", "enabled: false"),
                                   block(rules=TWO) + block(rules=TWO_B, name="off", enabled="false")).replace(
                                   "InputVariable: b\n  enabled: true", "InputVariable: b\n  enabled: false")
CHAIN = """  rule: if a is low then y is small
  rule: if a is high then y is large
  rule: if y is small or b is pos then z is medium
  rule: if y is not large then z is very small
"""
ENGINES["chaining_general"] = engine("chain", output("y") + output("z"), block(rules=CHAIN))
ENGINES["chaining_highest"] = engine("chain", output("y") + output("z"), block(rules=CHAIN, activation="Highest 3"))

GRID_A = [0.0, 0.15, 0.5, 0.62, 0.97, 1.2]
GRID_B = [-1.3, -0.6, 0.0, 0.25, 1.0]

def fmt(x):
    if isinstance(x, float) and math.isnan(x):
        return "f64::NAN"
    return repr(float(x))

HEADER = """//! fzb's flat engine against pyfuzzylite 8.0.6 on synthetic engines (generated by
//! `scripts/flat_oracle.py`; regenerate it rather than editing): every activation method, the
//! other norms, every defuzzifier, hedges, defaults, locks, disabled parts, two blocks on one
//! output, chaining. Rows are evaluated in order on one engine (`lock-previous`).

use fzb::engine::Engine;
use fzb::interop::{self, Format, ImportOptions};

#[test]
fn flat_engine_agrees_with_pyfuzzylite() {
    let mut bad = Vec::new();
    for (name, fll, rows) in ORACLE {
        let imported = interop::import(name, fll.as_bytes(), Format::Fll, &ImportOptions::default());
        let Some(engine) = imported.engine else {
            bad.push(format!("{name}: {}", fzb::render::short(&imported.diagnostics, &imported.sources)));
            continue;
        };
        let mut e = Engine::new(interop::to_plan(&engine, &imported.sources, name));
        for (x, want) in rows.iter() {
            e.eval(x).unwrap();
            for (k, w) in want.iter().enumerate() {
                let got = e.outputs()[k];
                let same = (got.is_nan() && w.is_nan()) || (got - w).abs() <= 1e-9 * w.abs().max(1.0);
                if !same {
                    bad.push(format!("{name} at {x:?}, output {k}: {got} (pyfuzzylite {w})"));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}
"""

print(HEADER)
print("// Generated by scripts/flat_oracle.py with pyfuzzylite", fl.__version__)
print("/// An engine's name, its FLL text, and rows of (inputs a and b, pyfuzzylite's outputs).")
print("type Case = (&'static str, &'static str, &'static [([f64; 2], &'static [f64])]);")
print()
print("#[rustfmt::skip]")
print("const ORACLE: &[Case] = &[")
for name, text in ENGINES.items():
    e = fl.FllImporter().from_string(text)
    rows = []
    for x in GRID_A:
        for y in GRID_B:
            e.input_variable("a").value = x
            e.input_variable("b").value = y
            e.process()
            outs = [float(np.asarray(v.value).reshape(-1)[-1]) for v in e.output_variables]
            rows.append((x, y, outs))
    print(f'    ("{name}", r#"{text}"#, &[')
    for x, y, outs in rows:
        print(f"        ([{fmt(x)}, {fmt(y)}], &[{', '.join(fmt(o) for o in outs)}]),")
    print("    ]),")
print("];")
