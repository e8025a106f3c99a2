//! The circular restricted three-body problem in the rotating frame (Elliott & Bosanac,
//! "Dynamics in a three-body environment", Eq. 1-6).
//!
//! Nondimensional units: length = distance between the primaries (LU), time = 1 / mean motion
//! (TU), mass = total mass. P1 (mass 1 - mu) sits at (-mu, 0, 0) and P2 (mass mu) at
//! (1 - mu, 0, 0); the frame rotates with omega_{R/N} = z-hat (E&B Eq. 5).
//!
//! Erratum of the OCR text: below Eq. 5 it prints r_1 = mu x-hat; with x-hat pointing from the
//! barycenter to P2 the barycenter condition requires r_1 = -mu x-hat (used here).

use crate::astro::constants::{cr3bp_system, Cr3bpSystem, CR3BP_SYSTEMS, DAY};
use crate::astro::dynamics::Dynamics;
use crate::astro::error::require_finite;
use crate::astro::integrate::second_order_jacobian_times;
use crate::astro::{Error, Mat3, Mat6, Result, Vec3, Vec6};

/// The CR3BP equations of motion in the rotating frame for mass ratio `mu` = m2 / (m1 + m2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cr3bp {
    /// Mass ratio m2 / (m1 + m2), 0 < mu <= 0.5 (E&B Eq. 4).
    pub mu: f64,
}

/// Validate a mass ratio: finite and 0 < mu <= 0.5.
fn check_mu(mu: f64) -> Result<f64> {
    require_finite("mass ratio mu", mu)?;
    if mu > 0.0 && mu <= 0.5 {
        Ok(mu)
    } else {
        Err(Error::invalid("mass ratio mu", format!("mu = {mu} must satisfy 0 < mu <= 0.5")))
    }
}

impl Cr3bp {
    /// A CR3BP with mass ratio `mu` (E&B Eq. 4); `Error::InvalidInput` unless 0 < mu <= 0.5.
    pub fn new(mu: f64) -> Result<Self> {
        Ok(Cr3bp { mu: check_mu(mu)? })
    }

    /// Position of P1 (mass 1 - mu) in the rotating frame: (-mu, 0, 0).
    pub fn primary1(&self) -> Vec3 {
        Vec3::new(-self.mu, 0.0, 0.0)
    }

    /// Position of P2 (mass mu) in the rotating frame: (1 - mu, 0, 0).
    pub fn primary2(&self) -> Vec3 {
        Vec3::new(1.0 - self.mu, 0.0, 0.0)
    }

    /// E&B Eq. 1: gravitational (inertial) acceleration of a particle at rotating-frame position
    /// `r` relative to the barycenter, -(1-mu) r_13 / r_13^3 - mu r_23 / r_23^3, in rotating
    /// components.
    pub fn gravity(&self, r: &Vec3) -> Vec3 {
        let mu = self.mu;
        let d1 = r - self.primary1();
        let d2 = r - self.primary2();
        let n1 = d1.norm();
        let n2 = d2.norm();
        -(1.0 - mu) * d1 / (n1 * n1 * n1) - mu * d2 / (n2 * n2 * n2)
    }

    /// Gravity gradient d(gravity)/dr at `r` (symmetric): the Hessian of the pseudo-potential
    /// without the centrifugal part diag(1, 1, 0).
    pub fn gravity_gradient(&self, r: &Vec3) -> Mat3 {
        let mu = self.mu;
        let mut g = Mat3::zeros();
        for (m, d) in [(1.0 - mu, r - self.primary1()), (mu, r - self.primary2())] {
            let n2 = d.norm_squared();
            let n = n2.sqrt();
            let n3 = n2 * n;
            let n5 = n3 * n2;
            g += m * (3.0 * d * d.transpose() / n5 - Mat3::identity() / n3);
        }
        g
    }

    /// Pseudo-potential U = (x^2 + y^2) / 2 + (1 - mu) / r_13 + mu / r_23 (the convention
    /// without the constant mu (1 - mu) / 2).
    pub fn pseudo_potential(&self, r: &Vec3) -> f64 {
        let mu = self.mu;
        0.5 * (r.x * r.x + r.y * r.y)
            + (1.0 - mu) / (r - self.primary1()).norm()
            + mu / (r - self.primary2()).norm()
    }

    /// Gradient of the pseudo-potential: (x, y, 0) + gravity(r). Zero at the libration points.
    pub fn pseudo_potential_gradient(&self, r: &Vec3) -> Vec3 {
        Vec3::new(r.x, r.y, 0.0) + self.gravity(r)
    }

