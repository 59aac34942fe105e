//! Plans: the listing of every example's compiled plan is snapshot-tested (reviewed with
//! `cargo insta review`), plans round-trip through JSON, and engine properties hold on every
//! example: outputs inside their universes, DOAs in [0, 1], the same inputs give the same bits.

use fzb::engine::Engine;
use fzb::plan::Plan;
use proptest::prelude::*;

fn example_plans() -> Vec<(String, Plan)> {
    static PLANS: std::sync::OnceLock<Vec<(String, Plan)>> = std::sync::OnceLock::new();
    PLANS.get_or_init(compile_examples).clone()
}

fn compile_examples() -> Vec<(String, Plan)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path().file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| {
            let path = format!("examples/{n}.fzb");
            let files =
                fzb::MemoryFiles::default().with(&path, std::fs::read(format!("{dir}/{n}.fzb")).unwrap());
            let checked = fzb::check(&path, &files);
            let model = checked.model.expect("examples check clean");
            (n, fzb::plan::compile_named(&model, &checked.sources, None).unwrap())
        })
        .collect()
}

#[test]
fn plan_listings() {
    for (name, plan) in example_plans() {
        insta::assert_snapshot!(format!("plan_{name}"), fzb::plan::listing(&plan));
    }
}

#[test]
fn plans_round_trip_through_json() {
    for (name, plan) in example_plans() {
        let json = serde_json::to_string(&plan).unwrap();
        plan.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        let back: Plan = serde_json::from_str(&json).unwrap();
        assert_eq!(back, plan, "{name}");
    }
}

