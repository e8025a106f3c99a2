//! The JSON of JPL's Three-Body Periodic Orbits API (version 1.0,
//! `periodic_orbits.api?sys=earth-moon&family=halo&libr=1&branch=N`, saved to a file):
//!
//! ```json
//! { "signature": { "source": "NASA/JPL Three-Body Periodic Orbits API", "version": "1.0" },
//!   "system": { "name": "earth-moon", "mass_ratio": "1.215058560962404E-2",
//!               "lunit": "389703.264829278", "tunit": "382981.289129055", ... },
//!   "family": "halo", "libration_point": "1", "branch": "N", "count": "3",
//!   "fields": ["x", "y", "z", "vx", "vy", "vz", "jacobi", "period", "stability"],
//!   "data": [["0.82338...", "0.0", ...], ...] }
//! ```
//!
//! The API writes its numbers as strings; plain JSON numbers are read too. Columns are found
//! by their names in `fields`, so their order does not matter. Every refusal names the field,
//! and the row (1-based, as counted in `data`) where one is wrong.

use crate::astro::Vec6;
use serde_json::Value;

/// The columns a row must have, by their names in `fields`.
pub const FIELDS: [&str; 9] = ["x", "y", "z", "vx", "vy", "vz", "jacobi", "period", "stability"];

/// Rows read at most (the API serves a few thousand for the largest families).
pub const MAX_ROWS: usize = 100_000;

/// One published orbit: the state at its epoch (rotating frame, LU, LU/TU), its period (TU),
/// Jacobi constant and stability index, as the catalogue gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// The state at the epoch.
    pub state: Vec6,
    /// Jacobi constant.
    pub jacobi: f64,
    /// Period, TU.
    pub period: f64,
    /// Stability index.
    pub stability: f64,
}

/// A catalogue file: the system and the rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Catalogue {
    /// `system.name` ("earth-moon"), if given.
    pub system: Option<String>,
    /// `system.mass_ratio`.
    pub mass_ratio: f64,
    /// `system.lunit`, km.
    pub lunit: f64,
    /// `system.tunit`, s.
    pub tunit: f64,
    /// `system.radius_secondary`, km, if given.
    pub radius_secondary: Option<f64>,
    /// `family`, `libration_point` and `branch` as given (empty when absent).
    pub family: String,
    /// `libration_point`.
    pub libration_point: String,
    /// `branch`.
    pub branch: String,
    /// The rows of `data`.
    pub rows: Vec<Row>,
}

/// Why a file is not a catalogue: the field (`system.mass_ratio`, `data[3].period`) and what
/// is wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("not a JPL periodic-orbit file: {field}: {why}")]
pub struct JplError {
    /// The field, with the row where one is meant.
    pub field: String,
    /// What is wrong.
    pub why: String,
}

fn fail(field: impl Into<String>, why: impl Into<String>) -> JplError {
    JplError { field: field.into(), why: why.into() }
}

/// A number given as a JSON number or as a string holding one (the API's form); finite.
fn real(v: &Value, field: &str) -> Result<f64, JplError> {
    let x = match v {
        Value::Number(n) => n.as_f64(),
        Value::String(s) => s.trim().parse::<f64>().ok(),
        _ => None,
    }
    .ok_or_else(|| fail(field, format!("expected a number, got {}", shown(v))))?;
    if !x.is_finite() {
        return Err(fail(field, format!("{x} is not finite")));
    }
    Ok(x)
}

fn shown(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 40 {
        format!("{}...", &s[..s.char_indices().nth(37).map_or(s.len(), |(i, _)| i)])
    } else {
        s
    }
}

fn text(v: Option<&Value>) -> String {
    match v {
        Some(Value::String(s)) => s.clone(),
        Some(Value::Number(n)) => n.to_string(),
        _ => String::new(),
    }
}

