//! `fzb eval`: run a hierarchy on crisp inputs given on the command line or in a CSV file.

use std::process::ExitCode;

use fzb::engine::{Engine, Trace};
use fzb::operators::Modulation;
use fzb::plan::{FORMAT_VERSION, Plan};

use super::{DiagnosticFlags, fail, load_plan, write_out};

#[derive(clap::Args)]
pub struct EvalArgs {
    /// A .fzb file, or a plan written by `fzb compile --emit json`.
    file: String,
    /// The hierarchy (default: the first in the file).
    #[arg(long)]
    hierarchy: Option<String>,
    /// Override the hierarchy's modulation mode.
    #[arg(long, value_parser = ["extended", "original"])]
    modulation: Option<String>,
    /// An input value, `NAME=VALUE`; every input must be given.
    #[arg(long = "set", value_name = "VAR=VALUE")]
    set: Vec<String>,
    /// How results are printed.
    #[arg(long, value_parser = ["text", "json"], default_value = "text")]
    format: String,
    /// Also print rule activations and the output fuzzy sets.
    #[arg(long)]
    trace: bool,
    /// Evaluate every row of a CSV file (header: input names); writes inputs then outputs.
    #[arg(long, value_name = "IN.csv")]
    csv: Option<String>,
    /// Write the results here instead of standard output.
    #[arg(short, long)]
    output: Option<String>,
    /// Print the crisp inputs, one per line: `NAME MIN MAX`.
    #[arg(long)]
    list_inputs: bool,
    #[command(flatten)]
    diagnostics: DiagnosticFlags,
}

fn read_plan(args: &EvalArgs) -> Result<Plan, ExitCode> {
    if args.file.ends_with(".json") {
        let text = std::fs::read_to_string(&args.file)
            .map_err(|e| fail(format!("cannot read `{}`: {e}", args.file)))?;
        let plan: Plan =
            serde_json::from_str(&text).map_err(|e| fail(format!("`{}` is not a plan: {e}", args.file)))?;
        if plan.format_version != FORMAT_VERSION {
            return Err(fail(format!(
                "`{}` is plan format {}, this fzb reads format {FORMAT_VERSION}; recompile it",
                args.file, plan.format_version
            )));
        }
        if let Err(e) = plan.validate() {
            return Err(fail(format!("`{}`: {e}; recompile it", args.file)));
        }
        if let Some(h) = &args.hierarchy {
            if *h != plan.hierarchy {
                return Err(fail(format!(
                    "`{}` is a plan of hierarchy `{}`, not `{h}`",
                    args.file, plan.hierarchy
                )));
            }
        }
        return Ok(plan);
    }
    load_plan(&args.file, args.hierarchy.as_deref(), &args.diagnostics.output())
}

