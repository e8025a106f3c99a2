//! The core's linear-algebra vocabulary: fixed-size aliases, the cross-product matrix, the split
//! of a 6-state into position and velocity, and the one checked linear solve / inverse.
//!
//! # The conditioning rule
//! Every solve and inverse of a square system in the core goes through [`solve`], [`inverse`]
//! or [`equilibrated_inverse`], which refuse a matrix A as singular when the 1-norm condition
//! number of its *equilibrated* form exceeds [`SINGULAR_CONDITION`] (or is not a number):
//!
//! ```text
//! E = R A C,   C: unit 2-norm columns of A,   R: then unit 2-norm rows of A C,
//! kappa = ||E||_1 ||E^-1||_1 > 1e14   ->   Error::Singular (naming the matrix and kappa).
//! ```
//!
//! Equilibrating first makes the test independent of the units of the unknowns (a column
//! scaling: the modal normalisation of B&S Eq. 26) and of the equations (a row scaling: km
//! against km/s rows), so diag(1e155) is well conditioned while a NaN entry or a zero column is
//! refused. kappa is exact, from the inverse the solve computes anyway (a few hundred flops for
//! 6x6; the SVD it replaced took 2.9 us per call), and an error reports it.
//!
//! [`solve`] and [`inverse`] work on A as given ([`solve`] returns the bits of
//! `a.lu().solve(b)`), with E^-1 = C^-1 A^-1 R^-1 for kappa; [`equilibrated_inverse`] inverts
//! E itself, for matrices whose rows or columns differ by orders of magnitude. The same rule
//! decides in all three ([`condition`]).
//!
//! # Null spaces without the SVD
//! [`orthogonal_complement`], [`range_basis`], [`rank_gap`] and [`solve_rank_revealing`] are
//! Householder QR (plain, or with column pivoting): nalgebra 0.35's SVD loses accuracy on
//! matrices with a small non-zero singular value (dimforge/nalgebra#1172: M - I of an
//! Earth-Moon DRO recomposed to 2e-3 relative), which is why the Floquet modes no longer use it.

use crate::astro::{Error, Result};
use nalgebra::allocator::Allocator;
use nalgebra::{
    Complex, DMatrix, DVector, DefaultAllocator, Dim, DimMin, OMatrix, OVector, SMatrix, SVector,
    U1,
};

/// A 3-vector (km, km/s, or nondimensional in the CR3BP).
pub type Vec3 = SVector<f64, 3>;
/// A 6-state (position, velocity).
pub type Vec6 = SVector<f64, 6>;
/// A 3x3 matrix.
pub type Mat3 = SMatrix<f64, 3, 3>;
/// A 6x6 matrix (STM, plant, fundamental-solution matrix).
pub type Mat6 = SMatrix<f64, 6, 6>;
/// A 6x3 matrix (the input matrix B_c of B&S Eq. 31).
pub type Mat63 = SMatrix<f64, 6, 3>;
/// A complex 6-vector (an eigenvector of a monodromy).
pub type CVec6 = SVector<Complex<f64>, 6>;
/// A complex 6x6 matrix.
pub type CMat6 = SMatrix<Complex<f64>, 6, 6>;

/// Condition number (1-norm, equilibrated; see the module doc) above which a matrix is
/// treated as singular.
pub const SINGULAR_CONDITION: f64 = 1e14;

/// Cross-product matrix [w x], so [w x] u = w x u.
pub fn skew(w: &Vec3) -> Mat3 {
    Mat3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Position and velocity of a 6-state.
pub fn split(x: &Vec6) -> (Vec3, Vec3) {
    (Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]))
}

/// The 6-state (position, velocity).
pub fn join(r: &Vec3, v: &Vec3) -> Vec6 {
    Vec6::new(r.x, r.y, r.z, v.x, v.y, v.z)
}

