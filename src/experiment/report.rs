//! An experiment's finished runs compared in the seed's layout (appendix C): per condition the
//! mean ± sd best-of-run test reward beside the seed's; per comparison the fold-paired Student's
//! t-test with the Bonferroni adjustment, the direction of the effect and the randomized two-way
//! ANOVA of the learning curves, each beside the seed's verdict; the learning curves' mean and
//! 95 % band as CSV and SVG (log x axis for RL); each run's best-of-run test reward as a dot
//! by condition, beside the baselines' lines ([`test_chart`]).
//!
//! **Pairing.** The t-test pairs folds: each condition's runs of a fold are averaged first, since
//! runs of one fold share their test environments (docs/learning.md).
//!
//! **Curves for the ANOVA.** When every curve of a comparison has the same snapshots (at most
//! [`ANOVA_POINTS`]) they are used as they are. Otherwise each curve is read at [`ANOVA_POINTS`]
//! points spaced evenly on a log scale (linear for GE) from the latest first snapshot to the
//! latest last one, taking at each point the curve's latest snapshot at or before it: a run that
//! stopped earlier keeps its last policy.
//!
//! **Weights.** For GE at a level, what each best-of-run ruleset weights (`sim::usage`): every
//! child of the evolved composite with its mean DOA over the run's test decisions and the share
//! of them in which it ran (not below its threshold), measured by the caller and carried in
//! [`Record::weights`]. A child "gets weight" in a run when it ran in at least [`WEIGHT_FLOOR`]
//! of the decisions — the seed's "non-zero weight" in its reading of its FLOCKING rulesets
//! (§7.3.2).

use std::collections::BTreeMap;

use serde::Serialize;

use super::seed::{self, SeedP};
use super::{Spec, slug};
use crate::chart::strip::{Reference, Row, Strip};
use crate::chart::{Chart, PALETTE, Series};
use crate::sim::baseline;
use crate::stats::{Anova, bonferroni, mean_sd, median, paired_t, paired_t_test, randomized_two_way};

/// The most snapshots an ANOVA reads per curve.
pub const ANOVA_POINTS: usize = 50;

/// The share of decisions a child must run in for a run to count as weighting it (module doc).
pub const WEIGHT_FLOOR: f64 = 0.01;

/// One finished run.
#[derive(Clone, Debug)]
pub struct Record {
    /// Index into the spec's conditions.
    pub condition: usize,
    pub fold: usize,
    pub seed: u64,
    pub validation: f64,
    pub test: f64,
    pub seconds: f64,
    /// CPU seconds of the run, from `complete.json` (absent in older markers).
    pub cpu_seconds: Option<f64>,
    /// Whether they are the last process's only (a run resumed before fzb summed them over the
    /// processes that worked on it): the run cost more.
    pub cpu_last_process_only: bool,
    /// (updates or generation, validation reward), in x order.
    pub curve: Vec<(f64, f64)>,
    /// GE: the best-of-run ruleset (the evolved composite's rules, as the run's summary holds them).
    pub rules: Option<String>,
    /// GE at a level: each child of the evolved composite under the best-of-run ruleset on the
    /// test environments (module doc).
    pub weights: Option<Vec<ChildUse>>,
    /// RL: the test reward of the run's last snapshot (its summary's `last_test`; absent in
    /// summaries from before fzb recorded it).
    pub last_test: Option<f64>,
}

/// A row of reference scores that learned nothing (the hand-written hierarchy, standing still, a
/// random or the best constant root DOA policy): mean ± sd over folds of its test reward.
#[derive(Clone, Debug, Serialize)]
pub struct Baseline {
    /// The row's label: the kind's name, then the file or task it is of where the spec has
    /// several (`best constant on training, ca_gs_ra.fzb on ca-gs-ra-2d`).
    pub name: String,
    pub kind: BaselineKind,
    /// The file or task the row is of (empty where the spec has one).
    pub of: String,
    pub test: (f64, f64),
}

/// What a baseline row measures; the picture colours its line by this.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaselineKind {
    HandWritten,
    StandingStill,
    Random,
    /// The best constant root DOA assignment on a fold's training environments (as a learner
    /// would pick it), scored on its test environments.
    BestConstantOnTraining,
    /// The best constant picked on the test environments themselves: an upper bound for
    /// constant policies.
    BestConstantOnTest,
}

