//! `fzb eval`: run a hierarchy or an imported engine (.fll, .fcl) on crisp inputs given on the
//! command line, in a CSV file, or in an FLD file (`--fld`, with `--check` against its outputs).

use std::process::ExitCode;

use fzb::SourceMap;
use fzb::engine::{Engine, Trace};
use fzb::interop::fld;
use fzb::operators::Modulation;
use fzb::plan::{Plan, READABLE_FORMATS};

use super::convert::{ImportFlags, load_engine_plan};
use super::diagnostics::{DiagnosticFlags, fail};
use super::files::{ResultFormat, write_out};

#[derive(clap::Args)]
pub struct EvalArgs {
    /// A .fzb file, an FLL (.fll) or FCL (.fcl) engine, or a plan written by `fzb compile --emit json`.
    file: String,
    /// The hierarchy (default: the first the file itself declares).
    #[arg(long)]
    hierarchy: Option<String>,
    /// Override the hierarchy's modulation mode.
    #[arg(long, value_enum)]
    modulation: Option<Modulation>,
    /// An input value, `NAME=VALUE` (a number, or `pi`, `-pi/2`, …); every input once.
    #[arg(long = "set", value_name = "VAR=VALUE")]
    set: Vec<String>,
    /// How results are printed.
    #[arg(long, value_enum, default_value_t = ResultFormat::Text)]
    format: ResultFormat,
    /// Also print rule activations and the output fuzzy sets.
    #[arg(long)]
    trace: bool,
    /// Evaluate every row of a CSV file (header: input names); writes inputs then outputs.
    #[arg(long, value_name = "IN.csv", conflicts_with_all = ["fld", "set", "trace", "format"])]
    csv: Option<String>,
    /// Evaluate every row of a FuzzyLite Dataset (columns named as the inputs; others are
    /// ignored); writes FLD: inputs then outputs, 9 decimals.
    #[arg(long, value_name = "IN.fld", conflicts_with_all = ["set", "trace", "format"])]
    fld: Option<String>,
    /// With --fld: compare the outputs with the file's output columns; exit 1 if any differs by
    /// more than --tolerance (nothing is written unless --output is given).
    #[arg(long, requires = "fld")]
    check: bool,
    /// The largest difference --check accepts.
    #[arg(long, default_value_t = 1e-6, requires = "check")]
    tolerance: f64,
    /// Write the results here instead of standard output.
    #[arg(short, long)]
    output: Option<String>,
    /// Print the crisp inputs, one per line: `NAME MIN MAX`.
    #[arg(long)]
    list_inputs: bool,
    #[command(flatten)]
    import: ImportFlags,
    #[command(flatten)]
    diagnostics: DiagnosticFlags,
}

