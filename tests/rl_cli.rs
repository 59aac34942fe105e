//! `fzb learn`, `fzb score RUN_DIR` and `fzb report` as a user runs them: a short run writes its
//! files, its best-of-run policy scores in `fzb score` exactly as the run reported, and the
//! report summarises it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

mod common;
use common::fzb;

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "fzb failed:\n{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fzb-rl-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// `fzb learn` of `ca_gs` at level `small` on `ca-gs-2d`.
fn learn_args(method: &str, updates: &str, seed: &str, out: &Path) -> Vec<String> {
    [
        "learn",
        "examples/ca_gs.fzb",
        "--behavior",
        "ca_gs",
        "--level",
        "small",
        "--task",
        "ca-gs-2d",
        "--method",
        method,
        "--updates",
        updates,
        "--every",
        "1000",
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

fn learn(method: &str, updates: &str, out: &Path) {
    ok(&fzb(learn_args(method, updates, "3", out)));
}

/// Holds the run directory's OS lock as another process would (`None`: it is taken).
fn take_lock(dir: &Path) -> Option<std::fs::File> {
    std::fs::create_dir_all(dir).unwrap();
    let f =
        std::fs::File::options().read(true).write(true).create(true).truncate(false).open(dir.join("lock"));
    let f = f.unwrap();
    f.try_lock().ok().map(|()| f)
}

fn lock_is_free(dir: &Path) -> bool {
    take_lock(dir).is_some()
}

/// Checks that the summary's `seconds` is the sum of its `segments`, and `cpu_seconds` of its
/// `cpu_segments`, one per segment; returns how many there are.
fn seconds_are_segments(dir: &Path) -> usize {
    let s = summary(dir);
    let numbers =
        |k: &str| -> Vec<f64> { s[k].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect() };
    let (segments, cpu) = (numbers("segments"), numbers("cpu_segments"));
    assert!(segments.iter().all(|x| *x > 0.0), "{segments:?}");
    assert!(cpu.iter().all(|x| *x > 0.0), "{cpu:?}");
    assert_eq!(s["seconds"].as_f64().unwrap(), segments.iter().sum::<f64>());
    assert_eq!(cpu.len(), segments.len(), "a CPU time per process");
    assert_eq!(s["cpu_seconds"].as_f64().unwrap(), cpu.iter().sum::<f64>());
    segments.len()
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn score_json(target: &str) -> Value {
    let out =
        ok(&fzb(["score", target, "--task", "ca-gs-2d", "--fold", "0", "--set", "test", "--format", "json"]));
    serde_json::from_str(&out).unwrap()
}

#[test]
fn a_composite_run_scores_as_reported_and_is_reported() {
    let dir = temp("composite");
    learn("composite", "3000", &dir);
    for f in [
        "curve.csv",
        "curve.svg",
        "best-networks.json",
        "best-policy.csv",
        "best-ca_gs.fzb",
        "checkpoint.json",
    ] {
        assert!(dir.join(f).is_file(), "{f} written");
    }
    let s = summary(&dir);
    let scored = score_json(dir.to_str().unwrap());
    let (mean, test) = (scored["mean"].as_f64().unwrap(), s["test"].as_f64().unwrap());
    assert_eq!(mean.to_bits(), test.to_bits(), "fzb score RUN_DIR {mean} = the run's test reward {test}");
    assert_eq!(scored["environments"].as_array().unwrap().len(), 4);
    // The run's own task and fold are the defaults.
    let own = ok(&fzb(["score", dir.to_str().unwrap(), "--set", "test", "--format", "json"]));
    assert_eq!(serde_json::from_str::<Value>(&own).unwrap()["mean"], scored["mean"]);
    // The exported rules act as the crisp table: the same outcome in every environment.
    let all = |t: &str| -> Value {
        serde_json::from_str(&ok(&fzb(["score", t, "--task", "ca-gs-2d", "--format", "json"]))).unwrap()
    };
    let (crisp, rules) = (all(dir.to_str().unwrap()), all(dir.join("best-ca_gs.fzb").to_str().unwrap()));
    let outcomes = |v: &Value| -> Vec<String> {
        v["environments"].as_array().unwrap().iter().map(|e| e["outcome"].to_string()).collect()
    };
    assert_eq!(outcomes(&crisp), outcomes(&rules));
    assert!((crisp["mean"].as_f64().unwrap() - rules["mean"].as_f64().unwrap()).abs() < 0.01);
    // The last snapshot's networks (the checkpoint's) score the summary's `last_test`, and on
    // the validation environments the curve's last point.
    let last = |subset: &str| -> f64 {
        let out =
            ok(&fzb(["score", dir.to_str().unwrap(), "--last", "--subset", subset, "--format", "json"]));
        serde_json::from_str::<Value>(&out).unwrap()["mean"].as_f64().unwrap()
    };
    assert_eq!(last("test").to_bits(), s["last_test"].as_f64().unwrap().to_bits());
    let curve = std::fs::read_to_string(dir.join("curve.csv")).unwrap();
    let final_point = curve.lines().last().unwrap().split(',').collect::<Vec<_>>();
    assert_eq!(final_point[0], "3000", "{curve}");
    assert_eq!(last("validation").to_bits(), final_point[3].parse::<f64>().unwrap().to_bits());
    // --last needs a learn run's checkpoint: a .fzb file is refused, as a usage error.
    let o = fzb(["score", "examples/ca_gs.fzb", "--task", "ca-gs-2d", "--last"]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    // A learned run acts through its networks: --doa is refused, as a usage error.
    let o = fzb(["score", dir.to_str().unwrap(), "--doa"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("act through its networks"), "{o:?}");
    // Damaged networks are an error, not a panic.
    let nets = dir.join("best-networks.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&nets).unwrap()).unwrap();
    v[0]["nets"][0]["weights"].as_array_mut().unwrap().pop();
    std::fs::write(&nets, v.to_string()).unwrap();
    let o = fzb(["score", dir.to_str().unwrap(), "--task", "ca-gs-2d"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("do not fit"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );

    let report = ok(&fzb(["report", dir.to_str().unwrap(), "--svg", dir.join("r.svg").to_str().unwrap()]));
    assert!(report.contains("| composite small | 1 | 3,000 |"), "{report}");
    assert!(std::fs::read_to_string(dir.join("r.svg")).unwrap().contains("composite small (1 runs)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_monolithic_run_scores_as_reported() {
    let dir = temp("monolithic");
    learn("monolithic", "2000", &dir);
    let scored = score_json(dir.to_str().unwrap());
    assert_eq!(scored["mean"].as_f64().unwrap().to_bits(), summary(&dir)["test"].as_f64().unwrap().to_bits());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn score_and_report_explain_a_directory_that_is_not_a_run() {
    let dir = temp("empty");
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.to_str().unwrap();
    for o in [fzb(["score", d, "--task", "ca-gs-2d"]), fzb(["report", d])] {
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(err.contains("summary.json"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run killed after its first checkpoint and continued with `--resume` ends exactly as an
/// uninterrupted run: same curve, same best of run, same test reward. While a run writes its
/// directory, another run there is refused.
#[test]
fn a_killed_run_resumes_to_the_same_result() {
    let args = |out: &Path| -> Vec<String> {
        [
            "learn",
            "examples/ca_gs.fzb",
            "--behavior",
            "ca_gs",
            "--task",
            "ca-gs-2d",
            "--method",
            "monolithic",
            "--updates",
            "150000",
            "--every",
            "25000",
            "--seed",
            "4",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([out.to_str().unwrap().to_string()])
        .collect()
    };
    let whole = temp("whole");
    ok(&fzb(args(&whole)));
    let killed = temp("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_fzb"))
        .args(args(&killed))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stderr(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while !killed.join("segments.json").exists() && started.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // While it runs, a second run on the same directory is refused (their checkpoints would race).
    let second = fzb(args(&killed));
    assert_eq!(second.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&second.stderr).contains("another fzb"),
        "{}",
        String::from_utf8_lossy(&second.stderr)
    );
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(killed.join("lock").exists(), "a killed run leaves its lock file; the OS released its lock");
    assert!(killed.join("checkpoint.json").exists(), "a checkpoint was written");
    assert!(!killed.join("summary.json").exists(), "killed before the run finished");
    let mut resumed = args(&killed);
    resumed.push("--resume".into());
    ok(&fzb(resumed));
    let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    assert_eq!(read(&killed, "curve.csv"), read(&whole, "curve.csv"));
    assert_eq!(read(&killed, "best-networks.json"), read(&whole, "best-networks.json"));
    assert_eq!(summary(&killed)["test"], summary(&whole)["test"]);
    for (d, n) in [(&whole, 1), (&killed, 2)] {
        assert_eq!(seconds_are_segments(d), n, "{}: one segment per process", d.display());
        assert!(lock_is_free(d), "finished runs unlock");
    }
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&killed);
}

/// The run directory rules (issue 13): a directory locked by another process is refused; a
/// finished directory is not overwritten without `--force`; symlinks planted in it are
/// replaced, never written through; the lock is free again after a run.
#[cfg(unix)]
#[test]
fn run_directories_lock_refuse_reuse_and_replace_symlinks() {
    let dir = temp("rules");
    let run = |extra: &[&str]| {
        let mut a = learn_args("composite", "1000", "5", &dir);
        a.extend(extra.iter().map(|s| s.to_string()));
        fzb(a)
    };
    let stderr = |o: &Output| String::from_utf8_lossy(&o.stderr).to_string();

    // Another process (this test) holds the lock: the run is refused and writes nothing.
    let held = take_lock(&dir).expect("a new directory's lock is free");
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("another fzb"), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "only the lock file");
    drop(held);

    // Free: the run takes the directory (its lock file alone does not make it non-empty).
    ok(&run(&[]));
    assert!(lock_is_free(&dir));
    let finished = std::fs::read_to_string(dir.join("summary.json")).unwrap();

    // A fresh run into the finished directory is refused; nothing changes.
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not empty") && stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.join("summary.json")).unwrap(), finished);

    // Symlinks planted for the summary, a result file and the lock: `--force` starts over and
    // replaces them; the files they point to are untouched.
    let victims = temp("victims");
    std::fs::create_dir_all(&victims).unwrap();
    for name in ["summary.json", "curve.csv", "lock"] {
        let victim = victims.join(name);
        std::fs::write(&victim, "precious").unwrap();
        std::fs::remove_file(dir.join(name)).unwrap();
        std::os::unix::fs::symlink(&victim, dir.join(name)).unwrap();
    }
    ok(&run(&["--force"]));
    for name in ["summary.json", "curve.csv", "lock"] {
        assert_eq!(
            std::fs::read_to_string(victims.join(name)).unwrap(),
            "precious",
            "{name} written through"
        );
        let meta = std::fs::symlink_metadata(dir.join(name)).unwrap();
        assert!(meta.file_type().is_file(), "{name} is a regular file again");
    }
    assert_eq!(summary(&dir)["test"], serde_json::from_str::<Value>(&finished).unwrap()["test"]);
    assert_eq!(seconds_are_segments(&dir), 1);
    // No temporary file is left behind.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!names.iter().any(|n| n.contains(".tmp")), "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&victims);
}

#[test]
fn a_team_shares_its_networks_without_diverging() {
    // Seed 3 of composite RL on FLOCKING-CA 2-D drove the shared networks to NaN within
    // 12,000 updates while every agent's update took the whole α (docs/rl.md): each of a team's
    // agents now takes α / agents, and a diverged run stops with an error instead of scoring.
    let out = temp("team-diverge");
    let o = fzb([
        "learn",
        "examples/flocking_ca.fzb",
        "--behavior",
        "flocking_ca",
        "--level",
        "full",
        "--task",
        "flocking-ca-2d",
        "--updates",
        "12000",
        "--every",
        "6000",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    let nets = std::fs::read_to_string(out.join("best-networks.json")).unwrap();
    assert!(!nets.contains("null"), "the best networks hold non-finite weights");
    let _ = std::fs::remove_dir_all(&out);
}
