//! `check(label, value, expected, tol)`: paper-vs-relmo checks and their closing table.

use std::fmt::Write as _;

/// One recorded check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// What is checked ("Table 1 c1").
    pub label: String,
    /// The paper's number.
    pub paper: f64,
    /// relmo's number.
    pub relmo: f64,
    /// Allowed absolute difference.
    pub tol: f64,
}

impl CheckRow {
    /// |relmo - paper|.
    pub fn diff(&self) -> f64 {
        (self.relmo - self.paper).abs()
    }

    /// Passed: finite and within tolerance.
    pub fn ok(&self) -> bool {
        self.relmo.is_finite() && self.diff() <= self.tol
    }

    /// The one-line report printed when the check runs.
    pub fn line(&self) -> String {
        format!(
            "check {}: relmo {} vs paper {} (|diff| {:.3e}, tol {}) {}",
            self.label,
            fmt_num(self.relmo),
            fmt_num(self.paper),
            self.diff(),
            fmt_num(self.tol),
            if self.ok() { "ok" } else { "FAILED" }
        )
    }
}

/// The table printed at the end of `relmo run`.
pub fn table(rows: &[CheckRow]) -> String {
    let header = ["label", "paper", "relmo", "|diff|", "tol", "ok"];
    let cells: Vec<[String; 6]> = rows
        .iter()
        .map(|r| {
            [
                r.label.clone(),
                fmt_num(r.paper),
                fmt_num(r.relmo),
                format!("{:.3e}", r.diff()),
                fmt_num(r.tol),
                if r.ok() { "ok".into() } else { "FAILED".into() },
            ]
        })
        .collect();
    let mut widths = header.map(str::len);
    for row in &cells {
        for (w, c) in widths.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut out = String::new();
    let line = |out: &mut String, row: &[String]| {
        let parts: Vec<String> = row.iter().zip(widths).map(|(c, w)| format!("{c:<w$}")).collect();
        let _ = writeln!(out, "{}", parts.join(" | ").trim_end());
    };
    line(&mut out, &header.map(String::from));
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    let _ = writeln!(out, "{}", rule.join("-|-"));
    for row in &cells {
        line(&mut out, row);
    }
    let failed = rows.iter().filter(|r| !r.ok()).count();
    let _ = write!(
        out,
        "checks: {} of {} within tolerance{}",
        rows.len() - failed,
        rows.len(),
        if failed > 0 { format!(", {failed} FAILED") } else { String::new() }
    );
    out
}

/// A number for people: plain decimals for moderate magnitudes, otherwise scientific, at up
/// to 10 significant digits with trailing zeros dropped.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-4..1e7).contains(&a) {
        let digits = (9 - a.log10().floor() as i32).clamp(0, 14) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.9e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{}", m.trim_end_matches('0').trim_end_matches('.'), e)
            }
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well() {
        assert_eq!(fmt_num(4.3), "4.3");
        assert_eq!(fmt_num(-0.014), "-0.014");
        assert_eq!(fmt_num(std::f64::consts::PI), "3.141592654");
        assert_eq!(fmt_num(5.2e-6), "5.2e-6");
        assert_eq!(fmt_num(384400.0), "384400");
        assert_eq!(fmt_num(0.0), "0");
    }

    #[test]
    fn table_marks_failures() {
        let rows = vec![
            CheckRow { label: "a".into(), paper: 1.0, relmo: 1.01, tol: 0.1 },
            CheckRow { label: "b".into(), paper: 1.0, relmo: 2.0, tol: 0.1 },
        ];
        let t = table(&rows);
        assert!(t.contains("FAILED"));
        assert!(t.ends_with("checks: 1 of 2 within tolerance, 1 FAILED"));
        assert!(!rows[1].ok() && rows[0].ok());
    }
}
