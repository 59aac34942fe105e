//! `fzb report RUN_DIR...`: compares finished `fzb learn` runs — a Markdown table per method and
//! level (best-of-run test reward, updates to a first effective policy, stability) and, with
//! `--svg`, their mean validation curves on a log axis.

use std::path::Path;
use std::process::ExitCode;

use fzb::rl::report::{self, EFFECTIVE, Record};
use fzb::rl::{Method, Point};

use super::diagnostics::fail;
use super::run_dir::{RunSummary, read_run_file};

/// The output of `fzb report` and `fzb experiment report`.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ReportFormat {
    /// Markdown tables.
    Md,
    /// One JSON document.
    Json,
}

#[derive(clap::Args)]
pub struct ReportArgs {
    /// Run directories written by `fzb learn` (each with summary.json and curve.csv).
    #[arg(required = true)]
    dirs: Vec<String>,
    /// How the comparison is printed: Markdown tables, or JSON (one object per group).
    #[arg(long, value_enum, default_value_t = ReportFormat::Md)]
    format: ReportFormat,
    /// Validation reward from which a policy counts as effective.
    #[arg(long, default_value_t = EFFECTIVE)]
    threshold: f64,
    /// Write the mean validation curves here as SVG.
    #[arg(long)]
    svg: Option<String>,
    /// The chart's title.
    #[arg(long, default_value = "learning curves")]
    title: String,
    /// A dashed reference line on the chart, `LABEL=VALUE` (e.g. a hand-written hierarchy's score).
    #[arg(long)]
    reference: Option<String>,
}

pub fn run(args: &ReportArgs) -> ExitCode {
    match report(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

fn record(dir: &str) -> Result<Record, String> {
    let d = Path::new(dir);
    let summary = RunSummary::read(d)?;
    let method = summary.learn(d)?.method;
    let group = match method {
        Method::Composite => format!("{} {}", method.as_str(), summary.level),
        _ => method.as_str().to_string(),
    };
    let mut curve = Vec::new();
    for (n, line) in read_run_file(d, "curve.csv")?.lines().enumerate().skip(1) {
        let bad = || format!("`{dir}/curve.csv` line {}: expected updates,episodes,train,validation", n + 1);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 4 {
            return Err(bad());
        }
        curve.push(Point {
            updates: f[0].parse().map_err(|_| bad())?,
            episodes: f[1].parse().map_err(|_| bad())?,
            train: f[2].parse().map_err(|_| bad())?,
            validation: f[3].parse().map_err(|_| bad())?,
        });
    }
    Ok(Record {
        group,
        fold: summary.fold as u64,
        seed: summary.seed,
        validation: summary.validation,
        test: summary.test,
        seconds: summary.seconds,
        curve,
    })
}

fn report(args: &ReportArgs) -> Result<(), String> {
    let mut runs = Vec::new();
    let mut errors = Vec::new();
    for d in &args.dirs {
        match record(d) {
            Ok(r) => runs.push(r),
            Err(e) => errors.push(e),
        }
    }
    for e in &errors {
        eprintln!("warning: skipped: {e}");
    }
    if runs.is_empty() {
        return Err("no finished runs to report".into());
    }
    let stats = report::stats(&runs, args.threshold);
    if args.format == ReportFormat::Json {
        let groups: Vec<serde_json::Value> = stats
            .iter()
            .map(|s| {
                serde_json::json!({
                    "group": s.group,
                    "runs": s.runs,
                    "test": {"mean": s.test.0, "sd": s.test.1},
                    "validation": {"mean": s.validation.0, "sd": s.validation.1},
                    "effective_runs": s.effective_runs,
                    "effective_median_updates": s.effective_median,
                    "stays_effective": s.stays_effective,
                    "last_validation": s.last,
                    "seconds": s.seconds,
                    "updates": s.updates,
                })
            })
            .collect();
        println!("{:#}", serde_json::json!({"threshold": args.threshold, "groups": groups}));
    } else {
        print!("{}", report::markdown(&stats, args.threshold));
        if runs.iter().any(|r| r.group != runs[0].group) {
            print!("\n{}", report::comparisons(&runs));
        }
    }
    if let Some(path) = &args.svg {
        let reference = match &args.reference {
            Some(r) => {
                let (label, v) = r.rsplit_once('=').ok_or("--reference takes LABEL=VALUE")?;
                Some((label, v.parse::<f64>().map_err(|_| format!("--reference: `{v}` is not a number"))?))
            }
            None => None,
        };
        std::fs::write(path, report::chart(&runs, &args.title, reference))
            .map_err(|e| format!("cannot write `{path}`: {e}"))?;
        eprintln!("wrote {path}");
    }
    Ok(())
}
