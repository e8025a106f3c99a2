//! `check(label, value, expected, tol)` records a paper check (the expected value is a number
//! printed in a paper); `invariant(label, value, expected, tol)` records a self-consistency
//! check (relmo against itself, an identity, a value derived here). `relmo run` prints them as
//! two separately titled tables; a failure in either fails the run, but only paper checks are
//! counted as reproductions of a paper.

use std::fmt::Write as _;

/// What a check compares against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckKind {
    /// A number printed in a paper (`check`).
    Paper,
    /// A self-consistency check: an identity, relmo against itself, a derived value (`invariant`).
    Invariant,
}

/// One recorded check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRow {
    /// Paper check or self-consistency check.
    pub kind: CheckKind,
    /// What is checked ("Table 1 c1").
    pub label: String,
    /// The expected number: the paper's for a paper check.
    pub paper: f64,
    /// relmo's number.
    pub relmo: f64,
    /// Allowed absolute difference.
    pub tol: f64,
}

impl CheckRow {
    /// A paper check.
    pub fn paper(label: impl Into<String>, relmo: f64, paper: f64, tol: f64) -> Self {
        CheckRow { kind: CheckKind::Paper, label: label.into(), paper, relmo, tol }
    }

    /// A self-consistency check.
    pub fn invariant(label: impl Into<String>, relmo: f64, expected: f64, tol: f64) -> Self {
        CheckRow { kind: CheckKind::Invariant, label: label.into(), paper: expected, relmo, tol }
    }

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
        let (what, against) = match self.kind {
            CheckKind::Paper => ("check", "paper"),
            CheckKind::Invariant => ("invariant", "expected"),
        };
        format!(
            "{what} {}: relmo {} vs {against} {} (|diff| {:.3e}, tol {}) {}",
            self.label,
            fmt_num(self.relmo),
            fmt_num(self.paper),
            self.diff(),
            fmt_num(self.tol),
            if self.ok() { "ok" } else { "FAILED" }
        )
    }
}

/// The tables printed at the end of `relmo run`: the paper checks, then (if any) the
/// self-consistency checks, each with its own title and tally.
pub fn table(rows: &[CheckRow]) -> String {
    let paper: Vec<&CheckRow> = rows.iter().filter(|r| r.kind == CheckKind::Paper).collect();
    let invariants: Vec<&CheckRow> =
        rows.iter().filter(|r| r.kind == CheckKind::Invariant).collect();
    let mut parts = Vec::new();
    if !paper.is_empty() || invariants.is_empty() {
        parts.push(section(
            "paper checks (expected: a number printed in the paper)",
            "paper",
            "paper checks",
            &paper,
        ));
    }
    if !invariants.is_empty() {
        parts.push(section(
            "self-consistency checks (not paper values)",
            "expected",
            "self-consistency checks",
            &invariants,
        ));
    }
    parts.join("\n\n")
}

fn section(title: &str, expected: &str, tally: &str, rows: &[&CheckRow]) -> String {
    let header = ["label", expected, "relmo", "|diff|", "tol", "ok"];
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
    let _ = writeln!(out, "{title}");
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
        "{tally}: {} of {} within tolerance{}",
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
        let rows = vec![CheckRow::paper("a", 1.01, 1.0, 0.1), CheckRow::paper("b", 2.0, 1.0, 0.1)];
        let t = table(&rows);
        assert!(t.contains("FAILED"));
        assert!(t.ends_with("paper checks: 1 of 2 within tolerance, 1 FAILED"));
        assert!(!rows[1].ok() && rows[0].ok());
        assert!(!t.contains("self-consistency"));
    }

    #[test]
    fn invariants_have_their_own_table() {
        let rows = vec![
            CheckRow::paper("Table 1 c1", 4.30168, 4.3, 0.05),
            CheckRow::invariant("norm kept", 1.0 + 1e-9, 1.0, 1e-12),
            CheckRow::invariant("closes", 1e-13, 0.0, 1e-10),
        ];
        let t = table(&rows);
        let (paper, rest) = t.split_once("\n\n").expect("two tables");
        assert!(paper.starts_with("paper checks"));
        assert!(paper.contains("Table 1 c1") && !paper.contains("norm kept"));
        assert!(paper.ends_with("paper checks: 1 of 1 within tolerance"));
        assert!(rest.starts_with("self-consistency checks"));
        assert!(rest.contains("| expected |"));
        assert!(rest.ends_with("self-consistency checks: 1 of 2 within tolerance, 1 FAILED"));
        assert!(rows[1].line().starts_with("invariant norm kept: relmo"));
        assert!(rows[1].line().ends_with("FAILED"));
    }
}
