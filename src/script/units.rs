//! Unit helpers at the script's edges. Inside relmo everything is km, s, km/s and rad.

use super::convert::finite;
use super::session::Session;
use crate::astro::constants::DAY;
use rhai::{Dynamic, Engine};
use std::rc::Rc;

/// Register the unit helpers. Each accepts integers or finite floats.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    register_fmt(engine);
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

/// `fmt(x, digits)`: `x` with `digits` decimals for labels; exponent form where plain
/// decimals would show nothing or too much.
pub fn fmt(x: f64, digits: usize) -> String {
    let a = x.abs();
    if x != 0.0 && (a >= 1e15 || a < 0.5 * 10f64.powi(-(digits as i32))) {
        format!("{x:.digits$e}")
    } else {
        format!("{x:.digits$}")
    }
}

/// Register `fmt(x, digits)`.
fn register_fmt(engine: &mut Engine) {
    reg!(
        engine,
        "fmt",
        ["x: float", "digits: int", "string"],
        "`x` as text with `digits` decimals (0..=17), for labels and titles: `fmt(9.2345, 2)` \
         is \"9.23\".\nMagnitudes of 1e15 and more, and nonzero ones that would round to 0, are \
         written in exponent form with `digits` decimals: `fmt(1.5e-9, 2)` is \"1.50e-9\".",
        |x: Dynamic, digits: rhai::INT| {
            let x = finite(&x, "x")?;
            if !(0..=17).contains(&digits) {
                return Err(super::errors::runtime_error(format!(
                    "digits = {digits} must be between 0 and 17"
                )));
            }
            Ok(fmt(x, digits as usize))
        }
    );
}

#[cfg(test)]
mod tests {
    use super::fmt;

    #[test]
    fn fmt_writes_decimals_or_exponents() {
        assert_eq!(fmt(9.2345, 2), "9.23");
        assert_eq!(fmt(-12.5, 1), "-12.5");
        assert_eq!(fmt(0.006, 2), "0.01");
        assert_eq!(fmt(2.0, 3), "2.000");
        assert_eq!(fmt(1.5e-9, 2), "1.50e-9");
        assert_eq!(fmt(0.0, 2), "0.00");
        assert_eq!(fmt(3e20, 1), "3.0e20");
        assert_eq!(fmt(0.004, 2), "4.00e-3");
    }
}
