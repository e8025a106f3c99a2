//! Values between rhai and Rust: the script's `Vec` and `Mat` types, the readers of script
//! arguments (numbers with integers accepted, vectors from a `Vec` or an array, matrices,
//! states, indices) and the writers (static nalgebra vectors and matrices to `Vec`/`Mat`,
//! floats to arrays). Domain-specific readers live with their types (`modes::six` reads
//! modal constants too).

use super::checks::fmt_num;
use super::errors::{runtime_error, RhaiResult};
use crate::astro::Vec6;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use rhai::{Array, Dynamic, FLOAT, INT};
use std::fmt;

/// A real vector, 0-indexed (`v[0]`), printed readably.
#[derive(Debug, Clone, PartialEq)]
pub struct Vector(pub DVector<f64>);

/// A real matrix, `m[i][j]` with 0-based indices, printed readably.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix(pub DMatrix<f64>);

impl fmt::Display for Vector {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|x| fmt_num(*x)).collect();
        write!(f, "[{}]", parts.join(", "))
    }
}

impl fmt::Display for Matrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let cells: Vec<Vec<String>> = (0..self.0.nrows())
            .map(|i| (0..self.0.ncols()).map(|j| fmt_num(self.0[(i, j)])).collect())
            .collect();
        let width = cells.iter().flatten().map(String::len).max().unwrap_or(1);
        write!(f, "Mat {}x{}", self.0.nrows(), self.0.ncols())?;
        for row in cells {
            let padded: Vec<String> = row.iter().map(|c| format!("{c:>width$}")).collect();
            write!(f, "\n[ {} ]", padded.join("  "))?;
        }
        Ok(())
    }
}

impl IntoIterator for Vector {
    type Item = f64;
    type IntoIter = std::vec::IntoIter<f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter().copied().collect::<Vec<_>>().into_iter()
    }
}

impl<const N: usize> From<&SVector<f64, N>> for Vector {
    fn from(x: &SVector<f64, N>) -> Self {
        Vector::from_slice(x.as_slice())
    }
}

impl<const N: usize> From<SVector<f64, N>> for Vector {
    fn from(x: SVector<f64, N>) -> Self {
        Vector::from(&x)
    }
}

impl<const R: usize, const C: usize> From<&SMatrix<f64, R, C>> for Matrix {
    fn from(m: &SMatrix<f64, R, C>) -> Self {
        Matrix(DMatrix::from_fn(R, C, |i, j| m[(i, j)]))
    }
}

impl Vector {
    /// From any slice of numbers.
    pub fn from_slice(xs: &[f64]) -> Self {
        Vector(DVector::from_column_slice(xs))
    }

    /// Check a 0-based index.
    pub fn index(&self, i: INT) -> RhaiResult<usize> {
        let n = self.0.len();
        if i >= 0 && (i as usize) < n {
            Ok(i as usize)
        } else {
            Err(runtime_error(format!(
                "index {i} out of range for a Vec of length {n} (valid: 0..{})",
                n.saturating_sub(1)
            )))
        }
    }

    /// The components as an array of floats.
    pub fn to_array(&self) -> Array {
        floats(self.0.iter().copied())
    }
}

impl Matrix {
    /// Check a 0-based row index.
    pub fn row_index(&self, i: INT) -> RhaiResult<usize> {
        let n = self.0.nrows();
        if i >= 0 && (i as usize) < n {
            Ok(i as usize)
        } else {
            Err(runtime_error(format!("row {i} out of range for a {}x{} Mat", n, self.0.ncols())))
        }
    }
}

/// An array of floats.
pub fn floats(xs: impl IntoIterator<Item = f64>) -> Array {
    xs.into_iter().map(Dynamic::from_float).collect()
}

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
    if let Some(arr) = value.clone().try_cast::<Array>() {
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

/// A 6-component state (position, velocity) from a `Vec` or an array.
pub fn state(value: &Dynamic, what: &str) -> RhaiResult<Vec6> {
    fixed::<6>(value, what)
}

/// A matrix from a `Mat` or an array of equal-length rows.
pub fn matrix(value: &Dynamic, what: &str) -> RhaiResult<DMatrix<f64>> {
    if let Some(m) = value.clone().try_cast::<Matrix>() {
        return Ok(m.0);
    }
    if let Some(rows) = value.clone().try_cast::<Array>() {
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

/// A 0-based index of one of the six modal constants (`c[0]` is c1).
pub fn constant_index(i: INT) -> RhaiResult<usize> {
    if (0..6).contains(&i) {
        Ok(i as usize)
    } else {
        Err(runtime_error(format!("modal constant index {i} out of range: 0 is c1, 5 is c6")))
    }
}

/// A mode number 1..=6, numbered as in the papers.
pub fn mode_number(k: f64, what: &str) -> RhaiResult<usize> {
    if (1.0..=6.0).contains(&k) && k.fract() == 0.0 {
        Ok(k as usize)
    } else {
        Err(runtime_error(format!(
            "{what} = {k} must be a mode number 1..6 (modes are numbered as in the papers)"
        )))
    }
}
