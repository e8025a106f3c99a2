//! Text formats of results: CSV and JSON of trajectories ([`ephemeris`]), maneuver plans,
//! modal-constant histories and tables; CCSDS OEM ([`oem`]); calendar epochs ([`epoch`]).
//!
//! The domain core (`astro`) returns data and writes no text formats; this module renders
//! that data, and the script layer writes the files (always through
//! [`crate::output::write`]: atomic, inside `--out`).
//!
//! **CSV rules** (so that `numpy.genfromtxt(names=True)`, pandas and spreadsheets read the
//! files without help): the first line is the header, one name per column with its unit as a
//! suffix (`t_s`, `x_km`, `vx_km_s`; `t_tu`, `x_lu`, `vx_lu_tu` in the CR3BP); no comment
//! lines (what a header cannot say goes into the JSON form); every number in its shortest
//! round-trip decimal form ([`number`]), so reading it back gives the same `f64`.

pub mod ephemeris;
pub mod epoch;
pub mod oem;
pub mod table;

use crate::astro::control::plan::ManeuverPlan;
use crate::astro::modes::osculating::history::ConstantsHistory;
use crate::astro::periodic::families::{Family, FamilyEnd};
use crate::astro::Vec6;
pub use table::{csv_text, number};

/// The units of an exported result: time, length (positions, normalised constants) and speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Units {
    /// Time unit ("s" or "TU").
    pub time: &'static str,
    /// Length unit ("km" or "LU").
    pub length: &'static str,
    /// Speed unit ("km/s" or "LU/TU").
    pub speed: &'static str,
}

impl Units {
    /// km, s, km/s (Keplerian chiefs).
    pub const KEPLER: Units = Units { time: "s", length: "km", speed: "km/s" };
    /// LU, TU, LU/TU (the CR3BP).
    pub const CR3BP: Units = Units { time: "TU", length: "LU", speed: "LU/TU" };

    /// The units of modes whose positions are in `length` ("km" or "LU").
    pub fn of_length(length: &str) -> Units {
        if length == "LU" {
            Units::CR3BP
        } else {
            Units::KEPLER
        }
    }

    /// Column-name suffixes: (time, length, speed), e.g. ("s", "km", "km_s").
    pub fn suffixes(&self) -> (String, String, String) {
        let tag = |u: &str| u.to_ascii_lowercase().replace('/', "_");
        (tag(self.time), tag(self.length), tag(self.speed))
    }

    /// The units as JSON: `{ "t": "s", "length": "km", "speed": "km/s" }`.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({ "t": self.time, "length": self.length, "speed": self.speed })
    }
}

/// The burns as CSV: header `t_s,dv_x_km_s,dv_y_km_s,dv_z_km_s,dv_km_s,dc1_km,..,dc6_km`
/// (`t_tu`, `.._lu_tu`, `.._lu` for a CR3BP plan), one row per burn.
pub fn plan_csv(plan: &ManeuverPlan, units: &Units) -> String {
    let (t, l, v) = units.suffixes();
    let mut header = vec![format!("t_{t}")];
    header.extend(["dv_x", "dv_y", "dv_z", "dv"].iter().map(|n| format!("{n}_{v}")));
    header.extend((1..=6).map(|k| format!("dc{k}_{l}")));
    let rows = plan.burns.iter().map(|b| {
        let mut row = vec![b.t, b.dv[0], b.dv[1], b.dv[2], b.dv.norm()];
        row.extend(b.dc.iter());
        row
    });
    csv_text(&header, rows)
}

/// The plan as JSON: units, frame, c0, target, final constants, total, burns, warnings.
pub fn plan_json(plan: &ManeuverPlan, units: &Units) -> serde_json::Value {
    let v6 = |v: &Vec6| v.iter().copied().collect::<Vec<f64>>();
    serde_json::json!({
        "units": { "t": units.time, "dv": units.speed, "c": units.length },
        "frame": plan.frame,
        "c0": v6(&plan.c0),
        "c_target": v6(&plan.c_target),
        "c_final": v6(&plan.final_constants()),
        "total_dv": plan.total_dv(),
        "count": plan.count(),
        "burns": plan.burns.iter().map(|b| serde_json::json!({
            "t": b.t,
            "dv": [b.dv[0], b.dv[1], b.dv[2]],
            "dv_norm": b.dv.norm(),
            "dc": v6(&b.dc),
        })).collect::<Vec<_>>(),
        "warnings": plan.warnings,
    })
}