    /// Hessian U_rr of the pseudo-potential: diag(1, 1, 0) + gravity gradient.
    pub fn pseudo_potential_hessian(&self, r: &Vec3) -> Mat3 {
        let mut h = self.gravity_gradient(r);
        h[(0, 0)] += 1.0;
        h[(1, 1)] += 1.0;
        h
    }

    /// Jacobi constant C = 2 U - |v|^2 (with [`Cr3bp::pseudo_potential`]'s U).
    pub fn jacobi(&self, x: &Vec6) -> f64 {
        let r = x.fixed_rows::<3>(0).into_owned();
        let v = x.fixed_rows::<3>(3);
        2.0 * self.pseudo_potential(&r) - v.norm_squared()
    }

    /// The five libration points L1..L5 in the rotating frame: L1 between the primaries, L2
    /// beyond P2, L3 beyond P1, L4 (y > 0) and L5 (y < 0) at the triangle vertices. Collinear
    /// points by [`Cr3bp::collinear_point`] (|dgamma| < 1e-15).
    pub fn libration_points(&self) -> Result<[Vec3; 5]> {
        let s = 0.5 * 3f64.sqrt();
        Ok([
            self.collinear_point(1)?,
            self.collinear_point(2)?,
            self.collinear_point(3)?,
            Vec3::new(0.5 - self.mu, s, 0.0),
            Vec3::new(0.5 - self.mu, -s, 0.0),
        ])
    }

    /// Libration point `k` = 1..=5 (see [`Cr3bp::libration_points`]).
    pub fn libration_point(&self, k: usize) -> Result<Vec3> {
        match k {
            1..=3 => self.collinear_point(k),
            4 | 5 => Ok(self.libration_points()?[k - 1]),
            _ => Err(Error::invalid("libration point", format!("L{k}: must be 1..=5"))),
        }
    }

    /// Collinear libration point L`k` (k = 1, 2, 3): safeguarded Newton (bisection fallback
    /// inside a sign-change bracket) on the quintic in gamma, the distance to the nearer
    /// primary (Szebehely's form):
    /// L1: g^5 - (3-mu) g^4 + (3-2mu) g^3 - mu g^2 + 2mu g - mu = 0, x = 1 - mu - g;
    /// L2: g^5 + (3-mu) g^4 + (3-2mu) g^3 - mu g^2 - 2mu g - mu = 0, x = 1 - mu + g;
    /// L3: g^5 + (2+mu) g^4 + (1+2mu) g^3 - (1-mu) g^2 - 2(1-mu) g - (1-mu) = 0, x = -mu - g.
    pub fn collinear_point(&self, k: usize) -> Result<Vec3> {
        let mu = self.mu;
        // Coefficients of g^5 .. g^0, the bracket [lo, hi] with p(lo) < 0 < p(hi), a guess.
        let (c, lo, hi, guess): ([f64; 6], f64, f64, f64) = match k {
            1 => (
                [1.0, -(3.0 - mu), 3.0 - 2.0 * mu, -mu, 2.0 * mu, -mu],
                0.0,
                1.0,
                (mu / 3.0).cbrt().min(0.5),
            ),
            2 => {
                ([1.0, 3.0 - mu, 3.0 - 2.0 * mu, -mu, -2.0 * mu, -mu], 0.0, 2.0, (mu / 3.0).cbrt())
            }
            3 => (
                [1.0, 2.0 + mu, 1.0 + 2.0 * mu, -(1.0 - mu), -2.0 * (1.0 - mu), -(1.0 - mu)],
                0.0,
                2.0,
                1.0 - 7.0 * mu / 12.0,
            ),
            _ => {
                return Err(Error::invalid(
                    "collinear libration point",
                    format!("L{k}: must be 1, 2 or 3"),
                ))
            }
        };
        let poly = |g: f64| -> (f64, f64) {
            let mut p = 0.0;
            let mut dp = 0.0;
            for &ci in &c {
                dp = dp * g + p;
                p = p * g + ci;
            }
            (p, dp)
        };
        let (mut lo, mut hi) = (lo, hi);
        let mut g = guess;
        let mut step = f64::INFINITY;
        const MAX_ITER: usize = 200;
        for _ in 0..MAX_ITER {
            let (p, dp) = poly(g);
            if p == 0.0 {
                step = 0.0;
                break;
            }
            if p < 0.0 {
                lo = g;
            } else {
                hi = g;
            }
            let newton = g - p / dp;
            let next =
                if dp != 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            step = (next - g).abs();
            g = next;
            if step < 1e-15 || hi - lo < 1e-15 {
                break;
            }
        }
        if step >= 1e-15 && hi - lo >= 1e-15 {
            return Err(Error::NoConvergence {
                what: "collinear libration point Newton",
                iterations: MAX_ITER,
                residual: step,
            });
        }
        let x = match k {
            1 => 1.0 - mu - g,
            2 => 1.0 - mu + g,
            _ => -mu - g,
        };
        Ok(Vec3::new(x, 0.0, 0.0))
    }
}

