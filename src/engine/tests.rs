//! Unit tests of the closed forms against sampling, on random activations of real term sets.

use super::sets::{self, Active};
use crate::membership::Shape;
use crate::operators::{SNorm, TNorm};
use crate::plan::{Grid, GridKind, Term};

fn term(shape: Shape, height: f64, min: f64, max: f64, grid: Grid) -> Term {
    let samples: Vec<f64> = (0..grid.n as usize).map(|i| height * shape.eval(grid.point(i))).collect();
    let m0 = samples.iter().sum();
    let m1 = samples.iter().enumerate().map(|(i, s)| grid.point(i) * s).sum();
    let linear =
        shape.piecewise_linear(min, max).map(|p| p.into_iter().map(|(x, y)| (x, y * height)).collect());
    Term { name: String::new(), var: 0, shape, height, samples, linear, moments: (m0, m1) }
}

#[test]
fn envelope_equals_sampling() {
    let grids = [
        Grid { min: -1.0, max: 1.0, n: 201, kind: GridKind::Ends }, // center of sums
        Grid { min: -1.0, max: 1.0, n: 200, kind: GridKind::Midpoints }, // midpoints
        Grid { min: -1.0, max: 1.0, n: 7, kind: GridKind::Ends },   // coarse
    ];
    for grid in grids {
        let terms = vec![
            term(Shape::LeftShoulder { a: -1.0, b: -0.5 }, 1.0, -1.0, 1.0, grid),
            term(Shape::Triangle { a: -1.0, b: -0.5, c: 0.0 }, 1.0, -1.0, 1.0, grid),
            term(Shape::Triangle { a: -0.7, b: 0.1, c: 0.3 }, 0.8, -1.0, 1.0, grid),
            term(Shape::Trapezoid { a: -0.2, b: 0.0, c: 0.4, d: 0.9 }, 1.0, -1.0, 1.0, grid),
            term(Shape::RightShoulder { a: 0.5, b: 1.0 }, 1.0, -1.0, 1.0, grid),
            term(
                Shape::Points { points: vec![(-0.9, 0.0), (-0.3, 0.7), (0.2, 0.1), (0.8, 0.9)] },
                1.0,
                -1.0,
                1.0,
                grid,
            ),
        ];
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let table = sets::LinearTable::new(&terms, grid);
        let mut buf = vec![0.0; grid.n as usize];
        for _ in 0..2000 {
            let mut active: Vec<Active> = Vec::new();
            for t in 0..terms.len() as u32 {
                if next() < 0.5 {
                    let degree = if next() < 0.1 { 1.0 } else { next() };
                    active.push(Active { term: t, degree });
                }
            }
            for agg in [SNorm::Max, SNorm::UnboundedSum] {
                let mut degrees = vec![0.0; terms.len()];
                for a in &active {
                    degrees[a.term as usize] = a.degree;
                }
                let closed =
                    sets::closed_form(&terms, table.as_ref(), &degrees, &active, TNorm::Product, agg)
                        .unwrap();
                sets::sample(&terms, &active, TNorm::Product, agg, &mut buf);
                let sampled = sets::moments_of(&buf, &grid.points());
                let scale = sampled.0.abs().max(1.0);
                assert!(
                    (closed.0 - sampled.0).abs() < 1e-9 * scale,
                    "{agg:?} {active:?}: {closed:?} vs {sampled:?}"
                );
                assert!(
                    (closed.1 - sampled.1).abs() < 1e-9 * scale,
                    "{agg:?} {active:?}: {closed:?} vs {sampled:?}"
                );
            }
        }
    }
}

