//! Numerical tests of the engine against the seed's equations, computed independently here.

mod common;
use common::heater_with;

use fzb::engine::{Engine, EvalError, Policy, State};
use fzb::plan::Plan;

fn plan_of(src: &str, hierarchy: Option<&str>) -> Plan {
    let checked = fzb::check_source("test.fzb", src);
    let rendered = fzb::render::short(&checked.diagnostics, &checked.sources);
    let model = checked.model.unwrap_or_else(|| panic!("{rendered}"));
    fzb::plan::compile_named(&model, &checked.sources, hierarchy).unwrap()
}

fn example(name: &str) -> Plan {
    let path = format!("{}/examples/{name}.fzb", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    plan_of(&text, None)
}

fn doa(engine: &Engine, name: &str) -> f64 {
    engine.doas()[engine.plan().behavior_named(name).unwrap() as usize]
}

/// `Σ f(u_i)` and `Σ u_i f(u_i)` over `n` points spanning `[a, b]` (center-of-sums grid).
fn grid_sums(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> (f64, f64) {
    let step = (b - a) / (n - 1) as f64;
    (0..n).map(|i| a + i as f64 * step).fold((0.0, 0.0), |(s0, s1), u| (s0 + f(u), s1 + u * f(u)))
}

fn tri(a: f64, b: f64, c: f64) -> impl Fn(f64) -> f64 {
    move |x| {
        if x < a || x > c {
            0.0
        } else if x == b {
            1.0
        } else if x < b {
            (x - a) / (b - a)
        } else {
            (c - x) / (c - b)
        }
    }
}

#[test]
fn heater_matches_the_seed_and_a_hand_computation() {
    let mut e = Engine::new(example("heater").validated().unwrap());
    // Memberships of 25° (seed §3.1): cold 0.75, cool 0.25, warm 0.
    let plan = e.plan().clone();
    let t = plan.inputs[0];
    let mu: Vec<f64> = plan.terms_of(t).iter().map(|term| term.membership(25.0)).collect();
    assert_eq!(mu, [0.75, 0.25, 0.0]);
    e.eval(&[25.0]).unwrap();
    // Rules: cold → high (0.75), cool → low (0.25); Larsen scaling, union (max) inside `heat`:
    //   β(u) = max(0.25·low(u), 0.75·high(u)) on [0, 10], low = tri(0,5,10), high = tri(5,10,10).
    // The sets cross at u = 6.25. Discrete center of sums (eq. 3.22) over 201 points u = 0.05 i:
    //   i = 0..=100:   β = 0.0025 i          Σβ = 12.625    Σiβ = 0.0025·338350          = 845.875
    //   i = 101..=125: β = 0.5 − 0.0025 i    Σβ = 5.4375    Σiβ = 0.5·2825 − 0.0025·320525 = 611.1875
    //   i = 126..=200: β = 0.0075 i − 0.75   Σβ = 35.4375   Σiβ = 0.0075·2027825 − 0.75·12225 = 6039.9375
    // u* = 0.05 · Σiβ / Σβ = 0.05 · 7497 / 53.5 = 374.85 / 53.5 = 7.0065420560...
    // The DOA of `heat` scales every membership equally, so it cancels (one primitive).
    let by_hand = 374.85 / 53.5;
    let (low, high) = (tri(0.0, 5.0, 10.0), tri(5.0, 10.0, 10.0));
    let (s0, s1) = grid_sums(0.0, 10.0, 201, |u| (0.25 * low(u)).max(0.75 * high(u)));
    let out = e.outputs()[0];
    assert!((out - by_hand).abs() < 1e-9, "{out} vs {by_hand}");
    assert!((out - s1 / s0).abs() < 1e-12);
}

/// Seed §3.3, fig. 3.10: B0 weights B1 LOW and β3 HIGH; B1 weights β1 and β2 HIGH.
const THREE_LEVEL: &str = "
    input s in [0, 1] { ON = right_shoulder(0, 1); }
    output act in [-1, 1] { NEG = triangle(-1, -1, 0); POS = triangle(0, 1, 1); }
    output doa in [0, 1] {
        LOW = triangle(0, 0.25, 0.5); HIGH = triangle(0.5, 0.75, 1);
    }
    primitive beta1 { inputs s; outputs act; rules { if s is ON then act is NEG; } }
    primitive beta2 { inputs s; outputs act; rules { if s is ON then act is NEG; } }
    primitive beta3 { inputs s; outputs act; rules { if s is ON then act is POS; } }
    composite b1 { children beta1, beta2; level full reads s { if s is ON then beta1 is HIGH and beta2 is HIGH; } }
    composite b0 { children b1, beta3; level full reads s { if s is ON then b1 is LOW and beta3 is HIGH; } }
    hierarchy ext { root b0; modulation extended; }
    hierarchy orig { root b0; modulation original; }
";

#[test]
fn extended_modulation_cascades_the_parents_doa_and_original_does_not() {
    let mut ext = Engine::new(plan_of(THREE_LEVEL, Some("ext")).validated().unwrap());
    let mut orig = Engine::new(plan_of(THREE_LEVEL, Some("orig")).validated().unwrap());
    ext.eval(&[1.0]).unwrap();
    orig.eval(&[1.0]).unwrap();
    // With one parent, α' = α_p · α_c (eq. 3.23); LOW's center is 0.25, HIGH's 0.75.
    let (b1, beta1_raw) = (doa(&ext, "b1"), doa(&orig, "beta1"));
    assert!((b1 - 0.25).abs() < 1e-9 && (beta1_raw - 0.75).abs() < 1e-9, "{b1} {beta1_raw}");
    assert!((doa(&ext, "beta1") - 0.75 * b1).abs() < 1e-9, "extended: β1 loses influence with B1's DOA");
    assert!((doa(&orig, "beta1") - 0.75).abs() < 1e-9, "original: β1 keeps B1's weighting");
    assert!((doa(&ext, "beta3") - 0.75).abs() < 1e-9 && (doa(&orig, "beta3") - 0.75).abs() < 1e-9);
    // β1+β2 steer negative, β3 positive: extended lets β3 win, original lets the pair win.
    assert!(ext.outputs()[0] > 0.0, "extended: {}", ext.outputs()[0]);
    assert!(orig.outputs()[0] < 0.0, "original: {}", orig.outputs()[0]);
}

#[test]
fn two_parents_follow_equation_3_25() {
    let src = "
        input s in [0, 1] { ON = right_shoulder(0, 1); }
        output act in [-1, 1] { NEG = triangle(-1, -1, 0); POS = triangle(0, 1, 1); }
        output doa in [0, 1] {
            LOW = triangle(0, 0.25, 0.5); MID = triangle(0.25, 0.5, 0.75); HIGH = triangle(0.5, 0.75, 1);
        }
        primitive p { inputs s; outputs act; rules { if s is ON then act is POS; } }
        primitive q { inputs s; outputs act; rules { if s is ON then act is NEG; } }
        composite c1 { children p; level full reads s { if s is ON then p is HIGH; } }
        composite c2 { children p, q; level full reads s { if s is ON then p is LOW with 0.5; if s is ON then q is MID; } }
        composite top { children c1, c2; level full reads s { if s is ON then c1 is HIGH and c2 is LOW; } }
        hierarchy h { root top; }
    ";
    let mut e = Engine::new(plan_of(src, None).validated().unwrap());
    e.eval(&[1.0]).unwrap();
    let (a1, a2) = (doa(&e, "c1"), doa(&e, "c2"));
    assert!((a1 - 0.75).abs() < 1e-9 && (a2 - 0.25).abs() < 1e-9);
    // B_c1→p = 1.0·HIGH, B_c2→p = 0.5·LOW (rule weight). On the 201-point DOA grid:
    let (h0, h1) = grid_sums(0.0, 1.0, 201, tri(0.5, 0.75, 1.0));
    let (l0, l1) = grid_sums(0.0, 1.0, 201, |u| 0.5 * tri(0.0, 0.25, 0.5)(u));
    let alpha_p = (a1 * h1 + a2 * l1) / (a1 * h0 + a2 * l0); // eq. 3.24
    let s_p = (a1 * h1 + a2 * l1) / (h1 + l1); // eq. 3.25
    let want = alpha_p * s_p; // eq. 3.26
    assert!((doa(&e, "p") - want).abs() < 1e-12, "{} vs {want}", doa(&e, "p"));
}

#[test]
fn a_child_given_no_doa_gets_zero_and_contributes_nothing() {
    let src = "
        input s in [0, 1] { ON = right_shoulder(0, 1); }
        output act in [-1, 1] { NEG = triangle(-1, -1, 0); POS = triangle(0, 1, 1); }
        output doa in [0, 1] { HIGH = triangle(0.5, 0.75, 1); }
        primitive p { inputs s; outputs act; rules { if s is ON then act is POS; } }
        primitive q { inputs s; outputs act; rules { if s is ON then act is NEG; } }
        composite c { children p, q; level full reads s { if s is ON then p is HIGH; } }
        hierarchy h { root c; }
    ";
    let mut e = Engine::new(plan_of(src, None).validated().unwrap());
    e.eval(&[1.0]).unwrap();
    assert_eq!(doa(&e, "q"), 0.0);
    // Only p's POS contributes: the output is POS's center of sums, 2/3 on the 201-point grid.
    let (s0, s1) = grid_sums(-1.0, 1.0, 201, tri(0.0, 1.0, 1.0));
    assert!((e.outputs()[0] - s1 / s0).abs() < 1e-12);
}

#[test]
fn thresholds_skip_behaviors() {
    let src = THREE_LEVEL.replace("primitive beta3 {", "primitive beta3 { threshold 0.8;");
    let mut e = Engine::new(plan_of(&src, Some("ext")).validated().unwrap());
    e.eval(&[1.0]).unwrap();
    // β3's DOA (0.75) is below its threshold: only β1, β2 act, so the output is negative.
    assert!(e.outputs()[0] < 0.0);
}

#[test]
fn inputs_are_clamped_and_nan_is_an_error() {
    let mut e = Engine::new(example("heater").validated().unwrap());
    e.eval(&[-50.0]).unwrap();
    let clamped = e.outputs()[0];
    e.eval(&[0.0]).unwrap();
    assert_eq!(clamped, e.outputs()[0]);
    assert_eq!(e.eval(&[f64::NAN]), Err(EvalError::NotANumber { input: "temperature".into() }));
    assert_eq!(e.eval(&[]), Err(EvalError::Arity { expected: 1, found: 0 }));
}

#[test]
fn closed_forms_equal_sampling_on_every_example() {
    let dir = format!("{}/examples", env!("CARGO_MANIFEST_DIR"));
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let plan = example(&name);
        let mut fast = Engine::new(plan.clone().validated().unwrap());
        let mut slow = Engine::new(plan.clone().validated().unwrap());
        slow.set_force_sampled(true);
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let inputs: Vec<f64> = plan
                .inputs
                .iter()
                .map(|v| {
                    let var = plan.var(*v);
                    var.min + next() * (var.max - var.min)
                })
                .collect();
            fast.eval(&inputs).unwrap();
            slow.eval(&inputs).unwrap();
            for (a, b) in fast.outputs().iter().zip(slow.outputs()) {
                assert!((a - b).abs() < 1e-9, "{name} {inputs:?}: {a} vs {b}");
            }
            for (a, b) in fast.doas().iter().zip(slow.doas()) {
                assert!((a - b).abs() < 1e-9, "{name}: doa {a} vs {b}");
            }
        }
    }
}