impl BaselineKind {
    /// The report's kind of a row of `sim::baseline::baselines` on a fold's test environments
    /// (its best constant was picked on them: the upper bound); `None` for a row of one given
    /// constant, which the report does not show.
    pub fn of_test_row(kind: baseline::Kind) -> Option<BaselineKind> {
        match kind {
            baseline::Kind::HandWritten => Some(BaselineKind::HandWritten),
            baseline::Kind::StandingStill => Some(BaselineKind::StandingStill),
            baseline::Kind::Random => Some(BaselineKind::Random),
            baseline::Kind::BestConstant => Some(BaselineKind::BestConstantOnTest),
            baseline::Kind::Constant => None,
        }
    }

    /// The row's name, as the report's tables show it.
    pub fn name(self) -> &'static str {
        match self {
            BaselineKind::HandWritten => baseline::Kind::HandWritten.name(),
            BaselineKind::StandingStill => baseline::Kind::StandingStill.name(),
            BaselineKind::Random => baseline::Kind::Random.name(),
            BaselineKind::BestConstantOnTraining => "best constant on training",
            BaselineKind::BestConstantOnTest => "best constant on test (upper bound)",
        }
    }

    /// The colour of its line (the Okabe-Ito palette, colour-blind friendly).
    fn color(self) -> &'static str {
        match self {
            BaselineKind::HandWritten => "#000000",
            BaselineKind::BestConstantOnTraining => "#d55e00",
            BaselineKind::BestConstantOnTest => "#e69f00",
            BaselineKind::Random => "#cc79a7",
            BaselineKind::StandingStill => "#999999",
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct ConditionRow {
    pub name: String,
    pub runs: usize,
    pub test: (f64, f64),
    pub validation: (f64, f64),
    /// The seed's mean ± sd for this condition, from the spec's t-test table.
    pub seed_test: Option<(f64, f64)>,
    /// Runs whose curve reached the spec's `effective` reward, and the median x of the first
    /// snapshot that did.
    pub effective_runs: usize,
    pub effective_median: Option<f64>,
    /// Whether runs stay there (seed §7.4.4's "converge"): of the snapshots after a run's first
    /// at the `effective` reward, the share still at it; the mean over the runs that have such
    /// snapshots.
    pub stays_effective: Option<f64>,
    pub seconds_per_run: f64,
    /// Mean ± sd of the last snapshot's test reward, where every run of the condition records it.
    pub last_test: Option<(f64, f64)>,
    /// The paired t-test's p of the last snapshots against the best of run (fold means,
    /// Bonferroni-adjusted by the number of conditions tested so).
    pub last_test_p: Option<f64>,
}

/// One child of an evolved composite in one run: its mean DOA and the share of decisions it ran.
#[derive(Clone, Debug)]
pub struct ChildUse {
    pub child: String,
    pub doa: f64,
    pub ran: f64,
}

/// What one condition's best-of-run rulesets weight (module doc).
#[derive(Clone, Debug, Serialize)]
pub struct WeightRow {
    pub condition: String,
    pub runs: usize,
    pub children: Vec<ChildWeight>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ChildWeight {
    pub child: String,
    /// Mean ± sd over runs of the child's mean DOA.
    pub doa: (f64, f64),
    /// Mean ± sd over runs of the share of decisions it ran in.
    pub ran: (f64, f64),
    /// Runs in which it ran in at least [`WEIGHT_FLOOR`] of the decisions.
    pub weighted_in: usize,
}

#[derive(Clone, Debug, Serialize)]
pub struct AnovaRow {
    pub f: [f64; 3],
    pub p: [f64; 3],
    pub significant: [bool; 3],
    pub points: usize,
    pub permutations: usize,
    pub seed: u64,
}

#[derive(Clone, Debug, Serialize)]
pub struct ComparisonRow {
    pub a: String,
    pub b: String,
    /// Folds both ran, and the two conditions' fold means' mean ± sd.
    pub folds: usize,
    pub a_test: (f64, f64),
    pub b_test: (f64, f64),
    pub t: Option<f64>,
    pub p: Option<f64>,
    /// p × comparisons, capped at 1.
    pub p_adjusted: Option<f64>,
    /// `a > b`, `a < b` (significant at 5 % after adjustment) or `none`.
    pub direction: String,
    pub seed_p: Option<String>,
    pub seed_direction: Option<String>,
    pub anova: Result<AnovaRow, String>,
    /// The seed's significant effects (A, B, interaction), from the spec's ANOVA table.
    pub seed_anova: Option<[bool; 3]>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub experiment: String,
    pub title: String,
    pub tables: Vec<String>,
    pub x: String,
    pub effective: f64,
    pub conditions: Vec<ConditionRow>,
    pub comparisons: Vec<ComparisonRow>,
    pub baselines: Vec<Baseline>,
    pub weights: Vec<WeightRow>,
    pub cost: Cost,
}

/// What the finished runs cost.
#[derive(Clone, Debug, Serialize)]
pub struct Cost {
    /// Wall-clock seconds of the runs, summed.
    pub run_seconds: f64,
    /// CPU seconds of the runs that recorded them, summed, and how many did; how many of those
    /// recorded their last process's only (the sum is then a lower bound).
    pub cpu_seconds: f64,
    pub cpu_runs: usize,
    pub cpu_last_process_only: usize,
    pub runs: usize,
}

impl Cost {
    pub fn of(records: &[Record]) -> Cost {
        Cost {
            run_seconds: records.iter().map(|r| r.seconds).sum(),
            cpu_seconds: records.iter().filter_map(|r| r.cpu_seconds).sum(),
            cpu_runs: records.iter().filter(|r| r.cpu_seconds.is_some()).count(),
            cpu_last_process_only: records
                .iter()
                .filter(|r| r.cpu_seconds.is_some() && r.cpu_last_process_only)
                .count(),
            runs: records.len(),
        }
    }

    /// The report's cost line (empty without runs).
    pub fn markdown(&self) -> String {
        if self.runs == 0 {
            return String::new();
        }
        let (at_least, partial) = match self.cpu_last_process_only {
            0 => ("", String::new()),
            n => (
                "at least ",
                format!(
                    "; {n} of them {} resumed before fzb summed CPU time over a run's processes and {} last process only",
                    if n == 1 { "was" } else { "were" },
                    if n == 1 { "counts its" } else { "count their" }
                ),
            ),
        };
        format!(
            "\nCost: {at_least}{:.2} CPU-hours over {} of {} runs (CPU time from each run's `complete.json`{partial}), {:.2} wall-clock hours summed over all runs.\n",
            self.cpu_seconds / 3600.0,
            self.cpu_runs,
            self.runs,
            self.run_seconds / 3600.0
        )
    }
}

fn seed_table<'a>(spec: &Spec, kind: &str) -> Option<&'a seed::Table> {
    spec.tables.iter().filter_map(|t| seed::table(t)).find(|t| t.kind == kind)
}

/// Each fold's mean test reward of condition `k`.
fn fold_means(records: &[Record], k: usize) -> BTreeMap<usize, f64> {
    fold_means_of(records, k, |r| Some(r.test)).unwrap_or_default()
}

/// Each fold's mean of `value` over condition `k`'s runs; `None` if a run has no value.
fn fold_means_of(
    records: &[Record],
    k: usize,
    value: impl Fn(&Record) -> Option<f64>,
) -> Option<BTreeMap<usize, f64>> {
    let mut f: BTreeMap<usize, (f64, usize)> = BTreeMap::new();
    for r in records.iter().filter(|r| r.condition == k) {
        let e = f.entry(r.fold).or_insert((0.0, 0));
        e.0 += value(r)?;
        e.1 += 1;
    }
    Some(f.into_iter().map(|(k, (s, n))| (k, s / n as f64)).collect())
}

/// The paired t-test (by fold, as the comparisons) of condition `k`'s last snapshots against
/// its best of run on test, unadjusted; `None` unless every run records its last snapshot.
fn last_against_best(records: &[Record], k: usize) -> Option<f64> {
    let last = fold_means_of(records, k, |r| r.last_test)?;
    let best = fold_means(records, k);
    paired_t(&last.into_values().collect::<Vec<_>>(), &best.into_values().collect::<Vec<_>>())
}

/// The value of `curve` at `x`: its latest point at or before `x` (the first if none is).
fn at(curve: &[(f64, f64)], x: f64) -> f64 {
    let i = curve.partition_point(|p| p.0 <= x);
    curve[i.saturating_sub(1)].1
}

/// The curves of two conditions on one grid (module doc), or why not.
pub fn anova_curves(records: &[Record], a: usize, b: usize, log: bool) -> Result<Vec<Vec<Vec<f64>>>, String> {
    let curves: Vec<Vec<&Record>> = [a, b]
        .iter()
        .map(|&k| records.iter().filter(|r| r.condition == k && !r.curve.is_empty()).collect())
        .collect();
    if curves.iter().any(Vec::is_empty) {
        return Err("no curves".into());
    }
    let all: Vec<&Record> = curves.iter().flatten().copied().collect();
    let xs: Vec<f64> = all[0].curve.iter().map(|p| p.0).collect();
    let same =
        all.iter().all(|r| r.curve.len() == xs.len() && r.curve.iter().zip(&xs).all(|(p, x)| p.0 == *x));
    let grid: Vec<f64> = if same && xs.len() <= ANOVA_POINTS {
        xs
    } else {
        let lo = all.iter().map(|r| r.curve[0].0).fold(f64::MIN, f64::max);
        let hi = all.iter().map(|r| r.curve[r.curve.len() - 1].0).fold(f64::MIN, f64::max);
        let n = ANOVA_POINTS;
        let log = log && lo > 0.0;
        let f = |x: f64| if log { x.log10() } else { x };
        let g = |x: f64| if log { 10f64.powf(x) } else { x };
        let mut v: Vec<f64> =
            (0..n).map(|i| g(f(lo) + (f(hi) - f(lo)) * i as f64 / (n - 1) as f64)).collect();
        v.dedup();
        v
    };
    Ok(curves
        .iter()
        .map(|rs| rs.iter().map(|r| grid.iter().map(|&x| at(&r.curve, x)).collect()).collect())
        .collect())
}

fn direction(a: &str, b: &str, ma: f64, mb: f64, significant: Option<bool>) -> String {
    match significant {
        Some(true) if ma > mb => format!("{a} > {b}"),
        Some(true) if ma < mb => format!("{a} < {b}"),
        Some(_) => "none".into(),
        None => "—".into(),
    }
}

/// The report of `records` (runs of `spec`), with ANOVAs from `spec.permutations` permutations
/// seeded by `anova_seed`.
pub fn build(spec: &Spec, records: &[Record], baselines: Vec<Baseline>, anova_seed: u64) -> Report {
    let t_table = seed_table(spec, "t-test");
    let a_table = seed_table(spec, "anova");
    let mut conditions: Vec<ConditionRow> = spec
        .conditions
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let rs: Vec<&Record> = records.iter().filter(|r| r.condition == k).collect();
            let col = |f: fn(&Record) -> f64| rs.iter().map(|r| f(r)).collect::<Vec<_>>();
            let reached: Vec<(f64, Option<f64>)> =
                rs.iter().filter_map(|r| reaching_effective(&r.curve, spec.effective)).collect();
            let mut firsts: Vec<f64> = reached.iter().map(|r| r.0).collect();
            let stays: Vec<f64> = reached.iter().filter_map(|r| r.1).collect();
            ConditionRow {
                name: c.name.clone(),
                runs: rs.len(),
                test: mean_sd(&col(|r| r.test)),
                validation: mean_sd(&col(|r| r.validation)),
                seed_test: t_table.and_then(|t| t.mean(&c.seed_label)),
                effective_runs: firsts.len(),
                effective_median: median(&mut firsts),
                stays_effective: (!stays.is_empty()).then(|| mean_sd(&stays).0),
                seconds_per_run: mean_sd(&col(|r| r.seconds)).0,
                last_test: rs
                    .iter()
                    .map(|r| r.last_test)
                    .collect::<Option<Vec<f64>>>()
                    .filter(|v| !v.is_empty())
                    .map(|v| mean_sd(&v)),
                last_test_p: last_against_best(records, k),
            }
        })
        .collect();
    let tested = conditions.iter().filter(|c| c.last_test_p.is_some()).count();
    for c in &mut conditions {
        c.last_test_p = c.last_test_p.map(|p| bonferroni(p, tested));
    }
    let m = spec.comparisons.len();
    let comparisons = spec
        .comparisons
        .iter()
        .enumerate()
        .map(|(i, &(a, b))| {
            let (ca, cb) = (&spec.conditions[a], &spec.conditions[b]);
            let (fa, fb) = (fold_means(records, a), fold_means(records, b));
            let (xa, xb): (Vec<f64>, Vec<f64>) =
                fa.iter().filter_map(|(k, x)| fb.get(k).map(|y| (*x, *y))).unzip();
            let test = paired_t_test(&xa, &xb);
            let p_adjusted = test.map(|t| bonferroni(t.p, m));
            let (ma, mb) = (mean_sd(&xa), mean_sd(&xb));
            let seed_p = t_table.and_then(|t| t.p(&ca.seed_label, &cb.seed_label));
            let seed_means = t_table.and_then(|t| Some((t.mean(&ca.seed_label)?, t.mean(&cb.seed_label)?)));
            let anova = anova_curves(records, a, b, spec.learns()).and_then(|g| {
                randomized_two_way(&g, spec.permutations, anova_seed.wrapping_add(i as u64)).map(
                    |r: Anova| {
                        let effects = [r.a, r.b, r.interaction];
                        AnovaRow {
                            f: effects.map(|e| e.f),
                            p: effects.map(|e| e.p),
                            significant: effects.map(|e| e.p <= 0.05),
                            points: g[0][0].len(),
                            permutations: r.permutations,
                            seed: r.seed,
                        }
                    },
                )
            });
            ComparisonRow {
                a: ca.name.clone(),
                b: cb.name.clone(),
                folds: xa.len(),
                a_test: ma,
                b_test: mb,
                t: test.map(|t| t.t),
                p: test.map(|t| t.p),
                p_adjusted,
                direction: direction(&ca.name, &cb.name, ma.0, mb.0, p_adjusted.map(|p| p <= 0.05)),
                seed_p: seed_p.map(SeedP::text),
                seed_direction: seed_p
                    .zip(seed_means)
                    .map(|(p, ((sa, _), (sb, _)))| direction(&ca.name, &cb.name, sa, sb, p.significant())),
                anova,
                seed_anova: a_table.and_then(|t| t.anova(&ca.seed_label, &cb.seed_label)),
            }
        })
        .collect();
    let weights = spec
        .conditions
        .iter()
        .enumerate()
        .filter_map(|(k, c)| {
            let all: Vec<&Vec<ChildUse>> =
                records.iter().filter(|r| r.condition == k).filter_map(|r| r.weights.as_ref()).collect();
            let first = *all.first()?;
            // A condition's runs share one hierarchy, so one list of children; a run whose list
            // differs (its file changed between runs) is left out rather than mismatched.
            let same_children =
                |w: &[ChildUse]| w.iter().map(|u| &u.child).eq(first.iter().map(|u| &u.child));
            let rs: Vec<&Vec<ChildUse>> = all.into_iter().filter(|w| same_children(w)).collect();
            let children = first
                .iter()
                .enumerate()
                .map(|(i, u)| {
                    let of = |f: fn(&ChildUse) -> f64| rs.iter().map(|w| f(&w[i])).collect();
                    let (doas, ran): (Vec<f64>, Vec<f64>) = (of(|u| u.doa), of(|u| u.ran));
                    ChildWeight {
                        child: u.child.clone(),
                        doa: mean_sd(&doas),
                        ran: mean_sd(&ran),
                        weighted_in: ran.iter().filter(|&&x| x >= WEIGHT_FLOOR).count(),
                    }
                })
                .collect();
            Some(WeightRow { condition: c.name.clone(), runs: rs.len(), children })
        })
        .collect();
    Report {
        experiment: spec.name.clone(),
        title: spec.title.clone(),
        tables: spec.tables.clone(),
        x: if spec.learns() { "Q-value updates".into() } else { "generations".into() },
        effective: spec.effective,
        conditions,
        comparisons,
        baselines,
        weights,
        cost: Cost::of(records),
    }
}

