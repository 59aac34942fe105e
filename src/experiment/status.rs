//! How far a campaign has got (`fzb experiment status SPEC`): per condition, the runs complete,
//! running, stopped midway (a `--skip-completed` rerun resumes them) and not started; the CPU
//! time the finished runs took; and what the rest will take if each costs its condition's median
//! finished run.
//!
//! No I/O: the CLI looks at the run directories and passes one [`RunState`] per planned run.

use serde::Serialize;

use super::{Run, Spec};
use crate::stats::median;

/// What a planned run's directories hold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// `complete.json` is written; its CPU seconds, when it records them; whether the run
    /// directory holds it (else only the results copy does: the networks are gone, and
    /// `--skip-completed` skips the run all the same).
    Complete {
        cpu_seconds: Option<f64>,
        in_run_dir: bool,
    },
    /// Started, and a process holds its directory's lock.
    Running,
    /// Started, and nothing holds the lock: killed or interrupted.
    Stopped,
    NotStarted,
}

/// One condition's runs.
#[derive(Clone, Debug, Serialize)]
pub struct ConditionStatus {
    pub name: String,
    pub runs: usize,
    pub complete: usize,
    /// Of those, the runs whose marker only the results copy holds.
    pub complete_in_results_only: usize,
    pub running: usize,
    pub stopped: usize,
    pub not_started: usize,
    /// CPU seconds of the finished runs that record them, summed.
    pub cpu_seconds: f64,
    /// The median of those (`None` before any finished run records one).
    pub median_cpu_seconds: Option<f64>,
    /// `median × unfinished runs` (`Some(0)` when every run is finished).
    pub cpu_seconds_left: Option<f64>,
}

/// A campaign's progress.
#[derive(Clone, Debug, Serialize)]
pub struct Status {
    pub experiment: String,
    pub conditions: Vec<ConditionStatus>,
    /// Ids of the runs running now, and of those stopped midway.
    pub running: Vec<String>,
    pub stopped: Vec<String>,
}

/// Sums over conditions (the `total` row of [`Status::text`]) or over specs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Totals {
    pub runs: usize,
    pub complete: usize,
    pub running: usize,
    pub stopped: usize,
    pub not_started: usize,
    pub cpu_seconds: f64,
    /// The estimate for the unfinished runs whose condition has a finished run.
    pub cpu_seconds_left: f64,
    /// Unfinished runs of conditions with no finished run yet: left out of the estimate.
    pub unestimated: usize,
}

impl Totals {
    /// The sums of `all`.
    pub fn sum(all: impl IntoIterator<Item = Totals>) -> Totals {
        all.into_iter().fold(Totals::default(), |a, t| Totals {
            runs: a.runs + t.runs,
            complete: a.complete + t.complete,
            running: a.running + t.running,
            stopped: a.stopped + t.stopped,
            not_started: a.not_started + t.not_started,
            cpu_seconds: a.cpu_seconds + t.cpu_seconds,
            cpu_seconds_left: a.cpu_seconds_left + t.cpu_seconds_left,
            unestimated: a.unestimated + t.unestimated,
        })
    }

    /// `LABEL: C of R runs complete, … not started` (the first line of [`Status::text`]).
    pub fn headline(&self, label: &str) -> String {
        format!(
            "{label}: {} of {} runs complete, {} running, {} stopped midway, {} not started",
            self.complete, self.runs, self.running, self.stopped, self.not_started
        )
    }
}

impl ConditionStatus {
    fn totals(&self) -> Totals {
        let unfinished = self.runs - self.complete;
        Totals {
            runs: self.runs,
            complete: self.complete,
            running: self.running,
            stopped: self.stopped,
            not_started: self.not_started,
            cpu_seconds: self.cpu_seconds,
            cpu_seconds_left: self.cpu_seconds_left.unwrap_or(0.0),
            unestimated: if self.cpu_seconds_left.is_none() { unfinished } else { 0 },
        }
    }
}

impl Status {
    /// The sums over the conditions.
    pub fn totals(&self) -> Totals {
        Totals::sum(self.conditions.iter().map(ConditionStatus::totals))
    }

