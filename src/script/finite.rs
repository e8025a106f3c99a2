//! No silent NaN. A number a binding returns is finite: [`result`] inspects every returned
//! value (a float, a `Vec`, a `Mat`, `ModalConstants`, and arrays and maps of them, however
//! nested) and turns the first NaN or infinity into an error naming the function and where
//! the number sits (`psi: the result is not finite: result[0][3] = inf`). The registration
//! macros (`reg!`, `getter!`, `op!`) apply it to every binding, so no function can hand a
//! non-finite number to a script; custom types (an `Orbit`, a plan) are inspected through
//! their getters, which are bindings too.
//!
//! The inputs are the bindings' own business, since what is in range depends on the
//! function; the shared rules live here: finite components ([`finite_components`],
//! [`finite_state`]) and
//! times within [`MAX_PERIODS`] periods of the epoch ([`time`]).

use super::checks::fmt_num;
use super::convert::{finite, state, Matrix, Vector};
use super::errors::{runtime_error, RhaiResult};
use super::modes::ModalConstants;
use crate::astro::Vec6;
use rhai::{Array, Dynamic, Map};
use std::any::Any;

/// How deep [`result`] looks into nested arrays and maps. The bindings build results two or
/// three levels deep (an array of maps of arrays); the bound only keeps a pathological
/// script-built value from costing a deep recursion.
const MAX_DEPTH: usize = 16;

/// The result of a binding body, refused if it holds a NaN or an infinity (see the module
/// doc). Cheap: a few type comparisons per value, one pass over the numbers of a `Vec`/`Mat`.
pub fn result<T: 'static>(body: impl FnOnce() -> RhaiResult<T>) -> RhaiResult<T> {
    checked("", body())
}

/// [`result`] for an operator or indexer, whose errors are not named by the guard: the
/// message starts with the operator (`` `*`: the result is not finite ``).
pub fn operator_result<T: 'static>(
    op: &str,
    body: impl FnOnce() -> RhaiResult<T>,
) -> RhaiResult<T> {
    checked(op, body())
}

fn checked<T: 'static>(op: &str, value: RhaiResult<T>) -> RhaiResult<T> {
    let value = value?;
    match non_finite(&value as &dyn Any) {
        None => Ok(value),
        Some((place, x)) => {
            let op = if op.is_empty() { String::new() } else { format!("`{op}`: ") };
            Err(runtime_error(format!(
                "{op}the result is not finite: {place} = {x} (relmo refuses NaN and \
                 infinities rather than return them)"
            )))
        }
    }
}

/// The place (`result[2].x[5]`) and value of the first non-finite number in `value`.
fn non_finite(value: &dyn Any) -> Option<(String, f64)> {
    let mut place = String::from("result");
    let x = if let Some(d) = value.downcast_ref::<Dynamic>() {
        in_dynamic(d, &mut place, 0)
    } else if let Some(x) = value.downcast_ref::<f64>() {
        bad(*x)
    } else if let Some(v) = value.downcast_ref::<Vector>() {
        in_slice(v.0.as_slice(), &mut place)
    } else if let Some(m) = value.downcast_ref::<Matrix>() {
        in_matrix(m, &mut place)
    } else if let Some(c) = value.downcast_ref::<ModalConstants>() {
        in_slice(c.c.as_slice(), &mut place)
    } else if let Some(a) = value.downcast_ref::<Array>() {
        in_array(a, &mut place, 0)
    } else if let Some(m) = value.downcast_ref::<Map>() {
        in_map(m, &mut place, 0)
    } else {
        None
    }?;
    Some((place, x))
}

fn bad(x: f64) -> Option<f64> {
    (!x.is_finite()).then_some(x)
}

fn in_slice(xs: &[f64], place: &mut String) -> Option<f64> {
    let (i, x) = xs.iter().enumerate().find(|(_, x)| !x.is_finite())?;
    place.push_str(&format!("[{i}]"));
    Some(*x)
}

fn in_matrix(m: &Matrix, place: &mut String) -> Option<f64> {
    let (k, x) = m.0.iter().enumerate().find(|(_, x)| !x.is_finite())?;
    // Column-major storage: entry k is row k % nrows of column k / nrows; scripts index
    // m[row][col].
    let rows = m.0.nrows();
    place.push_str(&format!("[{}][{}]", k % rows, k / rows));
    Some(*x)
}

fn in_array(a: &Array, place: &mut String, depth: usize) -> Option<f64> {
    for (i, item) in a.iter().enumerate() {
        let len = place.len();
        place.push_str(&format!("[{i}]"));
        if let Some(x) = in_dynamic(item, place, depth + 1) {
            return Some(x);
        }
        place.truncate(len);
    }
    None
}

fn in_map(m: &Map, place: &mut String, depth: usize) -> Option<f64> {
    for (key, item) in m {
        let len = place.len();
        place.push('.');
        place.push_str(key);
        if let Some(x) = in_dynamic(item, place, depth + 1) {
            return Some(x);
        }
        place.truncate(len);
    }
    None
}