impl Dynamics for Cr3bp {
    /// E&B Eq. 6 in components: r'' = grad U - 2 z-hat x r', i.e.
    /// x'' = 2 y' + U_x, y'' = -2 x' + U_y, z'' = U_z. Autonomous (t unused).
    fn derivative(&self, _t: f64, x: &Vec6) -> Vec6 {
        let r = Vec3::new(x[0], x[1], x[2]);
        let g = self.pseudo_potential_gradient(&r);
        Vec6::new(x[3], x[4], x[5], 2.0 * x[4] + g.x, -2.0 * x[3] + g.y, g.z)
    }

    /// Variational matrix A = [[0, I], [U_rr, 2 Omega]] with Omega = [[0, 1, 0], [-1, 0, 0],
    /// [0, 0, 0]] (the linearisation of E&B Eq. 6).
    fn jacobian(&self, _t: f64, x: &Vec6) -> Mat6 {
        let r = Vec3::new(x[0], x[1], x[2]);
        let mut a = Mat6::zeros();
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&Mat3::identity());
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.pseudo_potential_hessian(&r));
        a[(3, 4)] = 2.0;
        a[(4, 3)] = -2.0;
        a
    }

    /// A Phi without the products by A's zero blocks, bit for bit (`tests`): the 42-state
    /// right-hand side is ~2x cheaper.
    fn jacobian_times(&self, _t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        let h = self.pseudo_potential_hessian(&Vec3::new(x[0], x[1], x[2]));
        let coriolis = Mat3::new(0.0, 2.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        second_order_jacobian_times(&h, Some(&coriolis), phi)
    }
}

/// A CR3BP with its units: the dynamics plus the length unit (km) and time unit (s) that
/// convert nondimensional states to km, s and km/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cr3bpModel {
    /// The system (name, mu, lu km, tu s, primaries and their radii); "custom" for
    /// [`Cr3bpModel::custom`].
    pub system: Cr3bpSystem,
    /// The equations of motion.
    pub dynamics: Cr3bp,
}

impl Cr3bpModel {
    /// A model from a system record, validating 0 < mu <= 0.5, lu > 0, tu > 0, radii >= 0 (all
    /// finite) and r1 + r2 < lu.
    pub fn from_system(system: Cr3bpSystem) -> Result<Self> {
        let dynamics = Cr3bp::new(system.mu)?;
        for (name, v) in [("length unit lu (km)", system.lu), ("time unit tu (s)", system.tu)] {
            require_finite(name, v)?;
            if v <= 0.0 {
                return Err(Error::invalid(name, format!("{v} must be > 0")));
            }
        }
        for (name, r) in
            [("radius of P1 (km)", system.radii[0]), ("radius of P2 (km)", system.radii[1])]
        {
            require_finite(name, r)?;
            if r < 0.0 {
                return Err(Error::invalid(name, format!("{r} must be >= 0")));
            }
        }
        if system.radii[0] + system.radii[1] >= system.lu {
            return Err(Error::invalid(
                "primary radii",
                format!(
                    "r1 + r2 = {} km must be less than the distance between the primaries, lu = {} km",
                    system.radii[0] + system.radii[1],
                    system.lu
                ),
            ));
        }
        Ok(Cr3bpModel { system, dynamics })
    }

    /// A custom system from mu, length unit `lu` (km) and time unit `tu` (s), validated as in
    /// [`Cr3bpModel::from_system`]. The primaries' radii are unknown (0): orbits are not
    /// checked against their surfaces; see [`Cr3bpModel::custom_with_radii`].
    pub fn custom(mu: f64, lu: f64, tu: f64) -> Result<Self> {
        Self::custom_with_radii(mu, lu, tu, [0.0, 0.0])
    }

    /// A custom system with the radii of P1 and P2 (km, >= 0, 0 = unknown) for collision
    /// checks; the two bodies must not overlap (r1 + r2 < lu).
    pub fn custom_with_radii(mu: f64, lu: f64, tu: f64, radii: [f64; 2]) -> Result<Self> {
        Self::from_system(Cr3bpSystem {
            name: "custom",
            mu,
            lu,
            tu,
            primaries: ["P1", "P2"],
            radii,
        })
    }