fn read_plan(args: &EvalArgs) -> Result<Plan, ExitCode> {
    if args.file.ends_with(".json") {
        let text =
            super::read::text(&args.file).map_err(|e| fail(format!("cannot read `{}`: {e}", args.file)))?;
        let plan: Plan =
            serde_json::from_str(&text).map_err(|e| fail(format!("`{}` is not a plan: {e}", args.file)))?;
        if !READABLE_FORMATS.contains(&plan.format_version) {
            return Err(fail(format!(
                "`{}` is plan format {}, this fzb reads formats {READABLE_FORMATS:?}; recompile it",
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
    load_engine_plan(&args.file, args.hierarchy.as_deref(), &args.import, &args.diagnostics.output())
}

pub fn run(args: &EvalArgs) -> ExitCode {
    let mut plan = match read_plan(args) {
        Ok(p) => p,
        Err(code) => return code,
    };
    if let Some(m) = args.modulation {
        plan.modulation = m;
    }
    if args.list_inputs {
        let mut text = String::new();
        for &v in &plan.inputs {
            let var = plan.var(v);
            text.push_str(&format!("{} {} {}\n", var.name, var.min, var.max));
        }
        return write_out(None, &text);
    }
    let mut engine = match plan.validated() {
        Ok(plan) => Engine::new(plan),
        Err(e) => return fail(format!("`{}`: {e}", args.file)),
    };
    match (&args.csv, &args.fld) {
        (Some(path), _) => batch(&mut engine, path, args.output.as_deref()),
        (None, Some(path)) => fld_batch(&mut engine, path, args),
        (None, None) => single(&mut engine, args),
    }
}

/// Input values from `--set NAME=VALUE`, in plan order. An unknown name lists the inputs and
/// suggests the nearest; a name given twice is refused; a value outside its universe is warned
/// about (a hierarchy clamps it, an imported engine clamps only with `lock-range`).
pub(super) fn inputs_from_sets(plan: &Plan, sets: &[String]) -> Result<Vec<f64>, String> {
    let mut values = vec![None; plan.inputs.len()];
    for s in sets {
        let (name, value) = s.split_once('=').ok_or_else(|| format!("`--set {s}`: expected NAME=VALUE"))?;
        let name = name.trim();
        let k = plan.input_named(name).ok_or_else(|| {
            let known: Vec<&str> = plan.inputs.iter().map(|v| plan.var(*v).name.as_str()).collect();
            super::suggest::unknown("input", name, &known)
        })?;
        let x = super::values::parse(value).ok_or_else(|| {
            format!("`--set {s}`: `{value}` is not a number (numbers and `pi` expressions such as `-pi/2`)")
        })?;
        if let Some(before) = values[k] {
            return Err(format!("`{name}` is set twice (to {before} and to {x}); give each input once"));
        }
        let var = plan.var(plan.inputs[k]);
        if !(var.min..=var.max).contains(&x) {
            let what = match plan.flat {
                None => format!("it is clamped to {}", x.clamp(var.min, var.max)),
                Some(_) => "the engine reads it as given (it clamps only with lock-range)".to_string(),
            };
            eprintln!("warning: `{name}` = {x} is outside its universe [{}, {}]; {what}", var.min, var.max);
        }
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
    // An imported engine has no hierarchy, so no DOAs to show.
    let doas: Vec<(&str, f64)> = match plan.flat {
        Some(_) => Vec::new(),
        None => plan.behaviors.iter().zip(engine.doas()).map(|(b, x)| (b.name.as_str(), *x)).collect(),
    };
    let priorities: Vec<(&str, f64)> = plan
        .behaviors
        .iter()
        .zip(engine.priorities())
        .filter(|(b, _)| b.priority.is_some())
        .map(|(b, x)| (b.name.as_str(), *x))
        .collect();
    if args.format == ResultFormat::Json {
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
    if !doas.is_empty() {
        section(&mut text, "doa", &doas);
    }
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

/// `--csv IN.csv`: read with the `csv` crate, so a byte-order mark, quoted headers and fields
/// and CRLF line ends (what Excel and pandas write) are read as meant; the header names the
/// inputs (other columns are ignored), the output repeats the inputs, then the outputs.
fn batch(engine: &mut Engine, path: &str, out: Option<&str>) -> ExitCode {
    let bytes = match super::read::bytes(path) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read `{path}`: {e}")),
    };
    let mut reader =
        csv::ReaderBuilder::new().trim(csv::Trim::All).flexible(true).from_reader(bytes.as_slice());
    let columns: Vec<String> = match reader.headers() {
        Ok(h) => h.iter().map(|c| c.trim_start_matches('\u{feff}').to_string()).collect(),
        Err(e) => return fail(format!("`{path}`: {e}")),
    };
    if columns.iter().all(String::is_empty) {
        return fail(format!("`{path}` is empty"));
    }
    let plan = engine.plan().clone();
    let mut index = Vec::new();
    for &v in &plan.inputs {
        let name = &plan.var(v).name;
        match columns.iter().position(|c| c == name) {
            Some(i) => index.push(i),
            None => {
                return fail(format!(
                    "`{path}`: no column `{name}` (the header must name every input; it has {})",
                    columns.join(", ")
                ));
            }
        }
    }
    let mut writer =
        csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    let names: Vec<&str> =
        plan.inputs.iter().chain(&plan.outputs).map(|v| plan.var(*v).name.as_str()).collect();
    if let Err(e) = writer.write_record(&names) {
        return fail(format!("cannot write CSV: {e}"));
    }
    // All rows first (row-major), then one batch evaluation.
    let (mut inputs, mut line_of) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = match record {
            Ok(r) => r,
            Err(e) => return fail(format!("`{path}`: {e}")),
        };
        let line = record.position().map_or(0, |p| p.line());
        if record.iter().all(str::is_empty) {
            continue;
        }
        for &i in &index {
            let Some(cell) = record.get(i) else {
                return fail(format!("`{path}` line {line}: missing column {}", i + 1));
            };
            match cell.parse::<f64>() {
                Ok(x) => inputs.push(x),
                Err(_) => return fail(format!("`{path}` line {line}: `{cell}` is not a number")),
            }
        }
        line_of.push(line);
    }
    let (width, outs) = (plan.inputs.len(), plan.outputs.len());
    let mut outputs = vec![0.0; line_of.len() * outs];
    if let Err((r, e)) = engine.eval_batch(&inputs, &mut outputs) {
        return fail(format!("`{path}` line {}: {e}", line_of[r]));
    }
    for r in 0..line_of.len() {
        let values = inputs[r * width..(r + 1) * width].iter().chain(&outputs[r * outs..(r + 1) * outs]);
        let row: Vec<String> = values.map(|x| x.to_string()).collect();
        if let Err(e) = writer.write_record(&row) {
            return fail(format!("cannot write CSV: {e}"));
        }
    }
    match writer.into_inner() {
        Ok(bytes) => write_out(out, &String::from_utf8_lossy(&bytes)),
        Err(e) => fail(format!("cannot write CSV: {e}")),
    }
}

/// The worst rows of a `--check`, kept sorted by decreasing error.
const WORST: usize = 5;

fn fld_batch(engine: &mut Engine, path: &str, args: &EvalArgs) -> ExitCode {
    let text = match super::read::bytes(path) {
        Ok(t) => t,
        Err(e) => return fail(format!("cannot read `{path}`: {e}")),
    };
    let text = match String::from_utf8(text) {
        Ok(t) => t,
        Err(_) => return fail(format!("`{path}` is not UTF-8 text")),
    };
    let mut sources = SourceMap::new();
    let file = sources.add(path, text.clone());
    let table = match fld::read(&text, file) {
        Ok(t) => t,
        Err(diags) => {
            args.diagnostics.output().print(&diags, &sources);
            return fail(format!("`{path}` is not a valid FLD file"));
        }
    };
    let plan = engine.plan().clone();
    let mut index = Vec::new();
    for &v in &plan.inputs {
        let name = &plan.var(v).name;
        match table.column(name) {
            Some(i) => index.push(i),
            None => {
                return fail(format!(
                    "`{path}` has no column `{name}`; its columns are {} (every input must be one)",
                    table.names.join(", ")
                ));
            }
        }
    }
    let expected: Vec<Option<usize>> =
        plan.outputs.iter().map(|v| table.column(&plan.var(*v).name)).collect();
    if args.check && expected.iter().all(Option::is_none) {
        return fail(format!(
            "`{path}` has no column of an output ({}): nothing to check",
            names(&plan, &plan.outputs)
        ));
    }
    let mut out = String::new();
    let header: Vec<&str> =
        plan.inputs.iter().chain(&plan.outputs).map(|v| plan.var(*v).name.as_str()).collect();
    out.push_str(&header.join(" "));
    out.push('\n');
    let (width, outs) = (plan.inputs.len(), plan.outputs.len());
    let inputs: Vec<f64> = table.rows.iter().flat_map(|row| index.iter().map(|&i| row[i])).collect();
    let mut outputs = vec![0.0; table.rows.len() * outs];
    engine.reset();
    if let Err((r, e)) = engine.eval_batch(&inputs, &mut outputs) {
        return fail(format!("`{path}` line {}: {e}", table.lines[r]));
    }
    let mut values = Vec::with_capacity(width + outs);
    // (error, row, output, computed) of the worst rows; errors per output.
    let mut worst: Vec<(f64, usize, usize, f64)> = Vec::new();
    let mut max_error = vec![0.0f64; outs];
    let mut failing = 0usize;
    for (r, row) in table.rows.iter().enumerate() {
        let got = &outputs[r * outs..(r + 1) * outs];
        values.clear();
        values.extend_from_slice(&inputs[r * width..(r + 1) * width]);
        values.extend_from_slice(got);
        out.push_str(&fld::line(&values));
        if args.check {
            let mut row_fails = false;
            for (k, col) in expected.iter().enumerate() {
                let Some(c) = col else { continue };
                let err = difference(got[k], row[*c]);
                max_error[k] = max_error[k].max(err);
                if err > args.tolerance {
                    row_fails = true;
                    let at = worst.partition_point(|w| w.0 >= err);
                    if at < WORST {
                        worst.insert(at, (err, r, k, got[k]));
                        worst.truncate(WORST);
                    }
                }
            }
            failing += row_fails as usize;
        }
    }
    if !args.check {
        return write_out(args.output.as_deref(), &out);
    }
    if args.output.is_some() {
        let code = write_out(args.output.as_deref(), &out);
        if code != ExitCode::SUCCESS {
            return code;
        }
    }
    let mut report = String::new();
    for (k, col) in expected.iter().enumerate() {
        let name = &plan.var(plan.outputs[k]).name;
        match col {
            Some(_) => report.push_str(&format!("{name}: max error {:.3e}\n", max_error[k])),
            None => report.push_str(&format!("{name}: no column in `{path}`, not checked\n")),
        }
    }
    let rows = table.rows.len();
    if failing == 0 {
        println!("{report}ok: {rows} rows of `{path}` within {:e}", args.tolerance);
        return ExitCode::SUCCESS;
    }
    let mut text = format!(
        "{report}{failing} of {rows} rows of `{path}` differ by more than {:e}; the worst:\n",
        args.tolerance
    );
    for (err, r, k, got) in &worst {
        let row = &table.rows[*r];
        let shown: Vec<String> = index
            .iter()
            .zip(&plan.inputs)
            .map(|(i, v)| format!("{}={}", plan.var(*v).name, fld::format_value(row[*i])))
            .collect();
        let expect = expected[*k].map_or(f64::NAN, |c| row[c]);
        text.push_str(&format!(
            "  line {}: {} -> {} = {} expected {} (error {:.3e})\n",
            table.lines[*r],
            shown.join(" "),
            plan.var(plan.outputs[*k]).name,
            fld::format_value(*got),
            fld::format_value(expect),
            err
        ));
    }
    eprint!("{text}");
    ExitCode::FAILURE
}

fn names(plan: &Plan, vars: &[u32]) -> String {
    vars.iter().map(|v| plan.var(*v).name.as_str()).collect::<Vec<_>>().join(", ")
}

/// |a − b|, with `nan` equal to `nan` and infinitely far from any number.
fn difference(a: f64, b: f64) -> f64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0.0,
        (false, false) if a == b => 0.0,
        (false, false) => (a - b).abs(),
        _ => f64::INFINITY,
    }
}
