//! The functions and operators of the script's `Vec` (f64 vector) and `Mat` (f64 matrix)
//! types (the types themselves are in [`super::convert`]).

use super::convert::{finite, matrix, vector, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::session::Session;
use nalgebra::{DMatrix, DVector};
use rhai::{Array, Dynamic, Engine, INT};
use std::rc::Rc;

use super::limits::{components, MAX_COMPONENTS};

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

/// A size `n` in `0..=max`.
fn size(n: INT, max: usize) -> RhaiResult<usize> {
    let max = max as INT;
    if (0..=max).contains(&n) {
        Ok(n as usize)
    } else {
        Err(runtime_error(format!(
            "n = {n} must be in 0..={max} (the limit of Vec/Mat components; `relmo doc limits`)"
        )))
    }
}

fn same_shape(a: &Matrix, b: &Matrix, op: &str) -> RhaiResult<()> {
    if a.0.shape() == b.0.shape() {
        Ok(())
    } else {
        Err(runtime_error(format!("Mat {op} Mat: shapes differ")))
    }
}

/// Register `Vec`, `Mat` and their functions.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    engine.register_type_with_name::<Vector>("Vec");
    engine.register_type_with_name::<Matrix>("Mat");
    engine.register_iterator::<Vector>();

    reg!(
        engine,
        "vec",
        ["values: array", "Vec"],
        "A Vec from an array of numbers: `vec([1, 2.5, 3])`.",
        |values: Array| vector(&Dynamic::from_array(values), "vec").map(Vector)
    );
    reg!(engine, "zeros", ["n: int", "Vec"], "A Vec of n zeros.", |n: INT| {
        let n = size(n, MAX_COMPONENTS)?;
        components("zeros", n, 1)?;
        Ok(Vector(DVector::zeros(n)))
    });
    reg!(engine, "len", ["v: Vec", "int"], "Number of components.", |v: &mut Vector| {
        Ok(v.0.len() as INT)
    });
    reg!(engine, "norm", ["v: Vec", "float"], "Euclidean norm.", |v: &mut Vector| Ok(norm(&v.0)));
    reg!(
        engine,
        "dot",
        ["a: Vec", "b: Vec|array", "float"],
        "Dot product.",
        |a: &mut Vector, b: Dynamic| {
            let b = vector(&b, "b")?;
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
            let b = vector(&b, "b")?;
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
            Ok(Vector::from(a3.cross(&b3)))
        }
    );
    reg!(
        engine,
        "to_array",
        ["v: Vec", "array"],
        "The components as an array of floats.",
        |v: &mut Vector| Ok(v.to_array())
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
    op!(engine, get, |v: &mut Vector, i: INT| Ok(v.0[v.index(i)?]));
    op!(engine, set, |v: &mut Vector, i: INT, x: f64| {
        let k = v.index(i)?;
        v.0[k] = finite(&Dynamic::from_float(x), "the component")?;
        Ok(())
    });
    op!(engine, set, |v: &mut Vector, i: INT, x: INT| {
        let k = v.index(i)?;
        v.0[k] = x as f64;
        Ok(())
    });
    op!(engine, "==", |a: &mut Vector, b: Vector| Ok(a.0 == b.0));
    op!(engine, "!=", |a: &mut Vector, b: Vector| Ok(a.0 != b.0));
    op!(engine, "-", |a: &mut Vector| Ok(Vector(-a.0.clone())));

    // Vec (op) Vec is element-wise; Vec (op) number applies to every component.
    macro_rules! vec_ops {
        ($op:literal, $f:expr) => {
            op!(engine, $op, |a: &mut Vector, b: Vector| elementwise(a, &b, $op, $f));
            op!(engine, $op, |a: &mut Vector, b: f64| Ok(Vector(a.0.map(|x| $f(x, b)))));
            op!(engine, $op, |a: &mut Vector, b: INT| Ok(Vector(a.0.map(|x| $f(x, b as f64)))));
            op!(engine, $op, |a: f64, b: Vector| Ok(Vector(b.0.map(|x| $f(a, x)))));
            op!(engine, $op, |a: INT, b: Vector| Ok(Vector(b.0.map(|x| $f(a as f64, x)))));
        };
    }
    vec_ops!("+", |x: f64, y: f64| x + y);
    vec_ops!("-", |x: f64, y: f64| x - y);
    vec_ops!("*", |x: f64, y: f64| x * y);
    let div = |x: f64, y: f64| x / y;
    op!(engine, "/", |a: &mut Vector, b: Vector| elementwise(a, &b, "/", div));
    op!(engine, "/", |a: f64, b: Vector| Ok(Vector(b.0.map(|x| a / x))));
    op!(engine, "/", |a: INT, b: Vector| Ok(Vector(b.0.map(|x| a as f64 / x))));
    // Dividing by an infinity or zero would return zeros or infinities without a word.
    op!(engine, "/", |a: &mut Vector, b: f64| Ok(Vector(&a.0 / divisor(b, "Vec / x")?)));
    op!(engine, "/", |a: &mut Vector, b: INT| Ok(Vector(&a.0 / divisor(b as f64, "Vec / x")?)));

    reg!(
        engine,
        "mat",
        ["rows: array", "Mat"],
        "A Mat from an array of rows: `mat([[1, 0], [0, 1]])`.",
        |rows: Array| matrix(&Dynamic::from_array(rows), "mat").map(Matrix)
    );
    reg!(engine, "identity", ["n: int", "Mat"], "The n x n identity matrix.", |n: INT| {
        // n is bounded before n*n is formed, which could wrap.
        let n = size(n, (MAX_COMPONENTS as f64).sqrt() as usize)?;
        components("identity", n, n)?;
        Ok(Matrix(DMatrix::identity(n, n)))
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
        |m: &mut Matrix| invert(&m.0).map(Matrix)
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
                .map(|i| Dynamic::from_array(Vector(m.0.row(i).transpose()).to_array()))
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
            let rows: Vec<String> =
                (0..m.0.nrows()).map(|i| Vector(m.0.row(i).transpose()).to_string()).collect();
            Ok(format!("Mat[{}]", rows.join(", ")))
        }
    );
    op!(engine, get, |m: &mut Matrix, i: INT| { Ok(Vector(m.0.row(m.row_index(i)?).transpose())) });
    op!(engine, set, |m: &mut Matrix, i: INT, row: Vector| {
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
    op!(engine, "*", |a: &mut Matrix, b: Matrix| {
        if a.0.ncols() != b.0.nrows() {
            return Err(runtime_error(format!(
                "Mat * Mat: {}x{} times {}x{} does not conform",
                a.0.nrows(),
                a.0.ncols(),
                b.0.nrows(),
                b.0.ncols()
            )));
        }
        components("Mat * Mat", a.0.nrows(), b.0.ncols())?;
        Ok(Matrix(&a.0 * &b.0))
    });
    op!(engine, "*", |a: &mut Matrix, v: Vector| {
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
    op!(engine, "*", |a: &mut Matrix, s: f64| Ok(Matrix(&a.0 * s)));
    op!(engine, "*", |a: &mut Matrix, s: INT| Ok(Matrix(&a.0 * s as f64)));
    op!(engine, "*", |s: f64, a: Matrix| Ok(Matrix(a.0 * s)));
    op!(engine, "*", |s: INT, a: Matrix| Ok(Matrix(a.0 * s as f64)));
    op!(engine, "/", |a: &mut Matrix, s: f64| Ok(Matrix(&a.0 / divisor(s, "Mat / x")?)));
    op!(engine, "/", |a: &mut Matrix, s: INT| Ok(Matrix(&a.0 / divisor(s as f64, "Mat / x")?)));
    op!(engine, "+", |a: &mut Matrix, b: Matrix| {
        same_shape(a, &b, "+")?;
        Ok(Matrix(&a.0 + &b.0))
    });
    op!(engine, "-", |a: &mut Matrix, b: Matrix| {
        same_shape(a, &b, "-")?;
        Ok(Matrix(&a.0 - &b.0))
    });
    op!(engine, "-", |a: &mut Matrix| Ok(Matrix(-a.0.clone())));
    op!(engine, "==", |a: &mut Matrix, b: Matrix| Ok(a.0 == b.0));
}

/// Invert a square matrix by the core's one conditioning rule (equilibrated, so the scale of
/// the entries does not matter: diag(1e155) inverts), refusing empty, non-finite and singular
/// matrices with the reason (a NaN would otherwise reach the factorisation).
pub fn invert(m: &DMatrix<f64>) -> RhaiResult<DMatrix<f64>> {
    if !m.is_square() || m.is_empty() {
        return Err(runtime_error(format!(
            "inverse needs a non-empty square Mat, got {}x{}",
            m.nrows(),
            m.ncols()
        )));
    }
    if let Some(((i, j), x)) = m
        .iter()
        .enumerate()
        .map(|(k, x)| ((k % m.nrows(), k / m.nrows()), x))
        .find(|(_, x)| !x.is_finite())
    {
        return Err(runtime_error(format!(
            "inverse: entry ({i}, {j}) is {x}, not a finite number"
        )));
    }
    // A nonzero row so small that its reciprocal overflows (1e-320): the inverse, not the
    // matrix's shape, is the trouble, and the equilibration would call it singular.
    if let Some(i) = (0..m.nrows()).find(|&i| {
        let r = m.row(i).amax();
        r > 0.0 && !(1.0 / r).is_finite()
    }) {
        return Err(runtime_error(format!(
            "inverse: the inverse overflows: row {i} has entries of at most {:e}, whose \
             reciprocal is beyond the largest double",
            m.row(i).amax()
        )));
    }
    let inv = crate::astro::linalg::equilibrated_inverse(m, "matrix").script()?;
    if let Some(x) = inv.iter().find(|x| !x.is_finite()) {
        return Err(runtime_error(format!(
            "inverse: the inverse overflows (an entry is {x}): the matrix is too close to zero"
        )));
    }
    Ok(inv)
}

/// The Euclidean norm scaled by the largest |component|, so that neither the squares of tiny
/// components underflow (|[1e-200, 1e-200]| = 1.414e-200, not 0) nor those of large ones
/// overflow before the root.
pub fn norm(v: &DVector<f64>) -> f64 {
    let scale = v.amax();
    if scale == 0.0 || !scale.is_finite() {
        return v.norm();
    }
    scale * (v / scale).norm()
}

/// A divisor that is finite and nonzero, or the error naming the operation.
fn divisor(s: f64, what: &str) -> RhaiResult<f64> {
    if s.is_finite() && s != 0.0 {
        Ok(s)
    } else {
        Err(runtime_error(format!("{what}: the divisor must be finite and nonzero, got {s}")))
    }
}