/// The conditioning rule of the module doc: kappa_1 of the equilibrated R A C, from A and its
/// inverse (E^-1 = C^-1 A^-1 R^-1), without forming E. Infinite for a zero or non-finite row
/// or column, NaN when an entry of the inverse is NaN. Allocation-free for static sizes.
pub fn condition<D: Dim>(a: &OMatrix<f64, D, D>, a_inv: &OMatrix<f64, D, D>) -> f64
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    // Column-major passes over the slices (this runs inside ODE right-hand sides): the squared
    // column norms s_j^2, then the squared row norms t_i^2 of A C with C = diag(1 / s).
    let n = a.nrows();
    let (rows, _) = a.shape_generic();
    let mut col_norm = OVector::<f64, D>::zeros_generic(rows, U1);
    for (j, c) in a.column_iter().enumerate() {
        match norm2(c.norm(), c.iter()) {
            Some(s) => col_norm[j] = s,
            None => return f64::INFINITY,
        }
    }
    let mut row_sq = OVector::<f64, D>::zeros_generic(rows, U1);
    for (c, s) in a.column_iter().zip(col_norm.iter()) {
        let inv_s = 1.0 / s;
        for (r, x) in row_sq.iter_mut().zip(c.iter()) {
            let y = x * inv_s;
            *r += y * y;
        }
    }
    let mut row_norm = row_sq;
    for r in row_norm.iter_mut() {
        *r = r.sqrt();
        if !(*r > 0.0 && r.is_finite()) {
            return f64::INFINITY;
        }
    }
    let inv_row = row_norm.map(|t| 1.0 / t);
    // ||E||_1 with E_ij = a_ij / (t_i s_j), and ||E^-1||_1 with E^-1_ij = s_i A^-1_ij t_j.
    let mut e_norm = 0.0f64;
    let mut e_inv_norm = 0.0f64;
    for j in 0..n {
        let (mut ej, mut fj) = (0.0, 0.0);
        for i in 0..n {
            ej += (a[(i, j)] * inv_row[i]).abs();
            fj += (a_inv[(i, j)] * col_norm[i]).abs();
        }
        e_norm = e_norm.max(ej / col_norm[j]);
        e_inv_norm = e_inv_norm.max(fj * row_norm[j]);
    }
    e_norm * e_inv_norm
}

/// x with A x = b, from the LU factors of A (the bits of `a.lu().solve(b)`), refused by the
/// conditioning rule with `Error::Singular` naming `what` and the condition number.
pub fn solve<D, C>(
    a: &OMatrix<f64, D, D>,
    b: &OMatrix<f64, D, C>,
    what: &'static str,
) -> Result<OMatrix<f64, D, C>>
where
    D: Dim + DimMin<D, Output = D>,
    C: Dim,
    DefaultAllocator: Allocator<D, D> + Allocator<D> + Allocator<D, C>,
{
    let lu = a.clone().lu();
    let inv = lu.try_inverse().ok_or_else(|| singular(what, f64::INFINITY))?;
    check(what, condition(a, &inv))?;
    lu.solve(b).ok_or_else(|| singular(what, f64::INFINITY))
}

/// A^-1 by nalgebra's `try_inverse` (closed forms up to 4x4, Gauss-Jordan above), refused by
/// the conditioning rule.
pub fn inverse<D>(a: &OMatrix<f64, D, D>, what: &'static str) -> Result<OMatrix<f64, D, D>>
where
    D: Dim,
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let inv = a.clone().try_inverse().ok_or_else(|| singular(what, f64::INFINITY))?;
    check(what, condition(a, &inv))?;
    Ok(inv)
}