    /// What `fzb experiment status SPEC…` prints: each spec's table and, for several, a line of
    /// their sums.
    pub fn text_of_all(statuses: &[Status]) -> String {
        let mut s = statuses.iter().map(Status::text).collect::<Vec<_>>().join("\n");
        if statuses.len() > 1 {
            let t = Totals::sum(statuses.iter().map(Status::totals));
            let unestimated = match t.unestimated {
                0 => String::new(),
                n => format!(" ({n} unfinished runs without a finished run of their condition left out)"),
            };
            s.push_str(&format!(
                "\n{}; {:.2} CPU-h spent, {:.2} CPU-h left{unestimated}\n",
                t.headline(&format!("all {} specs", statuses.len())),
                t.cpu_seconds / 3600.0,
                t.cpu_seconds_left / 3600.0
            ));
        }
        s
    }

    /// The status of `runs` (the spec's plan), `states[i]` being `runs[i]`'s.
    pub fn of(spec: &Spec, runs: &[Run], states: &[RunState]) -> Status {
        let mut conditions: Vec<ConditionStatus> = spec
            .conditions
            .iter()
            .map(|c| ConditionStatus {
                name: c.name.clone(),
                runs: 0,
                complete: 0,
                complete_in_results_only: 0,
                running: 0,
                stopped: 0,
                not_started: 0,
                cpu_seconds: 0.0,
                median_cpu_seconds: None,
                cpu_seconds_left: None,
            })
            .collect();
        let mut cpu: Vec<Vec<f64>> = vec![Vec::new(); conditions.len()];
        let (mut running, mut stopped) = (Vec::new(), Vec::new());
        for (run, state) in runs.iter().zip(states) {
            let c = &mut conditions[run.condition];
            c.runs += 1;
            match *state {
                RunState::Complete { cpu_seconds, in_run_dir } => {
                    c.complete += 1;
                    c.complete_in_results_only += usize::from(!in_run_dir);
                    cpu[run.condition].extend(cpu_seconds);
                }
                RunState::Running => {
                    c.running += 1;
                    running.push(run.id.clone());
                }
                RunState::Stopped => {
                    c.stopped += 1;
                    stopped.push(run.id.clone());
                }
                RunState::NotStarted => c.not_started += 1,
            }
        }
        for (c, cpu) in conditions.iter_mut().zip(&mut cpu) {
            c.cpu_seconds = cpu.iter().sum();
            c.median_cpu_seconds = median(cpu);
            let left = c.runs - c.complete;
            c.cpu_seconds_left =
                if left == 0 { Some(0.0) } else { c.median_cpu_seconds.map(|m| m * left as f64) };
        }
        Status { experiment: spec.name.clone(), conditions, running, stopped }
    }