fn in_dynamic(d: &Dynamic, place: &mut String, depth: usize) -> Option<f64> {
    if depth > MAX_DEPTH {
        return None;
    }
    if let Ok(x) = d.as_float() {
        return bad(x);
    }
    if d.is_array() {
        return in_array(&*d.read_lock::<Array>()?, place, depth);
    }
    if d.is_map() {
        return in_map(&*d.read_lock::<Map>()?, place, depth);
    }
    if let Some(v) = d.read_lock::<Vector>() {
        return in_slice(v.0.as_slice(), place);
    }
    if let Some(m) = d.read_lock::<Matrix>() {
        return in_matrix(&m, place);
    }
    if let Some(c) = d.read_lock::<ModalConstants>() {
        return in_slice(c.c.as_slice(), place);
    }
    None
}

/// Refuse a vector argument with a NaN or infinite component, naming it (`state[3]`).
pub fn finite_components(xs: &[f64], what: &str) -> RhaiResult<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(runtime_error(format!("{what}[{i}] must be finite, got {}", xs[i]))),
    }
}

/// A 6-component state (a `Vec` or an array) with finite components.
pub fn finite_state(value: &Dynamic, what: &str) -> RhaiResult<Vec6> {
    let x = state(value, what)?;
    finite_components(x.as_slice(), what)?;
    Ok(x)
}

/// The longest span, in periods of the motion, that a time argument may lie from the epoch.
/// Past it a float no longer resolves the phase (after 1e6 orbits the phase 2 pi t / T keeps
/// about 1e-9 rad: a centimetre on a 10 000 km orbit; at 1e300 s no bit of it is left, and
/// `state_at` returned an ordinary-looking state), while the motion of interest in relative
/// navigation spans a few to a few thousand orbits.
pub const MAX_PERIODS: f64 = 1e6;

/// A time argument `what` (finite, integers accepted) within [`MAX_PERIODS`] periods
/// `period` of `epoch`, in the caller's time unit `unit` ("s", "TU").
pub fn time(value: &Dynamic, what: &str, epoch: f64, period: f64, unit: &str) -> RhaiResult<f64> {
    near_epoch(finite(value, what)?, what, epoch, period, unit)
}

/// [`time`] for a number already read (an option's value).
pub fn near_epoch(t: f64, what: &str, epoch: f64, period: f64, unit: &str) -> RhaiResult<f64> {
    let span = MAX_PERIODS * period;
    if !t.is_finite() || (t - epoch).abs() > span {
        return Err(runtime_error(format!(
            "{what} = {} {unit} is more than {MAX_PERIODS:.0e} periods ({} {unit}) from the \
             epoch {} {unit}, where a double no longer resolves the phase",
            fmt_num(t),
            fmt_num(span),
            fmt_num(epoch)
        )));
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn message<T: std::fmt::Debug>(r: RhaiResult<T>) -> String {
        match *r.unwrap_err() {
            rhai::EvalAltResult::ErrorRuntime(v, _) => {
                v.try_cast::<super::super::errors::Failure>().unwrap().to_string()
            }
            other => panic!("not a binding error: {other}"),
        }
    }

    #[test]
    fn finite_results_pass_unchanged() {
        assert_eq!(checked("", Ok(1.5)).unwrap(), 1.5);
        let m: Map = [("x".into(), Dynamic::from_float(2.0))].into_iter().collect();
        assert!(checked("", Ok(m)).is_ok());
        assert!(checked("", Ok("NaN".to_string())).is_ok());
        assert!(checked("", Ok(Dynamic::from(Vector(DVector::from_element(6, 1e308))))).is_ok());
    }

    #[test]
    fn a_non_finite_number_is_found_where_it_sits() {
        assert!(message(checked("", Ok(f64::NAN))).contains("result = NaN"));
        let v = Vector(DVector::from_vec(vec![0.0, 1.0, f64::INFINITY]));
        assert!(message(checked("", Ok(v.clone()))).contains("result[2] = inf"));
        let mut m = DMatrix::zeros(6, 6);
        m[(1, 4)] = f64::NEG_INFINITY;
        assert!(message(checked("", Ok(Matrix(m.clone())))).contains("result[1][4] = -inf"));
        // Nested: an array of maps holding a Vec, all through Dynamic.
        let inner: Map = [
            ("t".into(), Dynamic::from_array(vec![Dynamic::from_float(0.0)])),
            ("x".into(), Dynamic::from(v)),
        ]
        .into_iter()
        .collect();
        let arr: Array = vec![Dynamic::from_map(Map::new()), Dynamic::from_map(inner)];
        assert!(message(checked("", Ok(Dynamic::from_array(arr)))).contains("result[1].x[2] = inf"));
        assert!(message(checked("", Ok(Dynamic::from(Matrix(m))))).contains("result[1][4]"));
    }

    #[test]
    fn times_far_from_the_epoch_are_refused() {
        let t = |x: f64| time(&Dynamic::from_float(x), "t", 10.0, 100.0, "s");
        assert_eq!(t(10.0 + 1e8).unwrap(), 10.0 + 1e8);
        assert!(message(t(10.0 + 1.01e8)).contains("more than 1e6 periods"));
        assert!(message(t(-1e300)).contains("t = -1e300 s"), "{}", message(t(-1e300)));
        assert!(message(t(f64::NAN)).contains("must be finite"));
        assert!(message(finite_components(&[0.0, f64::NAN], "x")).contains("x[1]"));
    }
}
