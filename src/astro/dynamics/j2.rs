//! Two-body gravity plus the J2 zonal harmonic (B&S Eq. 64-66).

use crate::astro::constants::{Body, EARTH};
use crate::astro::dynamics::twobody::{
    self, gravity_derivative, gravity_jacobian, gravity_jacobian_times,
};
use crate::astro::dynamics::{Dynamics, GravityModel};
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

/// Two-body + J2 gravity of an oblate body with polar axis `pole` (unit vector, inertial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct J2Gravity {
    /// Gravitational parameter mu, km^3/s^2.
    pub mu: f64,
    /// Equatorial radius R, km.
    pub radius: f64,
    /// Unnormalised J2 (dimensionless).
    pub j2: f64,
    /// Polar-axis unit vector K_hat in inertial components.
    pub pole: Vec3,
}

impl J2Gravity {
    /// J2 model of a body with its pole along the inertial z axis.
    pub fn of_body(body: &Body) -> Self {
        J2Gravity { mu: body.mu, radius: body.radius, j2: body.j2, pole: Vec3::z() }
    }

    /// Earth (mu, R, J2 of [`EARTH`]), pole along inertial z.
    pub fn earth() -> Self {
        Self::of_body(&EARTH)
    }

    /// Validating constructor: finite positive mu and radius, finite j2, non-zero pole
    /// (normalised here).
    pub fn new(mu: f64, radius: f64, j2: f64, pole: Vec3) -> Result<Self> {
        crate::astro::error::require_finite("gravitational parameter", mu)?;
        crate::astro::error::require_finite("body radius", radius)?;
        crate::astro::error::require_finite("J2", j2)?;
        if mu <= 0.0 || radius <= 0.0 {
            return Err(Error::invalid(
                "gravity model",
                format!("mu = {mu} and radius = {radius} must be positive"),
            ));
        }
        let n = pole.norm();
        if !n.is_finite() || n == 0.0 {
            return Err(Error::invalid(
                "pole",
                format!("pole {pole:?} must be a non-zero finite vector"),
            ));
        }
        Ok(J2Gravity { mu, radius, j2, pole: pole / n })
    }

    /// B&S Eq. 64, J2 term only:
    /// a_J2 = -3 mu J2 R^2 / (2 r^4) [(1 - 5 (r_hat.K)^2) r_hat + 2 (r_hat.K) K].
    pub fn j2_acceleration(&self, r: &Vec3) -> Vec3 {
        let rn = r.norm();
        let u = r / rn;
        let s = u.dot(&self.pole);
        let k = 1.5 * self.mu * self.j2 * self.radius * self.radius / (rn * rn * rn * rn);
        (u * (1.0 - 5.0 * s * s) + self.pole * (2.0 * s)) * (-k)
    }

    /// B&S Eq. 65, J2 term only (verified against finite differences of Eq. 64):
    /// d a_J2 / dr = -3 mu J2 R^2 / (2 r^5) [(1 - 5 s^2) I + 2 K K^T + 5 (7 s^2 - 1) r_hat r_hat^T
    /// - 10 s (K r_hat^T + r_hat K^T)], s = K.r_hat.
    ///
    /// The printed Eq. 65 carries only this J2 part under the label of the full gradient; the
    /// full gradient ([`GravityModel::gradient`]) adds the two-body term -mu/r^3 (I - 3 r_hat r_hat^T).
    pub fn j2_gradient(&self, r: &Vec3) -> Mat3 {
        let rn = r.norm();
        let u = r / rn;
        let kk = self.pole;
        let s = u.dot(&kk);
        let c = -1.5 * self.mu * self.j2 * self.radius * self.radius / rn.powi(5);
        let m = Mat3::identity() * (1.0 - 5.0 * s * s)
            + kk * kk.transpose() * 2.0
            + u * u.transpose() * (5.0 * (7.0 * s * s - 1.0))
            - (kk * u.transpose() + u * kk.transpose()) * (10.0 * s);
        m * c
    }
}

impl Default for J2Gravity {
    fn default() -> Self {
        Self::earth()
    }
}

impl GravityModel for J2Gravity {
    fn mu(&self) -> f64 {
        self.mu
    }
    /// B&S Eq. 64: a = -mu r / r^3 - 3 mu J2 R^2 / (2 r^4) [(1 - 5 s^2) r_hat + 2 s K], s = r_hat.K.
    fn acceleration(&self, r: &Vec3) -> Vec3 {
        twobody::acceleration(self.mu, r) + self.j2_acceleration(r)
    }
    /// B&S Eq. 65 plus the two-body gradient (see [`J2Gravity::j2_gradient`]).
    fn gradient(&self, r: &Vec3) -> Mat3 {
        twobody::gravity_gradient(self.mu, r) + self.j2_gradient(r)
    }
    /// B&S Eq. 66 (lost in the OCR text; derived): the acceleration depends on r only, so along
    /// the motion its time derivative is the chain rule j = (d a / d r) v, with the full gradient
    /// (two-body + J2). Verified against finite differences of Eq. 64 along v.
    fn jerk(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        self.gradient(r) * v
    }
}

impl Dynamics for J2Gravity {
    /// x' = (v, a(r)) with a from B&S Eq. 64.
    fn derivative(&self, _t: f64, x: &Vec6) -> Vec6 {
        gravity_derivative(self, x)
    }
    /// [[0, I], [G(r), 0]] with G the full gradient (B&S Eq. 65 + two-body).
    fn jacobian(&self, _t: f64, x: &Vec6) -> Mat6 {
        gravity_jacobian(self, x)
    }
    fn jacobian_times(&self, _t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        gravity_jacobian_times(self, x, phi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::dynamics::twobody::TwoBody;

    #[test]
    fn the_structured_variational_products_have_the_bits_of_the_full_ones() {
        let j2 = J2Gravity::new(398600.4418, 6378.137, 1.08262668e-3, Vec3::new(0.1, -0.2, 1.0))
            .unwrap();
        let tb = TwoBody::new(398600.4418);
        let mut seed = 99u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..200 {
            let x = Vec6::from_fn(|i, _| if i < 3 { 2e4 * next() } else { 10.0 * next() });
            let mut phi = Mat6::from_fn(|_, _| next() * 10f64.powf(6.0 * next()));
            // Exact zeros of both signs, as planar orbits' decoupled blocks have them.
            for (k, v) in phi.iter_mut().enumerate() {
                match (k * 7 + (next() * 10.0) as usize) % 5 {
                    0 => *v = 0.0,
                    1 => *v = -0.0,
                    _ => {}
                }
            }
            for (full, fast) in [
                (j2.jacobian(0.0, &x) * phi, j2.jacobian_times(0.0, &x, &phi)),
                (tb.jacobian(0.0, &x) * phi, tb.jacobian_times(0.0, &x, &phi)),
            ] {
                for (a, b) in full.iter().zip(fast.iter()) {
                    assert_eq!(a.to_bits(), b.to_bits(), "{full} vs {fast}");
                }
            }
        }
    }
}
