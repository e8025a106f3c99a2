//! The interface a 6-state model offers the integrator (implemented in [`crate::astro::dynamics`]).

use crate::astro::{Mat3, Mat6, Vec6};

/// A first-order 6-state model x' = f(t, x) with its Jacobian df/dx.
pub trait Dynamics {
    /// State derivative f(t, x). Must not allocate (it runs inside the integrator).
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6;
    /// Jacobian df/dx at (t, x): the plant of the variational equations.
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6;
    /// The variational product A(t, x) Phi. A model whose A has known zeros may skip them
    /// (the CR3BP's [[0, I], [U_rr, 2 Omega]]); it must give the same bits as this product.
    fn jacobian_times(&self, t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        self.jacobian(t, x) * phi
    }
}

/// A reference to a model is one.
impl<D: Dynamics + ?Sized> Dynamics for &D {
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6 {
        (**self).derivative(t, x)
    }
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6 {
        (**self).jacobian(t, x)
    }
    fn jacobian_times(&self, t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        (**self).jacobian_times(t, x, phi)
    }
}

/// A Phi for a second-order system's A = [[0, I], [H, C]] (position' = velocity; C = 0 when
/// omitted), without the products by A's zero blocks: 63 or 90 multiplications instead of 216.
/// Each entry sums its terms in the order of the full product (column k = 0..5) and adds the
/// same exact zeros, so the bits equal `A * Phi` (tests of the models).
pub fn second_order_jacobian_times(h: &Mat3, c: Option<&Mat3>, phi: &Mat6) -> Mat6 {
    let mut out = Mat6::zeros();
    for j in 0..6 {
        let col = phi.column(j);
        for i in 0..3 {
            // Row i of [0, I]: Phi's entry itself, unless that is a zero, whose sign then
            // comes from the sum of the full product's zero terms.
            let v = col[i + 3];
            out[(i, j)] = if v != 0.0 {
                v
            } else {
                (0..6)
                    .fold(None, |acc: Option<f64>, k| {
                        let term = if k == i + 3 { col[k] } else { 0.0 * col[k] };
                        Some(acc.map_or(term, |a| a + term))
                    })
                    .unwrap_or(v)
            };
            let mut s = h[(i, 0)] * col[0];
            s += h[(i, 1)] * col[1];
            s += h[(i, 2)] * col[2];
            match c {
                Some(c) => {
                    s += c[(i, 0)] * col[3];
                    s += c[(i, 1)] * col[4];
                    s += c[(i, 2)] * col[5];
                }
                // The full product adds 0 * Phi here: only a zero sum can change (its sign).
                None if s == 0.0 => {
                    s += 0.0 * col[3];
                    s += 0.0 * col[4];
                    s += 0.0 * col[5];
                }
                None => {}
            }
            out[(i + 3, j)] = s;
        }
    }
    out
}