/// A^-1 = C E^-1 R through the equilibrated E = R A C (more accurate than [`inverse`] when the
/// rows or columns of A differ by orders of magnitude, e.g. a fundamental-solution matrix with
/// km and km/s rows), refused by the conditioning rule (kappa from E and E^-1 directly).
pub fn equilibrated_inverse<D>(
    a: &OMatrix<f64, D, D>,
    what: &'static str,
) -> Result<OMatrix<f64, D, D>>
where
    D: Dim + DimMin<D, Output = D>,
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let eq = equilibrate(a).ok_or_else(|| singular(what, f64::INFINITY))?;
    let e_inv = eq.e.clone().lu().try_inverse().ok_or_else(|| singular(what, f64::INFINITY))?;
    check(what, norm1(&eq.e) * norm1(&e_inv))?;
    let mut inv = e_inv.clone();
    let n = a.nrows();
    for j in 0..n {
        for i in 0..n {
            inv[(i, j)] = eq.col[i] * e_inv[(i, j)] * eq.row[j];
        }
    }
    Ok(inv)
}

/// E = R A C with C = diag(col) giving A C unit 2-norm columns and R = diag(row) then unit
/// rows (with nalgebra's norms, the bits [`equilibrated_inverse`] has always had).
struct Equilibrated<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    e: OMatrix<f64, D, D>,
    col: OVector<f64, D>,
    row: OVector<f64, D>,
}

/// [`Equilibrated`] of `a`; None for a zero or non-finite row or column.
fn equilibrate<D: Dim>(a: &OMatrix<f64, D, D>) -> Option<Equilibrated<D>>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let (rows, _) = a.shape_generic();
    let n = a.nrows();
    let mut e = a.clone();
    let mut col = OVector::<f64, D>::from_element_generic(rows, U1, 1.0);
    let mut row = col.clone();
    for j in 0..n {
        col[j] = 1.0 / norm2(e.column(j).norm(), e.column(j).iter())?;
        e.column_mut(j).scale_mut(col[j]);
    }
    for i in 0..n {
        row[i] = 1.0 / norm2(e.row(i).norm(), e.row(i).iter())?;
        e.row_mut(i).scale_mut(row[i]);
    }
    Some(Equilibrated { e, col, row })
}

/// The 2-norm `plain` of a row or column x, recomputed rescaled by its largest modulus where
/// the plain sum of squares over- or underflowed (so 1e155 entries equilibrate); None when x is
/// zero or not finite.
fn norm2<'a>(plain: f64, x: impl Iterator<Item = &'a f64> + Clone) -> Option<f64> {
    if plain.is_finite() && plain > f64::MIN_POSITIVE {
        return Some(plain);
    }
    let m = x.clone().fold(0.0, |m: f64, v| m.max(v.abs()));
    if !(m > 0.0 && m.is_finite()) {
        return None;
    }
    let s = m * x.map(|v| (v / m) * (v / m)).sum::<f64>().sqrt();
    s.is_finite().then_some(s)
}

fn singular(what: &'static str, cond: f64) -> Error {
    Error::Singular {
        what,
        reason: format!(
            "condition number {cond:.3e} (1-norm of the equilibrated matrix) exceeds \
             {SINGULAR_CONDITION:e}"
        ),
    }
}

fn check(what: &'static str, cond: f64) -> Result<()> {
    // Written so that NaN fails.
    if cond <= SINGULAR_CONDITION {
        Ok(())
    } else {
        Err(singular(what, cond))
    }
}

