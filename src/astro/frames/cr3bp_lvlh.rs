//! The Elliott & Bosanac LVLH (Hill) frame O = {o_r, o_theta, o_h} of a CR3BP target about P2
//! (E&B Eq. 7-13), and the maps between a chaser's rotating-frame state and the LVLH relative
//! state q = (rho, rho') of E&B Eq. 17.
//!
//! Conventions. Every vector is stored in **rotating-frame components** unless a name says
//! `_lvlh`. A dot (`v`, `a`, `jerk`, `hdot`, `omega_dot`) is a derivative seen by the inertial
//! frame N, whose Z axis is the rotating z axis (omega_{R/N} = z-hat, E&B Eq. 5); inertial
//! derivatives of vectors known in rotating components use the transport theorem,
//! d/dt|_N u = u' + z-hat x u. The relative velocity rho' in q is the derivative seen in O,
//! given in O components, so q' is the plain time derivative of q's components.
//!
//! Errata of the OCR text (all verified by finite differences along integrated trajectories,
//! tests/cr3bp_core.rs):
//! * Eq. 10 prints `\dot h_{2t} / r_{2t}^2`; the first term is the angular momentum **vector**
//!   h_2t / r_2t^2 (not its derivative): omega_{O/N} = h_2t / r^2 + r_2t (a . o_h) / h.
//! * Eq. 11 prints the last bracket as (r_2t'' . o_h + r_2t'' . o_h'); the first product is the
//!   **jerk** (third derivative) of r_2t: (jerk . o_h + a . o_h-dot).
//! * Eq. 12 prints `\ddot r_{2t}` on the left; it is the third derivative (jerk), with the
//!   inertial velocities r_2t-dot, r_1t-dot and r_21-dot = z-hat x r_21 on the right.

use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::linalg::skew;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

/// z-hat, the angular velocity omega_{R/N} of the rotating frame (E&B Eq. 5).
const Z: Vec3 = Vec3::new(0.0, 0.0, 1.0);

/// The E&B LVLH frame of a target at one instant, with the kinematics of r_2t it is built from.
/// All vectors in rotating-frame components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cr3bpLvlh {
    /// The target's rotating-frame state (barycentric) the frame was built from.
    pub target: Vec6,
    /// Target position relative to P2, r_2t.
    pub r: Vec3,
    /// Inertial velocity of the target relative to P2: r_2t' + z-hat x r_2t.
    pub v: Vec3,
    /// E&B Eq. 3: inertial acceleration of the target relative to P2.
    pub a: Vec3,
    /// E&B Eq. 12: inertial jerk (third derivative) of r_2t.
    pub jerk: Vec3,
    /// Angular momentum h_2t = r_2t x r_2t-dot (E&B Eq. 8).
    pub h: Vec3,
    /// Its inertial rate h_2t-dot = r_2t x a.
    pub hdot: Vec3,
    /// E&B Eq. 7: radial axis o_r = r_2t / r_2t.
    pub o_r: Vec3,
    /// E&B Eq. 9: along-track axis o_theta = o_h x o_r.
    pub o_theta: Vec3,
    /// E&B Eq. 8: cross-track axis o_h = h_2t / h_2t.
    pub o_h: Vec3,
    /// E&B Eq. 10 (corrected, see the module doc): omega_{O/N} = h / r^2 + r (a . o_h) / h.
    pub omega: Vec3,
    /// E&B Eq. 11 (corrected): the inertial (equally, LVLH-frame) rate of omega_{O/N}.
    pub omega_dot: Vec3,
}

impl Cr3bpLvlh {
    /// The frame of a target with rotating-frame state `target` (barycentric, nondimensional),
    /// E&B Eq. 3 and 7-13. `Error::Singular` when the target is at P2 or h_2t = 0 (rectilinear
    /// motion relative to P2, where the frame is undefined).
    pub fn new(cr3bp: &Cr3bp, target: &Vec6) -> Result<Self> {
        for (i, xi) in target.iter().enumerate() {
            if !xi.is_finite() {
                return Err(Error::invalid("target state", format!("component {i} is {xi}")));
            }
        }
        let f = Self::from_target_unchecked(cr3bp, target);
        let r = f.r.norm();
        let h = f.h.norm();
        // h_2t below 1e-12 r |v| is rectilinear to round-off: the axes would be noise.
        // (Written positively so that NaN fails the test.)
        let regular =
            r > 0.0 && h > 1e-12 * r * f.v.norm() && f.omega_dot.iter().all(|w| w.is_finite());
        if !regular {
            return Err(Error::Singular {
                what: "LVLH frame",
                reason: format!(
                    "target distance to P2 {r:e} and angular momentum {h:e} must be nonzero"
                ),
            });
        }
        Ok(f)
    }

