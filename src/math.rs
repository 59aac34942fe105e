//! Checked arithmetic expressions: constants, `function(…)` membership bodies and sensors.
//!
//! `check` lowers AST expressions into [`MathExpr`], resolving names into [`Leaf`]s that fit the
//! context (only `x` in a function term, only state and priorities in a sensor, nothing in a
//! constant). Evaluation takes the leaf values from the caller and never allocates.

use serde::{Deserialize, Serialize};

/// A value an expression reads from outside.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Leaf {
    /// The argument `x` of a `function(…)` term.
    X,
    /// A state variable (input or sensor), by variable index.
    Var(u32),
    /// The adaptive priority of a behavior, by behavior index.
    Priority(u32),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MathFn {
    Abs,
    Sqrt,
    Exp,
    Log,
    Log10,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Floor,
    Ceil,
    Round,
    Pow,
    Min,
    Max,
    Clamp,
    Scale,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Neq,
}

impl MathFn {
    /// The function of a name and the number of arguments it takes (`None`: one or more).
    pub fn lookup(name: &str) -> Option<(MathFn, Option<usize>)> {
        use MathFn::*;
        Some(match name {
            "abs" => (Abs, Some(1)),
            "sqrt" => (Sqrt, Some(1)),
            "exp" => (Exp, Some(1)),
            "log" => (Log, Some(1)),
            "log10" => (Log10, Some(1)),
            "sin" => (Sin, Some(1)),
            "cos" => (Cos, Some(1)),
            "tan" => (Tan, Some(1)),
            "asin" => (Asin, Some(1)),
            "acos" => (Acos, Some(1)),
            "atan" => (Atan, Some(1)),
            "floor" => (Floor, Some(1)),
            "ceil" => (Ceil, Some(1)),
            "round" => (Round, Some(1)),
            "pow" => (Pow, Some(2)),
            "min" => (Min, None),
            "max" => (Max, None),
            "clamp" => (Clamp, Some(3)),
            "scale" => (Scale, Some(5)),
            "lt" => (Lt, Some(2)),
            "le" => (Le, Some(2)),
            "gt" => (Gt, Some(2)),
            "ge" => (Ge, Some(2)),
            "eq" => (Eq, Some(2)),
            "neq" => (Neq, Some(2)),
            _ => return None,
        })
    }

    /// Names accepted by [`MathFn::lookup`], for suggestions.
    pub const NAMES: &'static [&'static str] = &[
        "abs", "sqrt", "exp", "log", "log10", "sin", "cos", "tan", "asin", "acos", "atan", "floor", "ceil",
        "round", "pow", "min", "max", "clamp", "scale", "lt", "le", "gt", "ge", "eq", "neq",
    ];
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Rem,
    Pow,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MathExpr {
    Const(f64),
    Leaf(Leaf),
    Neg(Box<MathExpr>),
    Binary(BinOp, Box<MathExpr>, Box<MathExpr>),
    Call(MathFn, Vec<MathExpr>),
}

fn truth(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

impl MathExpr {
    /// Evaluates with `leaf` giving the value of every leaf.
    pub fn eval(&self, leaf: &dyn Fn(Leaf) -> f64) -> f64 {
        match self {
            MathExpr::Const(c) => *c,
            MathExpr::Leaf(l) => leaf(*l),
            MathExpr::Neg(e) => -e.eval(leaf),
            MathExpr::Binary(op, a, b) => {
                let (a, b) = (a.eval(leaf), b.eval(leaf));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                    BinOp::Rem => a % b,
                    BinOp::Pow => a.powf(b),
                }
            }
            MathExpr::Call(f, args) => {
                let arg = |i: usize| args.get(i).map_or(f64::NAN, |a| a.eval(leaf));
                match f {
                    MathFn::Abs => arg(0).abs(),
                    MathFn::Sqrt => arg(0).sqrt(),
                    MathFn::Exp => arg(0).exp(),
                    MathFn::Log => arg(0).ln(),
                    MathFn::Log10 => arg(0).log10(),
                    MathFn::Sin => arg(0).sin(),
                    MathFn::Cos => arg(0).cos(),
                    MathFn::Tan => arg(0).tan(),
                    MathFn::Asin => arg(0).asin(),
                    MathFn::Acos => arg(0).acos(),
                    MathFn::Atan => arg(0).atan(),
                    MathFn::Floor => arg(0).floor(),
                    MathFn::Ceil => arg(0).ceil(),
                    MathFn::Round => arg(0).round(),
                    MathFn::Pow => arg(0).powf(arg(1)),
                    MathFn::Min => args.iter().map(|a| a.eval(leaf)).fold(f64::INFINITY, f64::min),
                    MathFn::Max => args.iter().map(|a| a.eval(leaf)).fold(f64::NEG_INFINITY, f64::max),
                    MathFn::Clamp => arg(0).max(arg(1)).min(arg(2)),
                    MathFn::Scale => {
                        let (v, a, b, c, d) = (arg(0), arg(1), arg(2), arg(3), arg(4));
                        c + (v - a) * (d - c) / (b - a)
                    }
                    MathFn::Lt => truth(arg(0) < arg(1)),
                    MathFn::Le => truth(arg(0) <= arg(1)),
                    MathFn::Gt => truth(arg(0) > arg(1)),
                    MathFn::Ge => truth(arg(0) >= arg(1)),
                    MathFn::Eq => truth(arg(0) == arg(1)),
                    MathFn::Neq => truth(arg(0) != arg(1)),
                }
            }
        }
    }

    /// Every leaf the expression reads, in order of appearance.
    pub fn leaves(&self, out: &mut Vec<Leaf>) {
        match self {
            MathExpr::Const(_) => {}
            MathExpr::Leaf(l) => out.push(*l),
            MathExpr::Neg(e) => e.leaves(out),
            MathExpr::Binary(_, a, b) => {
                a.leaves(out);
                b.leaves(out);
            }
            MathExpr::Call(_, args) => args.iter().for_each(|a| a.leaves(out)),
        }
    }
}