struct Constant(f64);

impl Policy for Constant {
    fn act(&mut self, _state: &State<'_>, out: &mut [f64]) {
        out.fill(self.0);
    }
}

#[test]
fn a_crisp_policy_plugs_in_as_a_singleton() {
    let mut e = Engine::new(example("heater").validated().unwrap());
    e.attach("heat", Box::new(Constant(3.0))).unwrap();
    e.eval(&[25.0]).unwrap();
    assert!((e.outputs()[0] - 3.0).abs() < 1e-12, "a lone singleton defuzzifies to itself");
    assert!(e.attach("nobody", Box::new(Constant(0.0))).is_err());
}

#[test]
fn other_defuzzifiers_and_operators_run() {
    for d in [
        "centroid",
        "bisector",
        "mean_of_maximum",
        "smallest_of_maximum",
        "largest_of_maximum",
        "weighted_average",
    ] {
        for agg in ["max", "algebraic_sum", "unbounded_sum"] {
            let src = std::fs::read_to_string(format!("{}/examples/heater.fzb", env!("CARGO_MANIFEST_DIR")))
                .unwrap();
            let src = src.replace(
                "    level full;\n}",
                &format!("    level full;\n    operators {{ defuzzifier = {d}; aggregation = {agg}; conjunction = product; }}\n}}"),
            );
            let mut e = Engine::new(plan_of(&src, None).validated().unwrap());
            e.eval(&[25.0]).unwrap();
            let out = e.outputs()[0];
            assert!((0.0..=10.0).contains(&out), "{d}/{agg}: {out}");
            assert!(out > 5.0, "{d}/{agg}: mostly `high` at 25°: {out}");
        }
    }
}

