//! `fzb ge map`: map a genome through a BNF grammar file.
//!
//! The grammar is read in PonyGE2's dialect (`docs/bnf.md`); its diagnostics go to standard
//! error in the `--diagnostics` format, warnings included, and an error exits 1. The result goes
//! to standard output: the phenotype or `INVALID` (text), or one JSON object
//! `{"valid": bool, "phenotype": string|null, "used_codons": int|null}`. An invalid genome is a
//! result, not a failure: it exits 0. `--genomes FILE` maps one genome per line (comma-separated
//! codons, optionally in brackets as Python prints a list) to one result per line, in one
//! process; `--codon-size N` allows codons `0..N` (PonyGE2's `CODON_SIZE`, 100,000 by default
//! there; 256 here, the codons of fzb's own runs).

use std::process::ExitCode;

use fzb::SourceMap;
use fzb::bnf::{self, MapOptions, ParseOptions};

use super::diagnostics::{DiagnosticFlags, JsonTo, fail, has_errors};
use super::files::ResultFormat;

#[derive(clap::Subcommand)]
pub enum GeCommand {
    /// Map a genome (comma-separated codons), or a file of them, through a grammar.
    Map {
        /// The grammar file (.bnf).
        grammar: String,
        /// Codons from 0 to the codon size − 1, comma-separated.
        #[arg(long, required_unless_present = "genomes", conflicts_with = "genomes")]
        genome: Option<String>,
        /// A file of genomes, one per line; one result per line, in the same order.
        #[arg(long, value_name = "FILE")]
        genomes: Option<String>,
        /// Codons are whole numbers below this (PonyGE2's `CODON_SIZE`), at most 2^32.
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u64).range(1..=1 << 32))]
        codon_size: u64,
        /// How many times reading may wrap to the first codon (0: the genome is read once).
        #[arg(long, default_value_t = 0)]
        max_wraps: usize,
        /// Values for `GE_RANGE:NAME` alternatives, `NAME=VALUE`.
        #[arg(long = "ge-range", value_name = "NAME=VALUE")]
        ge_range: Vec<String>,
        /// How the result is printed.
        #[arg(long, value_enum, default_value_t = ResultFormat::Text)]
        format: ResultFormat,
        /// Make what PonyGE2 accepts silently (unclosed quotes, empty alternatives, …) an error.
        #[arg(long)]
        strict: bool,
        /// Whether a rule with one alternative reads a codon (PonyGE2: consume; GRAPE, libGE:
        /// skip).
        #[arg(long, value_enum, default_value_t = UnitRules::Consume)]
        unit_rules: UnitRules,
        /// At most this many non-terminal expansions; a derivation needing more is invalid.
        #[arg(long, default_value_t = bnf::DEFAULT_MAX_EXPANSIONS)]
        max_expansions: usize,
        #[command(flatten)]
        diagnostics: DiagnosticFlags,
    },
}

/// Whether a rule with one alternative reads a codon.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum UnitRules {
    Consume,
    Skip,
}

pub fn run(cmd: &GeCommand) -> ExitCode {
    match cmd {
        GeCommand::Map {
            grammar,
            genome,
            genomes,
            codon_size,
            max_wraps,
            ge_range,
            format,
            strict,
            unit_rules,
            max_expansions,
            diagnostics,
        } => {
            let options = MapOptions {
                max_wraps: *max_wraps,
                max_expansions: *max_expansions,
                unit_rules_consume: *unit_rules == UnitRules::Consume,
            };
            let genomes = match (genome, genomes) {
                (Some(g), _) => Genomes::One(g.clone()),
                (None, Some(file)) => Genomes::File(file.clone()),
                (None, None) => return fail("give --genome or --genomes"),
            };
            let json = *format == ResultFormat::Json;
            map(grammar, &genomes, *codon_size, ge_range, *strict, options, json, diagnostics)
        }
    }
}

/// Where the genomes come from.
enum Genomes {
    One(String),
    File(String),
}

/// Codons from `12,250,7` (spaces allowed; `[12, 250, 7]` too), each below `size`.
fn codons(text: &str, size: u64) -> Result<Vec<u32>, String> {
    let text = text.trim();
    let text = text.strip_prefix('[').and_then(|t| t.strip_suffix(']')).unwrap_or(text);
    let genome = text
        .split(',')
        .map(|c| {
            let c = c.trim();
            c.parse::<u32>()
                .ok()
                .filter(|&v| u64::from(v) < size)
                .ok_or_else(|| format!("codon `{c}` is not a whole number from 0 to {}", size - 1))
        })
        .collect::<Result<Vec<u32>, String>>()?;
    if genome.is_empty() {
        return Err("the genome needs at least one codon".into());
    }
    Ok(genome)
}