    /// A named system (case-insensitive, e.g. "earth-moon"); the error lists the known names.
    pub fn by_name(name: &str) -> Result<Self> {
        match cr3bp_system(name) {
            Some(s) => Self::from_system(s),
            None => {
                let known: Vec<&str> = CR3BP_SYSTEMS.iter().map(|s| s.name).collect();
                Err(Error::invalid(
                    "CR3BP system",
                    format!("unknown system \"{name}\"; known systems: {}", known.join(", ")),
                ))
            }
        }
    }

    /// Mass ratio.
    pub fn mu(&self) -> f64 {
        self.system.mu
    }
    /// Length unit, km.
    pub fn lu(&self) -> f64 {
        self.system.lu
    }
    /// Time unit, s.
    pub fn tu(&self) -> f64 {
        self.system.tu
    }
    /// Velocity unit LU/TU in km/s.
    pub fn vu(&self) -> f64 {
        self.system.lu / self.system.tu
    }
    /// Kilometres to LU.
    pub fn km_to_lu(&self, km: f64) -> f64 {
        km / self.system.lu
    }
    /// LU to kilometres.
    pub fn lu_to_km(&self, lu: f64) -> f64 {
        lu * self.system.lu
    }
    /// Seconds to TU.
    pub fn s_to_tu(&self, s: f64) -> f64 {
        s / self.system.tu
    }
    /// TU to seconds.
    pub fn tu_to_s(&self, tu: f64) -> f64 {
        tu * self.system.tu
    }
    /// Days (86400 s) to TU.
    pub fn days_to_tu(&self, days: f64) -> f64 {
        days * DAY / self.system.tu
    }
    /// TU to days (86400 s).
    pub fn tu_to_days(&self, tu: f64) -> f64 {
        tu * self.system.tu / DAY
    }
    /// km/s to LU/TU.
    pub fn kms_to_vu(&self, kms: f64) -> f64 {
        kms / self.vu()
    }
    /// LU/TU to km/s.
    pub fn vu_to_kms(&self, v: f64) -> f64 {
        v * self.vu()
    }
    /// Nondimensional state (LU, LU/TU) to dimensional (km, km/s).
    pub fn state_to_km(&self, x: &Vec6) -> Vec6 {
        let (l, v) = (self.lu(), self.vu());
        Vec6::new(x[0] * l, x[1] * l, x[2] * l, x[3] * v, x[4] * v, x[5] * v)
    }
    /// Dimensional state (km, km/s) to nondimensional (LU, LU/TU).
    pub fn state_from_km(&self, x: &Vec6) -> Vec6 {
        let (l, v) = (self.lu(), self.vu());
        Vec6::new(x[0] / l, x[1] / l, x[2] / l, x[3] / v, x[4] / v, x[5] / v)
    }
}

impl Dynamics for Cr3bpModel {
    /// Same as [`Cr3bp`]'s (E&B Eq. 6), nondimensional.
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6 {
        self.dynamics.derivative(t, x)
    }
    /// Same as [`Cr3bp`]'s variational matrix.
    fn jacobian(&self, t: f64, x: &Vec6) -> Mat6 {
        self.dynamics.jacobian(t, x)
    }
    fn jacobian_times(&self, t: f64, x: &Vec6, phi: &Mat6) -> Mat6 {
        self.dynamics.jacobian_times(t, x, phi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_structured_variational_product_has_the_bits_of_the_full_one() {
        let model = Cr3bp::new(0.01215058560962404).unwrap();
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 3.0
        };
        for _ in 0..200 {
            let x = Vec6::from_fn(|_, _| next());
            let mut phi = Mat6::from_fn(|_, _| next() * 10f64.powf(next()));
            // Exact zeros of both signs, as planar orbits' decoupled blocks have them.
            for (k, v) in phi.iter_mut().enumerate() {
                match (k * 7 + (next() * 10.0) as usize) % 5 {
                    0 => *v = 0.0,
                    1 => *v = -0.0,
                    _ => {}
                }
            }
            let full = model.jacobian(0.0, &x) * phi;
            let fast = model.jacobian_times(0.0, &x, &phi);
            for (a, b) in full.iter().zip(fast.iter()) {
                assert_eq!(a.to_bits(), b.to_bits(), "{full} vs {fast}");
            }
        }
    }
}