    /// The table `fzb experiment status` prints.
    pub fn text(&self) -> String {
        let t = self.totals();
        let Totals { runs, complete, running, stopped, not_started, .. } = t;
        let mut s = format!("{}\n\n", t.headline(&self.experiment));
        let width = self.conditions.iter().map(|c| c.name.len()).chain([9]).max().unwrap_or(9);
        s.push_str(&format!(
            "{:<width$}  {:>5}  {:>8}  {:>7}  {:>7}  {:>11}  {:>11}  {:>13}  {:>10}\n",
            "condition",
            "runs",
            "complete",
            "running",
            "stopped",
            "not started",
            "CPU-h spent",
            "CPU-s per run",
            "CPU-h left"
        ));
        let hours = |x: Option<f64>| x.map_or("?".to_string(), |v| format!("{:.2}", v / 3600.0));
        for c in &self.conditions {
            s.push_str(&format!(
                "{:<width$}  {:>5}  {:>8}  {:>7}  {:>7}  {:>11}  {:>11}  {:>13}  {:>10}\n",
                c.name,
                c.runs,
                c.complete,
                c.running,
                c.stopped,
                c.not_started,
                format!("{:.2}", c.cpu_seconds / 3600.0),
                c.median_cpu_seconds.map_or("?".to_string(), |m| format!("{m:.1}")),
                hours(c.cpu_seconds_left),
            ));
        }
        let (spent, left, unknown) = (t.cpu_seconds, t.cpu_seconds_left, t.unestimated);
        s.push_str(&format!(
            "{:<width$}  {runs:>5}  {complete:>8}  {running:>7}  {stopped:>7}  {not_started:>11}  {:>11}  {:>13}  {:>10}\n",
            "total",
            format!("{:.2}", spent / 3600.0),
            "",
            format!("{:.2}", left / 3600.0),
        ));
        if !self.running.is_empty() {
            s.push_str(&format!("\nrunning: {}\n", self.running.join(", ")));
        }
        if !self.stopped.is_empty() {
            s.push_str(&format!(
                "\nstopped midway (`fzb experiment run SPEC --all --skip-completed` resumes them): {}\n",
                self.stopped.join(", ")
            ));
        }
        s.push_str(
            "\nCPU-s per run: the median of the condition's finished runs (`complete.json`). CPU-h left: that median \
             for each unfinished run, a running or stopped one counted whole.\n",
        );
        let results_only: usize = self.conditions.iter().map(|c| c.complete_in_results_only).sum();
        if results_only > 0 {
            s.push_str(&format!(
                "{} complete in the results directory only (small files, no networks); `--skip-completed` skips {}.\n",
                if results_only == 1 { "1 run is".to_string() } else { format!("{results_only} runs are") },
                if results_only == 1 { "it" } else { "them" }
            ));
        }
        if unknown > 0 {
            s.push_str(&format!(
                "The total leaves out {unknown} unfinished runs of conditions with no finished run yet (`?`).\n"
            ));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::experiment::tests::SPEC;

    #[test]
    fn counts_each_state_and_estimates_what_is_left_from_the_median() {
        let spec = Spec::parse(SPEC).unwrap();
        let runs = spec.plan();
        assert_eq!(runs.len(), 8);
        let full: Vec<usize> = (0..8).filter(|&i| runs[i].condition == 0).collect();
        let small: Vec<usize> = (0..8).filter(|&i| runs[i].condition == 1).collect();
        let mut states = vec![RunState::NotStarted; 8];
        // Full: three finished (10, 30 and 20 CPU-s: median 20), one stopped midway.
        for (&i, cpu) in full.iter().zip([10.0, 30.0, 20.0]) {
            states[i] = RunState::Complete { cpu_seconds: Some(cpu), in_run_dir: cpu != 30.0 };
        }
        states[full[3]] = RunState::Stopped;
        // Small: one running, none finished: no estimate.
        states[small[0]] = RunState::Running;
        let s = Status::of(&spec, &runs, &states);
        let (f, m) = (&s.conditions[0], &s.conditions[1]);
        assert_eq!((f.runs, f.complete, f.stopped, f.running, f.not_started), (4, 3, 1, 0, 0));
        assert_eq!((f.cpu_seconds, f.median_cpu_seconds, f.cpu_seconds_left), (60.0, Some(20.0), Some(20.0)));
        assert_eq!((m.runs, m.complete, m.running, m.not_started), (4, 0, 1, 3));
        assert_eq!((m.median_cpu_seconds, m.cpu_seconds_left), (None, None));
        assert_eq!(s.stopped, vec![runs[full[3]].id.clone()]);
        assert_eq!(s.running, vec![runs[small[0]].id.clone()]);
        let text = s.text();
        assert!(
            text.starts_with("tiny: 3 of 8 runs complete, 1 running, 1 stopped midway, 3 not started"),
            "{text}"
        );
        assert!(text.contains("leaves out 4 unfinished runs"), "{text}");
        assert_eq!(f.complete_in_results_only, 1);
        assert!(text.contains("1 run is complete in the results directory only"), "{text}");
        // Every run finished: nothing left, whatever the median.
        let done = vec![RunState::Complete { cpu_seconds: Some(36.0), in_run_dir: true }; 8];
        let s = Status::of(&spec, &runs, &done);
        assert!(
            s.conditions
                .iter()
                .all(|c| c.cpu_seconds_left == Some(0.0) && c.median_cpu_seconds == Some(36.0))
        );
        assert!(
            !s.text().contains("leaves out") && !s.text().contains("results directory only"),
            "{}",
            s.text()
        );
    }
}