/// `codons` without allocating per codon: digits, commas, spaces and tabs, optionally in
/// brackets; `None` for anything else (then `codons` says what is wrong).
fn codons_fast(text: &str, size: u64) -> Option<Vec<u32>> {
    let text = text.trim();
    let text = text.strip_prefix('[').and_then(|t| t.strip_suffix(']')).unwrap_or(text);
    let bytes = text.as_bytes();
    let n = bytes.len();
    let mut out = Vec::with_capacity(n / 3 + 1);
    let blank = |b: u8| b == b' ' || b == b'\t';
    let mut i = 0;
    // Per codon: blanks, digits (a tight loop: reading is most of `ge map --genomes`' work; at
    // most 19 digits cannot overflow a u64, and the range is checked once), blanks, a comma.
    loop {
        while i < n && blank(bytes[i]) {
            i += 1;
        }
        let (first, mut value) = (i, 0u64);
        while i < n {
            let d = bytes[i].wrapping_sub(b'0');
            if d >= 10 {
                break;
            }
            value = value.wrapping_mul(10).wrapping_add(u64::from(d));
            i += 1;
        }
        let digits = i - first;
        if digits == 0 || digits > 19 || value >= size {
            return None;
        }
        out.push(value as u32);
        while i < n && blank(bytes[i]) {
            i += 1;
        }
        if i == n {
            return Some(out);
        }
        if bytes[i] != b',' {
            return None;
        }
        i += 1;
    }
}

/// Every genome to map, in order (a bad line is an error naming it).
fn read_genomes(genomes: &Genomes, size: u64) -> Result<Vec<Vec<u32>>, String> {
    match genomes {
        Genomes::One(text) => Ok(vec![codons_fast(text, size).map_or_else(|| codons(text, size), Ok)?]),
        Genomes::File(path) => {
            let text = super::read::text(path).map_err(|e| format!("cannot read `{path}`: {e}"))?;
            text.lines()
                .enumerate()
                .map(|(k, line)| match codons_fast(line, size) {
                    Some(genome) => Ok(genome),
                    None => codons(line, size).map_err(|e| format!("`{path}` line {}: {e}", k + 1)),
                })
                .collect()
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn map(
    path: &str,
    genomes: &Genomes,
    codon_size: u64,
    ge_range: &[String],
    strict: bool,
    options: MapOptions,
    json: bool,
    flags: &DiagnosticFlags,
) -> ExitCode {
    let genomes = match read_genomes(genomes, codon_size) {
        Ok(g) => g,
        Err(e) => return fail(e),
    };
    let parse_options = match (ParseOptions { strict, ..ParseOptions::default() })
        .with_ranges(ge_range.iter().map(String::as_str))
    {
        Ok(o) => o,
        Err(e) => return fail(e),
    };
    let bytes = match super::read::bytes(path) {
        Ok(b) => b,
        Err(e) => return fail(format!("cannot read `{path}`: {e}")),
    };
    let mut sources = SourceMap::new();
    // Nothing of a file that is not text is shown (it may be anything): its diagnostic points at
    // the start of an empty source.
    let file = sources.add(path, std::str::from_utf8(&bytes).unwrap_or(""));
    let parsed = bnf::parse::parse_bytes(file, &bytes, &parse_options);
    // Always standard error: standard output holds the result.
    flags.output().print_to(&parsed.diagnostics, &sources, JsonTo::Stderr);
    let Some(grammar) = parsed.grammar else {
        return has_errors(path, &parsed.diagnostics);
    };
    let compiled = match grammar.compile() {
        Ok(c) => c,
        Err(e) => return fail(format!("`{path}`: {e}")),
    };
    // Results are written in blocks, not a write per line.
    let mut out = String::new();
    for genome in &genomes {
        let mapped = bnf::map_codons(&compiled, genome, options);
        if json {
            let phenotype = match &mapped.phenotype {
                Some(p) => serde_json::Value::String(p.clone()).to_string(),
                None => "null".into(),
            };
            let used = if mapped.valid() { mapped.used_codons.to_string() } else { "null".into() };
            let valid = mapped.valid();
            out.push_str(&format!(
                "{{\"valid\": {valid}, \"phenotype\": {phenotype}, \"used_codons\": {used}}}\n"
            ));
        } else {
            out.push_str(mapped.phenotype.as_deref().unwrap_or("INVALID"));
            out.push('\n');
        }
        if out.len() >= 1 << 16 {
            print!("{out}");
            out.clear();
        }
    }
    print!("{out}");
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::{codons, codons_fast};

    #[test]
    fn the_fast_reader_reads_what_the_plain_one_reads() {
        for text in [
            "1,2,3",
            " 12 , 250,7 ",
            "[1, 2, 0, 1]",
            "0",
            "99999",
            "1,,2",
            "1 2",
            "x",
            "",
            "1,",
            "[]",
            "100000",
            "4294967296",
            "00012,7",
            "1 ,2",
            "1, 2 3",
            "\t4\t,5",
            "99999,100000",
            "9999999999999999999",
            "12345678901234567890123",
            "1,2,",
            ",1",
        ] {
            let plain = codons(text, 100_000).ok();
            let fast = codons_fast(text, 100_000);
            assert_eq!(fast, plain, "{text:?}");
        }
        assert_eq!(codons_fast("255,256", 256), None);
    }
}
