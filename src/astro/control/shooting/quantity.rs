//! The element quantities of a shooting problem (free variables and constraints), their
//! values and gradients in the non-singular elements (E&B Eq. 44-45, 50-51), and the polar map
//! of a geometric departure (Eq. 36-40).

use crate::astro::elements::geometric::{ElementSet, Nonsingular};
use crate::astro::{Error, Mat6, Result, Vec6};
use std::f64::consts::PI;

/// An element quantity that can be a free variable or a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// h (LU).
    H,
    /// eps (LU).
    Eps,
    /// theta (rad).
    Theta,
    /// alpha = eps cos theta (LU).
    Alpha,
    /// beta = eps sin theta (LU).
    Beta,
    /// h-dot.
    HDot,
    /// eps-dot.
    EpsDot,
    /// theta-dot (rad / TU).
    ThetaDot,
    /// alpha-dot.
    AlphaDot,
    /// beta-dot.
    BetaDot,
}

impl Quantity {
    /// All quantities with their script names.
    pub const ALL: [(Quantity, &'static str); 10] = [
        (Quantity::H, "h"),
        (Quantity::Eps, "eps"),
        (Quantity::Theta, "theta"),
        (Quantity::Alpha, "alpha"),
        (Quantity::Beta, "beta"),
        (Quantity::HDot, "hdot"),
        (Quantity::EpsDot, "epsdot"),
        (Quantity::ThetaDot, "thetadot"),
        (Quantity::AlphaDot, "alphadot"),
        (Quantity::BetaDot, "betadot"),
    ];

    /// Parse a name ("h", "eps", "theta", "alpha", "beta", and each with "dot").
    pub fn parse(name: &str) -> Result<Self> {
        Self::ALL.iter().find(|(_, n)| *n == name).map(|(q, _)| *q).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|(_, n)| *n).collect();
            Error::invalid("element quantity", format!("\"{name}\": known {}", names.join(", ")))
        })
    }

    /// The script name.
    pub fn name(self) -> &'static str {
        Self::ALL.iter().find(|(q, _)| *q == self).map_or("?", |(_, n)| n)
    }

    /// Whether this is an element rate.
    pub fn is_rate(self) -> bool {
        matches!(
            self,
            Quantity::HDot
                | Quantity::EpsDot
                | Quantity::ThetaDot
                | Quantity::AlphaDot
                | Quantity::BetaDot
        )
    }

    /// Whether this is an angle (differences wrapped to (-pi, pi]).
    pub fn is_angle(self) -> bool {
        self == Quantity::Theta
    }

    /// The value at the non-singular elements `w` = (h, alpha, beta, rates).
    pub fn value(self, w: &Nonsingular) -> Result<f64> {
        Ok(match self {
            Quantity::H => w.h,
            Quantity::Alpha => w.alpha,
            Quantity::Beta => w.beta,
            Quantity::HDot => w.hdot,
            Quantity::AlphaDot => w.alphadot,
            Quantity::BetaDot => w.betadot,
            _ => {
                let e = w.to_elements()?;
                match self {
                    Quantity::Eps => e.eps,
                    Quantity::Theta => e.theta,
                    Quantity::EpsDot => e.epsdot,
                    _ => e.thetadot,
                }
            }
        })
    }

    /// The gradient with respect to w = (h, alpha, beta, h-dot, alpha-dot, beta-dot), from
    /// E&B Eq. 44-45 and 50-51.
    pub fn gradient(self, w: &Nonsingular) -> Result<Vec6> {
        let mut g = Vec6::zeros();
        let (a, b, ad, bd) = (w.alpha, w.beta, w.alphadot, w.betadot);
        match self {
            Quantity::H => g[0] = 1.0,
            Quantity::Alpha => g[1] = 1.0,
            Quantity::Beta => g[2] = 1.0,
            Quantity::HDot => g[3] = 1.0,
            Quantity::AlphaDot => g[4] = 1.0,
            Quantity::BetaDot => g[5] = 1.0,
            _ => {
                let e = w.to_elements()?;
                let (eps, e2) = (e.eps, e.eps * e.eps);
                match self {
                    Quantity::Eps => {
                        g[1] = a / eps;
                        g[2] = b / eps;
                    }
                    Quantity::Theta => {
                        g[1] = -b / e2;
                        g[2] = a / e2;
                    }
                    Quantity::EpsDot => {
                        g[1] = ad / eps - e.epsdot * a / e2;
                        g[2] = bd / eps - e.epsdot * b / e2;
                        g[4] = a / eps;
                        g[5] = b / eps;
                    }
                    _ => {
                        g[1] = bd / e2 - 2.0 * e.thetadot * a / e2;
                        g[2] = -ad / e2 - 2.0 * e.thetadot * b / e2;
                        g[4] = -b / e2;
                        g[5] = a / e2;
                    }
                }
            }
        }
        Ok(g)
    }
}

/// Which parametrisation of the departure the free rates belong to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Param {
    /// (h, eps, theta, h-dot, eps-dot, theta-dot).
    Geometric,
    /// (h, alpha, beta, h-dot, alpha-dot, beta-dot).
    Nonsingular,
}

/// The index of a free rate in its parametrisation.
pub(super) fn rate_index(q: Quantity, p: Param) -> Option<usize> {
    match (q, p) {
        (Quantity::HDot, _) => Some(3),
        (Quantity::EpsDot, Param::Geometric) | (Quantity::AlphaDot, Param::Nonsingular) => Some(4),
        (Quantity::ThetaDot, Param::Geometric) | (Quantity::BetaDot, Param::Nonsingular) => Some(5),
        _ => None,
    }
}

/// The polar map p = (h, eps, theta, rates) -> w = (h, alpha, beta, rates) (E&B Eq. 36-40)
/// and its Jacobian dw/dp.
pub(super) fn polar_to_nonsingular(p: &Vec6) -> (Vec6, Mat6) {
    let (eps, th, epsd, thd) = (p[1], p[2], p[4], p[5]);
    let (s, c) = th.sin_cos();
    let w = ElementSet::from_vector(p).to_nonsingular().to_vector();
    let mut j = Mat6::zeros();
    j[(0, 0)] = 1.0;
    j[(3, 3)] = 1.0;
    // alpha = eps c, beta = eps s.
    j[(1, 1)] = c;
    j[(1, 2)] = -eps * s;
    j[(2, 1)] = s;
    j[(2, 2)] = eps * c;
    // alpha-dot = epsd c - eps thd s, beta-dot = epsd s + eps thd c.
    j[(4, 1)] = -thd * s;
    j[(4, 2)] = -epsd * s - eps * thd * c;
    j[(4, 4)] = c;
    j[(4, 5)] = -eps * s;
    j[(5, 1)] = thd * c;
    j[(5, 2)] = epsd * c - eps * thd * s;
    j[(5, 4)] = s;
    j[(5, 5)] = eps * c;
    (w, j)
}

/// An angle difference wrapped to (-pi, pi].
pub(super) fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y == -PI {
        PI
    } else {
        y
    }
}
