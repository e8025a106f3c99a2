//! Text formats of results: CSV and JSON of maneuver plans and of modal-constant histories.
//!
//! The domain core (`astro`) returns data and writes no text formats; this module renders
//! that data, and the script layer writes the files.

use crate::astro::control::plan::ManeuverPlan;
use crate::astro::modes::osculating::history::ConstantsHistory;
use crate::astro::Vec6;
use std::fmt::Write as _;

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

    fn line(&self) -> String {
        format!("# units: t {}, dv {}, dc and c {}", self.time, self.speed, self.length)
    }
}

/// The burns as CSV: a `# units: ...` line, the header `t,dv_x,dv_y,dv_z,dv,dc1..dc6`, one
/// row per burn.
pub fn plan_csv(plan: &ManeuverPlan, units: &Units) -> String {
    let mut s = format!("{}\nt,dv_x,dv_y,dv_z,dv,dc1,dc2,dc3,dc4,dc5,dc6\n", units.line());
    for b in &plan.burns {
        let _ = write!(s, "{:e},{:e},{:e},{:e},{:e}", b.t, b.dv[0], b.dv[1], b.dv[2], b.dv.norm());
        for x in b.dc.iter() {
            let _ = write!(s, ",{x:e}");
        }
        s.push('\n');
    }
    s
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

/// A history of modal constants as CSV (km, s, km/s: Keplerian chiefs): a `# label` line, a
/// `# units` line, the header
/// `t,c1,..,c6,x,y,z,xdot,ydot,zdot,segment` and one row per sample (shortest round-trip
/// decimal form of each number).
pub fn history_csv(h: &ConstantsHistory) -> String {
    let mut s = format!(
        "# {}\n# units: t s, c1..c6 km, x y z km, xdot ydot zdot km/s\n\
         t,c1,c2,c3,c4,c5,c6,x,y,z,xdot,ydot,zdot,segment\n",
        h.label.replace('\n', " ")
    );
    for (k, t) in h.times.iter().enumerate() {
        s.push_str(&t.to_string());
        for v in h.constants[k].iter().chain(h.states[k].iter()) {
            s.push(',');
            s.push_str(&v.to_string());
        }
        s.push_str(&format!(",{}\n", h.segment[k]));
    }
    s
}
