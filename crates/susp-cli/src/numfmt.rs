//! Numbers in tables and messages: six decimals for ordinary magnitudes, exponent form for the
//! extreme ones (`{:.6}` of 1e300 is a 308-character cell). JSON output keeps its numbers as
//! they are (shortest round-trip).

/// A table cell: `{:.6}` for magnitudes in [1e-4, 1e9) and for zero, `{:.6e}` otherwise
/// (`1.234568e12`, `3.000000e-9`), non-finite values as `-`.
pub fn cell(x: f64) -> String {
    if !x.is_finite() {
        "-".into()
    } else if x == 0.0 || (1e-4..1e9).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

/// A value in a message: the shortest round-trip decimal, in exponent form when long.
pub fn text(x: f64) -> String {
    susp_core::scenario::number_text(x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn extreme_magnitudes_are_short() {
        assert_eq!(super::cell(1.5), "1.500000");
        assert_eq!(super::cell(0.0), "0.000000");
        assert_eq!(super::cell(1e300), "1.000000e300");
        assert_eq!(super::cell(-2.5e-9), "-2.500000e-9");
        assert_eq!(super::text(1e300), "1e300");
        assert_eq!(super::text(0.25), "0.25");
    }
}
