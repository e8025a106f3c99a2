//! The script's `Vec` (f64 vector) and `Mat` (f64 matrix) types.

use super::args::{matrix, vector};
use super::checks::fmt_num;
use super::errors::{runtime_error, RhaiResult};
use nalgebra::{DMatrix, DVector};
use rhai::{Array, Dynamic, Engine, INT};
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

impl Vector {
    /// From any slice of numbers.
    pub fn from_slice(xs: &[f64]) -> Self {
        Vector(DVector::from_column_slice(xs))
    }

    fn index(&self, i: INT) -> RhaiResult<usize> {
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

    fn to_array(&self) -> Array {
        self.0.iter().map(|x| Dynamic::from_float(*x)).collect()
    }
}

impl Matrix {
    fn row_index(&self, i: INT) -> RhaiResult<usize> {
        let n = self.0.nrows();
        if i >= 0 && (i as usize) < n {
            Ok(i as usize)
        } else {
            Err(runtime_error(format!("row {i} out of range for a {}x{} Mat", n, self.0.ncols())))
        }
    }
}

fn same_len(a: &DVector<f64>, b: &DVector<f64>, op: &str) -> RhaiResult<()> {
    if a.len() == b.len() {
        Ok(())
    } else {
        Err(runtime_error(format!("Vec {op} Vec: lengths differ ({} and {})", a.len(), b.len())))
    }
}

fn elementwise(
    a: &Vector,
    b: &Vector,
    op: &str,
    f: impl Fn(f64, f64) -> f64,
) -> RhaiResult<Vector> {
    same_len(&a.0, &b.0, op)?;
    Ok(Vector(a.0.zip_map(&b.0, f)))
}

/// Register `Vec`, `Mat` and their functions.
pub fn register(engine: &mut Engine, _session: &std::rc::Rc<super::session::Session>) {
    engine.register_type_with_name::<Vector>("Vec");
    engine.register_type_with_name::<Matrix>("Mat");
    engine.register_iterator::<Vector>();

    reg!(
        engine,
        "vec",
        ["values: array", "Vec"],
        "A Vec from an array of numbers: `vec([1, 2.5, 3])`.",
        |values: Array| { vector(&Dynamic::from_array(values), "vec").map(Vector) }
    );
    reg!(engine, "zeros", ["n: int", "Vec"], "A Vec of n zeros.", |n: INT| {
        if n < 0 {
            return Err(runtime_error(format!("zeros: n = {n} must be >= 0")));
        }
        Ok(Vector(DVector::zeros(n as usize)))
    });
    reg!(engine, "len", ["v: Vec", "int"], "Number of components.", |v: &mut Vector| {
        Ok(v.0.len() as INT)
    });
    reg!(engine, "norm", ["v: Vec", "float"], "Euclidean norm.", |v: &mut Vector| {
        Ok(v.0.norm())
    });
    reg!(
        engine,
        "dot",
        ["a: Vec", "b: Vec|array", "float"],
        "Dot product.",
        |a: &mut Vector, b: Dynamic| {
            let b = vector(&b, "dot: b")?;
            same_len(&a.0, &b, "dot")?;
            Ok(a.0.dot(&b))
        }
    );
    reg!(
        engine,
        "cross",
        ["a: Vec", "b: Vec|array", "Vec"],
        "Cross product of two 3-vectors.",
        |a: &mut Vector, b: Dynamic| {
            let b = vector(&b, "cross: b")?;
            if a.0.len() != 3 || b.len() != 3 {
                return Err(runtime_error(format!(
                    "cross needs two 3-vectors, got lengths {} and {}",
                    a.0.len(),
                    b.len()
                )));
            }
            let (a3, b3) = (
                nalgebra::Vector3::new(a.0[0], a.0[1], a.0[2]),
                nalgebra::Vector3::new(b[0], b[1], b[2]),
            );
            Ok(Vector::from_slice(a3.cross(&b3).as_slice()))
        }
    );
    reg!(
        engine,
        "to_array",
        ["v: Vec", "array"],
        "The components as an array of floats.",
        |v: &mut Vector| { Ok(v.to_array()) }
    );
    reg!(
        engine,
        "to_string",
        ["v: Vec", "string"],
        "Readable text of the Vec.",
        |v: &mut Vector| { Ok(v.to_string()) }
    );
    reg!(
        engine,
        "to_debug",
        ["v: Vec", "string"],
        "Readable text of the Vec.",
        |v: &mut Vector| { Ok(format!("Vec{v}")) }
    );
    engine
        .register_indexer_get(|v: &mut Vector, i: INT| -> RhaiResult<f64> { Ok(v.0[v.index(i)?]) });
    engine.register_indexer_set(|v: &mut Vector, i: INT, x: f64| -> RhaiResult<()> {
        let k = v.index(i)?;
        v.0[k] = x;
        Ok(())
    });
    engine.register_indexer_set(|v: &mut Vector, i: INT, x: INT| -> RhaiResult<()> {
        let k = v.index(i)?;
        v.0[k] = x as f64;
        Ok(())
    });
    engine.register_fn("==", |a: &mut Vector, b: Vector| a.0 == b.0);
    engine.register_fn("!=", |a: &mut Vector, b: Vector| a.0 != b.0);
    engine.register_fn("-", |a: &mut Vector| Vector(-a.0.clone()));

    // Vec (op) Vec is element-wise; Vec (op) number applies to every component.
    macro_rules! vec_ops {
        ($op:literal, $f:expr) => {
            engine.register_fn($op, |a: &mut Vector, b: Vector| elementwise(a, &b, $op, $f));
            engine.register_fn($op, |a: &mut Vector, b: f64| Vector(a.0.map(|x| $f(x, b))));
            engine.register_fn($op, |a: &mut Vector, b: INT| Vector(a.0.map(|x| $f(x, b as f64))));
            engine.register_fn($op, |a: f64, b: Vector| Vector(b.0.map(|x| $f(a, x))));
            engine.register_fn($op, |a: INT, b: Vector| Vector(b.0.map(|x| $f(a as f64, x))));
        };
    }
    vec_ops!("+", |x: f64, y: f64| x + y);
    vec_ops!("-", |x: f64, y: f64| x - y);
    vec_ops!("*", |x: f64, y: f64| x * y);
    vec_ops!("/", |x: f64, y: f64| x / y);

    reg!(
        engine,
        "mat",
        ["rows: array", "Mat"],
        "A Mat from an array of rows: `mat([[1, 0], [0, 1]])`.",
        |rows: Array| { matrix(&Dynamic::from_array(rows), "mat").map(Matrix) }
    );
    reg!(engine, "identity", ["n: int", "Mat"], "The n x n identity matrix.", |n: INT| {
        if n < 0 {
            return Err(runtime_error(format!("identity: n = {n} must be >= 0")));
        }
        Ok(Matrix(DMatrix::identity(n as usize, n as usize)))
    });
    reg!(engine, "rows", ["m: Mat", "int"], "Number of rows.", |m: &mut Matrix| {
        Ok(m.0.nrows() as INT)
    });
    reg!(engine, "cols", ["m: Mat", "int"], "Number of columns.", |m: &mut Matrix| {
        Ok(m.0.ncols() as INT)
    });
    reg!(engine, "transpose", ["m: Mat", "Mat"], "The transpose.", |m: &mut Matrix| {
        Ok(Matrix(m.0.transpose()))
    });
    reg!(
        engine,
        "det",
        ["m: Mat", "float"],
        "Determinant of a square matrix.",
        |m: &mut Matrix| {
            if !m.0.is_square() {
                return Err(runtime_error(format!(
                    "det needs a square Mat, got {}x{}",
                    m.0.nrows(),
                    m.0.ncols()
                )));
            }
            Ok(m.0.determinant())
        }
    );
    reg!(
        engine,
        "inverse",
        ["m: Mat", "Mat"],
        "The inverse of a square matrix; an error if it is singular.",
        |m: &mut Matrix| { invert(&m.0).map(Matrix) }
    );
    reg!(
        engine,
        "col",
        ["m: Mat", "j: int", "Vec"],
        "Column j as a Vec.",
        |m: &mut Matrix, j: INT| {
            if j < 0 || j as usize >= m.0.ncols() {
                return Err(runtime_error(format!(
                    "column {j} out of range for a {}x{} Mat",
                    m.0.nrows(),
                    m.0.ncols()
                )));
            }
            Ok(Vector(m.0.column(j as usize).into_owned()))
        }
    );
    reg!(
        engine,
        "to_array",
        ["m: Mat", "array"],
        "The rows as an array of arrays.",
        |m: &mut Matrix| {
            Ok((0..m.0.nrows())
                .map(|i| {
                    Dynamic::from_array(
                        m.0.row(i).iter().map(|x| Dynamic::from_float(*x)).collect(),
                    )
                })
                .collect::<Array>())
        }
    );
    reg!(
        engine,
        "to_string",
        ["m: Mat", "string"],
        "Readable text of the Mat.",
        |m: &mut Matrix| { Ok(m.to_string()) }
    );
    reg!(
        engine,
        "to_debug",
        ["m: Mat", "string"],
        "One-line text of the Mat.",
        |m: &mut Matrix| {
            let rows: Vec<String> = (0..m.0.nrows())
                .map(|i| Vector(m.0.row(i).transpose().into_owned()).to_string())
                .collect();
            Ok(format!("Mat[{}]", rows.join(", ")))
        }
    );
    engine.register_indexer_get(|m: &mut Matrix, i: INT| -> RhaiResult<Vector> {
        Ok(Vector(m.0.row(m.row_index(i)?).transpose().into_owned()))
    });
    engine.register_indexer_set(|m: &mut Matrix, i: INT, row: Vector| -> RhaiResult<()> {
        let k = m.row_index(i)?;
        if row.0.len() != m.0.ncols() {
            return Err(runtime_error(format!(
                "Mat row must have {} components, got {}",
                m.0.ncols(),
                row.0.len()
            )));
        }
        m.0.set_row(k, &row.0.transpose());
        Ok(())
    });
    engine.register_fn("*", |a: &mut Matrix, b: Matrix| -> RhaiResult<Matrix> {
        if a.0.ncols() != b.0.nrows() {
            return Err(runtime_error(format!(
                "Mat * Mat: {}x{} times {}x{} does not conform",
                a.0.nrows(),
                a.0.ncols(),
                b.0.nrows(),
                b.0.ncols()
            )));
        }
        Ok(Matrix(&a.0 * &b.0))
    });
    engine.register_fn("*", |a: &mut Matrix, v: Vector| -> RhaiResult<Vector> {
        if a.0.ncols() != v.0.len() {
            return Err(runtime_error(format!(
                "Mat * Vec: {}x{} times a Vec of length {} does not conform",
                a.0.nrows(),
                a.0.ncols(),
                v.0.len()
            )));
        }
        Ok(Vector(&a.0 * &v.0))
    });
    engine.register_fn("*", |a: &mut Matrix, s: f64| Matrix(&a.0 * s));
    engine.register_fn("*", |a: &mut Matrix, s: INT| Matrix(&a.0 * s as f64));
    engine.register_fn("*", |s: f64, a: Matrix| Matrix(a.0 * s));
    engine.register_fn("*", |s: INT, a: Matrix| Matrix(a.0 * s as f64));
    engine.register_fn("/", |a: &mut Matrix, s: f64| Matrix(&a.0 / s));
    engine.register_fn("/", |a: &mut Matrix, s: INT| Matrix(&a.0 / s as f64));
    engine.register_fn("+", |a: &mut Matrix, b: Matrix| -> RhaiResult<Matrix> {
        if a.0.shape() != b.0.shape() {
            return Err(runtime_error("Mat + Mat: shapes differ"));
        }
        Ok(Matrix(&a.0 + &b.0))
    });
    engine.register_fn("-", |a: &mut Matrix, b: Matrix| -> RhaiResult<Matrix> {
        if a.0.shape() != b.0.shape() {
            return Err(runtime_error("Mat - Mat: shapes differ"));
        }
        Ok(Matrix(&a.0 - &b.0))
    });
    engine.register_fn("-", |a: &mut Matrix| Matrix(-a.0.clone()));
    engine.register_fn("==", |a: &mut Matrix, b: Matrix| a.0 == b.0);
}

/// Invert a square matrix, refusing singular or badly conditioned ones with the condition
/// number in the message.
pub fn invert(m: &DMatrix<f64>) -> RhaiResult<DMatrix<f64>> {
    if !m.is_square() {
        return Err(runtime_error(format!(
            "inverse needs a square Mat, got {}x{}",
            m.nrows(),
            m.ncols()
        )));
    }
    let sv = m.clone().singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    let cond = if smin > 0.0 { smax / smin } else { f64::INFINITY };
    if !cond.is_finite() || cond > 1e15 {
        return Err(runtime_error(format!(
            "matrix is singular (condition number {cond:.3e}); it has no inverse"
        )));
    }
    m.clone().try_inverse().ok_or_else(|| runtime_error("matrix is singular; it has no inverse"))
}