/// Where `curve` first gets to `effective` or above (its x), and of the snapshots after that the
/// share still there (`None` when that was its last snapshot); `None` when it never gets there.
fn reaching_effective(curve: &[(f64, f64)], effective: f64) -> Option<(f64, Option<f64>)> {
    let first = curve.iter().position(|p| p.1 >= effective)?;
    let later = &curve[first + 1..];
    let stays = (!later.is_empty())
        .then(|| later.iter().filter(|p| p.1 >= effective).count() as f64 / later.len() as f64);
    Some((curve[first].0, stays))
}

fn pm((m, sd): (f64, f64)) -> String {
    if m.is_nan() { "—".into() } else { format!("{m:.1} ± {sd:.1}") }
}

fn opt<T>(v: Option<T>, f: impl Fn(T) -> String) -> String {
    v.map_or("—".into(), f)
}

fn marks(m: [bool; 3]) -> String {
    m.iter().map(|&x| if x { "X" } else { "·" }).collect::<Vec<_>>().join(" ")
}

/// The report as Markdown: conditions, t-tests, ANOVAs.
pub fn markdown(r: &Report) -> String {
    let t_id = r.tables.iter().find(|t| seed::table(t).is_some_and(|t| t.kind == "t-test"));
    let a_id = r.tables.iter().find(|t| seed::table(t).is_some_and(|t| t.kind == "anova"));
    let seed_col = |id: Option<&String>| id.map_or("seed".to_string(), |t| format!("seed (table {t})"));
    let mut s = format!("## {}\n\n", r.title);
    // The last snapshot's test reward, beside the best of run's, where runs record it.
    let last = r.conditions.iter().any(|c| c.last_test.is_some());
    let (last_head, last_rule) =
        if last { (" last snapshot's test (p against best of run) |", " --- |") } else { ("", "") };
    s.push_str(&format!(
        "| condition | runs | best-of-run test (mean ± sd) | {} | its validation |{last_head} first validation ≥ {} (median {}) | seconds per run |\n| --- | --- | --- | --- | --- |{last_rule} --- | --- |\n",
        seed_col(t_id),
        r.effective,
        r.x
    ));
    for c in &r.conditions {
        let stays =
            c.stays_effective.map_or(String::new(), |f| format!("; then {:.0} % of snapshots", 100.0 * f));
        let first = match c.effective_median {
            Some(x) => format!("{x} ({}/{} runs{stays})", c.effective_runs, c.runs),
            None if c.runs == 0 => "—".into(),
            None => format!("never (0/{} runs)", c.runs),
        };
        let last_cell = match (last, c.last_test, c.last_test_p) {
            (false, ..) => String::new(),
            (true, Some(t), Some(p)) => format!(" {} (p {p:.2}) |", pm(t)),
            (true, t, _) => format!(" {} |", opt(t, pm)),
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |{last_cell} {first} | {} |\n",
            c.name,
            c.runs,
            pm(c.test),
            opt(c.seed_test, pm),
            pm(c.validation),
            if c.seconds_per_run.is_nan() { "—".into() } else { format!("{:.1}", c.seconds_per_run) }
        ));
    }
    for b in &r.baselines {
        let last_cell = if last { " — |" } else { "" };
        s.push_str(&format!("| {} (baseline) | — | {} | — | — |{last_cell} — | — |\n", b.name, pm(b.test)));
    }
    if r.conditions.iter().any(|c| c.stays_effective.is_some()) {
        s.push_str(&format!(
            "\nFirst validation ≥ {}: the median {} of each run's first snapshot there, the runs that got there, and the share of their later snapshots still there (mean over runs).\n",
            r.effective, r.x
        ));
    }
    let tested = r.conditions.iter().filter(|c| c.last_test_p.is_some()).count();
    if tested > 0 {
        s.push_str(&format!(
            "\nThe last snapshot's p: a paired t-test of its fold means against the best of run's, Bonferroni × {tested} (the conditions tested).\n"
        ));
    }
    s.push_str(&format!(
        "\nPaired t-tests of the fold means (Bonferroni × {}):\n\n| A | A (fold means) | B | B (fold means) | folds | p (fzb) | {} p | effect (fzb) | effect (seed) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        r.comparisons.len(),
        seed_col(t_id)
    ));
    for c in &r.comparisons {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            c.a,
            pm(c.a_test),
            c.b,
            pm(c.b_test),
            c.folds,
            opt(c.p_adjusted, |p| format!("{p:.2}")),
            c.seed_p.clone().unwrap_or_else(|| "—".into()),
            c.direction,
            c.seed_direction.clone().unwrap_or_else(|| "—".into())
        ));
    }
    s.push_str(&format!(
        "\nRandomized two-way ANOVA of the validation curves (A = condition, B = {}; X = p ≤ 0.05):\n\n| A | B | F A (p) | F B (p) | F A×B (p) | fzb A B A×B | {} A B A×B |\n| --- | --- | --- | --- | --- | --- | --- |\n",
        r.x,
        seed_col(a_id)
    ));
    for c in &r.comparisons {
        let (cells, mask) = match &c.anova {
            Ok(a) => (
                (0..3).map(|i| format!("{:.2} ({:.4})", a.f[i], a.p[i])).collect::<Vec<_>>().join(" | "),
                marks(a.significant),
            ),
            Err(e) => (format!("— ({e}) | — | —"), "—".into()),
        };
        s.push_str(&format!("| {} | {} | {cells} | {mask} | {} |\n", c.a, c.b, opt(c.seed_anova, marks)));
    }
    if let Some(a) = r.comparisons.iter().find_map(|c| c.anova.as_ref().ok()) {
        s.push_str(&format!(
            "\nANOVA p values from {} permutations (seed {}, +1 per comparison), curves read at up to {} snapshots.\n",
            a.permutations, a.seed, ANOVA_POINTS
        ));
    }
    s.push_str(&weights_markdown(&r.weights));
    s.push_str(&r.cost.markdown());
    s
}