#[test]
fn no_closed_form_where_it_would_not_be_exact() {
    let grid = Grid { min: 0.0, max: 1.0, n: 11, kind: GridKind::Ends };
    let terms = vec![
        term(Shape::Gaussian { mean: 0.5, sd: 0.1 }, 1.0, 0.0, 1.0, grid),
        term(Shape::Triangle { a: 0.0, b: 0.5, c: 1.0 }, 1.0, 0.0, 1.0, grid),
    ];
    let both = [Active { term: 0, degree: 0.5 }, Active { term: 1, degree: 0.5 }];
    let table = sets::LinearTable::new(&terms, grid);
    assert!(table.is_none(), "a gaussian has no piecewise-linear form");
    assert!(sets::closed_form(&terms, None, &[0.5, 0.5], &both, TNorm::Product, SNorm::Max).is_none());
    assert!(sets::closed_form(&terms, None, &[0.5, 0.5], &both, TNorm::Min, SNorm::Max).is_none());
    assert!(
        sets::closed_form(&terms, None, &[0.5, 0.5], &both, TNorm::Product, SNorm::AlgebraicSum).is_none()
    );
    // One scaled set is always exact, whatever its shape.
    assert!(sets::closed_form(&terms, None, &[0.5, 0.0], &both[..1], TNorm::Product, SNorm::Max).is_some());
}

/// Issue 12: two scaled terms meeting at a breakpoint where rounding puts the less steep one an
/// ulp higher. Both envelopes (Larsen, and the flat engine's mixed clip/scale one) must take the
/// crossing there, not sum the wrong line over the whole next interval.
#[test]
fn envelopes_keep_a_crossing_on_a_breakpoint() {
    let grid = Grid { min: 0.0, max: 1.0, n: 201, kind: GridKind::Ends };
    let terms = vec![
        term(Shape::Trapezoid { a: 0.0, b: 0.1, c: 0.5, d: 0.55 }, 1.0, 0.0, 1.0, grid),
        term(Shape::Trapezoid { a: 0.2, b: 0.4, c: 1.0, d: 1.0 }, 1.0, 0.0, 1.0, grid),
    ];
    let table = sets::LinearTable::new(&terms, grid).unwrap();
    let (d0, d1) = (0.3, f64::from_bits(0.3f64.to_bits() - 1));
    let points = grid.points();
    let plain = |f: &dyn Fn(f64, f64) -> f64| {
        let set: Vec<f64> = (0..points.len()).map(|i| f(terms[0].samples[i], terms[1].samples[i])).collect();
        sets::moments_of(&set, &points)
    };
    let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
    let larsen = plain(&|a, b| (d0 * a).max(d1 * b));
    let active = [Active { term: 0, degree: d0 }, Active { term: 1, degree: d1 }];
    let closed =
        sets::closed_form(&terms, Some(&table), &[d0, d1], &active, TNorm::Product, SNorm::Max).unwrap();
    assert!(close(closed, larsen), "{closed:?} vs {larsen:?}");
    for clip in [false, true] {
        let want = if clip { plain(&|a, b| a.min(d0).max(b.min(d1))) } else { larsen };
        let acts =
            [sets::Activation { term: 0, degree: d0, clip }, sets::Activation { term: 1, degree: d1, clip }];
        let got = sets::envelope_mixed(&table, &acts);
        assert!(close(got, want), "clip {clip}: {got:?} vs {want:?}");
    }
}

/// Every example's default hierarchy, compiled.
fn example_plans() -> Vec<(String, crate::plan::Plan)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "fzb"))
        .collect();
    names.sort();
    names
        .into_iter()
        .filter_map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let files = crate::MemoryFiles::default().with(&name, std::fs::read(&path).unwrap());
            let checked = crate::check(&name, &files);
            let plan = crate::plan::compile_named(checked.model.as_ref()?, &checked.sources, None).ok()?;
            Some((name, plan))
        })
        .collect()
}

/// Pseudo-random rows inside each input's universe, row-major.
fn rows(plan: &crate::plan::Plan, n: usize) -> Vec<f64> {
    let mut seed = 11u64;
    (0..n * plan.inputs.len())
        .map(|k| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let t = (seed >> 11) as f64 / (1u64 << 53) as f64;
            let var = plan.var(plan.inputs[k % plan.inputs.len()]);
            // Every eighth value on a universe's bound, where memberships are exactly 0 or 1.
            if seed % 8 == 0 {
                if t < 0.5 { var.min } else { var.max }
            } else {
                var.min + t * (var.max - var.min)
            }
        })
        .collect()
}

