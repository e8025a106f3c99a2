//! The geometric element set (h, eps, theta) with rates and the non-singular set (h, alpha,
//! beta) with rates, and the polar maps between them (E&B Eq. 32-40, 44-45, 50-51).

use crate::astro::{Error, Result, Vec3, Vec6};

/// E&B Eq. 32-33: the geometric elements (h, eps, theta) and their rates. Nondimensional: h,
/// eps in LU, theta in rad, rates per TU.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementSet {
    /// Distance from the center plane along n-hat.
    pub h: f64,
    /// Size of the relative ellipse through the chaser's projection on the center plane.
    pub eps: f64,
    /// Phase on that ellipse from r_r, rad.
    pub theta: f64,
    /// dh/dt.
    pub hdot: f64,
    /// d eps/dt.
    pub epsdot: f64,
    /// d theta/dt, rad per TU.
    pub thetadot: f64,
}

/// E&B Eq. 35-40: the non-singular quantities z = (h, alpha, beta) and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Nonsingular {
    /// Distance from the center plane along n-hat.
    pub h: f64,
    /// alpha = eps cos theta (Eq. 36).
    pub alpha: f64,
    /// beta = eps sin theta (Eq. 37).
    pub beta: f64,
    /// dh/dt.
    pub hdot: f64,
    /// Eq. 39.
    pub alphadot: f64,
    /// Eq. 40.
    pub betadot: f64,
}

impl Nonsingular {
    /// (h, alpha, beta, hdot, alphadot, betadot).
    pub fn to_vector(&self) -> Vec6 {
        Vec6::new(self.h, self.alpha, self.beta, self.hdot, self.alphadot, self.betadot)
    }
    /// From (h, alpha, beta, hdot, alphadot, betadot).
    pub fn from_vector(w: &Vec6) -> Self {
        Nonsingular { h: w[0], alpha: w[1], beta: w[2], hdot: w[3], alphadot: w[4], betadot: w[5] }
    }
    /// eps = sqrt(alpha^2 + beta^2) (Eq. 44).
    pub fn eps(&self) -> f64 {
        self.alpha.hypot(self.beta)
    }
    /// Whether eps is zero to round-off of z, where theta is undefined.
    pub fn is_singular(&self) -> bool {
        let scale = Vec3::new(self.h, self.alpha, self.beta).norm();
        let eps = self.eps();
        eps.is_nan() || eps <= 1e-14 * scale
    }
    /// E&B Eq. 44, 45, 50, 51: the geometric elements. `Error::Singular` at eps = 0 (the chaser
    /// on the n-hat axis, theta undefined): use the non-singular set there.
    pub fn to_elements(&self) -> Result<ElementSet> {
        if self.is_singular() {
            return Err(Error::Singular {
                what: "geometric element set",
                reason: format!(
                    "eps = {:e} (h = {:e}): theta is undefined at eps = 0; use the non-singular \
                     elements (h, alpha, beta) and their rates instead",
                    self.eps(),
                    self.h
                ),
            });
        }
        let eps = self.eps();
        let (a, b, ad, bd) = (self.alpha, self.beta, self.alphadot, self.betadot);
        Ok(ElementSet {
            h: self.h,
            eps,
            theta: b.atan2(a),
            hdot: self.hdot,
            epsdot: (a * ad + b * bd) / eps,
            thetadot: (a * bd - b * ad) / (eps * eps),
        })
    }
}

impl ElementSet {
    /// (h, eps, theta, hdot, epsdot, thetadot).
    pub fn to_vector(&self) -> Vec6 {
        Vec6::new(self.h, self.eps, self.theta, self.hdot, self.epsdot, self.thetadot)
    }
    /// From (h, eps, theta, hdot, epsdot, thetadot).
    pub fn from_vector(e: &Vec6) -> Self {
        ElementSet { h: e[0], eps: e[1], theta: e[2], hdot: e[3], epsdot: e[4], thetadot: e[5] }
    }
    /// E&B Eq. 36-37 and 39-40 (Eq. 39 with theta-dot): the non-singular quantities.
    pub fn to_nonsingular(&self) -> Nonsingular {
        let (s, c) = self.theta.sin_cos();
        Nonsingular {
            h: self.h,
            alpha: self.eps * c,
            beta: self.eps * s,
            hdot: self.hdot,
            alphadot: self.epsdot * c - self.eps * self.thetadot * s,
            betadot: self.epsdot * s + self.eps * self.thetadot * c,
        }
    }
    /// The elements in km, rad, m/s and rad/s with length unit `lu` (km) and time unit `tu`
    /// (s).
    pub fn describe(&self, lu: f64, tu: f64) -> String {
        let mps = lu / tu * 1000.0;
        format!(
            "ElementSet(h = {:.6} km, eps = {:.6} km, theta = {:.6} rad, hdot = {:.6e} m/s, \
             epsdot = {:.6e} m/s, thetadot = {:.6e} rad/s)",
            self.h * lu,
            self.eps * lu,
            self.theta,
            self.hdot * mps,
            self.epsdot * mps,
            self.thetadot / tu
        )
    }
}

impl Nonsingular {
    /// The quantities in km, m/s with length unit `lu` (km) and time unit `tu` (s).
    pub fn describe(&self, lu: f64, tu: f64) -> String {
        let mps = lu / tu * 1000.0;
        format!(
            "Nonsingular(h = {:.6} km, alpha = {:.6} km, beta = {:.6} km, hdot = {:.6e} m/s, \
             alphadot = {:.6e} m/s, betadot = {:.6e} m/s)",
            self.h * lu,
            self.alpha * lu,
            self.beta * lu,
            self.hdot * mps,
            self.alphadot * mps,
            self.betadot * mps
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polar_maps_invert() {
        let el =
            ElementSet { h: 0.1, eps: 2.0, theta: -2.5, hdot: 0.3, epsdot: -0.2, thetadot: 0.7 };
        let back = el.to_nonsingular().to_elements().unwrap();
        assert!((back.to_vector() - el.to_vector()).norm() < 1e-14);
        let zero = Nonsingular { h: 1.0, ..Default::default() };
        let err = zero.to_elements().unwrap_err().to_string();
        assert!(err.contains("non-singular"), "{err}");
    }
}