/// The weights tables: one per set of children (conditions of one hierarchy share a table).
fn weights_markdown(rows: &[WeightRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "\nWhat the best-of-run rulesets weight, on each run's test environments: each child's mean DOA over every decision (mean ± sd over runs) · the share of decisions it ran in (not below its threshold; mean over runs) · the runs in which it ran in at least {} % of them:\n",
        100.0 * WEIGHT_FLOOR
    );
    let mut groups: Vec<(Vec<&str>, Vec<&WeightRow>)> = Vec::new();
    for row in rows {
        let names: Vec<&str> = row.children.iter().map(|c| c.child.as_str()).collect();
        match groups.iter_mut().find(|(n, _)| *n == names) {
            Some((_, g)) => g.push(row),
            None => groups.push((names, vec![row])),
        }
    }
    for (names, group) in groups {
        s.push_str(&format!(
            "\n| condition | runs | {} |\n| --- | --- |{}\n",
            names.join(" | "),
            " --- |".repeat(names.len())
        ));
        for row in group {
            let cells: Vec<String> = row
                .children
                .iter()
                .map(|c| {
                    format!(
                        "{:.2} ± {:.2} · {:.0} % · {}/{}",
                        c.doa.0,
                        c.doa.1,
                        100.0 * c.ran.0,
                        c.weighted_in,
                        row.runs
                    )
                })
                .collect();
            s.push_str(&format!("| {} | {} | {} |\n", row.condition, row.runs, cells.join(" | ")));
        }
    }
    s
}

