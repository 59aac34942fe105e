//! Every hierarchy of the seed's figs. 4.4–4.6 as an example file, with table A.1's action
//! counts computed from it: composite RL and GE over each new root learn over dⁿ joint DOA
//! actions (dⁿ − (d − 1)ⁿ pruned), monolithic RL over the seed's 35 / 175 motor commands, and
//! `fzb learn` / `fzb evolve` print the row where a run starts.

use std::process::Command;

use fzb::check::model::BehaviorKind;
use fzb::ge;
use fzb::rl::{Encoding, Method, MotorActions, Options, Problem};
use fzb::sim::Task;

/// (file stem = root composite = hierarchy, task, hierarchy levels, all actions, pruned).
const HIERARCHIES: [(&str, &str, usize, usize, usize); 10] = [
    ("flocking_ca_2level", "flocking-ca-2d", 2, 625, 369),
    ("flocking_ca_gs_2level", "flocking-ca-gs-2d", 2, 3_125, 2_101),
    ("flocking_ca_gs_ra_2level", "flocking-ca-gs-ra-2d", 2, 15_625, 11_529),
    ("flocking_ca_2level_3d", "flocking-ca-3d", 2, 625, 369),
    ("flocking_ca_gs_2level_3d", "flocking-ca-gs-3d", 2, 3_125, 2_101),
    ("flocking_ca_gs_ra_2level_3d", "flocking-ca-gs-ra-3d", 2, 15_625, 11_529),
    ("flocking_ca_gs_reuse", "flocking-ca-gs-2d", 3, 125, 61),
    ("flocking_ca_gs_ra_reuse", "flocking-ca-gs-ra-2d", 3, 625, 369),
    ("flocking_ca_gs_reuse_3d", "flocking-ca-gs-3d", 3, 125, 61),
    ("flocking_ca_gs_ra_reuse_3d", "flocking-ca-gs-ra-3d", 3, 625, 369),
];

fn files(stem: &str) -> (String, fzb::MemoryFiles) {
    let path = format!("examples/{stem}.fzb");
    let text = std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let files = fzb::MemoryFiles::default().with(&path, text);
    (path, files)
}

fn options(method: Method) -> Options {
    Options {
        method,
        encoding: Encoding::Terms,
        prune: true,
        hierarchy: None,
        motor_actions: MotorActions::Seed,
        modulation: None,
    }
}

#[test]
fn the_new_hierarchies_have_table_a1s_action_counts() {
    for (stem, task, levels, all, pruned) in HIERARCHIES {
        let (path, files) = files(stem);
        let task = Task::parse(task).unwrap();
        let p = Problem::new(&path, &files, stem, "small", task, &options(Method::Composite)).unwrap();
        assert_eq!((p.all_actions, p.actions.len()), (all, pruned), "{stem}: composite RL's action set");
        assert_eq!(
            (p.space.hierarchy_levels, p.space.all, p.space.pruned),
            (levels, all, pruned),
            "{stem}: table A.1's row"
        );
        let g = ge::Problem::new(&path, &files, None, stem, "small", task, None).unwrap();
        assert_eq!(g.space, p.space, "{stem}: GE prints the same row");
        let m = Problem::new(&path, &files, stem, "", task, &options(Method::Monolithic)).unwrap();
        let motor = if stem.ends_with("_3d") { 175 } else { 35 };
        assert_eq!((m.actions.len(), m.space.all, m.space.hierarchy_levels), (motor, motor, 1), "{stem}");
    }
}

#[test]
fn every_level_of_the_new_hierarchies_checks_and_compiles() {
    for (stem, _, _, _, _) in HIERARCHIES {
        let (path, files) = files(stem);
        let checked = fzb::check(&path, &files);
        let model = checked.model.unwrap_or_else(|| panic!("{stem} checks"));
        let root = model.behavior_named(stem).unwrap();
        let BehaviorKind::Composite { levels, .. } = &model.behavior(root).kind else { panic!("{stem}") };
        let mut names: Vec<&str> = levels.iter().map(|l| l.name.as_str()).collect();
        names.sort();
        assert_eq!(names, ["full", "large", "medium", "minimal", "small"], "{stem}: the seed's levels");
    }
}

