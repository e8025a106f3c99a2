// relmo stdlib `units`: conversions that read better in a script than in Rust.
// Inside relmo everything is km, s, km/s and rad; `deg`, `days`, `hours`, `mps` and `to_mps`
// are built in. Use:  import "units" as u;  let r = u::m(150);

/// Metres to km.
fn m(x) { x / 1000.0 }

/// km (identity, for readable scripts).
fn km(x) { x * 1.0 }

/// Minutes to seconds.
fn minutes(x) { x * 60.0 }

/// Seconds to hours.
fn to_hours(s) { s / 3600.0 }

/// Seconds to minutes.
fn to_minutes(s) { s / 60.0 }

/// km to metres.
fn to_m(x) { x * 1000.0 }

/// Arc-seconds to radians.
fn arcsec(x) { deg(x / 3600.0) }