/// A point of a mean curve: x, the runs' mean, its 95 % band and the number of runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandPoint {
    pub x: f64,
    pub mean: f64,
    pub low: f64,
    pub high: f64,
    pub runs: usize,
}

/// Each condition's mean curve and its 95 % band (mean ± t₀.₉₇₅ × sd / √n, normal 1.96 from 30
/// runs) at the snapshots every run of the condition saved.
pub fn bands(spec: &Spec, records: &[Record]) -> Vec<(String, Vec<BandPoint>)> {
    spec.conditions
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let rs: Vec<&Record> = records.iter().filter(|r| r.condition == k).collect();
            let mut at: BTreeMap<u64, (f64, Vec<f64>)> = BTreeMap::new();
            for r in &rs {
                for p in &r.curve {
                    at.entry(p.0.to_bits()).or_insert((p.0, Vec::new())).1.push(p.1);
                }
            }
            let mut points: Vec<BandPoint> = at
                .into_values()
                .filter(|(_, ys)| ys.len() == rs.len())
                .map(|(x, ys)| {
                    let (m, sd) = mean_sd(&ys);
                    let h = t975(ys.len()) * sd / (ys.len() as f64).sqrt();
                    BandPoint { x, mean: m, low: m - h, high: m + h, runs: ys.len() }
                })
                .collect();
            points.sort_by(|a, b| a.x.total_cmp(&b.x));
            (c.name.clone(), points)
        })
        .collect()
}