/// Read a catalogue from the file's text.
pub fn parse(json: &str) -> Result<Catalogue, JplError> {
    let root: Value = serde_json::from_str(json).map_err(|e| {
        fail(format!("line {}, column {}", e.line(), e.column()), format!("not JSON ({e})"))
    })?;
    let root = root.as_object().ok_or_else(|| fail("(top level)", "expected a JSON object"))?;
    if let Some(Value::String(msg)) = root.get("message") {
        if !root.contains_key("data") {
            return Err(fail("message", format!("the API answered with an error: {msg}")));
        }
    }
    let signature = root.get("signature").ok_or_else(|| {
        fail("signature", "missing (a file saved from the JPL periodic_orbits API has one)")
    })?;
    let source = text(signature.get("source"));
    if !source.contains("Periodic Orbits") {
        return Err(fail(
            "signature.source",
            format!("\"{source}\" is not the Three-Body Periodic Orbits API"),
        ));
    }
    let system = root.get("system").and_then(Value::as_object).ok_or_else(|| {
        fail("system", "missing or not an object (with mass_ratio, lunit, tunit)")
    })?;
    let sys = |k: &str| -> Result<f64, JplError> {
        let f = format!("system.{k}");
        real(system.get(k).ok_or_else(|| fail(&f, "missing"))?, &f)
    };
    let mass_ratio = sys("mass_ratio")?;
    if !(mass_ratio > 0.0 && mass_ratio <= 0.5) {
        return Err(fail("system.mass_ratio", format!("{mass_ratio} is not in (0, 0.5]")));
    }
    let (lunit, tunit) = (sys("lunit")?, sys("tunit")?);
    for (k, v) in [("system.lunit", lunit), ("system.tunit", tunit)] {
        if v <= 0.0 {
            return Err(fail(k, format!("{v} must be > 0")));
        }
    }
    let radius_secondary = match system.get("radius_secondary") {
        Some(v) => Some(real(v, "system.radius_secondary")?),
        None => None,
    };
    let fields = root
        .get("fields")
        .and_then(Value::as_array)
        .ok_or_else(|| fail("fields", "missing or not an array of column names"))?;
    let names: Vec<String> = fields.iter().map(|f| text(Some(f))).collect();
    let mut column = [0usize; 9];
    for (k, want) in FIELDS.iter().enumerate() {
        column[k] = names.iter().position(|n| n == want).ok_or_else(|| {
            fail("fields", format!("no column \"{want}\" (has: {})", names.join(", ")))
        })?;
    }
    let data = root
        .get("data")
        .and_then(Value::as_array)
        .ok_or_else(|| fail("data", "missing or not an array of rows"))?;
    if data.is_empty() {
        return Err(fail("data", "no rows (the query matched no orbit)"));
    }
    if data.len() > MAX_ROWS {
        return Err(fail(
            "data",
            format!("{} rows, more than the limit of {MAX_ROWS}", data.len()),
        ));
    }
    if let Some(count) = root.get("count") {
        let n = real(count, "count")?;
        if n != data.len() as f64 {
            return Err(fail("count", format!("{n} but data has {} rows", data.len())));
        }
    }
    let mut rows = Vec::with_capacity(data.len());
    for (r, row) in data.iter().enumerate() {
        let at = |name: &str| format!("data row {} ({name})", r + 1);
        let cells = row.as_array().ok_or_else(|| fail(at("row"), "expected an array"))?;
        if cells.len() != names.len() {
            return Err(fail(
                at("row"),
                format!("{} values for {} fields", cells.len(), names.len()),
            ));
        }
        let mut v = [0.0; 9];
        for (k, name) in FIELDS.iter().enumerate() {
            v[k] = real(&cells[column[k]], &at(name))?;
        }
        if v[7] <= 0.0 {
            return Err(fail(at("period"), format!("{} must be > 0", v[7])));
        }
        rows.push(Row {
            state: Vec6::new(v[0], v[1], v[2], v[3], v[4], v[5]),
            jacobi: v[6],
            period: v[7],
            stability: v[8],
        });
    }
    Ok(Catalogue {
        system: system.get("name").map(|n| text(Some(n))).filter(|n| !n.is_empty()),
        mass_ratio,
        lunit,
        tunit,
        radius_secondary,
        family: text(root.get("family")),
        libration_point: text(root.get("libration_point")),
        branch: text(root.get("branch")),
        rows,
    })
}
