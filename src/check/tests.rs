//! Unit tests of the checker: the model it builds from small inline sources.

use super::model::*;
use super::*;

fn model(src: &str) -> Model {
    let checked = check_source("test.fzb", src);
    let rendered = crate::render::short(&checked.diagnostics, &checked.sources);
    checked.model.unwrap_or_else(|| panic!("expected a clean check:\n{rendered}"))
}

fn codes(src: &str) -> Vec<&'static str> {
    check_source("test.fzb", src).diagnostics.iter().map(|d| d.code.as_str()).collect()
}

const BASE: &str = "
    input a in [0, 1] { LO = left_shoulder(0, 1); HI = right_shoulder(0, 1); }
    output o in [-1, 1] { NEG = triangle(-1, -1, 0); POS = triangle(0, 1, 1); }
    output doa in [0, 1] { LOW = triangle(0, 0, 1); HIGH = triangle(0, 1, 1); }
    primitive p1 { inputs a; outputs o; rules { if a is LO then o is NEG; } }
    primitive p2 { inputs a; outputs o; rules { if a is HI then o is POS; } }
";

#[test]
fn builds_terms_and_rules() {
    let m = model(&format!(
        "{BASE} composite c {{ children p1, p2; level full reads a {{ if a is LO then p1 is HIGH; }} }}"
    ));
    let a = m.var(m.var_named("a").unwrap());
    assert_eq!((a.min, a.max), (0.0, 1.0));
    assert_eq!(a.terms[1].shape, Shape::RightShoulder { a: 0.0, b: 1.0 });
    let p1 = m.behavior(m.behavior_named("p1").unwrap());
    let BehaviorKind::Primitive { rules, .. } = &p1.kind else { panic!() };
    assert_eq!(rules.rules.len(), 1);
    assert_eq!(rules.rules[0].weight, 1.0);
}

#[test]
fn constants_fold_and_heights_apply() {
    let m = model("input t in [-pi, 2*pi/2] { A = triangle(-pi, 0, pi) height 0.5; B = gaussian(0, 2^-1); }");
    let t = m.var(VarId(0));
    assert_eq!(t.min, -std::f64::consts::PI);
    assert_eq!(t.max, std::f64::consts::PI);
    assert_eq!(t.terms[0].height, 0.5);
    assert_eq!(t.terms[1].shape, Shape::Gaussian { mean: 0.0, sd: 0.5 });
}

#[test]
fn operator_settings_merge_innermost_first() {
    let m = model(&format!(
        "{BASE} composite c {{ children p1, p2; operators {{ conjunction = product; }}
            level full reads a {{ operators {{ defuzzifier = centroid; resolution = 51; }} if a is LO then p1 is HIGH; }} }}
         hierarchy h {{ root c; operators {{ implication = min; }} }}"
    ));
    let c = m.behavior(m.behavior_named("c").unwrap());
    assert_eq!(c.operators.conjunction, Some(crate::operators::TNorm::Product));
    let rules = c.level("full").unwrap().rules.as_ref().unwrap();
    assert_eq!(rules.operators.resolution, Some(51));
    let h = m.hierarchy_named("h").unwrap();
    assert_eq!(h.operators.implication, Some(crate::operators::TNorm::Min));
    let merged = rules.operators.or(c.operators).or(h.operators);
    assert_eq!(merged.defuzzifier, Some(crate::operators::Defuzzifier::Centroid));
    assert_eq!(merged.conjunction, Some(crate::operators::TNorm::Product));
    assert_eq!(merged.implication, Some(crate::operators::TNorm::Min));
}

#[test]
fn dag_hierarchy_orders_parents_before_children() {
    let m = model(&format!(
        "{BASE}
         composite b1 {{ children p1, p2; level full reads a {{ if a is LO then p1 is HIGH and p2 is LOW; }} }}
         composite b0 {{ children b1, p2; level full reads a {{ if a is HI then b1 is LOW and p2 is HIGH; }} }}
         hierarchy h {{ root b0; modulation original; }}"
    ));
    let h = m.hierarchy_named("h").unwrap();
    let names: Vec<&str> = h.order.iter().map(|b| m.behavior(*b).name.as_str()).collect();
    assert_eq!(names, ["b0", "b1", "p1", "p2"]);
    assert_eq!(h.modulation, crate::operators::Modulation::Original);
    assert_eq!(h.level_of(m.behavior_named("b1").unwrap()), Some("full"));
}

#[test]
fn level_choice_and_overrides() {
    let src = format!(
        "{BASE}
         composite c {{ children p1, p2;
            level full reads a {{ if a is LO then p1 is HIGH; }}
            level small reads a {{ if a is HI then p2 is HIGH; }}
            level bare reads a; }}
         hierarchy h1 {{ root c; level small; }}
         hierarchy h2 {{ root c; level full; level c = small; }}
         hierarchy h3 {{ root c; }}"
    );
    let m = model(&src);
    let c = m.behavior_named("c").unwrap();
    assert_eq!(m.hierarchy_named("h1").unwrap().level_of(c), Some("small"));
    assert_eq!(m.hierarchy_named("h2").unwrap().level_of(c), Some("small"));
    assert_eq!(m.hierarchy_named("h3").unwrap().level_of(c), Some("full"), "first level with rules");
    assert_eq!(codes(&format!("{src} hierarchy h4 {{ root c; level bare; }}")), ["E0404"]);
    assert_eq!(codes(&format!("{src} hierarchy h4 {{ root c; level large; }}")), ["E0403"]);
}

#[test]
fn all_errors_of_a_file_are_reported() {
    let src = "
        input a in [1, 0] { X = triangle(0, 1, 2); }
        input b in [0, 1] { X = triangel(0, 1, 2); }
        output o in [0, 1] { Y = gaussian(0, -1); }
        primitive p { inputs a, zz; outputs o; rules { if b is X then o is Y; } }
    ";
    assert_eq!(codes(src), ["E0201", "E0202", "E0203", "E0101", "E0305"]);
}

#[test]
fn every_diagnostic_has_a_primary_label_in_bounds() {
    let checked = check_source("t.fzb", "primitive p { inputs q; }\nhierarchy h { level x; }");
    assert!(!checked.diagnostics.is_empty());
    for d in &checked.diagnostics {
        let text = &checked.sources.get(d.primary().file).text;
        assert!(d.primary().end as usize <= text.len());
    }
}
