//! CSV text: one header row, no comment lines, numbers at full precision.

/// A number in its shortest decimal form that reads back as the same `f64` (Rust's `Display`
/// between 1e-5 and 1e16, the exponent form `1.5e-7` outside, where `Display` would print
/// long runs of zeros). Non-finite values print as `nan`, `inf`, `-inf`.
pub fn number(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// CSV text of a header and rows of numbers (see [`number`]), written by the `csv` crate
/// (quoting where a name needs it).
pub fn csv_text<R: IntoIterator<Item = f64>>(
    header: &[String],
    rows: impl IntoIterator<Item = R>,
) -> String {
    let rows = rows.into_iter().map(|r| r.into_iter().map(number).collect::<Vec<_>>());
    csv_cells(header, rows)
}

/// CSV text of a header and rows of cells already rendered.
pub fn csv_cells(header: &[String], rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing into memory cannot fail; a row of another length is the caller's defect and
    // the `csv` crate refuses it, which `expect` turns into a guarded internal error.
    w.write_record(header).expect("CSV header");
    for row in rows {
        w.write_record(&row).expect("CSV row of the header's length");
    }
    String::from_utf8(w.into_inner().expect("CSV buffer")).expect("CSV of UTF-8 cells")
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_read_back_exactly() {
        for x in [0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 1e-7, -2.5e-300, 6.02e23, 1e16, 123456.789] {
            let s = number(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{x}: {s}");
            assert!(s.len() <= 24, "{s}");
        }
        assert_eq!(number(1.0), "1");
        assert_eq!(number(1e-7), "1e-7");
    }
}
