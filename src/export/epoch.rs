//! Calendar epochs as text: `"2027-03-01T12:00:00 UTC"` in and out, with the time scale
//! stated. The arithmetic, leap seconds and scale conversions are hifitime's.
//!
//! Times inside relmo stay seconds from an epoch ([`at`]): elapsed SI seconds for a UTC epoch
//! (a leap second in the span is counted, so the calendar time after it is one second
//! earlier than naive addition gives), seconds of the scale itself for TAI, TT and TDB.

use hifitime::{Duration, Epoch, TimeScale};

/// The time scales an epoch may be given in, as written in text and in CCSDS TIME_SYSTEM.
pub const SCALES: [(&str, TimeScale); 5] = [
    ("UTC", TimeScale::UTC),
    ("TAI", TimeScale::TAI),
    ("TT", TimeScale::TT),
    ("TDB", TimeScale::TDB),
    ("GPS", TimeScale::GPST),
];

/// Why an epoch's text is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum EpochError {
    /// No time scale after the date.
    #[error(
        "epoch \"{0}\": no time scale; write the date and its scale, e.g. \
         \"2027-03-01T12:00:00 UTC\" or \"2027-03-01T12:00:00 TDB\" (scales: {scales})",
        scales = scale_names()
    )]
    NoScale(String),
    /// A time scale relmo does not know.
    #[error("epoch \"{text}\": unknown time scale \"{scale}\" (known: {scales})", scales = scale_names())]
    UnknownScale {
        /// The whole text.
        text: String,
        /// The scale given.
        scale: String,
    },
    /// The date is not `YYYY-MM-DDThh:mm:ss[.fffffffff]` or not a real date.
    #[error("epoch \"{text}\": {why}")]
    BadDate {
        /// The whole text.
        text: String,
        /// What is wrong.
        why: String,
    },
}

fn scale_names() -> String {
    SCALES.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

/// The name of a time scale as in [`SCALES`] (CCSDS TIME_SYSTEM), or `None` for one relmo does
/// not write.
pub fn scale_name(ts: TimeScale) -> Option<&'static str> {
    SCALES.iter().find(|(_, s)| *s == ts).map(|(n, _)| *n)
}

/// Parse `"YYYY-MM-DDThh:mm:ss[.f] SCALE"` (a space or `T` between date and time; 1 to 9
/// fractional digits) into an epoch kept in that scale. A leap second (`23:59:60`) cannot be
/// given: hifitime has no calendar form for it.
pub fn parse(text: &str) -> Result<Epoch, EpochError> {
    let t = text.trim();
    let bad = |why: &str| EpochError::BadDate { text: t.to_string(), why: why.to_string() };
    let (date, scale) =
        match t.rsplit_once(' ') {
            Some((d, s)) if s.chars().all(|c| c.is_ascii_alphabetic()) => (d.trim(), s),
            _ if t.chars().last().is_some_and(|c| c.is_ascii_digit()) => {
                return Err(EpochError::NoScale(t.to_string()))
            }
            _ => return Err(bad(
                "expected \"YYYY-MM-DDThh:mm:ss[.fff] SCALE\", e.g. \"2027-03-01T12:00:00 UTC\"",
            )),
        };
    let ts =
        SCALES.iter().find(|(n, _)| n.eq_ignore_ascii_case(scale)).map(|(_, s)| *s).ok_or_else(
            || EpochError::UnknownScale { text: t.to_string(), scale: scale.to_string() },
        )?;
    let fields = split_date(date).ok_or_else(|| {
        bad("the date is not YYYY-MM-DDThh:mm:ss[.fff] (e.g. 2027-03-01T12:00:00)")
    })?;
    let [y, mo, d, h, mi, s, ns] = fields;
    if s == 60 {
        return Err(bad("a leap second (ss = 60) cannot be given as an epoch; give the second before or after it"));
    }
    let year = i32::try_from(y).ok().filter(|y| (1900..=2200).contains(y)).ok_or_else(|| {
        bad("the year must be within 1900..2200 (leap seconds and TDB are defined there)")
    })?;
    let small = |v: u64| u8::try_from(v).unwrap_or(u8::MAX);
    Epoch::maybe_from_gregorian(
        year,
        small(mo),
        small(d),
        small(h),
        small(mi),
        small(s),
        u32::try_from(ns).unwrap_or(u32::MAX),
        ts,
    )
    .map_err(|_| bad("not a calendar date and time (month 1-12, day within the month, hh < 24, mm and ss < 60)"))
}

