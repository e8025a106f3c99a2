//! The center plane of the oscillatory mode at one time (E&B Eq. 41-51): R = [n-hat r_r r_i],
//! its rate, and the maps between the LVLH relative state and the elements.

use super::sets::{ElementSet, Nonsingular};
use crate::astro::linalg;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

/// The error of collinear real and imaginary position parts.
pub(super) fn degenerate_plane(nn: f64) -> Error {
    Error::Singular {
        what: "center plane",
        reason: format!(
            "the real and imaginary position parts of the eigenvector are collinear \
             (|r_r x r_i| = {nn:.3e}): R = [n-hat r_r r_i] (E&B Eq. 41) is not invertible; \
             for a planar orbit use its in-plane mode"
        ),
    }
}

/// The center plane at one time: the propagated eigenvector, R = [n-hat r_r r_i] (E&B Eq. 41),
/// its rate R-dot = [n-hat-dot v_r v_i] (Eq. 48) and R^-1. LVLH components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenterPlane {
    /// Time from the epoch, TU.
    pub t: f64,
    /// The target's rotating-frame state at t.
    pub target: Vec6,
    /// Re q~(t) = (r_r, v_r).
    pub real: Vec6,
    /// Im q~(t) = (r_i, v_i).
    pub imag: Vec6,
    /// Unit normal n-hat = r_r x r_i / |r_r x r_i| (Eq. 25).
    pub normal: Vec3,
    /// Its rate n-hat-dot.
    pub normal_rate: Vec3,
    r: Mat3,
    rdot: Mat3,
    r_inv: Mat3,
}

impl CenterPlane {
    /// The plane of the eigenvector (Re, Im) at time `t` with the target state `target`.
    /// `Error::Singular` when r_r and r_i are collinear.
    pub fn new(t: f64, target: Vec6, real: Vec6, imag: Vec6) -> Result<Self> {
        let rr = Vec3::new(real[0], real[1], real[2]);
        let vr = Vec3::new(real[3], real[4], real[5]);
        let ri = Vec3::new(imag[0], imag[1], imag[2]);
        let vi = Vec3::new(imag[3], imag[4], imag[5]);
        let n = rr.cross(&ri);
        let nn = n.norm();
        // Collinear to round-off: |r_r x r_i| tiny against |r_r| |r_i|.
        if nn.is_nan() || nn <= 1e-10 * rr.norm() * ri.norm() {
            return Err(degenerate_plane(nn));
        }
        let n_hat = n / nn;
        let ndot = vr.cross(&ri) + rr.cross(&vi);
        let n_hat_dot = (ndot - n_hat * n_hat.dot(&ndot)) / nn;
        let r = Mat3::from_columns(&[n_hat, rr, ri]);
        let rdot = Mat3::from_columns(&[n_hat_dot, vr, vi]);
        let r_inv = linalg::inverse(&r, "center plane R = [n-hat r_r r_i] (E&B Eq. 41)")?;
        Ok(CenterPlane {
            t,
            target,
            real,
            imag,
            normal: n_hat,
            normal_rate: n_hat_dot,
            r,
            rdot,
            r_inv,
        })
    }

    /// E&B Eq. 41: R = [n-hat r_r r_i].
    pub fn basis(&self) -> Mat3 {
        self.r
    }

    /// The linear map K from w = (z, z-dot) to q = (rho, rho') (E&B Eq. 42 and 47):
    /// K = [[R, 0], [R-dot, R]].
    pub fn nonsingular_to_state_matrix(&self) -> Mat6 {
        let mut k = Mat6::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r);
        k.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.rdot);
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r);
        k
    }

    /// K^-1 = [[R^-1, 0], [-R^-1 R-dot R^-1, R^-1]] (E&B Eq. 43 and 49).
    pub fn state_to_nonsingular_matrix(&self) -> Mat6 {
        let mut k = Mat6::zeros();
        k.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r_inv);
        k.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-self.r_inv * self.rdot * self.r_inv));
        k.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r_inv);
        k
    }

    /// E&B Eq. 43 and 49: z = R^-1 rho, z-dot = R^-1 (rho' - R-dot z).
    pub fn nonsingular(&self, q: &Vec6) -> Nonsingular {
        let rho = Vec3::new(q[0], q[1], q[2]);
        let rho_p = Vec3::new(q[3], q[4], q[5]);
        let z = self.r_inv * rho;
        let zd = self.r_inv * (rho_p - self.rdot * z);
        Nonsingular { h: z.x, alpha: z.y, beta: z.z, hdot: zd.x, alphadot: zd.y, betadot: zd.z }
    }

    /// E&B Eq. 42 and 47: rho = R z, rho' = R-dot z + R z-dot.
    pub fn state_from_nonsingular(&self, w: &Nonsingular) -> Vec6 {
        let z = Vec3::new(w.h, w.alpha, w.beta);
        let zd = Vec3::new(w.hdot, w.alphadot, w.betadot);
        let rho = self.r * z;
        let rho_p = self.rdot * z + self.r * zd;
        Vec6::new(rho.x, rho.y, rho.z, rho_p.x, rho_p.y, rho_p.z)
    }

    /// E&B Eq. 43-45 and 49-51: the geometric elements of the LVLH relative state q.
    /// `Error::Singular` at eps = 0 (use [`CenterPlane::nonsingular`]).
    pub fn elements(&self, q: &Vec6) -> Result<ElementSet> {
        self.nonsingular(q).to_elements()
    }

    /// E&B Eq. 34 and 46 (through Eq. 36-40 and 42, 47): the LVLH relative state.
    pub fn state(&self, el: &ElementSet) -> Vec6 {
        self.state_from_nonsingular(&el.to_nonsingular())
    }
}