/// Student's t quantile 0.975 for n values (n − 1 degrees of freedom).
fn t975(n: usize) -> f64 {
    const T: [f64; 29] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045,
    ];
    match n {
        0 | 1 => f64::NAN,
        n if n - 1 <= T.len() => T[n - 2],
        _ => 1.96,
    }
}

/// The bands as CSV: `condition,x,mean,low,high,runs`.
pub fn curves_csv(spec: &Spec, records: &[Record]) -> String {
    let mut s = String::from("condition,x,mean,low,high,runs\n");
    for (name, points) in bands(spec, records) {
        for p in points {
            s.push_str(&format!("{},{},{},{},{},{}\n", slug(&name), p.x, p.mean, p.low, p.high, p.runs));
        }
    }
    s
}

/// The mean curves with their 95 % bands (dashed, same colour) as SVG.
pub fn chart(spec: &Spec, records: &[Record]) -> String {
    let mut series = Vec::new();
    for (k, (name, points)) in bands(spec, records).into_iter().enumerate() {
        if points.is_empty() {
            continue;
        }
        let color = PALETTE[k % PALETTE.len()];
        let n = points.iter().map(|p| p.runs).min().unwrap_or(0);
        series.push(Series::new(
            format!("{name} ({n} runs)"),
            color,
            points.iter().map(|p| (p.x, p.mean)).collect(),
        ));
        for (label, f) in [("95 % band", (|p: &BandPoint| p.low) as fn(&BandPoint) -> f64), ("", |p| p.high)]
        {
            if n >= 2 {
                let mut s = Series::new(label, color, points.iter().map(|p| (p.x, f(p))).collect());
                s.dashed = true;
                series.push(s);
            }
        }
    }
    Chart {
        title: spec.title.clone(),
        x_label: if spec.learns() { "Q-value updates (log scale)".into() } else { "generation".into() },
        y_label: "mean validation reward".into(),
        log_x: spec.learns(),
        series,
    }
    .svg()
}

