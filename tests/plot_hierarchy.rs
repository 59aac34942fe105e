//! `fzb plot FILE --hierarchy H` (issue 18, item 4): the behavior DAG as the seed's figs.
//! 4.1–4.6 draw it — composites with their level, primitives on the bottom row, one box per
//! shared child with an edge from each parent — optionally annotated with one evaluation's DOAs
//! (`--set`), which must be the DOAs `fzb eval` reports. The picture of CA-GS is a reviewed
//! snapshot; the rest is read back from the SVG's structure. Also here: the contour lines of
//! `fzb plot --surface … --contours N` (item 3; the marching squares are unit-tested in
//! `src/plot/contour.rs`).

use serde_json::Value;

mod common;
use common::fzb;

const DAG: &str = "tests/corpus/ok/hierarchy_dag_levels_overrides.fzb";

/// Standard output of a run that must exit with `code`.
fn exits(args: &[&str], code: i32) -> (String, String) {
    let o = fzb(args);
    let (out, err) =
        (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned());
    assert_eq!(o.status.code(), Some(code), "fzb {args:?}\nstdout:\n{out}\nstderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    (out, err)
}

/// The value of attribute `name` in the tag `tag` (text from `<` to `>`).
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    Some(&tag[at..at + tag[at..].find('"')?])
}

/// Every opening tag whose text contains `needle`.
fn tags<'a>(svg: &'a str, needle: &str) -> Vec<&'a str> {
    svg.match_indices('<')
        .map(|(i, _)| &svg[i..i + svg[i..].find('>').unwrap() + 1])
        .filter(|t| t.contains(needle))
        .collect()
}

/// One behavior box: its group's text up to the group's end.
struct Box_ {
    name: String,
    class: String,
    y: f64,
    text: String,
}

fn boxes(svg: &str) -> Vec<Box_> {
    svg.match_indices("<g class=\"behavior")
        .map(|(i, _)| {
            let group = &svg[i..i + svg[i..].find("</g>").unwrap()];
            let head = &group[..group.find('>').unwrap() + 1];
            let rect = tags(group, "<rect").into_iter().next().unwrap();
            Box_ {
                name: attr(head, "data-name").unwrap().to_string(),
                class: attr(head, "class").unwrap().to_string(),
                y: attr(rect, "y").unwrap().parse().unwrap(),
                text: group.to_string(),
            }
        })
        .collect()
}

#[test]
fn the_ca_gs_hierarchy_is_drawn_as_the_seeds_figure_4_1() {
    let (svg, _) = exits(&["plot", "examples/ca_gs.fzb"], 0);
    insta::assert_snapshot!("ca_gs_hierarchy", svg);
}

#[test]
fn a_dag_has_one_box_per_behavior_and_an_edge_per_parent() {
    let (svg, _) = exits(&["plot", DAG, "--hierarchy", "dag_overrides"], 0);
    let b = boxes(&svg);
    let names: Vec<&str> = b.iter().map(|x| x.name.as_str()).collect();
    for n in ["root_group", "left_group", "right_group", "shared", "only_left", "only_right"] {
        assert_eq!(names.iter().filter(|m| **m == n).count(), 1, "one box for `{n}`: {names:?}");
    }
    assert_eq!(b.len(), 6);
    // The levels each composite runs at, from the hierarchy's overrides.
    let text = |n: &str| &b.iter().find(|x| x.name == n).unwrap().text;
    assert!(text("root_group").contains(">level full<"));
    assert!(text("left_group").contains(">level modified_small<"));
    assert!(text("right_group").contains(">level medium<"));
    assert!(text("shared").contains(">primitive<"));
    // Rows: the root above the composites above every primitive.
    let y = |n: &str| b.iter().find(|x| x.name == n).unwrap().y;
    assert!(y("root_group") < y("left_group"));
    assert_eq!(y("left_group"), y("right_group"));
    for p in ["shared", "only_left", "only_right"] {
        assert!(y(p) > y("left_group"), "{p} is below the composites");
        assert_eq!(y(p), y("shared"), "primitives share the bottom row");
    }
    // Edges: one per (parent, child), each ended by a weight circle; `shared` has two parents.
    let edges: Vec<(&str, &str)> = tags(&svg, "class=\"edge\"")
        .iter()
        .map(|t| (attr(t, "data-from").unwrap(), attr(t, "data-to").unwrap()))
        .collect();
    let mut sorted = edges.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        vec![
            ("left_group", "only_left"),
            ("left_group", "shared"),
            ("right_group", "only_right"),
            ("right_group", "shared"),
            ("root_group", "left_group"),
            ("root_group", "right_group"),
        ]
    );
    assert_eq!(tags(&svg, "class=\"weight\"").len() - 1, edges.len(), "a circle per edge (+ the legend's)");
    // Not annotated: no DOA bars.
    assert!(!svg.contains("class=\"doa\""));
    // A sub-hierarchy draws only what it runs.
    let (left, _) = exits(&["plot", DAG, "--hierarchy", "left_only"], 0);
    let names: Vec<String> = boxes(&left).into_iter().map(|x| x.name).collect();
    assert_eq!(names, ["left_group", "shared", "only_left"]);
}

