//! Small text helpers shared by the FLL, FCL and FLD readers and the writers: words with their
//! byte ranges, numbers as fuzzylite reads and writes them, did-you-mean.

use std::ops::Range;

/// Whitespace-separated words of `text` (which starts at byte `base` of its file).
pub(super) fn words(text: &str, base: usize) -> Vec<(&str, Range<usize>)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices() {
        match (c.is_whitespace(), start) {
            (true, Some(s)) => {
                out.push((&text[s..i], base + s..base + i));
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((&text[s..], base + s..base + text.len()));
    }
    out
}

/// A number as fuzzylite reads it: decimal, exponent, `nan`, `inf`, `-inf` (any case).
pub(super) fn number(word: &str) -> Option<f64> {
    let w = word.strip_prefix('+').unwrap_or(word);
    if w.is_empty() || w.starts_with(['+', '-']) && w.len() == 1 {
        return None;
    }
    let ok = w.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+'));
    if !ok {
        return None;
    }
    w.parse::<f64>().ok()
}

/// A number as FLL and FLD write it: `nan`, `inf`, `-inf`, or shortest round-trip decimal
/// (`decimals` fixed decimals instead when given).
pub(super) fn format_number(x: f64, decimals: Option<usize>) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    match decimals {
        Some(d) => format!("{x:.d$}"),
        None => {
            let s = format!("{x}");
            if s == "-0" { "0".into() } else { s }
        }
    }
}

/// The candidate closest to `name` by edit distance, if it is close enough to be a likely typo.
pub(super) fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    let mut sorted: Vec<&str> = candidates.into_iter().collect();
    sorted.sort_unstable();
    for c in sorted {
        let d = distance(&name.to_lowercase(), &c.to_lowercase());
        let limit = (name.chars().count().max(c.chars().count()) / 3).max(1);
        if d <= limit && best.is_none_or(|(b, _)| d < b) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = if ca == *cb { prev } else { 1 + prev.min(row[j]).min(row[j + 1]) };
            prev = cur;
        }
    }
    row[b.len()]
}

/// `did you mean `x`?` or nothing.
pub(super) fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    closest(name, candidates).map(|c| format!("did you mean `{c}`?"))
}

/// The message for a term `ty` of `n` parameters (and an optional height) given `found`.
pub(super) fn parameter_count(ty: &str, n: usize, found: usize) -> String {
    format!("`{ty}` takes {n} parameters (or {} with a height), found {found}", n + 1)
}

/// The message for a linear term `ty` of an engine with `inputs` inputs given `found`
/// coefficients.
pub(super) fn linear_count(ty: &str, inputs: usize, found: usize) -> String {
    format!("`{ty}` takes a coefficient per input and a constant ({} at most), found {found}", inputs + 1)
}

/// Whether `name` is an identifier in the sense of FLL, FCL and `.fzb`.
pub(super) fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_like_fuzzylite() {
        assert_eq!(number("0.500"), Some(0.5));
        assert_eq!(number("-1e-3"), Some(-0.001));
        assert!(number("nan").unwrap().is_nan());
        assert_eq!(number("-inf"), Some(f64::NEG_INFINITY));
        assert_eq!(number("+2"), Some(2.0));
        assert_eq!(number("x"), None);
        assert_eq!(number("-"), None);
        assert_eq!(number("1,5"), None);
    }

    #[test]
    fn words_keep_their_offsets() {
        let w = words("  ab  c", 10);
        assert_eq!(w, vec![("ab", 12..14), ("c", 16..17)]);
    }

    #[test]
    fn suggestions_are_close_names() {
        assert_eq!(closest("servce", ["service", "food"]), Some("service"));
        assert_eq!(closest("zzz", ["service", "food"]), None);
    }
}