pub fn run(args: &EvalArgs) -> ExitCode {
    let mut plan = match read_plan(args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    if let Some(m) = &args.modulation {
        plan.modulation = Modulation::from_keyword(m).unwrap_or(plan.modulation);
    }
    if args.list_inputs {
        let mut text = String::new();
        for &v in &plan.inputs {
            let var = plan.var(v);
            text.push_str(&format!("{} {} {}\n", var.name, var.min, var.max));
        }
        return write_out(None, &text);
    }
    let mut engine = Engine::new(plan);
    match &args.csv {
        Some(path) => batch(&mut engine, path, args.output.as_deref()),
        None => single(&mut engine, args),
    }
}

/// Input values from `--set NAME=VALUE`, in plan order.
fn inputs_from_sets(plan: &Plan, sets: &[String]) -> Result<Vec<f64>, String> {
    let mut values = vec![None; plan.inputs.len()];
    for s in sets {
        let (name, value) = s.split_once('=').ok_or_else(|| format!("`--set {s}`: expected NAME=VALUE"))?;
        let k = plan.input_named(name.trim()).ok_or_else(|| {
            let known: Vec<&str> = plan.inputs.iter().map(|v| plan.var(*v).name.as_str()).collect();
            format!("`{name}` is not an input of this hierarchy; its inputs are {}", known.join(", "))
        })?;
        let x: f64 = value.trim().parse().map_err(|_| format!("`--set {s}`: `{value}` is not a number"))?;
        values[k] = Some(x);
    }
    let missing: Vec<String> = plan
        .inputs
        .iter()
        .zip(&values)
        .filter(|(_, x)| x.is_none())
        .map(|(v, _)| {
            let var = plan.var(*v);
            format!("{} [{}, {}]", var.name, var.min, var.max)
        })
        .collect();
    if !missing.is_empty() {
        return Err(format!("missing inputs (give each with --set NAME=VALUE): {}", missing.join(", ")));
    }
    Ok(values.into_iter().map(|x| x.unwrap_or(0.0)).collect())
}

fn single(engine: &mut Engine, args: &EvalArgs) -> ExitCode {
    let inputs = match inputs_from_sets(engine.plan(), &args.set) {
        Ok(v) => v,
        Err(e) => return fail(e),
    };
    let trace = if args.trace {
        match engine.eval_traced(&inputs) {
            Ok(t) => Some(t),
            Err(e) => return fail(e),
        }
    } else {
        if let Err(e) = engine.eval(&inputs) {
            return fail(e);
        }
        None
    };
    let plan = engine.plan();
    let outputs: Vec<(&str, f64)> =
        plan.outputs.iter().zip(engine.outputs()).map(|(v, x)| (plan.var(*v).name.as_str(), *x)).collect();
    let doas: Vec<(&str, f64)> =
        plan.behaviors.iter().zip(engine.doas()).map(|(b, x)| (b.name.as_str(), *x)).collect();
    let priorities: Vec<(&str, f64)> = plan
        .behaviors
        .iter()
        .zip(engine.priorities())
        .filter(|(b, _)| b.priority.is_some())
        .map(|(b, x)| (b.name.as_str(), *x))
        .collect();
    if args.format == "json" {
        let obj = |pairs: &[(&str, f64)]| {
            serde_json::Value::Object(
                pairs.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect(),
            )
        };
        let mut value =
            serde_json::json!({"outputs": obj(&outputs), "doa": obj(&doas), "priorities": obj(&priorities)});
        if let Some(t) = &trace {
            value["trace"] = trace_json(plan, t);
        }
        return write_out(args.output.as_deref(), &format!("{value}\n"));
    }
    let mut text = String::new();
    let section = |text: &mut String, title: &str, pairs: &[(&str, f64)]| {
        text.push_str(title);
        text.push('\n');
        for (k, v) in pairs {
            text.push_str(&format!("  {k} = {v}\n"));
        }
    };
    section(&mut text, "outputs", &outputs);
    section(&mut text, "doa", &doas);
    if !priorities.is_empty() {
        section(&mut text, "priorities", &priorities);
    }
    if let Some(t) = &trace {
        text.push_str(&trace_text(plan, t));
    }
    write_out(args.output.as_deref(), &text)
}

fn trace_json(plan: &Plan, t: &Trace) -> serde_json::Value {
    let rulesets: Vec<serde_json::Value> = t
        .activations
        .iter()
        .enumerate()
        .filter(|(_, a)| !a.is_empty())
        .map(|(i, a)| {
            let rs = &plan.rulesets[i];
            serde_json::json!({
                "ruleset": i,
                "behavior": plan.behaviors[rs.behavior as usize].name,
                "purpose": format!("{:?}", rs.purpose).to_lowercase(),
                "activations": a,
                "rules": plan.spans.rules[i],
            })
        })
        .collect();
    let sets: serde_json::Map<String, serde_json::Value> = plan
        .outputs
        .iter()
        .zip(&t.output_sets)
        .map(|(v, s)| (plan.var(*v).name.clone(), serde_json::json!(s)))
        .collect();
    serde_json::json!({"rulesets": rulesets, "output_sets": sets})
}

/// A one-line picture of a sampled set: eight levels of block characters.
fn sparkline(set: &[(f64, f64)], width: usize) -> String {
    const BLOCKS: [char; 9] = [' ', '▁', '▂', '▃', '▄', '▅', '▆', '▇', '█'];
    let top = set.iter().map(|p| p.1).fold(0.0, f64::max);
    (0..width)
        .map(|c| {
            let lo = c * set.len() / width;
            let hi = ((c + 1) * set.len() / width).max(lo + 1).min(set.len());
            let m = set[lo..hi].iter().map(|p| p.1).fold(0.0, f64::max);
            if top <= 0.0 { BLOCKS[0] } else { BLOCKS[((m / top) * 8.0).round() as usize] }
        })
        .collect()
}

fn trace_text(plan: &Plan, t: &Trace) -> String {
    let mut text = String::from("trace\n");
    for (i, a) in t.activations.iter().enumerate() {
        if a.is_empty() {
            continue;
        }
        let rs = &plan.rulesets[i];
        let purpose = format!("{:?}", rs.purpose).to_lowercase();
        text.push_str(&format!("  r{i} {purpose} of {}\n", plan.behaviors[rs.behavior as usize].name));
        for (k, act) in a.iter().enumerate() {
            if *act > 0.0 {
                text.push_str(&format!("    rule {k} fired {act:.6}  @ {}\n", plan.spans.rules[i][k]));
            }
        }
    }
    for (v, set) in plan.outputs.iter().zip(&t.output_sets) {
        let var = plan.var(*v);
        text.push_str(&format!("  {} [{}, {}] |{}|\n", var.name, var.min, var.max, sparkline(set, 60)));
    }
    text
}

fn batch(engine: &mut Engine, path: &str, out: Option<&str>) -> ExitCode {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read `{path}`: {e}")),
    };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else { return fail(format!("`{path}` is empty")) };
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let plan = engine.plan().clone();
    let mut index = Vec::new();
    for &v in &plan.inputs {
        let name = &plan.var(v).name;
        match columns.iter().position(|c| c == name) {
            Some(i) => index.push(i),
            None => return fail(format!("`{path}`: no column `{name}` (the header must name every input)")),
        }
    }
    let mut csv = String::new();
    let names: Vec<&str> =
        plan.inputs.iter().chain(&plan.outputs).map(|v| plan.var(*v).name.as_str()).collect();
    csv.push_str(&names.join(","));
    csv.push('\n');
    let mut inputs = vec![0.0; plan.inputs.len()];
    for (line, row) in lines {
        let cells: Vec<&str> = row.split(',').map(str::trim).collect();
        for (k, &i) in index.iter().enumerate() {
            let Some(cell) = cells.get(i) else {
                return fail(format!("`{path}` line {}: missing column {}", line + 1, i + 1));
            };
            match cell.parse::<f64>() {
                Ok(x) => inputs[k] = x,
                Err(_) => return fail(format!("`{path}` line {}: `{cell}` is not a number", line + 1)),
            }
        }
        if let Err(e) = engine.eval(&inputs) {
            return fail(format!("`{path}` line {}: {e}", line + 1));
        }
        let row: Vec<String> = inputs.iter().chain(engine.outputs()).map(|x| x.to_string()).collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    write_out(out, &csv)
}
