//! Text formats of results: CSV and JSON of maneuver plans and of modal-constant histories.
//!
//! The domain core (`astro`) returns data and writes no text formats; this module renders
//! that data, and the script layer writes the files.

use crate::astro::control::plan::ManeuverPlan;
use crate::astro::modes::osculating::history::ConstantsHistory;
use crate::astro::Vec6;
use std::fmt::Write as _;

/// The burns as CSV: `t,dv_x,dv_y,dv_z,dv,dc1..dc6`, one row per burn.
pub fn plan_csv(plan: &ManeuverPlan) -> String {
    let mut s = String::from("t,dv_x,dv_y,dv_z,dv,dc1,dc2,dc3,dc4,dc5,dc6\n");
    for b in &plan.burns {
        let _ = write!(s, "{:e},{:e},{:e},{:e},{:e}", b.t, b.dv[0], b.dv[1], b.dv[2], b.dv.norm());
        for x in b.dc.iter() {
            let _ = write!(s, ",{x:e}");
        }
        s.push('\n');
    }
    s
}

/// The plan as JSON: frame, c0, target, final constants, total, burns, warnings.
pub fn plan_json(plan: &ManeuverPlan) -> serde_json::Value {
    let v6 = |v: &Vec6| v.iter().copied().collect::<Vec<f64>>();
    serde_json::json!({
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

/// A history of modal constants as CSV: a `# label` line, the header
/// `t,c1,..,c6,x,y,z,xdot,ydot,zdot,segment` and one row per sample (shortest round-trip
/// decimal form of each number).
pub fn history_csv(h: &ConstantsHistory) -> String {
    let mut s = format!(
        "# {}\nt,c1,c2,c3,c4,c5,c6,x,y,z,xdot,ydot,zdot,segment\n",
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
