//! The LVLH (Hill) frame of a chief on any orbit (Keplerian or perturbed), B&S Eq. 12-13, with
//! its angular velocity and angular acceleration, and the map of a deputy's inertial state to
//! the relative state seen in the frame.
//!
//! Derivation of the frame rates (verified by finite-differencing the rotation matrix along an
//! integrated J2 orbit, `tests/kepler_core.rs`). With h = r x v, a the chief acceleration and
//! (a_r, a_t, a_n) its LVLH components:
//! - d e_r/dt = (h / r^2) e_t and d e_n/dt = -(r a_n / h) e_t, so
//!   omega = (r a_n / h) e_r + (h / r^2) e_n (omega_t = 0; omega_r = 0 for a central force).
//! - dh/dt = r a_t, dr/dt = v.e_r = r_dot, and d a_n/dt = j.e_n - omega_r a_t (j the jerk), so
//!   omega_dot_n = r a_t / r^2 - 2 h r_dot / r^3 and
//!   omega_dot_r = (r_dot a_n + r j_n) / h - 2 omega_r r a_t / h.
//!   omega_dot is the same seen inertially or in the frame (omega x omega = 0).

use crate::astro::dynamics::GravityModel;
use crate::astro::linalg::{join, skew, split};
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

/// The LVLH frame of a chief at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lvlh {
    /// Chief inertial position, km.
    pub r: Vec3,
    /// Chief inertial velocity, km/s.
    pub v: Vec3,
    /// B&S Eq. 13: rotation inertial -> LVLH, rows e_r, e_t, e_n (x_lvlh = C x_inertial).
    pub dcm: Mat3,
    /// Frame angular velocity in LVLH components (omega_r, 0, omega_n), rad/s.
    pub omega: Vec3,
    /// Frame angular acceleration in LVLH components, rad/s^2.
    pub omega_dot: Vec3,
}

impl Lvlh {
    /// The frame of a chief with inertial position r, velocity v, acceleration a and jerk j
    /// (a and j enter omega_r and omega_dot only). Errors with [`Error::Singular`] when r = 0
    /// or h = r x v = 0, where the frame is undefined.
    pub fn new(r: &Vec3, v: &Vec3, a: &Vec3, jerk: &Vec3) -> Result<Lvlh> {
        let rn = r.norm();
        let hn = r.cross(v).norm();
        if !(rn.is_finite() && hn.is_finite() && a.norm().is_finite() && jerk.norm().is_finite()) {
            return Err(Error::invalid(
                "chief state",
                "position, velocity, acceleration and jerk must be finite",
            ));
        }
        if rn == 0.0 || hn <= 1e-14 * rn * v.norm() || hn == 0.0 {
            return Err(Error::Singular {
                what: "LVLH frame",
                reason: format!(
                    "chief angular momentum |r x v| = {hn:.3e} km^2/s is zero: the frame is undefined for rectilinear motion"
                ),
            });
        }
        Ok(Self::new_unchecked(r, v, a, jerk))
    }

    /// Like [`Lvlh::new`] without the checks (used inside integrator right-hand sides; a
    /// degenerate chief gives non-finite entries, which the integrator reports).
    pub fn new_unchecked(r: &Vec3, v: &Vec3, a: &Vec3, jerk: &Vec3) -> Lvlh {
        let rn = r.norm();
        let h = r.cross(v);
        let hn = h.norm();
        let er = r / rn;
        let en = h / hn;
        let et = en.cross(&er);
        let dcm = Mat3::from_rows(&[er.transpose(), et.transpose(), en.transpose()]);
        let a_t = a.dot(&et);
        let a_n = a.dot(&en);
        let j_n = jerk.dot(&en);
        let r_dot = v.dot(&er);
        let w_r = rn * a_n / hn;
        let w_n = hn / (rn * rn);
        let wd_n = a_t / rn - 2.0 * hn * r_dot / (rn * rn * rn);
        let wd_r = (r_dot * a_n + rn * j_n) / hn - 2.0 * w_r * rn * a_t / hn;
        Lvlh {
            r: *r,
            v: *v,
            dcm,
            omega: Vec3::new(w_r, 0.0, w_n),
            omega_dot: Vec3::new(wd_r, 0.0, wd_n),
        }
    }

    /// The frame of a chief state (r, v) under a gravity model (acceleration and jerk from it).
    pub fn from_chief<G: GravityModel + ?Sized>(model: &G, chief: &Vec6) -> Result<Lvlh> {
        let (r, v) = split(chief);
        Lvlh::new(&r, &v, &model.acceleration(&r), &model.jerk(&r, &v))
    }

    /// Radial unit vector e_r = r / r (B&S Eq. 13a), inertial components.
    pub fn e_r(&self) -> Vec3 {
        self.dcm.row(0).transpose()
    }
    /// Along-track unit vector e_t = e_n x e_r (B&S Eq. 13c), inertial components.
    pub fn e_t(&self) -> Vec3 {
        self.dcm.row(1).transpose()
    }
    /// Orbit-normal unit vector e_n = h / h (B&S Eq. 13b), inertial components.
    pub fn e_n(&self) -> Vec3 {
        self.dcm.row(2).transpose()
    }

    /// B&S Eq. 12: deputy inertial state -> LVLH relative state (rho, rho'), with
    /// rho = C (r_d - r_c) and the velocity seen in the frame rho' = C (v_d - v_c - w x (r_d - r_c)).
    pub fn to_lvlh(&self, deputy: &Vec6) -> Vec6 {
        let (rd, vd) = split(deputy);
        let dr = rd - self.r;
        let dv = vd - self.v;
        let rho = self.dcm * dr;
        let rho_p = self.dcm * dv - self.omega.cross(&rho);
        join(&rho, &rho_p)
    }

    /// Inverse of [`Lvlh::to_lvlh`]: r_d = r_c + C^T rho, v_d = v_c + C^T (rho' + w x rho).
    pub fn to_inertial(&self, rel: &Vec6) -> Vec6 {
        let (rho, rho_p) = split(rel);
        let ct = self.dcm.transpose();
        let rd = self.r + ct * rho;
        let vd = self.v + ct * (rho_p + self.omega.cross(&rho));
        join(&rd, &vd)
    }

    /// The linear map T of inertial relative states (dr, dv) to LVLH relative states:
    /// T = [[C, 0], [-[w x] C, C]] (so [`Lvlh::to_lvlh`] is T (x_d - x_c), exactly).
    pub fn relative_map(&self) -> Mat6 {
        let mut t = Mat6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.dcm);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.dcm);
        t.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-(skew(&self.omega) * self.dcm)));
        t
    }

    /// T^-1 = [[C^T, 0], [C^T [w x], C^T]].
    pub fn relative_map_inverse(&self) -> Mat6 {
        let ct = self.dcm.transpose();
        let mut t = Mat6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&ct);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&ct);
        t.fixed_view_mut::<3, 3>(3, 0).copy_from(&(ct * skew(&self.omega)));
        t
    }
}