/// The engine's shortcuts change no bit of any result: skipping rules by their zero clauses,
/// the packed rule loop, antecedents in clause form instead of the stack machine, and slot
/// moments computed without the list of active terms.
#[test]
fn shortcuts_change_no_bit() {
    let mut plans = example_plans();
    assert!(plans.len() >= 5, "the examples compile");
    // No example hedges a consequent (evolved rulesets do): `ca_gs` with `very` and `not` ones.
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ca_gs.fzb")).unwrap();
    let text = text.replace(" is FULL", " is very FULL").replace("goal_seek is LOW", "goal_seek is not LOW");
    let files = crate::MemoryFiles::default().with("hedged.fzb", text.into_bytes());
    let checked = crate::check("hedged.fzb", &files);
    let hedged = crate::plan::compile_named(checked.model.as_ref().unwrap(), &checked.sources, None).unwrap();
    assert!(
        hedged
            .rulesets
            .iter()
            .flat_map(|r| &r.rules)
            .flat_map(|r| &r.consequents)
            .any(|c| c.hedges.len() == 1)
    );
    plans.push(("hedged.fzb".into(), hedged));
    let mut cnf = 0;
    for (name, plan) in plans {
        let valid = plan.clone().validated().unwrap();
        let (mut fast, mut plain) =
            (super::Engine::new(valid.clone()), super::Engine::without_shortcuts(valid));
        cnf += fast
            .fast
            .iter()
            .flat_map(|f| &f.rules)
            .filter(|r| matches!(r.fast, super::Fast::Cnf(..)))
            .count();
        assert!(fast.fast.iter().any(|f| !f.plain.is_empty()), "{name}: the packed loop runs");
        let width = plan.inputs.len();
        let data = rows(&plan, 300);
        for row in data.chunks(width.max(1)).take(300) {
            let (a, b) = (fast.eval(row), plain.eval(row));
            assert_eq!(a, b, "{name} {row:?}");
            let bits = |e: &super::Engine| {
                e.outputs()
                    .iter()
                    .chain(e.doas())
                    .chain(e.priorities())
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&fast), bits(&plain), "{name} {row:?}");
        }
    }
    assert!(cnf > 0, "some example antecedent takes the clause form");
}

/// A batch gives each row what `eval` gives it alone, and says which row failed.
#[test]
fn eval_batch_equals_row_by_row() {
    for (name, plan) in example_plans() {
        let valid = plan.clone().validated().unwrap();
        let (mut batch, mut single) = (super::Engine::new(valid.clone()), super::Engine::new(valid));
        let (width, outs) = (plan.inputs.len(), plan.outputs.len());
        let mut data = rows(&plan, 50);
        let mut out = vec![f64::NAN; 50 * outs];
        batch.eval_batch(&data, &mut out).unwrap();
        for (k, row) in data.chunks(width).enumerate() {
            single.eval(row).unwrap();
            let want: Vec<u64> = single.outputs().iter().map(|x| x.to_bits()).collect();
            let got: Vec<u64> = out[k * outs..(k + 1) * outs].iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, want, "{name} row {k}");
        }
        if width > 0 {
            data[7 * width] = f64::NAN;
            let err = batch.eval_batch(&data, &mut out).unwrap_err();
            assert_eq!(err.0, 7, "{name}");
            assert!(matches!(err.1, super::EvalError::NotANumber { .. }), "{name}");
            assert!(batch.eval_batch(&data[..width * 3], &mut out).is_err(), "{name}: short output");
            assert!(
                batch.eval_batch(&data[..width * 3 - 1], &mut out[..3 * outs]).is_err(),
                "{name}: ragged rows"
            );
        }
    }
}
