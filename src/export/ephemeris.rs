//! A sampled trajectory with what it takes to read it elsewhere: times, states, units, the
//! frame stated exactly, the centre and the calendar epoch of t = 0. The one input of the
//! trajectory writers (CSV, JSON, CCSDS OEM).

use super::{csv_text, epoch, Units};
use crate::astro::Vec6;

/// The frame of an ephemeris's states.
#[derive(Debug, Clone, PartialEq)]
pub enum Frame {
    /// Inertial axes (`name`, e.g. EME2000) centred on a body (`center`, e.g. EARTH): a
    /// Keplerian chief's or deputy's states, km and km/s.
    Inertial {
        /// The axes' name (CCSDS REF_FRAME).
        name: String,
        /// The origin (CCSDS CENTER_NAME).
        center: String,
    },
    /// The LVLH frame of a chief (B&S Eq. 12-13): origin at the chief, x radial outward, z
    /// along the chief's orbital angular momentum, y = z x x (along-track); velocities are
    /// those seen in the rotating frame. km and km/s.
    Lvlh {
        /// The chief, named as its own ephemeris is (CCSDS CENTER_NAME of the relative motion).
        chief: String,
    },
    /// The CR3BP rotating (synodic) frame of a system: origin at the primaries' barycentre, x
    /// from P1 to P2, z along the primaries' orbital angular momentum; nondimensional (LU,
    /// TU), with the units that make it dimensional.
    Rotating {
        /// The system's name ("earth-moon").
        system: String,
        /// The primaries' names (P1, P2).
        primaries: [String; 2],
        /// Mass ratio.
        mu: f64,
        /// Length unit, km.
        lu_km: f64,
        /// Time unit, s.
        tu_s: f64,
    },
}

impl Frame {
    /// A short name for the JSON `frame` field and CSV side-cars.
    pub fn name(&self) -> String {
        match self {
            Frame::Inertial { name, .. } => name.clone(),
            Frame::Lvlh { .. } => "LVLH".into(),
            Frame::Rotating { .. } => "CR3BP rotating (barycentric)".into(),
        }
    }

    /// The frame's definition in words (OEM COMMENT lines, JSON `frame_definition`).
    pub fn definition(&self) -> String {
        match self {
            Frame::Inertial { name, center } => format!(
                "{name} axes centred on {center}: the axes the chief's elements are given in \
                 (inertial, km and km/s)"
            ),
            Frame::Lvlh { chief } => format!(
                "LVLH of the chief {chief}: origin at the chief, x radial outward (r/|r|), z along \
                 the chief's orbital angular momentum (h/|h|), y = z x x (along-track); \
                 velocities are seen in the rotating frame (rho' = C (v_d - v_c - w x (r_d - r_c)))"
            ),
            Frame::Rotating { system, primaries, mu, lu_km, tu_s } => format!(
                "CR3BP rotating frame of {system} (mu = {mu}): origin at the barycentre of \
                 {} and {}, x from {} to {}, z along their orbital angular momentum, y \
                 completing the right-handed set; LU = {lu_km} km, TU = {tu_s} s; velocities are \
                 seen in the rotating frame",
                primaries[0], primaries[1], primaries[0], primaries[1]
            ),
        }
    }
}

/// A sampled trajectory (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Ephemeris {
    /// What the states are of ("chief", "deputy", "deputy relative to chief", "halo L2").
    pub object: String,
    /// Sample times from the epoch, in `units.time`.
    pub times: Vec<f64>,
    /// States in `units`, in `frame`.
    pub states: Vec<Vec6>,
    /// The units of times and states (km, s, km/s or LU, TU, LU/TU).
    pub units: Units,
    /// The frame of the states.
    pub frame: Frame,
    /// The calendar instant of t = 0, if known (an OEM needs it).
    pub epoch: Option<hifitime::Epoch>,
}

impl Ephemeris {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Times in s and states in km, km/s (a CR3BP ephemeris converted with its LU and TU).
    pub fn dimensional(&self) -> (Vec<f64>, Vec<Vec6>) {
        match &self.frame {
            Frame::Rotating { lu_km, tu_s, .. } => {
                let v = lu_km / tu_s;
                let states = self
                    .states
                    .iter()
                    .map(|x| {
                        Vec6::new(
                            x[0] * lu_km,
                            x[1] * lu_km,
                            x[2] * lu_km,
                            x[3] * v,
                            x[4] * v,
                            x[5] * v,
                        )
                    })
                    .collect();
                (self.times.iter().map(|t| t * tu_s).collect(), states)
            }
            _ => (self.times.clone(), self.states.clone()),
        }
    }

    /// CSV column names: `t_s,x_km,y_km,z_km,vx_km_s,vy_km_s,vz_km_s` (`t_tu,x_lu,..,vx_lu_tu`
    /// in the CR3BP).
    pub fn columns(&self) -> Vec<String> {
        let (t, l, v) = self.units.suffixes();
        let mut c = vec![format!("t_{t}")];
        c.extend(["x", "y", "z"].iter().map(|n| format!("{n}_{l}")));
        c.extend(["vx", "vy", "vz"].iter().map(|n| format!("{n}_{v}")));
        c
    }

    /// The samples as CSV (see [`super`] for the rules).
    pub fn csv(&self) -> String {
        let rows = self.times.iter().zip(&self.states).map(|(t, x)| {
            let mut row = vec![*t];
            row.extend(x.iter());
            row
        });
        csv_text(&self.columns(), rows)
    }

    /// The samples as JSON: object, frame (name and definition), units, epoch, columns,
    /// times, states (and lu_km, tu_s, mu in the CR3BP).
    pub fn json(&self) -> serde_json::Value {
        let mut j = serde_json::json!({
            "object": self.object,
            "frame": self.frame.name(),
            "frame_definition": self.frame.definition(),
            "units": {
                "t": self.units.time,
                "position": self.units.length,
                "velocity": self.units.speed,
            },
            "epoch": self.epoch.map(epoch::text),
            "time_scale": self.epoch.and_then(|e| epoch::scale_name(e.time_scale)),
            "columns": self.columns(),
            "t": self.times,
            "states": self.states.iter().map(|x| x.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>(),
        });
        match &self.frame {
            Frame::Rotating { system, mu, lu_km, tu_s, .. } => {
                j["system"] = system.as_str().into();
                j["mu"] = (*mu).into();
                j["lu_km"] = (*lu_km).into();
                j["tu_s"] = (*tu_s).into();
            }
            Frame::Inertial { center, .. } => j["center"] = center.as_str().into(),
            Frame::Lvlh { chief } => j["center"] = chief.as_str().into(),
        }
        j
    }
}
