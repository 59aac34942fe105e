//! `fzb plot`: the behavior hierarchy (the default: its DAG, optionally with the DOAs of one
//! evaluation, `--set NAME=VALUE …`), a variable's terms over its universe (`--variable V`), or
//! a control surface (`--surface OUTPUT --x A --y B [--fix C=VALUE …]`: the output over a grid of
//! two inputs, the others held, as an SVG heat map with a colour bar, `--contours N` lines, and
//! the grid as CSV beside it), for a `.fzb` hierarchy or an imported `.fll`/`.fcl` engine (`fzb::plot`).

use std::process::ExitCode;

use fzb::engine::Engine;
use fzb::plot::{self, Surface};

use super::convert::{ImportFlags, load_engine_plan};
use super::diagnostics::{DiagnosticFlags, fail, fail_usage};
use super::files::write_out;

/// The most grid points per axis of a surface (401² evaluations).
const MAX_POINTS: usize = 401;
/// The most contour lines of a surface.
const MAX_CONTOURS: usize = 20;

#[derive(clap::Args)]
pub struct PlotArgs {
    /// A .fzb file, or an FLL (.fll) or FCL (.fcl) engine.
    file: String,
    /// The hierarchy of a .fzb file (default: the first the file itself declares). Without
    /// --variable or --surface, its behavior DAG is drawn.
    #[arg(long)]
    hierarchy: Option<String>,
    /// Annotate the hierarchy with the DOAs and priorities of one evaluation: an input value,
    /// `NAME=VALUE` (as `fzb eval` takes them; every input once).
    #[arg(long = "set", value_name = "NAME=VALUE", conflicts_with_all = ["variable", "surface"])]
    set: Vec<String>,
    /// Draw this variable's terms over its universe.
    #[arg(long, conflicts_with = "surface")]
    variable: Option<String>,
    /// Draw this output over a grid of the inputs --x and --y (a control surface); the grid is
    /// written as CSV beside the SVG (OUT.csv for -o OUT.svg).
    #[arg(long, requires_all = ["x", "y", "output"])]
    surface: Option<String>,
    /// The surface's horizontal input.
    #[arg(long, requires = "surface")]
    x: Option<String>,
    /// The surface's vertical input.
    #[arg(long, requires = "surface")]
    y: Option<String>,
    /// Hold another input at a value, `NAME=VALUE` (default: the middle of its universe).
    #[arg(long, value_name = "NAME=VALUE", requires = "surface")]
    fix: Vec<String>,
    /// Draw at most this many contour lines over the surface, at round levels (0 to 20; they
    /// are also marked on the colour bar).
    #[arg(long, default_value_t = 0, requires = "surface")]
    contours: usize,
    /// Grid points per axis of a surface (2 to 401).
    #[arg(long, default_value_t = 41)]
    points: usize,
    /// Where the SVG is written (default: standard output; a surface needs a file).
    #[arg(short, long, value_name = "OUT.svg")]
    output: Option<String>,
    #[command(flatten)]
    import: ImportFlags,
    #[command(flatten)]
    diagnostics: DiagnosticFlags,
}