#[test]
fn an_edge_that_spans_rows_passes_between_the_boxes() {
    // Fig. 4.5b/4.6b: the root weights the reused FLOCKING composite and three primitives
    // directly, so those three edges cross FLOCKING's row.
    let (svg, _) = exits(&["plot", "examples/flocking_ca_gs_ra_reuse.fzb"], 0);
    let b = boxes(&svg);
    let flocking = b.iter().find(|x| x.name == "flocking").unwrap();
    let rect = tags(&flocking.text, "<rect").into_iter().next().unwrap();
    let left: f64 = attr(rect, "x").unwrap().parse().unwrap();
    let right = left + attr(rect, "width").unwrap().parse::<f64>().unwrap();
    let mut crossing = 0;
    for edge in tags(&svg, "class=\"edge\"") {
        let d = attr(edge, "d").unwrap();
        // The straight pieces (`L`) are the edge's way down through a row it crosses.
        for piece in d.split(" L").skip(1) {
            let x: f64 = piece.split(',').next().unwrap().parse().unwrap();
            assert!(x < left || x > right, "{d} passes through flocking's box [{left}, {right}]");
            crossing += 1;
        }
    }
    let from_root = |to: &str| {
        tags(&svg, &format!("data-to=\"{to}\""))
            .iter()
            .any(|t| t.contains("data-from=\"flocking_ca_gs_ra_reuse\""))
    };
    assert!(["collision_avoidance", "goal_seek", "runaway"].iter().all(|c| from_root(c)));
    assert_eq!(crossing, 3, "one straight piece per edge from the root to a primitive");
}

#[test]
fn the_annotation_is_the_evaluation_fzb_eval_reports() {
    let sets = ["--set", "s1=0.8", "--set", "s2=0.3"];
    let mut args = vec!["plot", DAG, "--hierarchy", "dag_overrides"];
    args.extend(sets);
    let (svg, _) = exits(&args, 0);
    let (again, _) = exits(&args, 0);
    assert_eq!(svg, again, "deterministic");
    let mut eval = vec!["eval", DAG, "--hierarchy", "dag_overrides", "--format", "json"];
    eval.extend(sets);
    let (json, _) = exits(&eval, 0);
    let json: Value = serde_json::from_str(&json).unwrap();
    let doas = json["doa"].as_object().unwrap();
    let b = boxes(&svg);
    assert_eq!(b.len(), doas.len());
    let mut differ = 0;
    for x in &b {
        let want = doas[&x.name].as_f64().unwrap();
        let bar = tags(&x.text, "class=\"doa\"");
        let shown: f64 = attr(bar[0], "data-doa").unwrap().parse().unwrap();
        assert!((shown - want).abs() <= 5e-5, "{}: shown {shown}, eval says {want}", x.name);
        assert!(x.text.contains(&format!("DOA {}", attr(bar[0], "data-doa").unwrap())), "{}", x.text);
        differ += usize::from((want - 1.0).abs() > 1e-3);
    }
    assert!(differ >= 3, "the evaluation gives different DOAs: {doas:?}");
    // only_left (threshold 1) and only_right (DOA 0) are skipped; the others run.
    let skipped: Vec<&str> =
        b.iter().filter(|x| x.class.contains("skipped")).map(|x| x.name.as_str()).collect();
    assert_eq!(skipped, ["only_left", "only_right"], "{doas:?}");
    assert!(svg.contains(">at s1=0.8, s2=0.3<"), "the inputs are named");
    // Other inputs, other DOAs.
    let (other, _) =
        exits(&["plot", DAG, "--hierarchy", "dag_overrides", "--set", "s1=0.1", "--set", "s2=0.9"], 0);
    assert_ne!(other, svg);
}

#[test]
fn priorities_are_shown_beside_the_doas() {
    let (svg, _) = exits(
        &[
            "plot",
            "examples/ca_gs.fzb",
            "--set",
            "time_to_collision=0.2",
            "--set",
            "collision_theta=0.3",
            "--set",
            "goal_time=0.5",
            "--set",
            "goal_theta=-pi/3",
        ],
        0,
    );
    assert_eq!(boxes(&svg).iter().filter(|x| x.text.contains("· priority ")).count(), 3, "{svg}");
}

#[test]
fn mistakes_are_reported_not_drawn() {
    let (_, err) = exits(&["plot", DAG, "--hierarchy", "dag_overrides", "--set", "s3=1", "--set", "s2=0"], 1);
    assert!(err.contains("unknown input `s3`") && err.contains("s1"), "{err}");
    let (_, err) = exits(&["plot", DAG, "--hierarchy", "dag_overrides", "--set", "s1=1"], 1);
    assert!(err.contains("missing inputs") && err.contains("s2"), "{err}");
    let (_, err) = exits(&["plot", DAG, "--set", "s1=1", "--variable", "s1"], 2);
    assert!(err.contains("cannot be used with"), "{err}");
    let (_, err) = exits(&["plot", DAG, "--hierarchy", "nope"], 1);
    assert!(err.contains("nope"), "{err}");
    let engine = "fuzz/seeds/fll_import/heater.fll";
    let (_, err) = exits(&["plot", engine], 2);
    assert!(err.contains("no behavior hierarchy"), "{err}");
}

#[test]
fn a_surface_takes_contour_lines() {
    let dir = std::env::temp_dir().join(format!("fzb-plot-contours-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let count = |contours: &str| {
        let out = dir.join(format!("s{contours}.svg"));
        let args = [
            "plot",
            "examples/ca_gs.fzb",
            "--surface",
            "steer_yaw",
            "--x",
            "collision_theta",
            "--y",
            "time_to_collision",
            "--contours",
            contours,
            "-o",
            out.to_str().unwrap(),
        ];
        exits(&args, 0);
        std::fs::read_to_string(&out).unwrap().matches("<polyline").count()
    };
    let (none, some) = (count("0"), count("8"));
    assert!(some > none + 50, "contours add line segments: {none} -> {some}");
    let (_, err) = exits(&["plot", "examples/ca_gs.fzb", "--contours", "3"], 2);
    assert!(err.contains("--surface"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