#[test]
fn three_level_examples_show_the_modulation_difference() {
    // Seed §3.3: in `extended` mode a grandchild's DOA is scaled by its parent composite's DOA
    // (one parent: α′ = α_p · α_c, eq. 3.23); in `original` mode it is not.
    for (name, plan) in example_plans() {
        let Some(flocking) = plan.behavior_named("flocking").filter(|_| name.starts_with("flocking_ca"))
        else {
            continue;
        };
        let mut ext = Engine::new(plan.clone().validated().unwrap());
        let mut orig_plan = plan.clone();
        orig_plan.modulation = fzb::operators::Modulation::Original;
        let mut orig = Engine::new(orig_plan.validated().unwrap());
        let alignment = plan.behavior_named("alignment").unwrap() as usize;
        // Uniform states rarely leave every collision far away, where the calibrated
        // FLOCKING-CA-GS roots let the flock speak: sample enough of them.
        let (mut active, mut differed) = (0, 0);
        for k in 0..4000 {
            let inputs: Vec<f64> = plan
                .inputs
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let var = plan.var(*v);
                    // A sixth of the values sit at each end of the universe.
                    let u = ((k * 7919 + i * 104729) % 1000) as f64 / 999.0;
                    let t = (1.5 * u - 0.25).clamp(0.0, 1.0);
                    var.min + t * (var.max - var.min)
                })
                .collect();
            ext.eval(&inputs).unwrap();
            orig.eval(&inputs).unwrap();
            let (fe, fo) = (ext.doas()[flocking as usize], orig.doas()[flocking as usize]);
            let threshold = plan.behaviors[flocking as usize].threshold;
            if fe >= threshold && fe > 0.0 && fo >= threshold && fo > 0.0 {
                active += 1;
                let want = orig.doas()[alignment] * fe;
                assert!(
                    (ext.doas()[alignment] - want).abs() < 1e-9,
                    "{name}: {} vs {want}",
                    ext.doas()[alignment]
                );
                if (ext.doas()[alignment] - orig.doas()[alignment]).abs() > 1e-3 {
                    differed += 1;
                }
            }
        }
        assert!(
            differed >= 10 && differed * 2 > active,
            "{name}: the modes differed in only {differed} of {active} states with the flock active"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn outputs_stay_in_universes_and_doas_in_unit_interval(
        which in 0usize..8,
        unit in proptest::collection::vec(-0.2f64..1.2, 16),
    ) {
        let plans = example_plans();
        let (name, plan) = &plans[which % plans.len()];
        let inputs: Vec<f64> = plan.inputs.iter().enumerate().map(|(i, v)| {
            let var = plan.var(*v);
            var.min + unit[i % unit.len()] * (var.max - var.min)
        }).collect();
        let mut e = Engine::new(plan.clone().validated().unwrap());
        e.eval(&inputs).unwrap();
        for (v, x) in plan.outputs.iter().zip(e.outputs()) {
            let var = plan.var(*v);
            prop_assert!(x.is_finite() && *x >= var.min && *x <= var.max, "{name}: {} = {x}", var.name);
        }
        for d in e.doas() {
            prop_assert!((0.0..=1.0).contains(d), "{name}: DOA {d}");
        }
        let first: Vec<u64> = e.outputs().iter().map(|x| x.to_bits()).collect();
        let mut again = Engine::new(plan.clone().validated().unwrap());
        again.eval(&inputs).unwrap();
        e.eval(&inputs).unwrap();
        prop_assert_eq!(&first, &again.outputs().iter().map(|x| x.to_bits()).collect::<Vec<_>>());
        prop_assert_eq!(&first, &e.outputs().iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    }
}

/// `plan::compile_with` changes a hierarchy without editing the (closed) checked model: a
/// composite runs at another level, and with `expose_level_state` the plan computes every state
/// variable of that level through weight-0 rules, leaving the level's own rules as they are.
#[test]
fn overrides_change_the_level_and_expose_its_state() {
    use fzb::plan::{BehaviorKind, Overrides, compile_with};
    let path = "examples/ca_gs.fzb";
    let dir = env!("CARGO_MANIFEST_DIR");
    let files = fzb::MemoryFiles::default().with(path, std::fs::read(format!("{dir}/{path}")).unwrap());
    let checked = fzb::check(path, &files);
    let model = checked.model.expect("the example checks clean");
    let h = &model.hierarchies()[0];
    let b = model.behavior_named("ca_gs").unwrap();
    let composite = |plan: &Plan| {
        let i = plan.behaviors.iter().position(|x| x.name == "ca_gs").unwrap();
        let BehaviorKind::Composite { level, .. } = &plan.behaviors[i].kind else { panic!("a composite") };
        (level.clone(), plan.rulesets[plan.behaviors[i].ruleset as usize].rules.clone())
    };
    let has = |plan: &Plan, name: &str| plan.variables.iter().any(|v| v.name == name);
    let plain = fzb::plan::compile(&model, &checked.sources, h);
    assert_eq!(composite(&plain).0, "small", "the file's own level");

    let levels = vec![(b, "full".to_string())];
    let full = compile_with(
        &model,
        &checked.sources,
        h,
        &Overrides { levels: levels.clone(), ..Default::default() },
    );
    let (level, rules) = composite(&full);
    assert_eq!(level, "full");
    assert_ne!(rules, composite(&plain).1, "the full level's rules, not the small level's");

    let exposed =
        compile_with(&model, &checked.sources, h, &Overrides { levels, expose_level_state: vec![b] });
    let (_, with_extra) = composite(&exposed);
    let reads = ["time_to_collision", "collision_theta", "goal_time", "goal_theta"];
    assert_eq!(with_extra.len(), rules.len() + reads.len(), "one weight-0 rule per state variable");
    assert_eq!(&with_extra[..rules.len()], &rules[..], "the level's own rules come first, unchanged");
    assert!(with_extra[rules.len()..].iter().all(|r| r.weight == 0.0));
    assert!(reads.iter().all(|v| has(&exposed, v)));
    // The model itself is unchanged: compiling it plainly again gives the same plan.
    assert_eq!(fzb::plan::compile(&model, &checked.sources, h), plain);
}