/// The numbers of `YYYY-MM-DD[T ]hh:mm:ss[.f]`: year, month, day, hour, minute, second, ns.
fn split_date(date: &str) -> Option<[u64; 7]> {
    let b = date.as_bytes();
    let digits = |r: std::ops::Range<usize>| -> Option<u64> {
        let s = date.get(r)?;
        s.bytes().all(|c| c.is_ascii_digit()).then(|| s.parse().ok())?
    };
    if b.len() < 19 || b[4] != b'-' || b[7] != b'-' || !matches!(b[10], b'T' | b' ') {
        return None;
    }
    if b[13] != b':' || b[16] != b':' {
        return None;
    }
    let mut ns = 0;
    if b.len() > 19 {
        let frac = date.get(20..)?;
        if b[19] != b'.' || frac.is_empty() || frac.len() > 9 {
            return None;
        }
        ns = digits(20..b.len())? * 10u64.pow(9 - frac.len() as u32);
    }
    Some([
        digits(0..4)?,
        digits(5..7)?,
        digits(8..10)?,
        digits(11..13)?,
        digits(14..16)?,
        digits(17..19)?,
        ns,
    ])
}

/// The epoch `t` seconds after `epoch`, in `epoch`'s scale: elapsed SI seconds for UTC
/// (through TAI, so leap seconds count), seconds of the scale otherwise.
///
/// hifitime's TAI -> UTC conversion reads the second before a leap second (and the leap
/// second itself) one second early, so a UTC sample inside that second prints one second
/// off; t = 0 returns `epoch` itself.
pub fn at(epoch: Epoch, t: f64) -> Epoch {
    if t == 0.0 {
        return epoch;
    }
    let d = Duration::from_seconds(t);
    if epoch.time_scale == TimeScale::UTC {
        (epoch.to_time_scale(TimeScale::TAI) + d).to_time_scale(TimeScale::UTC)
    } else {
        epoch + d
    }
}

/// Seconds from `b` to `a` (elapsed, as [`at`] counts them for UTC: through TAI).
pub fn seconds_between(a: Epoch, b: Epoch) -> f64 {
    (a.to_time_scale(TimeScale::TAI) - b.to_time_scale(TimeScale::TAI)).to_seconds()
}

/// The calendar form `YYYY-MM-DDThh:mm:ss.fffffffff` of `epoch` in `scale` (no scale
/// written: CCSDS epochs carry it in TIME_SYSTEM). `digits` fractional digits (0..=9),
/// truncated to hifitime's nanoseconds.
pub fn calendar(epoch: Epoch, scale: TimeScale, digits: usize) -> String {
    let (y, mo, d, h, mi, s, ns) = epoch.to_gregorian(scale);
    let mut out = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}");
    let digits = digits.min(9);
    if digits > 0 {
        let frac = format!("{ns:09}");
        out.push('.');
        out.push_str(&frac[..digits]);
    }
    out
}

/// `epoch` as text in its own scale: `2027-03-01T12:00:00 UTC` (fractional seconds only when
/// there are any), which [`parse`] reads back.
pub fn text(epoch: Epoch) -> String {
    let ts = epoch.time_scale;
    let full = calendar(epoch, ts, 9);
    let trimmed = full.trim_end_matches('0').trim_end_matches('.');
    let name = scale_name(ts).map(str::to_string).unwrap_or_else(|| format!("{ts:?}"));
    format!("{trimmed} {name}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_round_trips() {
        for s in [
            "2027-03-01T12:00:00 UTC",
            "2027-03-01T12:00:00.25 TDB",
            "1999-12-31T23:59:59.123456789 TT",
        ] {
            assert_eq!(text(parse(s).unwrap()), s);
        }
        assert_eq!(text(parse("2027-03-01 12:00:00 utc").unwrap()), "2027-03-01T12:00:00 UTC");
    }

    #[test]
    fn bad_text_is_refused_with_the_reason() {
        let e = |s: &str| parse(s).unwrap_err().to_string();
        assert!(e("2027-03-01T12:00:00").contains("no time scale"));
        assert!(e("2027-03-01T12:00:00 XYZ").contains("unknown time scale \"XYZ\""));
        assert!(e("2027-13-01T12:00:00 UTC").contains("not a calendar date"));
        assert!(e("2027-02-29T12:00:00 UTC").contains("not a calendar date"));
        assert!(e("March 1st UTC").contains("not YYYY-MM-DD"));
        assert!(e("2016-12-31T23:59:60 UTC").contains("leap second"));
        assert!(e("").contains("expected"));
    }
}