pub fn run(args: &PlotArgs) -> ExitCode {
    let plan = match load_engine_plan(
        &args.file,
        args.hierarchy.as_deref(),
        &args.import,
        &args.diagnostics.output(),
    ) {
        Ok(p) => p,
        Err(code) => return code,
    };
    if args.variable.is_none() && args.surface.is_none() {
        return hierarchy(&plan, args);
    }
    if let Some(name) = &args.variable {
        let var = match plot::variable(&plan, name) {
            Ok(v) => v,
            Err(e) => return fail(e),
        };
        return match plot::terms_svg(&plan, var) {
            Ok(svg) => write_out(args.output.as_deref(), &svg),
            Err(e) => fail(e),
        };
    }
    let (Some(output), Some(x), Some(y), Some(out)) = (&args.surface, &args.x, &args.y, &args.output) else {
        return fail_usage("--surface needs --x, --y and -o OUT.svg");
    };
    if !(2..=MAX_POINTS).contains(&args.points) {
        return fail_usage(format!(
            "--points is {}; a surface takes 2 to {MAX_POINTS} points per axis",
            args.points
        ));
    }
    let inputs: Vec<&str> = plan.inputs.iter().map(|v| plan.var(*v).name.as_str()).collect();
    let outputs: Vec<&str> = plan.outputs.iter().map(|v| plan.var(*v).name.as_str()).collect();
    let input = |name: &str| {
        inputs.iter().position(|n| *n == name).ok_or_else(|| super::suggest::unknown("input", name, &inputs))
    };
    let found = (|| -> Result<(usize, usize, usize), String> {
        let o = outputs
            .iter()
            .position(|n| n == output)
            .ok_or_else(|| super::suggest::unknown("output", output, &outputs))?;
        let (xi, yi) = (input(x)?, input(y)?);
        if xi == yi {
            return Err(format!("--x and --y are both `{x}`: a surface needs two inputs"));
        }
        Ok((o, xi, yi))
    })();
    let (o, xi, yi) = match found {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    let mut fixed: Vec<f64> =
        plan.inputs.iter().map(|v| (plan.var(*v).min + plan.var(*v).max) / 2.0).collect();
    let mut given = vec![false; fixed.len()];
    for f in &args.fix {
        let Some((name, value)) = f.split_once('=') else {
            return fail_usage(format!("`--fix {f}`: expected NAME=VALUE"));
        };
        let k = match input(name.trim()) {
            Ok(k) => k,
            Err(e) => return fail(e),
        };
        if k == xi || k == yi {
            return fail(format!(
                "`{}` is an axis of the surface; --fix holds the other inputs",
                name.trim()
            ));
        }
        if std::mem::replace(&mut given[k], true) {
            return fail(format!("`{}` is fixed twice; give each input once", name.trim()));
        }
        match super::values::parse(value) {
            Some(v) => fixed[k] = v,
            None => return fail(format!("`--fix {f}`: `{value}` is not a number")),
        }
    }
    let mut engine = match plan.validated() {
        Ok(p) => Engine::new(p),
        Err(e) => return fail(format!("`{}`: {e}", args.file)),
    };
    let surface = match Surface::compute(&mut engine, o, xi, yi, &fixed, args.points) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    if args.contours > MAX_CONTOURS {
        return fail_usage(format!(
            "--contours is {}; a surface takes 0 to {MAX_CONTOURS} lines",
            args.contours
        ));
    }
    let svg = match surface.svg(args.contours) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let csv_path = std::path::Path::new(out).with_extension("csv");
    let csv_path = csv_path.to_string_lossy();
    if csv_path == *out {
        return fail_usage(format!("-o `{out}` would be overwritten by the CSV: name the SVG OUT.svg"));
    }
    let code = write_out(Some(out), &svg);
    if code != ExitCode::SUCCESS {
        return code;
    }
    let code = write_out(Some(&csv_path), &surface.csv());
    if code == ExitCode::SUCCESS {
        eprintln!("wrote {out} and {csv_path}");
    }
    code
}

/// The behavior DAG, annotated with one evaluation when `--set` gives the inputs.
fn hierarchy(plan: &fzb::plan::Plan, args: &PlotArgs) -> ExitCode {
    if plan.flat.is_some() {
        return fail_usage(format!(
            "`{}` is an imported engine: it has no behavior hierarchy; give --variable V or --surface OUTPUT",
            args.file
        ));
    }
    let eval = if args.set.is_empty() {
        None
    } else {
        let inputs = match super::eval::inputs_from_sets(plan, &args.set) {
            Ok(v) => v,
            Err(e) => return fail(e),
        };
        let mut engine = match plan.clone().validated() {
            Ok(p) => Engine::new(p),
            Err(e) => return fail(format!("`{}`: {e}", args.file)),
        };
        match plot::Evaluation::run(&mut engine, &inputs) {
            Ok(e) => Some(e),
            Err(e) => return fail(e),
        }
    };
    match plot::hierarchy_svg(plan, eval.as_ref()) {
        Ok(svg) => write_out(args.output.as_deref(), &svg),
        Err(e) => fail(e),
    }
}
