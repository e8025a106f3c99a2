//! Reading script arguments: numbers (integers accepted where a float is meant), vectors
//! (a `Vec` or a plain array of numbers) and option maps.

use super::errors::{runtime_error, RhaiResult};
use super::vecmat::{Matrix, Vector};
use nalgebra::{DMatrix, DVector, SVector};
use rhai::{Dynamic, Map, FLOAT, INT};

/// A number from a script value: float or integer.
pub fn number(value: &Dynamic, what: &str) -> RhaiResult<f64> {
    if let Some(x) = value.clone().try_cast::<FLOAT>() {
        Ok(x)
    } else if let Some(i) = value.clone().try_cast::<INT>() {
        Ok(i as f64)
    } else {
        Err(runtime_error(format!("{what} must be a number, got {}", value.type_name())))
    }
}

/// A finite number (NaN and infinities refused with a message naming `what`).
pub fn finite(value: &Dynamic, what: &str) -> RhaiResult<f64> {
    let x = number(value, what)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(runtime_error(format!("{what} must be finite, got {x}")))
    }
}

/// A vector from a `Vec` or an array of numbers.
pub fn vector(value: &Dynamic, what: &str) -> RhaiResult<DVector<f64>> {
    if let Some(v) = value.clone().try_cast::<Vector>() {
        return Ok(v.0);
    }
    if let Some(c) = value.clone().try_cast::<super::modes::ModalConstants>() {
        return Ok(DVector::from_column_slice(c.c.as_slice()));
    }
    if let Some(arr) = value.clone().try_cast::<rhai::Array>() {
        let xs = arr
            .iter()
            .enumerate()
            .map(|(i, x)| number(x, &format!("{what}[{i}]")))
            .collect::<RhaiResult<Vec<f64>>>()?;
        return Ok(DVector::from_vec(xs));
    }
    Err(runtime_error(format!(
        "{what} must be a Vec or an array of numbers, got {}",
        value.type_name()
    )))
}

/// A vector of exactly `N` components, as a static nalgebra vector.
pub fn fixed<const N: usize>(value: &Dynamic, what: &str) -> RhaiResult<SVector<f64, N>> {
    let v = vector(value, what)?;
    if v.len() != N {
        return Err(runtime_error(format!("{what} must have {N} components, got {}", v.len())));
    }
    Ok(SVector::<f64, N>::from_iterator(v.iter().copied()))
}

/// A matrix from a `Mat` or an array of equal-length rows.
pub fn matrix(value: &Dynamic, what: &str) -> RhaiResult<DMatrix<f64>> {
    if let Some(m) = value.clone().try_cast::<Matrix>() {
        return Ok(m.0);
    }
    if let Some(rows) = value.clone().try_cast::<rhai::Array>() {
        let rows = rows
            .iter()
            .enumerate()
            .map(|(i, r)| vector(r, &format!("{what} row {i}")))
            .collect::<RhaiResult<Vec<_>>>()?;
        let ncols = rows.first().map_or(0, |r| r.len());
        if rows.iter().any(|r| r.len() != ncols) {
            return Err(runtime_error(format!("{what}: all rows must have the same length")));
        }
        return Ok(DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j]));
    }
    Err(runtime_error(format!(
        "{what} must be a Mat or an array of rows, got {}",
        value.type_name()
    )))
}

/// Named options of a `#{ ... }` map, with unknown keys refused (a typo should not be
/// silently ignored).
pub struct Options<'a> {
    map: &'a Map,
    context: &'a str,
}

impl<'a> Options<'a> {
    /// Read `map` for function `context`, allowing only `known` keys.
    pub fn new(map: &'a Map, context: &'a str, known: &[&str]) -> RhaiResult<Self> {
        for key in map.keys() {
            if !known.contains(&key.as_str()) {
                return Err(runtime_error(format!(
                    "{context}: unknown option `{key}` (known: {})",
                    known.join(", ")
                )));
            }
        }
        Ok(Options { map, context })
    }

    /// Whether `key` is present.
    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    /// A required number.
    pub fn number(&self, key: &str) -> RhaiResult<f64> {
        match self.map.get(key) {
            Some(v) => finite(v, &format!("{}: option `{key}`", self.context)),
            None => Err(runtime_error(format!("{}: missing option `{key}`", self.context))),
        }
    }

    /// An optional number with a default.
    pub fn number_or(&self, key: &str, default: f64) -> RhaiResult<f64> {
        if self.has(key) {
            self.number(key)
        } else {
            Ok(default)
        }
    }

    /// An optional number.
    pub fn number_opt(&self, key: &str) -> RhaiResult<Option<f64>> {
        if self.has(key) {
            self.number(key).map(Some)
        } else {
            Ok(None)
        }
    }

    /// An optional string with a default.
    pub fn string_or(&self, key: &str, default: &str) -> RhaiResult<String> {
        match self.map.get(key) {
            Some(v) => v.clone().into_string().map_err(|t| {
                runtime_error(format!("{}: option `{key}` must be a string, got {t}", self.context))
            }),
            None => Ok(default.to_string()),
        }
    }

    /// An optional boolean with a default.
    pub fn bool_or(&self, key: &str, default: bool) -> RhaiResult<bool> {
        match self.map.get(key) {
            Some(v) => v.as_bool().map_err(|t| {
                runtime_error(format!(
                    "{}: option `{key}` must be true or false, got {t}",
                    self.context
                ))
            }),
            None => Ok(default),
        }
    }

    /// The raw value of `key`.
    pub fn get(&self, key: &str) -> Option<&Dynamic> {
        self.map.get(key)
    }
}
