//! An SVG line chart of a run: best and mean training fitness and the best-of-generation's
//! validation fitness per generation (drawn by [`crate::chart`]).

use super::{Generation, INVALID_FITNESS};
use crate::chart::{Chart, Series};

/// One plotted line: its legend, colour and value per generation.
type Line = (&'static str, &'static str, fn(&Generation) -> f64);

pub fn svg(history: &[Generation], title: &str) -> String {
    let lines: [Line; 3] = [
        ("best (train)", "#1f77b4", |g| g.best_train),
        ("mean (train)", "#aec7e8", |g| g.mean_train),
        ("best-of-generation (validation)", "#d62728", |g| g.validation),
    ];
    let series = lines
        .iter()
        .map(|(name, color, f)| {
            let points = history
                .iter()
                .enumerate()
                .map(|(i, g)| (i as f64, if f(g) > INVALID_FITNESS { f(g) } else { f64::NAN }))
                .collect();
            Series::new(*name, *color, points)
        })
        .collect();
    Chart {
        title: title.into(),
        x_label: "generation".into(),
        y_label: "fitness".into(),
        log_x: false,
        series,
    }
    .svg()
}