/// `activation = highest` fires only the rule of highest activation (fuzzylite's `Highest 1`);
/// on a tie, the earliest rule. The heater at 25° (cold 0.75, cool 0.25): only `cold → high`
/// fires, so the output is the discrete centroid of `high` alone; at 30° cold and cool tie at 0.5
/// and the first rule (`high`) wins; with every rule firing (the default) 25° blends to 7.0065.
#[test]
fn activation_highest_fires_only_the_strongest_rule() {
    let path = format!("{}/examples/heater.fzb", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let highest = text.replacen(
        "    rules {\n        if temperature is cold",
        "    rules {\n        operators { activation = highest; }\n        if temperature is cold",
        1,
    );
    assert_ne!(highest, text, "the heater's rules block was found");
    let (s0, s1) = grid_sums(0.0, 10.0, 201, tri(5.0, 10.0, 10.0));
    let centroid_high = s1 / s0;
    let mut e = Engine::new(plan_of(&highest, None).validated().unwrap());
    for t in [25.0, 30.0] {
        e.eval(&[t]).unwrap();
        assert!(
            (e.outputs()[0] - centroid_high).abs() < 1e-12,
            "{t}°: {} vs {centroid_high}",
            e.outputs()[0]
        );
    }
    let listing = fzb::plan::listing(e.plan());
    assert!(listing.contains("activation=highest"), "the listing shows the setting");
    // Such a plan is format 3, so an fzb that would fire every rule refuses it.
    let plan = e.plan().clone();
    assert_eq!(plan.format_version, fzb::plan::HIGHEST_FORMAT_VERSION);
    plan.validate().unwrap();
    let relabelled = fzb::plan::Plan { format_version: fzb::plan::FORMAT_VERSION, ..plan };
    assert!(relabelled.validate().unwrap_err().contains("does not match its contents"));
    let mut all = Engine::new(plan_of(&text, None).validated().unwrap());
    all.eval(&[25.0]).unwrap();
    assert!((all.outputs()[0] - 374.85 / 53.5).abs() < 1e-9, "the default fires every rule");
    // An unknown value is E0501 with the allowed values.
    let bad =
        text.replacen("    rules {\n", "    rules {\n        operators { activation = strongest; }\n", 1);
    let checked = fzb::check_source("bad.fzb", &bad);
    let d = checked.diagnostics.iter().find(|d| d.code.as_str() == "E0501").expect("E0501");
    assert!(d.help.as_deref().unwrap_or("").contains("all, highest"), "{:?}", d.help);
}

/// A zero-order Takagi-Sugeno output in `.fzb`: `constant` terms under `weighted_average` are
/// their values, weighted by DOA × activation. The heater at 25° (cold 0.75, cool 0.25): cold →
/// `high = constant(9)`, cool → `low = constant(4)`, so (0.75 · 9 + 0.25 · 4) / 1.
#[test]
fn constant_terms_are_zero_order_takagi_sugeno() {
    let sugeno = heater_with(["constant(0)", "constant(4)", "constant(9)"], "weighted_average");
    let plan = plan_of(&sugeno, None);
    assert_eq!(plan.format_version, fzb::plan::WEIGHTED_FORMAT_VERSION, "a plan with constant terms");
    let json = serde_json::to_string(&plan).unwrap();
    let mut e = Engine::new(Plan::from_json(&json).expect("reads back"));
    e.eval(&[25.0]).unwrap();
    assert!((e.outputs()[0] - (0.75 * 9.0 + 0.25 * 4.0)).abs() < 1e-12, "{}", e.outputs()[0]);
    // Under another defuzzifier, or read in a condition, a constant term is an error.
    let centroid = sugeno.replace("defuzzifier = weighted_average", "defuzzifier = centroid");
    let checked = fzb::check_source("test.fzb", &centroid);
    let shown = fzb::render::short(&checked.diagnostics, &checked.sources);
    assert!(shown.contains("E0505") && shown.contains("weighted_average"), "{shown}");
    let read = sugeno
        .replace(
            "input temperature in [0, 100] {",
            "input temperature in [0, 100] {\n    flat = constant(1);",
        )
        .replace("if temperature is cold then", "if temperature is flat then");
    let checked = fzb::check_source("test.fzb", &read);
    let shown = fzb::render::short(&checked.diagnostics, &checked.sources);
    assert!(shown.contains("E0202") && shown.contains("not a membership function"), "{shown}");
    // First order: an output's function term may read inputs (its value at the current state).
    let linear = sugeno.replace("    high = constant(9);", "    high = function(0.3 * temperature + 1);");
    let plan = plan_of(&linear, None);
    let mut e = Engine::new(plan.validated().unwrap());
    e.eval(&[25.0]).unwrap();
    let expected = 0.75 * (0.3 * 25.0 + 1.0) + 0.25 * 4.0;
    assert!((e.outputs()[0] - expected).abs() < 1e-12, "{} vs {expected}", e.outputs()[0]);
}

/// `weighted_sum` is fuzzylite's `WeightedSum`: `Σ w_t v_t` without the division. With `very
/// low` the heater's weights at 25° are 0.75 and 0.25² (not summing to 1), so the sum and the
/// average differ.
#[test]
fn weighted_sum_does_not_divide() {
    let sugeno = |defuzzifier: &str| {
        heater_with(["constant(0)", "constant(4)", "constant(9)"], defuzzifier)
            .replace("then heater is low;", "then heater is very low;")
    };
    // The weights are DOA × activation: the primitive's DOA (`heat is FULL` fired to 0.75) is
    // not 1, and a sum, unlike an average, keeps it.
    let eval = |text: &str| {
        let plan = plan_of(text, None);
        let heat = plan.behaviors.iter().position(|b| b.name == "heat").unwrap();
        let json = serde_json::to_string(&plan).unwrap();
        let mut e = Engine::new(Plan::from_json(&json).expect("reads back"));
        e.eval(&[25.0]).unwrap();
        (plan.format_version, e.outputs()[0], e.doas()[heat])
    };
    let (w, c) = (0.75 * 9.0 + 0.0625 * 4.0, 0.75 + 0.0625);
    let (format, sum, doa) = eval(&sugeno("weighted_sum"));
    assert_eq!(format, fzb::plan::WEIGHTED_FORMAT_VERSION);
    assert!(doa > 0.5 && doa < 1.0, "{doa}");
    assert!((sum - doa * w).abs() < 1e-12, "{sum} vs {}", doa * w);
    let (_, average, _) = eval(&sugeno("weighted_average"));
    assert!((average - w / c).abs() < 1e-12, "{average} vs {}", w / c);
    // Constant terms under another defuzzifier are still refused, naming both weighted ones.
    let checked = fzb::check_source("test.fzb", &sugeno("centroid"));
    let shown = fzb::render::short(&checked.diagnostics, &checked.sources);
    assert!(shown.contains("E0505") && shown.contains("weighted_sum"), "{shown}");
}

/// A Tsukamoto output in `.fzb`: under a weighted defuzzifier, an output whose terms are all
/// monotonic takes each activated term's inverse at its activation (fuzzylite's `Tsukamoto`).
/// The heater at 25°: cold 0.75 → `high = ramp(5, 10)` at 0.75 is 8.75; cool 0.25 → `low =
/// ramp(0, 10)` at 0.25 is 2.5.
#[test]
fn monotonic_terms_under_a_weighted_defuzzifier_are_tsukamoto() {
    let tsukamoto = heater_with(["ramp(5, 0)", "ramp(0, 10)", "ramp(5, 10)"], "weighted_average");
    let plan = plan_of(&tsukamoto, None);
    assert_eq!(plan.format_version, fzb::plan::WEIGHTED_FORMAT_VERSION, "a Tsukamoto plan");
    let mut e = Engine::new(plan.validated().unwrap());
    e.eval(&[25.0]).unwrap();
    let expected = 0.75 * 8.75 + 0.25 * 2.5;
    assert!((e.outputs()[0] - expected).abs() < 1e-12, "{} vs {expected}", e.outputs()[0]);
    // One term that is not monotonic: the output is not Tsukamoto; each term stands for its
    // centroid again (the triangle's is 5).
    let mixed = tsukamoto.replace("    low  = ramp(0, 10);", "    low  = triangle(0, 5, 10);");
    let mut e = Engine::new(plan_of(&mixed, None).validated().unwrap());
    e.eval(&[25.0]).unwrap();
    assert!((e.outputs()[0] - expected).abs() > 0.1, "{}", e.outputs()[0]);
}