/// Real 3-D abstraction levels (seed §6.2) in every 3-D example: in each composite, Full reads
/// the pitch Φ of every direction whose yaw Θ it reads, Large |Φ| beside every |Θ|, and Medium
/// reads no separate angle at all (only max(|Θ|, |Φ|), `*_dir_max_abs`).
#[test]
fn every_3d_composite_reads_phi_at_full_and_large() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
    let mut stems: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.unwrap().file_name().into_string().ok())
        .filter_map(|n| n.strip_suffix("_3d.fzb").map(|s| format!("{s}_3d")))
        .collect();
    stems.sort();
    let (mut composites, mut checked_levels) = (0, 0);
    for stem in &stems {
        let (path, files) = files(stem);
        let model = fzb::check(&path, &files).model.unwrap_or_else(|| panic!("{stem} checks"));
        for behavior in model.behaviors() {
            let BehaviorKind::Composite { children, levels, .. } = &behavior.kind else { continue };
            if children.len() < 2 {
                continue; // primitive_tasks_3d.fzb's wrappers run one primitive task alone
            }
            composites += 1;
            for level in levels {
                let reads: Vec<&str> = level.reads.iter().map(|&v| model.var(v).name.as_str()).collect();
                let at = format!("{stem}: {}.{} reads {reads:?}", behavior.name, level.name);
                let (theta, phi) = match level.name.as_str() {
                    "full" => ("_theta", "_phi"),
                    "large" => ("_theta_abs", "_phi_abs"),
                    "medium" => {
                        assert!(!reads.iter().any(|r| r.contains("_theta") || r.contains("_phi")), "{at}");
                        checked_levels += 1;
                        continue;
                    }
                    _ => continue,
                };
                let directions: Vec<&str> = reads.iter().filter_map(|r| r.strip_suffix(theta)).collect();
                assert!(!directions.is_empty(), "{at}: no direction at all");
                for d in directions {
                    assert!(
                        reads.contains(&format!("{d}{phi}").as_str()),
                        "{at}: {d}{theta} without {d}{phi}"
                    );
                }
                checked_levels += 1;
            }
        }
    }
    // every composite of every 3-D example has the three levels; 18 composites in 11 files today
    assert_eq!(checked_levels, 3 * composites, "{stems:?}");
    assert!(composites >= 18, "{stems:?}: {composites} composites");
}