    /// Like [`Cr3bpLvlh::new`] without the checks (NaN where the frame is undefined), for
    /// right-hand sides. Does not allocate.
    pub fn from_target_unchecked(cr3bp: &Cr3bp, target: &Vec6) -> Self {
        let mu = cr3bp.mu;
        let rt = Vec3::new(target[0], target[1], target[2]);
        let vt_rot = Vec3::new(target[3], target[4], target[5]);
        let p1 = cr3bp.primary1();
        let p2 = cr3bp.primary2();
        // Positions relative to the primaries, and P1 relative to P2 (r_21 = -x-hat).
        let r = rt - p2;
        let r1 = rt - p1;
        let r21 = p1 - p2;
        // Inertial velocities (transport theorem; the primaries are fixed in R).
        let v = vt_rot + Z.cross(&r);
        let v1 = vt_rot + Z.cross(&r1);
        let v21 = Z.cross(&r21);
        let rn = r.norm();
        let r1n = r1.norm();
        let r21n = r21.norm();
        let (rn3, r1n3, r21n3) = (rn * rn * rn, r1n * r1n * r1n, r21n * r21n * r21n);
        // E&B Eq. 3.
        let a = -mu * r / rn3 - (1.0 - mu) * (r1 / r1n3 + r21 / r21n3);
        // E&B Eq. 12: d/dt (u / |u|^3) = u-dot / u^3 - 3 u (u . u-dot) / u^5.
        let dd = |u: &Vec3, ud: &Vec3, un: f64, un3: f64| -> Vec3 {
            ud / un3 - 3.0 * u * u.dot(ud) / (un3 * un * un)
        };
        let jerk = -mu * dd(&r, &v, rn, rn3)
            - (1.0 - mu) * (dd(&r1, &v1, r1n, r1n3) + dd(&r21, &v21, r21n, r21n3));
        let h = r.cross(&v);
        let hdot = r.cross(&a);
        let hn = h.norm();
        let o_r = r / rn;
        let o_h = h / hn;
        let o_theta = o_h.cross(&o_r);
        let a_h = a.dot(&o_h);
        // E&B Eq. 10 (h vector, not h-dot, in the first term).
        let omega = h / (rn * rn) + r * (a_h / hn);
        // E&B Eq. 13.
        let o_h_dot = omega.cross(&o_h);
        // E&B Eq. 11 (jerk . o_h in the last bracket).
        let omega_dot = hdot / (rn * rn) - 2.0 * r.dot(&v) * h / (rn * rn * rn * rn)
            + (v / hn - r * h.dot(&hdot) / (hn * hn * hn)) * a_h
            + r / hn * (jerk.dot(&o_h) + a.dot(&o_h_dot));
        Cr3bpLvlh { target: *target, r, v, a, jerk, h, hdot, o_r, o_theta, o_h, omega, omega_dot }
    }

    /// Direction cosine matrix C from rotating to LVLH components: rows o_r, o_theta, o_h, so
    /// u_lvlh = C u_rot.
    pub fn rotation(&self) -> Mat3 {
        Mat3::from_rows(&[self.o_r.transpose(), self.o_theta.transpose(), self.o_h.transpose()])
    }

    /// E&B Eq. 14 and 17: LVLH relative state q = (rho, rho') of a chaser with rotating-frame
    /// state `chaser`, for this target: rho = C (r_c - r_t), rho' = C (rho-dot - omega_{O/N} x
    /// rho) with rho-dot = (v_c - v_t) + z-hat x rho.
    pub fn relative_state(&self, chaser: &Vec6) -> Vec6 {
        let target = &self.target;
        let c = self.rotation();
        let rho = Vec3::new(chaser[0] - target[0], chaser[1] - target[1], chaser[2] - target[2]);
        let drho = Vec3::new(chaser[3] - target[3], chaser[4] - target[4], chaser[5] - target[5]);
        let rho_dot_n = drho + Z.cross(&rho);
        let rho_p = rho_dot_n - self.omega.cross(&rho);
        let p = c * rho;
        let pv = c * rho_p;
        Vec6::new(p.x, p.y, p.z, pv.x, pv.y, pv.z)
    }

    /// Inverse of [`Cr3bpLvlh::relative_state`]: the chaser's rotating-frame state from q.
    pub fn chaser_state(&self, q: &Vec6) -> Vec6 {
        let target = &self.target;
        let ct = self.rotation().transpose();
        let rho = ct * Vec3::new(q[0], q[1], q[2]);
        let rho_p = ct * Vec3::new(q[3], q[4], q[5]);
        // rho-dot = rho' + omega x rho, and v_c - v_t = rho-dot - z x rho.
        let dv = rho_p + (self.omega - Z).cross(&rho);
        Vec6::new(
            target[0] + rho.x,
            target[1] + rho.y,
            target[2] + rho.z,
            target[3] + dv.x,
            target[4] + dv.y,
            target[5] + dv.z,
        )
    }

    /// The linear map T from a rotating-frame state deviation dx to q (exact, since
    /// [`Cr3bpLvlh::relative_state`] is linear in the chaser state): T = [[C, 0],
    /// [C [(z-hat - omega) x], C]].
    pub fn rotating_to_lvlh(&self) -> Mat6 {
        let c = self.rotation();
        let mut t = Mat6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&c);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&c);
        t.fixed_view_mut::<3, 3>(3, 0).copy_from(&(c * skew(&(Z - self.omega))));
        t
    }

    /// The inverse map T^-1 (q to dx): [[C^T, 0], [[(omega - z-hat) x] C^T, C^T]].
    pub fn lvlh_to_rotating(&self) -> Mat6 {
        let ct = self.rotation().transpose();
        let mut t = Mat6::zeros();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&ct);
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&ct);
        t.fixed_view_mut::<3, 3>(3, 0).copy_from(&(skew(&(self.omega - Z)) * ct));
        t
    }
}
