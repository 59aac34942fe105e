//! Helpers shared by the integration tests (each test binary includes this module).

/// `examples/heater.fzb` with the heater's three terms `[off, low, high]` replaced and the
/// hierarchy defuzzifying by `defuzzifier`.
pub fn heater_with(terms: [&str; 3], defuzzifier: &str) -> String {
    let path = format!("{}/examples/heater.fzb", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    text.replace("    off  = triangle(0, 0, 5);", &format!("    off  = {};", terms[0]))
        .replace("    low  = triangle(0, 5, 10);", &format!("    low  = {};", terms[1]))
        .replace("    high = triangle(5, 10, 10);", &format!("    high = {};", terms[2]))
        .replace(
            "    level full;\n}",
            &format!("    level full;\n    operators {{ defuzzifier = {defuzzifier}; }}\n}}"),
        )
}