/// The 1-norm (largest column sum of moduli).
fn norm1<D: Dim>(m: &OMatrix<f64, D, D>) -> f64
where
    DefaultAllocator: Allocator<D, D>,
{
    m.column_iter().map(|c| c.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// An orthonormal basis of the vectors orthogonal to every `rows[j]` (6 - k vectors for k
/// independent rows): the last 6 - k columns of the full Q of the QR of [rows^T | 0].
pub fn orthogonal_complement(rows: &[Vec6]) -> Vec<Vec6> {
    let k = rows.len();
    let mut a = Mat6::zeros();
    for (j, r) in rows.iter().enumerate() {
        a.set_column(j, &(r / r.norm()));
    }
    let q = a.qr().q();
    (k..6).map(|i| q.column(i).into_owned()).collect()
}

/// Householder QR with column-norm pivoting (Businger-Golub) of a (m x n): the explicit Q
/// (m x m), R (m x n) and the column order.
fn pivoted_qr(a: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>, Vec<usize>) {
    let (m, n) = a.shape();
    let mut r = a.clone();
    let mut q = DMatrix::<f64>::identity(m, m);
    let mut perm: Vec<usize> = (0..n).collect();
    for k in 0..m.min(n) {
        // Pivot: the remaining column of largest norm below row k.
        let (mut best, mut bn) = (k, -1.0);
        for j in k..n {
            let cn = r.view((k, j), (m - k, 1)).norm();
            if cn > bn {
                best = j;
                bn = cn;
            }
        }
        r.swap_columns(k, best);
        perm.swap(k, best);
        let x = r.view((k, k), (m - k, 1)).into_owned();
        let alpha = -x[0].signum() * x.norm();
        if x.norm() == 0.0 {
            continue;
        }
        let mut v = x.clone();
        v[0] -= alpha;
        let vn = v.norm();
        if vn == 0.0 {
            continue;
        }
        v /= vn;
        // R <- (I - 2 v v^T) R on rows k.., Q <- Q (I - 2 v v^T).
        let block = r.view((k, 0), (m - k, n)).into_owned();
        let upd = &v * (v.transpose() * &block) * 2.0;
        r.view_mut((k, 0), (m - k, n)).copy_from(&(block - upd));
        let qb = q.view((0, k), (m, m - k)).into_owned();
        let qupd = (&qb * &v) * v.transpose() * 2.0;
        q.view_mut((0, k), (m, m - k)).copy_from(&(qb - qupd));
    }
    (q, r, perm)
}

/// A basic solution of a system that is singular by design, a x = b by pivoted QR treating
/// |R_ii| <= rtol |R_00| as zero (a rank-deficient but consistent system gets an exact
/// solution; an inconsistent one the least-squares one on the retained columns), and the
/// numerical rank. Not a replacement for [`solve`]: it is for the one system whose rank drop is
/// expected and harmless (the generalised eigenvector of the Floquet modes when a second
/// multiplier pair sits at +1, where every solution is valid); a system that should be regular
/// goes through [`solve`] and its conditioning rule.
pub fn solve_rank_revealing(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    rtol: f64,
) -> (DVector<f64>, usize) {
    let n = a.ncols();
    let (q, r, perm) = pivoted_qr(a);
    let qtb = q.transpose() * b;
    let r00 = r[(0, 0)].abs();
    let mut rank = 0;
    while rank < n.min(a.nrows()) && r[(rank, rank)].abs() > rtol * r00 {
        rank += 1;
    }
    let mut y = DVector::<f64>::zeros(n);
    for i in (0..rank).rev() {
        let mut s = qtb[i];
        for j in i + 1..rank {
            s -= r[(i, j)] * y[j];
        }
        y[i] = s / r[(i, i)];
    }
    let mut x = DVector::<f64>::zeros(n);
    for (i, &p) in perm.iter().enumerate() {
        x[p] = y[i];
    }
    (x, rank)
}

/// An orthonormal basis of the dominant `k`-dimensional range of a (pivoted QR).
pub fn range_basis(a: &DMatrix<f64>, k: usize) -> Vec<DVector<f64>> {
    let (q, _, _) = pivoted_qr(a);
    (0..k).map(|i| q.column(i).into_owned()).collect()
}

/// The smallest |R_ii| / |R_00| of the pivoted QR of a: ~ its smallest singular value
/// relative to the largest (a rank check without the SVD).
pub fn rank_gap(a: &DMatrix<f64>) -> f64 {
    let (_, r, _) = pivoted_qr(a);
    let k = a.nrows().min(a.ncols());
    let r00 = r[(0, 0)].abs();
    (0..k).map(|i| r[(i, i)].abs() / r00).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_ignores_scaling_and_refuses_nan_and_rank_loss() {
        let d = Mat6::from_diagonal_element(1e155);
        assert_eq!(inverse(&d, "test").unwrap()[(2, 2)], 1e-155);
        assert!((condition(&d, &Mat6::from_diagonal_element(1e-155)) - 1.0).abs() < 1e-15);
        // Rows in km and km/s, columns in any unit: the identity after equilibration.
        let s = Mat6::from_diagonal(&Vec6::new(1e4, 1e4, 1e4, 1e-3, 1e-3, 1e-3));
        assert!((condition(&s, &s.try_inverse().unwrap()) - 1.0).abs() < 1e-12);
        let mut nan = Mat6::identity();
        nan[(3, 1)] = f64::NAN;
        assert!(matches!(solve(&nan, &Vec6::zeros(), "test"), Err(Error::Singular { .. })));
        assert!(matches!(inverse(&nan, "test"), Err(Error::Singular { .. })));
        let mut rank5 = Mat6::identity();
        rank5.set_column(5, &(rank5.column(0) + rank5.column(1) * 1e-3));
        let e = equilibrated_inverse(&rank5, "rank-5 matrix").unwrap_err().to_string();
        assert!(e.contains("rank-5 matrix") && e.contains("condition number"), "{e}");
        let e = solve(&rank5, &Vec6::zeros(), "rank-5 matrix").unwrap_err().to_string();
        assert!(e.contains("rank-5 matrix") && e.contains("condition number"), "{e}");
    }

    #[test]
    fn solve_and_inverses_agree_with_the_exact_answer() {
        let a = Mat6::from_fn(|i, j| if i == j { 4.0 } else { 1.0 / (1.0 + (i + 2 * j) as f64) });
        let x = Vec6::new(1.0, -2.0, 3.0, -4.0, 5.0, -6.0);
        let b = a * x;
        let got = solve(&a, &b, "test").unwrap();
        assert!((got - x).norm() < 1e-13);
        assert_eq!(got, a.lu().solve(&b).unwrap());
        for inv in [inverse(&a, "test").unwrap(), equilibrated_inverse(&a, "test").unwrap()] {
            assert!((inv * a - Mat6::identity()).norm() < 1e-14);
        }
        let dynamic = nalgebra::DMatrix::from_fn(3, 3, |i, j| a[(i, j)]);
        let inv = dynamic.clone().try_inverse().unwrap();
        let kappa = condition(&dynamic, &inv);
        assert!(kappa > 1.0 && kappa < 10.0, "{kappa}");
    }

    #[test]
    fn rank_revealing_solve_of_a_consistent_singular_system() {
        // Rank 4 of 6: a = U diag(5, 3, 1, 1e-3, 0, 0) V^T with rotations for U, V.
        let u = Mat6::from_fn(|i, j| ((i * 3 + j * 5) as f64 * 0.37).sin()).qr().q();
        let v = Mat6::from_fn(|i, j| ((i * 7 + j * 2) as f64 * 0.23).cos()).qr().q();
        let s = Mat6::from_diagonal(&Vec6::new(5.0, 3.0, 1.0, 1e-3, 0.0, 0.0));
        let a = u * s * v.transpose();
        let x0 = Vec6::new(0.3, -0.2, 0.5, 0.1, 0.7, -0.4);
        let b = a * x0;
        let ad = DMatrix::from_column_slice(6, 6, a.as_slice());
        let bd = DVector::from_column_slice(b.as_slice());
        let (x, rank) = solve_rank_revealing(&ad, &bd, 1e-10);
        assert_eq!(rank, 4);
        assert!((&ad * &x - &bd).norm() < 1e-14, "{}", (&ad * &x - &bd).norm());
        // The complement of three rows is orthogonal to them and orthonormal.
        let rows = [u.column(0).into_owned(), u.column(1).into_owned(), v.column(2).into_owned()];
        let c = orthogonal_complement(&rows);
        for w in &c {
            assert!((w.norm() - 1.0).abs() < 1e-15);
            for r in &rows {
                assert!(w.dot(r).abs() < 1e-15);
            }
        }
        assert!(rank_gap(&ad) < 1e-15 && rank_gap(&DMatrix::identity(3, 3)) == 1.0);
    }
}