/// Column names of a history (km, s, km/s: Keplerian chiefs).
const HISTORY_COLUMNS: [&str; 14] = [
    "t_s",
    "c1_km",
    "c2_km",
    "c3_km",
    "c4_km",
    "c5_km",
    "c6_km",
    "x_km",
    "y_km",
    "z_km",
    "xdot_km_s",
    "ydot_km_s",
    "zdot_km_s",
    "segment",
];

/// A history of modal constants as CSV (km, s, km/s: Keplerian chiefs): the header
/// `t_s,c1_km,..,c6_km,x_km,y_km,z_km,xdot_km_s,ydot_km_s,zdot_km_s,segment` and one row
/// per sample; the label goes to the JSON form ([`history_json`]).
pub fn history_csv(h: &ConstantsHistory) -> String {
    let header: Vec<String> = HISTORY_COLUMNS.iter().map(|s| s.to_string()).collect();
    let rows = h.times.iter().enumerate().map(|(k, t)| {
        let mut row = vec![*t];
        row.extend(h.constants[k].iter().chain(h.states[k].iter()));
        row.push(h.segment[k] as f64);
        row
    });
    csv_text(&header, rows)
}

/// A history as JSON: label, units, frame, the constants' names, columns and samples.
pub fn history_json(h: &ConstantsHistory) -> serde_json::Value {
    let v6 = |v: &Vec6| v.iter().copied().collect::<Vec<f64>>();
    serde_json::json!({
        "label": h.label,
        "units": { "t": "s", "c": "km", "position": "km", "velocity": "km/s" },
        "frame": "LVLH",
        "names": h.names,
        "columns": HISTORY_COLUMNS,
        "t": h.times,
        "constants": h.constants.iter().map(v6).collect::<Vec<_>>(),
        "states": h.states.iter().map(v6).collect::<Vec<_>>(),
        "segment": h.segment,
        "reinit": h.reinit,
    })
}

/// Column names of a family table (rotating frame, LU, TU).
const FAMILY_COLUMNS: [&str; 15] = [
    "index",
    "period_tu",
    "period_days",
    "jacobi",
    "x0_lu",
    "y0_lu",
    "z0_lu",
    "vx0_lu_tu",
    "vy0_lu_tu",
    "vz0_lu_tu",
    "stability1",
    "stability2",
    "stable",
    "perilune_km",
    "amplitude_km",
];

fn family_row(f: &Family, k: usize) -> Vec<f64> {
    let m = &f.members[k];
    let mut row = vec![k as f64, m.period, f.model.tu_to_days(m.period), m.jacobi];
    row.extend(m.state0.iter());
    row.extend([
        m.stability[0].re,
        m.stability[1].re,
        if m.is_stable() { 1.0 } else { 0.0 },
        f.model.lu_to_km(m.perilune_radius),
        f.model.lu_to_km(m.amplitude),
    ]);
    row
}

/// A family as CSV, one row per member: `index,period_tu,period_days,jacobi,x0_lu,..,
/// vz0_lu_tu,stability1,stability2,stable,perilune_km,amplitude_km` (epoch states in the
/// rotating frame; `stable` is 1 or 0).
pub fn family_csv(f: &Family) -> String {
    let header: Vec<String> = FAMILY_COLUMNS.iter().map(|s| s.to_string()).collect();
    csv_text(&header, (0..f.members.len()).map(|k| family_row(f, k)))
}

/// A family as JSON: system (name, mu, LU, TU), kind, start and end, units, frame, columns
/// and the rows of [`family_csv`].
pub fn family_json(f: &Family) -> serde_json::Value {
    serde_json::json!({
        "family": f.name(),
        "system": {
            "name": f.model.system.name,
            "mu": f.model.mu(),
            "lu_km": f.model.lu(),
            "tu_s": f.model.tu(),
        },
        "start": f.start.to_string(),
        "end": f.end.to_string(),
        "complete": matches!(
            f.end,
            FamilyEnd::Surface { .. } | FamilyEnd::ReturnedToPlane | FamilyEnd::SizeLimit(_)
        ),
        "units": { "t": "TU", "position": "LU", "velocity": "LU/TU", "perilune": "km", "amplitude": "km" },
        "frame": "CR3BP rotating (barycentric)",
        "columns": FAMILY_COLUMNS,
        "rows": (0..f.members.len()).map(|k| family_row(f, k)).collect::<Vec<_>>(),
    })
}
