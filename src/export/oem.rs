//! CCSDS Orbit Ephemeris Message, KVN, version 2.0 (CCSDS 502.0-B-2): one segment of a header
//! (`CCSDS_OEM_VERS`, `CREATION_DATE`, `ORIGINATOR`), a metadata block (`OBJECT_NAME`,
//! `OBJECT_ID`, `CENTER_NAME`, `REF_FRAME`, `TIME_SYSTEM`, `START_TIME`, `STOP_TIME`) and
//! data lines `epoch x y z vx vy vz` in km and km/s.
//!
//! Frames: a Keplerian chief or deputy is written in its body's inertial axes (EME2000 for the
//! Earth), a standard frame. Two frames relmo writes are **not** CCSDS frames, and the
//! message says so in COMMENT lines at the start of its metadata, with the exact definition:
//! the LVLH frame of relative motion (REF_FRAME `RELMO_LVLH`, CENTER_NAME the chief) and the
//! CR3BP rotating frame (REF_FRAME `RELMO_CR3BP_ROTATING`, CENTER_NAME the barycentre),
//! whose states are made dimensional with the system's LU and TU (not converted to an
//! inertial frame: a CR3BP has no ephemeris of the primaries to fix that rotation honestly).

use super::ephemeris::{Ephemeris, Frame};
use super::epoch;
use hifitime::Epoch;

/// The message's identification and the frame names that override the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct OemMeta {
    /// OBJECT_NAME (spacecraft name).
    pub object_name: String,
    /// OBJECT_ID (international designator, or any agreed identifier).
    pub object_id: String,
    /// CENTER_NAME; default from the frame (the body, the chief, the barycentre).
    pub center_name: Option<String>,
    /// REF_FRAME; default from the frame (EME2000, RELMO_LVLH, RELMO_CR3BP_ROTATING).
    pub ref_frame: Option<String>,
    /// ORIGINATOR.
    pub originator: String,
    /// CREATION_DATE (UTC).
    pub creation: Epoch,
    /// The epoch of t = 0 when the ephemeris has none (or to override it).
    pub epoch: Option<Epoch>,
    /// Extra COMMENT lines of the header.
    pub comments: Vec<String>,
}

/// Why an OEM cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OemError {
    /// No samples.
    #[error("the trajectory is empty: an OEM needs at least one data line")]
    Empty,
    /// No calendar epoch for t = 0.
    #[error(
        "the trajectory has no epoch: give its chief one (kepler(#{{..., epoch: \
         epoch(\"2027-03-01T12:00:00 UTC\")}})), or write_oem's option `epoch`"
    )]
    NoEpoch,
    /// Times that do not increase.
    #[error("the sample times must increase strictly (an OEM's epochs do): sample {index} at {t} does not")]
    NotIncreasing {
        /// The sample.
        index: usize,
        /// Its time (s).
        t: f64,
    },
    /// A keyword value KVN cannot carry.
    #[error("{key} = \"{value}\" cannot be written: {why}")]
    BadValue {
        /// The keyword.
        key: &'static str,
        /// The value.
        value: String,
        /// Why.
        why: &'static str,
    },
    /// A time scale CCSDS TIME_SYSTEM does not name.
    #[error("the epoch's time scale has no CCSDS TIME_SYSTEM name")]
    Scale,
}

/// Fractional digits of the data-line epochs (hifitime keeps nanoseconds).
const EPOCH_DIGITS: usize = 9;

