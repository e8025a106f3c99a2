//! Initial guesses of the families: Richardson's third-order halo and the linearised planar
//! Lyapunov orbit about a collinear point.

use crate::astro::dynamics::cr3bp::Cr3bp;
use crate::astro::{Error, Result, Vec6};

/// Distance gamma of collinear point L`l` (1 or 2) from P2.
pub(super) fn gamma(model: &Cr3bp, l: usize) -> Result<f64> {
    let x = model.collinear_point(l)?.x;
    Ok((x - (1.0 - model.mu)).abs())
}

/// Richardson's (1980) third-order halo about L1 or L2 at tau1 = 0 (the z-extreme crossing):
/// the state (x, 0, z, 0, ydot, 0) and the period (TU) for the out-of-plane amplitude `az`
/// (LU). Richardson's frame is centred at the libration point, unit gamma, axes parallel to
/// the rotating frame's; class I (`north`) has z > 0 here. Coefficients as in Richardson,
/// "Analytic construction of periodic orbits about the collinear points", Celestial Mechanics
/// 22 (1980), with c_n of Eq. (8) there.
pub(super) fn richardson_halo(
    model: &Cr3bp,
    l: usize,
    az: f64,
    north: bool,
) -> Result<(Vec6, f64)> {
    let mu = model.mu;
    let g = gamma(model, l)?;
    let cn = |n: i32| -> f64 {
        let sgn = if n % 2 == 0 { 1.0 } else { -1.0 };
        match l {
            1 => (mu + sgn * (1.0 - mu) * g.powi(n + 1) / (1.0 - g).powi(n + 1)) / g.powi(3),
            _ => (sgn * mu + sgn * (1.0 - mu) * g.powi(n + 1) / (1.0 + g).powi(n + 1)) / g.powi(3),
        }
    };
    let (c2, c3, c4) = (cn(2), cn(3), cn(4));
    let lam = (0.5 * (2.0 - c2 + (9.0 * c2 * c2 - 8.0 * c2).sqrt())).sqrt();
    let k = (lam * lam + 1.0 + 2.0 * c2) / (2.0 * lam);
    let delta = lam * lam - c2;
    let d1 = 3.0 * lam * lam / k * (k * (6.0 * lam * lam - 1.0) - 2.0 * lam);
    let d2 = 8.0 * lam * lam / k * (k * (11.0 * lam * lam - 1.0) - 2.0 * lam);
    let a21 = 3.0 * c3 * (k * k - 2.0) / (4.0 * (1.0 + 2.0 * c2));
    let a22 = 3.0 * c3 / (4.0 * (1.0 + 2.0 * c2));
    let a23 =
        -3.0 * c3 * lam / (4.0 * k * d1) * (3.0 * k.powi(3) * lam - 6.0 * k * (k - lam) + 4.0);
    let a24 = -3.0 * c3 * lam / (4.0 * k * d1) * (2.0 + 3.0 * k * lam);
    let b21 = -3.0 * c3 * lam / (2.0 * d1) * (3.0 * k * lam - 4.0);
    let b22 = 3.0 * c3 * lam / d1;
    let d21 = -c3 / (2.0 * lam * lam);
    let w9 = 9.0 * lam * lam;
    let a31 = -9.0 * lam / (4.0 * d2) * (4.0 * c3 * (k * a23 - b21) + k * c4 * (4.0 + k * k))
        + (w9 + 1.0 - c2) / (2.0 * d2)
            * (3.0 * c3 * (2.0 * a23 - k * b21) + c4 * (2.0 + 3.0 * k * k));
    let a32 = -9.0 * lam / (4.0 * d2) * (4.0 * c3 * (k * a24 - b22) + k * c4)
        - 3.0 / (2.0 * d2) * (w9 + 1.0 - c2) * (c3 * (k * b22 + d21 - 2.0 * a24) - c4);
    let b31 = 3.0 / (8.0 * d2)
        * (8.0 * lam * (3.0 * c3 * (k * b21 - 2.0 * a23) - c4 * (2.0 + 3.0 * k * k))
            + (w9 + 1.0 + 2.0 * c2) * (4.0 * c3 * (k * a23 - b21) + k * c4 * (4.0 + k * k)));
    let b32 = 1.0 / d2
        * (9.0 * lam * (c3 * (k * b22 + d21 - 2.0 * a24) - c4)
            + 3.0 / 8.0 * (w9 + 1.0 + 2.0 * c2) * (4.0 * c3 * (k * a24 - b22) + k * c4));
    let d31 = 3.0 / (64.0 * lam * lam) * (4.0 * c3 * a24 + c4);
    let d32 = 3.0 / (64.0 * lam * lam) * (4.0 * c3 * (a23 - d21) + c4 * (4.0 + k * k));
    let den = 2.0 * lam * (lam * (1.0 + k * k) - 2.0 * k);
    let s1 = (1.5 * c3 * (2.0 * a21 * (k * k - 2.0) - a23 * (k * k + 2.0) - 2.0 * k * b21)
        - 0.375 * c4 * (3.0 * k.powi(4) - 8.0 * k * k + 8.0))
        / den;
    let s2 =
        (1.5 * c3 * (2.0 * a22 * (k * k - 2.0) + a24 * (k * k + 2.0) + 2.0 * k * b22 + 5.0 * d21)
            + 0.375 * c4 * (12.0 - k * k))
            / den;
    let l1 = -1.5 * c3 * (2.0 * a21 + a23 + 5.0 * d21) - 0.375 * c4 * (12.0 - k * k)
        + 2.0 * lam * lam * s1;
    let l2 = 1.5 * c3 * (a24 - 2.0 * a22) + 1.125 * c4 + 2.0 * lam * lam * s2;
    let azn = az / g;
    let ax2 = -(l2 * azn * azn + delta) / l1;
    if ax2.is_nan() || ax2 <= 0.0 {
        return Err(Error::invalid("Richardson halo", format!("no halo with Az = {az} LU")));
    }
    let axn = ax2.sqrt();
    let nu = 1.0 + s1 * ax2 + s2 * azn * azn;
    let dm = if north { 1.0 } else { -1.0 };
    // tau1 = 0: sin terms vanish.
    let x = a21 * ax2 + a22 * azn * azn - axn
        + (a23 * ax2 - a24 * azn * azn)
        + (a31 * ax2 * axn - a32 * axn * azn * azn);
    let z =
        dm * azn + dm * d21 * axn * azn * (1.0 - 3.0) + dm * (d32 * azn * ax2 - d31 * azn.powi(3));
    let ydot = lam
        * nu
        * (k * axn
            + 2.0 * (b21 * ax2 - b22 * azn * azn)
            + 3.0 * (b31 * ax2 * axn - b32 * axn * azn * azn));
    let xl = model.collinear_point(l)?.x;
    let state = Vec6::new(xl + g * x, 0.0, g * z, 0.0, g * ydot, 0.0);
    Ok((state, 2.0 * std::f64::consts::PI / (lam * nu)))
}

/// Linearised planar Lyapunov orbit about L`l` with x-amplitude `ax` (LU): the state at the
/// crossing nearer P2 and the period 2 pi / lambda.
pub(super) fn linear_lyapunov(model: &Cr3bp, l: usize, ax: f64) -> Result<(Vec6, f64)> {
    let g = gamma(model, l)?;
    let mu = model.mu;
    let c2 = match l {
        1 => (mu + (1.0 - mu) * g.powi(3) / (1.0 - g).powi(3)) / g.powi(3),
        _ => (mu + (1.0 - mu) * g.powi(3) / (1.0 + g).powi(3)) / g.powi(3),
    };
    let lam = (0.5 * (2.0 - c2 + (9.0 * c2 * c2 - 8.0 * c2).sqrt())).sqrt();
    let k = (lam * lam + 1.0 + 2.0 * c2) / (2.0 * lam);
    let xl = model.collinear_point(l)?.x;
    let sgn = if l == 1 { 1.0 } else { -1.0 };
    Ok((
        Vec6::new(xl + sgn * ax, 0.0, 0.0, 0.0, -sgn * k * ax * lam, 0.0),
        2.0 * std::f64::consts::PI / lam,
    ))
}