/// Every run's best-of-run test reward, a row per condition (spec order), beside the baselines
/// (their mean over folds) as dashed lines: a learned result that a baseline matches shows as one.
/// Baselines are named as in the report's rows, without the file's `.fzb`; colour by kind,
/// dash pattern by the file (or task) a row is of.
pub fn test_chart(spec: &Spec, records: &[Record], baselines: &[Baseline]) -> String {
    let rows = spec
        .conditions
        .iter()
        .enumerate()
        .map(|(k, c)| Row {
            name: c.name.clone(),
            values: records.iter().filter(|r| r.condition == k).map(|r| r.test).collect(),
        })
        .collect();
    // A colour per kind of baseline, a dash pattern per file (or task) it is of.
    let mut groups: Vec<&str> = Vec::new();
    let references = baselines
        .iter()
        .map(|b| {
            let g = groups.iter().position(|x| *x == b.of).unwrap_or_else(|| {
                groups.push(&b.of);
                groups.len() - 1
            });
            let dash = ["6 4", "2 3", "10 3 2 3", "12 4", "1 2"][g % 5];
            Reference {
                name: b.name.replace(".fzb", ""),
                value: b.test.0,
                color: b.kind.color().into(),
                dash: dash.into(),
            }
        })
        .collect();
    Strip {
        title: spec.title.clone(),
        x_label: "best-of-run test reward (each dot a run)".into(),
        rows,
        references,
    }
    .svg()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(fold: usize, seed: u64, test: f64, last: Option<f64>) -> Record {
        Record {
            condition: 0,
            fold,
            seed,
            validation: 0.0,
            test,
            seconds: 1.0,
            cpu_seconds: None,
            cpu_last_process_only: false,
            curve: Vec::new(),
            rules: None,
            weights: None,
            last_test: last,
        }
    }

    #[test]
    fn the_last_snapshot_is_tested_against_the_best_of_run_by_fold() {
        // Fold means: best 1, 2, 3; last 2, 4, 3 (fold 1's two runs average 4). Differences
        // 1, 2, 0: mean 1, sd 1, t = √3 with 2 degrees of freedom, two-sided p = 1 − t/√(t² + 2).
        let rs = [
            run(0, 1, 1.0, Some(2.0)),
            run(1, 1, 1.0, Some(3.0)),
            run(1, 2, 3.0, Some(5.0)),
            run(2, 1, 3.0, Some(3.0)),
        ];
        let t = 3f64.sqrt();
        let p = last_against_best(&rs, 0).unwrap();
        assert!((p - (1.0 - t / (t * t + 2.0).sqrt())).abs() < 1e-12, "{p}");
        // Not tested unless every run of the condition records its last snapshot.
        let mut partial = rs.clone();
        partial[2].last_test = None;
        assert_eq!(last_against_best(&partial, 0), None);
        assert_eq!(last_against_best(&rs, 1), None, "a condition without runs");
    }

    #[test]
    fn staying_effective_counts_the_snapshots_after_the_first_there() {
        let curve = |v: &[f64]| v.iter().enumerate().map(|(k, &y)| (k as f64, y)).collect::<Vec<_>>();
        // First at 140 is the second snapshot (x = 1); of the four after it, two are still
        // there (140 itself counts).
        let stays = |v: &[f64]| reaching_effective(&curve(v), 140.0).and_then(|r| r.1);
        assert_eq!(
            reaching_effective(&curve(&[100.0, 145.0, 130.0, 140.0, 149.0, 0.0]), 140.0),
            Some((1.0, Some(0.5)))
        );
        assert_eq!(reaching_effective(&curve(&[100.0, 120.0]), 140.0), None, "never there");
        assert_eq!(
            reaching_effective(&curve(&[100.0, 141.0]), 140.0),
            Some((1.0, None)),
            "no snapshot after"
        );
        assert_eq!(stays(&[141.0, 142.0, 143.0]), Some(1.0));
    }

    #[test]
    fn the_cost_is_a_lower_bound_when_a_run_counts_its_last_process_only() {
        let mut rs = [run(0, 1, 0.0, None), run(0, 2, 0.0, None), run(1, 1, 0.0, None)];
        rs[0].cpu_seconds = Some(3600.0);
        rs[1].cpu_seconds = Some(1800.0);
        let md = Cost::of(&rs).markdown();
        assert!(md.contains("Cost: 1.50 CPU-hours over 2 of 3 runs (CPU time from each run's `complete.json`), 0.00 wall-clock"), "{md}");
        rs[1].cpu_last_process_only = true;
        let md = Cost::of(&rs).markdown();
        assert!(md.contains("Cost: at least 1.50 CPU-hours over 2 of 3 runs"), "{md}");
        assert!(
            md.contains(
                "1 of them was resumed before fzb summed CPU time over a run's processes and counts its"
            ),
            "{md}"
        );
        assert_eq!(Cost::of(&[]).markdown(), "");
    }
}