#[test]
fn learn_and_evolve_print_the_action_counts() {
    let dir = std::env::temp_dir().join(format!("fzb-hierarchies-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let run = |args: &[&str], out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_fzb"))
            .args(args)
            .arg("--out")
            .arg(dir.join(out))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(o.status.success(), "{args:?}: {err}");
        err
    };
    let file = "examples/flocking_ca_2level.fzb";
    let common = ["--behavior", "flocking_ca_2level", "--level", "small", "--task", "flocking-ca-2d"];
    let learn = [&["learn", file, "--updates", "20", "--every", "10"][..], &common[..]].concat();
    let err = run(&learn, "learn");
    assert!(err.contains("369 actions (of 625)"), "{err}");
    assert!(err.contains("table A.1: 2 hierarchy levels, 625 actions, 369 pruned"), "{err}");
    let evolve = [&["evolve", file, "--generations", "1", "--population", "2"][..], &common[..]].concat();
    let err = run(&evolve, "evolve");
    assert!(err.contains("table A.1: 2 hierarchy levels, 625 actions, 369 pruned"), "{err}");
    let mono =
        [&["learn", file, "--method", "monolithic", "--updates", "20", "--every", "10"][..], &common[..]]
            .concat();
    let err = run(&mono, "monolithic");
    assert!(err.contains("35 actions (of 35)"), "{err}");
    assert!(err.contains("table A.1: 1 hierarchy level (monolithic), 35 actions, 35 pruned"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `composite NAME { … }` of `file`, comments dropped and whitespace collapsed, and renamed to
/// `as_name`: the text a reused copy must keep.
fn composite_text(file: &str, name: &str, as_name: &str) -> String {
    let text = std::fs::read_to_string(format!("{}/examples/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let start = text.find(&format!("composite {name} {{")).unwrap_or_else(|| panic!("{name} in {file}"));
    let mut depth = 0;
    let mut end = start;
    for (i, c) in text[start..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    end = start + i + 1;
                    break;
                }
            }
            _ => {}
        }
    }
    let block: String =
        text[start..end].lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join(" ");
    let words: Vec<&str> = block.split_whitespace().collect();
    words.join(" ").replacen(&format!("composite {name} "), &format!("composite {as_name} "), 1)
}

/// The team tasks reuse the single-agent and FLOCKING composites as copies (a `.fzb` file
/// declares what it runs); the copies must not drift from their sources unnoticed. Known,
/// deliberate differences: the 3-D `ca_gs` copy adds the priority ruleset its parent reads, and
/// the 2-D team files keep calibration v2's `flocking` Small level (calibration v3 rewrote
/// `flocking.fzb`'s for the FLOCKING task alone; docs/simulator.md) — all their other text is the
/// source's.
#[test]
fn reused_composites_are_their_sources_text() {
    for (team, copy, source, name) in [
        ("flocking_ca_gs.fzb", "ca_gs", "ca_gs.fzb", "ca_gs"),
        ("flocking_ca_gs_ra.fzb", "ca_gs_ra", "ca_gs_ra.fzb", "ca_gs_ra"),
        ("flocking_ca_gs_ra_3d.fzb", "ca_gs_ra", "ca_gs_ra_3d.fzb", "ca_gs_ra_3d"),
        ("flocking_ca_3d.fzb", "flocking", "flocking_3d.fzb", "flocking_3d"),
        ("flocking_ca_gs_3d.fzb", "flocking", "flocking_3d.fzb", "flocking_3d"),
        ("flocking_ca_gs_ra_3d.fzb", "flocking", "flocking_3d.fzb", "flocking_3d"),
    ] {
        assert_eq!(composite_text(team, copy, copy), composite_text(source, name, copy), "{team}: `{copy}`");
    }
    // The 3-D ca_gs copy: the source's text with a priority ruleset before the levels.
    let copy = composite_text("flocking_ca_gs_3d.fzb", "ca_gs", "ca_gs");
    let source = composite_text("ca_gs_3d.fzb", "ca_gs_3d", "ca_gs");
    let priority = copy.find(" priority {").expect("a priority ruleset");
    let levels = copy[priority..].find(" level ").unwrap() + priority;
    assert_eq!(format!("{}{}", &copy[..priority], &copy[levels..]), source);
    // The 2-D flocking copies: one text in every team file, the source's but for level small.
    let without_small = |t: &str| {
        let at = t.find(" level small ").expect("a small level");
        let end = t[at + 1..].find(" level ").map_or(t.len() - 1, |e| at + 1 + e);
        format!("{}{}", &t[..at], &t[end..])
    };
    let copies: Vec<String> = ["flocking_ca.fzb", "flocking_ca_gs.fzb", "flocking_ca_gs_ra.fzb"]
        .iter()
        .map(|f| composite_text(f, "flocking", "flocking"))
        .collect();
    assert!(copies.iter().all(|c| *c == copies[0]), "the 2-D team files share one flocking");
    assert_eq!(
        without_small(&copies[0]),
        without_small(&composite_text("flocking.fzb", "flocking", "flocking"))
    );
}
