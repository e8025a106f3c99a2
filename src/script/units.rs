//! Unit helpers at the script's edges. Inside relmo everything is km, s, km/s and rad.

use super::convert::finite;
use super::session::Session;
use crate::astro::constants::DAY;
use rhai::{Dynamic, Engine};
use std::rc::Rc;

/// Register the unit helpers. Each accepts integers or finite floats.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    reg!(
        engine,
        "deg",
        ["degrees: float", "float"],
        "Degrees to radians: `deg(180)` is pi.",
        |x: Dynamic| { Ok(finite(&x, "degrees")?.to_radians()) }
    );
    reg!(engine, "rad2deg", ["radians: float", "float"], "Radians to degrees.", |x: Dynamic| {
        Ok(finite(&x, "radians")?.to_degrees())
    });
    reg!(
        engine,
        "days",
        ["days: float", "float"],
        "Days to seconds (86400 s per day).",
        |x: Dynamic| { Ok(finite(&x, "days")? * DAY) }
    );
    reg!(engine, "hours", ["hours: float", "float"], "Hours to seconds.", |x: Dynamic| {
        Ok(finite(&x, "hours")? * 3600.0)
    });
    reg!(
        engine,
        "mps",
        ["metres_per_second: float", "float"],
        "m/s to km/s: `mps(2.7)` is 0.0027.",
        |x: Dynamic| { Ok(finite(&x, "metres_per_second")? / 1000.0) }
    );
    reg!(engine, "to_mps", ["km_per_second: float", "float"], "km/s to m/s.", |x: Dynamic| {
        Ok(finite(&x, "km_per_second")? * 1000.0)
    });
    reg!(engine, "to_days", ["seconds: float", "float"], "Seconds to days.", |x: Dynamic| {
        Ok(finite(&x, "seconds")? / DAY)
    });
}
