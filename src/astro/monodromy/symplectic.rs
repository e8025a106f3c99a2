//! The symplectic form of the variational equations and the complements it gives.
//!
//! The CR3BP is Hamiltonian in (q, p) with p = (vx - y, vy + x, vz) (rotating frame, unit
//! rotation rate), so its STM in the state (q, v) preserves Omega = K^T J K with
//! K = [[I, 0], [W, I]], W q = (-y, x, 0), J = [[0, I], [-I, 0]]:
//!
//! Omega = [[W - W^T, I], [-I, 0]],  Phi^T Omega Phi = Omega.
//!
//! For an M-invariant subspace S on which Omega is non-degenerate (a symplectic subspace:
//! the trivial plane span(v1, v2), a reciprocal pair's plane), the Omega-orthogonal
//! complement S^Omega = { x : Omega(s, x) = 0 for all s in S } is M-invariant too
//! (Omega(s, M x) = Omega(M^-1 s, x) = 0). It is a null space, so it is as well conditioned as
//! S itself whatever the multipliers inside it: this is how the blocks near +-1 are found
//! without the (ill-conditioned) eigenvectors that merge there.

use crate::astro::{linalg, Mat6, Vec6};

/// Omega of the CR3BP rotating-frame state (x, y, z, vx, vy, vz).
pub fn cr3bp_form() -> Mat6 {
    let mut o = Mat6::zeros();
    o[(0, 1)] = -2.0;
    o[(1, 0)] = 2.0;
    for i in 0..3 {
        o[(i, i + 3)] = 1.0;
        o[(i + 3, i)] = -1.0;
    }
    o
}

/// The canonical J = [[0, I], [-I, 0]] of a state ordered (q1, q2, q3, p1, p2, p3).
pub fn canonical_form() -> Mat6 {
    let mut o = Mat6::zeros();
    for i in 0..3 {
        o[(i, i + 3)] = 1.0;
        o[(i + 3, i)] = -1.0;
    }
    o
}

/// max |M^T Omega M - Omega| / max(1, |M|^2): how far M is from preserving Omega, relative to
/// the rounding scale of the product.
pub fn symplectic_defect(m: &Mat6, omega: &Mat6) -> f64 {
    let d = (m.transpose() * omega * m - omega).amax();
    d / m.amax().powi(2).max(1.0)
}

/// An orthonormal basis of { x : Omega(s_j, x) = 0 for every s_j } (6 - k vectors for k
/// independent s_j): the orthogonal complement of the Omega^T s_j (Householder QR).
pub fn omega_complement(s: &[Vec6], omega: &Mat6) -> Vec<Vec6> {
    let rows: Vec<Vec6> = s.iter().map(|sj| omega.transpose() * sj).collect();
    linalg::orthogonal_complement(&rows)
}