/// A real in KVN exponent form at full precision: `-1.2345678901234567E+03`.
pub fn kvn_real(x: f64) -> String {
    let s = format!("{x:e}");
    let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let mantissa =
        if mantissa.contains('.') { mantissa.to_string() } else { format!("{mantissa}.0") };
    format!("{mantissa}E{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs())
}

fn value(key: &'static str, v: &str) -> Result<String, OemError> {
    let why = if v.trim().is_empty() {
        Some("empty")
    } else if v.chars().any(|c| c.is_control()) {
        Some("control characters (a newline would end the line)")
    } else if !v.is_ascii() {
        Some("KVN values are ASCII")
    } else {
        None
    };
    match why {
        Some(why) => Err(OemError::BadValue { key, value: v.escape_debug().to_string(), why }),
        None => Ok(v.trim().to_string()),
    }
}

/// The default CENTER_NAME and REF_FRAME of a frame.
fn default_frame(frame: &Frame) -> (String, String) {
    match frame {
        Frame::Inertial { name, center } => (center.to_ascii_uppercase(), name.clone()),
        Frame::Lvlh { chief } => (chief.clone(), "RELMO_LVLH".into()),
        Frame::Rotating { primaries, .. } => (
            format!("{}-{} BARYCENTER", primaries[0], primaries[1]).to_ascii_uppercase(),
            "RELMO_CR3BP_ROTATING".into(),
        ),
    }
}

/// The OEM text of `eph` (see the module doc).
pub fn oem(eph: &Ephemeris, meta: &OemMeta) -> Result<String, OemError> {
    if eph.is_empty() {
        return Err(OemError::Empty);
    }
    let t0 = meta.epoch.or(eph.epoch).ok_or(OemError::NoEpoch)?;
    let ts = t0.time_scale;
    let time_system = epoch::scale_name(ts).ok_or(OemError::Scale)?;
    let (times, states) = eph.dimensional();
    for k in 1..times.len() {
        if times[k] <= times[k - 1] {
            return Err(OemError::NotIncreasing { index: k, t: times[k] });
        }
    }
    let (center, frame) = default_frame(&eph.frame);
    let center = value("CENTER_NAME", meta.center_name.as_deref().unwrap_or(&center))?;
    let frame = value("REF_FRAME", meta.ref_frame.as_deref().unwrap_or(&frame))?;
    let stamp = |t: f64| epoch::calendar(epoch::at(t0, t), ts, EPOCH_DIGITS);
    let mut out = String::from("CCSDS_OEM_VERS = 2.0\n");
    for c in &meta.comments {
        out.push_str(&format!("COMMENT {}\n", value("COMMENT", c)?));
    }
    out.push_str(&format!(
        "CREATION_DATE = {}\nORIGINATOR = {}\n\nMETA_START\n",
        epoch::calendar(meta.creation, hifitime::TimeScale::UTC, 3),
        value("ORIGINATOR", &meta.originator)?
    ));
    let standard = matches!(eph.frame, Frame::Inertial { .. }) && meta.ref_frame.is_none();
    if !standard && meta.ref_frame.is_none() {
        out.push_str(&format!(
            "COMMENT REF_FRAME {frame} is not a CCSDS (SANA) reference frame.\n"
        ));
    }
    for line in wrap(&format!("Frame: {}.", eph.frame.definition()), 72) {
        out.push_str(&format!("COMMENT {line}\n"));
    }
    if let Frame::Rotating { lu_km, tu_s, .. } = &eph.frame {
        out.push_str(&format!(
            "COMMENT Dimensional: km = LU * {lu_km}, s = TU * {tu_s}, km/s = LU/TU * {}.\n",
            lu_km / tu_s
        ));
    }
    out.push_str(&format!(
        "COMMENT Epochs: t = 0 is {}; t seconds later as elapsed {}.\n",
        epoch::text(t0),
        if ts == hifitime::TimeScale::UTC {
            "SI seconds (leap seconds counted)"
        } else {
            "seconds of the scale"
        }
    ));
    out.push_str(&format!(
        "OBJECT_NAME = {}\nOBJECT_ID = {}\nCENTER_NAME = {center}\nREF_FRAME = {frame}\n\
         TIME_SYSTEM = {time_system}\nSTART_TIME = {}\nSTOP_TIME = {}\nMETA_STOP\n\n",
        value("OBJECT_NAME", &meta.object_name)?,
        value("OBJECT_ID", &meta.object_id)?,
        stamp(times[0]),
        stamp(times[times.len() - 1]),
    ));
    for (t, x) in times.iter().zip(&states) {
        out.push_str(&stamp(*t));
        for v in x.iter() {
            out.push(' ');
            out.push_str(&kvn_real(*v));
        }
        out.push('\n');
    }
    Ok(out)
}

/// Words of `text` in lines of at most about `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("one line");
        if !last.is_empty() && last.len() + 1 + word.len() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::kvn_real;

    #[test]
    fn reals_keep_full_precision() {
        for x in [0.0, 1.0, -7000.123456789012, 1.0 / 3.0, 6.5e-12, 4.2e15] {
            let s = kvn_real(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
            assert!(s.contains('E') && s.contains('.'), "{s}");
        }
        assert_eq!(kvn_real(-1234.5), "-1.2345E+03");
    }
}
