//! Floquet modes about a periodic CR3BP chief (B&S Eq. 35-46), numerically: the fundamental
//! solutions psi_i(tau) = P(tau) eta_i(tau) in the rotating frame.
//!
//! From the monodromy M (one period of the chief's STM):
//! - the trivial pair: v1 = +f(x0) / |f(x0)| by default (the flow direction; B&S Table 4's
//!   sign), `v1_sign = -1` for Table 2's; the generalised eigenvector v2 solves
//!   (M - I) v2 = T v1 with v2 orthogonal to the null vector (truncated SVD). **Printed Eq. 35 reads
//!   (M - I) v2 = v1**; with the Jordan block [[1, 1], [0, 1]] of Eq. 36 that gives
//!   Lambda v2 = v1 / T and eta_2 = v1 tau / T + v2, contradicting Eq. 41b (eta_2 = v1 tau + v2).
//!   Scaling v2 by T makes Eq. 36-41 consistent: Lambda v2 = v1, M v2 = v2 + T v1
//!   (checked by the tests: psi_2(T) = M psi_2(0)).
//! - the other multipliers from the real Schur form, each eigenvector by complex inverse
//!   iteration, unit norm with its largest-modulus entry real and positive, the +i omega member
//!   of each unit-circle pair; frequencies omega = arg(lambda) / T (REPRO.md);
//! - modes ordered trivial, drift, center pairs (decreasing omega), then each saddle pair as
//!   stable, unstable; the real basis [V] of Eq. 43 / 46:
//!   [v1, v2, 2 vR_1, -2 vI_1, ...] for center pairs and [..., v_s, v_u] for a saddle pair.
//!   **Printed Eq. 45f reads eta_6 = v5 exp(lambda_6 tau)**; v6 is meant (Eq. 46 has v6).
//! - Lambda = V L V^-1 with L = [[0, 1], [0, 0]] on (v1, v2), [[0, -omega], [omega, 0]] on
//!   (2 vR, -2 vI), diag(ln lambda_s / T, ln lambda_u / T) on a saddle pair (Eq. 37 in the real
//!   basis), so eta(tau) = V exp(L tau) is Eq. 41 / 45 and
//!   P(tau') = Phi(tau', 0) V exp(-L tau') V^-1 (Eq. 5) for tau' = tau mod T in [0, T).
//!
//! psi(tau) = P(tau mod T) eta(tau): one period of the STM serves any number of orbits.

use crate::astro::integrate::Options;
use crate::astro::linalg::{self, CVec6};
use crate::astro::modes::{FundamentalSolutions, ModeKind};
use crate::astro::monodromy::logm::LyapunovFloquet;
use crate::astro::monodromy::spectrum::{classify, eigenvalues, eigenvector};
use crate::astro::monodromy::{monodromy, PeriodicChief};
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::Complex;

/// Settings of the Floquet modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetOptions {
    /// Sign of v1 relative to the state rate f(x0): +1 (default, B&S Table 4) or -1 (Table 2).
    pub v1_sign: f64,
    /// Integration settings of the one-period STM (default rtol = atol = 1e-12).
    pub integration: Options,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        FloquetOptions { v1_sign: 1.0, integration: Options::default() }
    }
}

/// A 2x2 block of the real modal form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Block {
    /// Trivial and drift modes (v1, v2).
    Drift,
    /// A center pair with frequency omega (rad/TU).
    Center(f64),
    /// A saddle pair: (ln lambda_s / T, ln lambda_u / T).
    Saddle(f64, f64),
}

impl Block {
    /// exp(L s) on this block.
    fn exp(&self, s: f64) -> nalgebra::Matrix2<f64> {
        match *self {
            Block::Drift => nalgebra::Matrix2::new(1.0, s, 0.0, 1.0),
            Block::Center(w) => {
                let (sn, cs) = (w * s).sin_cos();
                nalgebra::Matrix2::new(cs, -sn, sn, cs)
            }
            Block::Saddle(a, b) => nalgebra::Matrix2::new((a * s).exp(), 0.0, 0.0, (b * s).exp()),
        }
    }
    /// The generator L on this block.
    fn generator(&self) -> nalgebra::Matrix2<f64> {
        match *self {
            Block::Drift => nalgebra::Matrix2::new(0.0, 1.0, 0.0, 0.0),
            Block::Center(w) => nalgebra::Matrix2::new(0.0, -w, w, 0.0),
            Block::Saddle(a, b) => nalgebra::Matrix2::new(a, 0.0, 0.0, b),
        }
    }
}

/// The Floquet modes of a periodic chief with one trivial (Jordan) pair.
#[derive(Debug, Clone)]
pub struct FloquetModes {
    /// Lambda and P(t).
    pub floquet: LyapunovFloquet,
    /// The real modal basis [V] (Eq. 43 / 46): column i is eta_i(0) = psi_i(0).
    pub basis: Mat6,
    /// [V]^-1 (Eq. 42: c = V^-1 dx0).
    pub basis_inverse: Mat6,
    /// The three 2x2 blocks in mode order.
    pub blocks: [Block; 3],
    /// Kind of each mode.
    pub kinds: [ModeKind; 6],
    /// Multipliers in mode order (the computed pair near 1 first).
    pub multipliers: [Complex<f64>; 6],
    /// Complex eigenvectors of the non-trivial modes in mode order (for a center pair the
    /// +i omega member twice).
    pub eigenvectors: [CVec6; 4],
    /// |(M - I) v2 - T v1| (consistency of the generalised eigenvector).
    pub v2_residual: f64,
}

fn c(x: f64) -> Complex<f64> {
    Complex::new(x, 0.0)
}

impl FloquetModes {
    /// Decompose the chief's monodromy (see the module doc), its multipliers classified by
    /// [`classify`]. Errors (for now) when the monodromy has more than two unit multipliers (a
    /// Keplerian chief: use [`LyapunovFloquet::from_log`]), a flip pair on the negative real
    /// axis or a complex-unstable quartet.
    pub fn new<C: PeriodicChief + ?Sized>(chief: &C, opts: &FloquetOptions) -> Result<Self> {
        if opts.v1_sign != 1.0 && opts.v1_sign != -1.0 {
            return Err(Error::invalid("v1 sign", format!("{} must be +1 or -1", opts.v1_sign)));
        }
        let mono = monodromy(chief, &opts.integration)?;
        let m = mono.matrix;
        let period = mono.period;
        let ev = eigenvalues(&m)?;
        let spectrum = classify(&ev);
        let refuse = |reason: String| Error::Singular { what: "Floquet modes", reason };
        if !spectrum.unit.is_empty() {
            return Err(refuse(format!(
                "the monodromy has more than two unit multipliers ({} within 1e-3 of +1 besides \
                 the trivial pair; a Keplerian chief?): use LyapunovFloquet::from_log for \
                 Lambda and P(t)",
                spectrum.unit.len()
            )));
        }
        if let Some((l, _)) = spectrum.flips.first() {
            return Err(refuse(format!(
                "multiplier {l:.6} on the negative real axis (a flip pair, period-doubling): \
                 no real Lambda; Floquet modes of such orbits are not supported yet"
            )));
        }
        if let Some(z) = spectrum.quartets.first() {
            return Err(refuse(format!(
                "complex-unstable multiplier {z:.6} (a quartet off the unit circle): Floquet \
                 modes of such orbits are not supported yet"
            )));
        }
        if !spectrum.unpaired.is_empty() {
            return Err(refuse(format!("could not pair the multipliers {ev:?}")));
        }
        let trivial = [spectrum.trivial[0], spectrum.trivial[1]];
        let centers = &spectrum.centers;

        // Trivial pair: v1 along the flow, v2 from the bordered system (B&S Eq. 35, with T).
        let f = chief.rate0();
        let v1 = f * (opts.v1_sign / f.norm());
        // (M - I) has rank 5 (one Jordan block): v2 = (M - I)^+ T v1 by the SVD with the
        // smallest singular value dropped, which makes v2 orthogonal to the numerical null
        // vector (~ v1). (A bordered system [[M - I, v1], [v1^T, 0]] is singular here: the left
        // null vector of M - I is orthogonal to v1 for a defective eigenvalue.)
        let svd = (m - Mat6::identity()).svd(true, true);
        let (u_mat, vt) = match (svd.u, svd.v_t) {
            (Some(u), Some(vt)) => (u, vt),
            _ => {
                return Err(Error::Singular {
                    what: "generalised eigenvector",
                    reason: "SVD of M - I failed".into(),
                })
            }
        };
        let sv = svd.singular_values;
        let kmin = sv.imin();
        let mut v2 = Vec6::zeros();
        for k in 0..6 {
            if k != kmin {
                let coef = u_mat.column(k).dot(&(v1 * period)) / sv[k];
                v2 += vt.row(k).transpose() * coef;
            }
        }
        let v2_residual = ((m - Mat6::identity()) * v2 - v1 * period).norm();

        let mut basis = Mat6::zeros();
        basis.set_column(0, &v1);
        basis.set_column(1, &v2);
        let mut kinds = [
            ModeKind::Periodic,
            ModeKind::Drift,
            ModeKind::Center,
            ModeKind::Center,
            ModeKind::Center,
            ModeKind::Center,
        ];
        let mut blocks = [Block::Drift; 3];
        let mut multipliers = [trivial[0], trivial[1], c(0.0), c(0.0), c(0.0), c(0.0)];
        let mut vecs = [CVec6::zeros(); 4];
        let mut col = 2;
        for z in centers {
            let v = eigenvector(&m, *z)?;
            let (vr, vi) = (v.map(|x| x.re), v.map(|x| x.im));
            basis.set_column(col, &(vr * 2.0));
            basis.set_column(col + 1, &(vi * -2.0));
            blocks[col / 2] = Block::Center(z.arg() / period);
            multipliers[col] = *z;
            multipliers[col + 1] = z.conj();
            vecs[col - 2] = v;
            vecs[col - 1] = v;
            col += 2;
        }
        for &(ls, lu) in &spectrum.saddles {
            for (k, l) in [ls, lu].into_iter().enumerate() {
                let v = eigenvector(&m, c(l))?;
                basis.set_column(col + k, &v.map(|x| x.re));
                multipliers[col + k] = c(l);
                vecs[col + k - 2] = v;
            }
            kinds[col] = ModeKind::Stable;
            kinds[col + 1] = ModeKind::Unstable;
            blocks[col / 2] = Block::Saddle(ls.ln() / period, lu.ln() / period);
            col += 2;
        }
        let basis_inverse = linalg::inverse(&basis, "Floquet modal basis [V] (Eq. 43)")?;
        let mut l = Mat6::zeros();
        for (b, blk) in blocks.iter().enumerate() {
            l.fixed_view_mut::<2, 2>(2 * b, 2 * b).copy_from(&blk.generator());
        }
        let lambda = basis * l * basis_inverse;
        Ok(FloquetModes {
            floquet: LyapunovFloquet::with_lambda(mono, lambda),
            basis,
            basis_inverse,
            blocks,
            kinds,
            multipliers,
            eigenvectors: vecs,
            v2_residual,
        })
    }

    /// exp(L s): the modal evolution in the real basis, eta(s) = V exp(L s).
    pub fn modal_exp(&self, s: f64) -> Mat6 {
        let mut e = Mat6::zeros();
        for (b, blk) in self.blocks.iter().enumerate() {
            e.fixed_view_mut::<2, 2>(2 * b, 2 * b).copy_from(&blk.exp(s));
        }
        e
    }

    /// eta_i(tau) of Eq. 41 / 45, as columns.
    pub fn eta(&self, tau: f64) -> Mat6 {
        self.basis * self.modal_exp(tau)
    }

    /// P(t) = Phi(t0 + tau', t0) V exp(-L tau') V^-1 with tau' = (t - t0) mod T (Eq. 5).
    pub fn p(&self, t: f64) -> Result<Mat6> {
        let tau = self.floquet.reduce(t);
        Ok(self.floquet.stm(tau)? * self.basis * self.modal_exp(-tau) * self.basis_inverse)
    }

    /// The LTI plant Lambda (Eq. 37).
    pub fn lambda(&self) -> Mat6 {
        self.floquet.lambda
    }

    /// The monodromy matrix.
    pub fn monodromy(&self) -> Mat6 {
        self.floquet.monodromy.matrix
    }
}

impl FundamentalSolutions for FloquetModes {
    /// psi(t) = P(t) eta(t - t0) (Eq. 40b).
    fn psi(&self, t: f64) -> Result<Mat6> {
        let t0 = self.floquet.monodromy.t0;
        Ok(self.p(t)? * self.eta(t - t0))
    }
    fn epoch(&self) -> f64 {
        self.floquet.monodromy.t0
    }
    fn period(&self) -> f64 {
        self.floquet.monodromy.period
    }
    fn kinds(&self) -> [ModeKind; 6] {
        self.kinds
    }
    fn names(&self) -> [&'static str; 6] {
        let tail: [&'static str; 4] = match self.blocks {
            [_, Block::Center(_), Block::Center(_)] => {
                ["center 1 (cos)", "center 1 (sin)", "center 2 (cos)", "center 2 (sin)"]
            }
            [_, Block::Center(_), Block::Saddle(..)] => {
                ["center 1 (cos)", "center 1 (sin)", "stable", "unstable"]
            }
            _ => ["stable 1", "unstable 1", "stable 2", "unstable 2"],
        };
        ["trivial (periodic)", "drift", tail[0], tail[1], tail[2], tail[3]]
    }
    fn frame(&self) -> &'static str {
        "rotating"
    }
    /// Center frequencies omega = arg(lambda) / T in mode order (rad/TU).
    fn frequencies(&self) -> Vec<f64> {
        self.blocks
            .iter()
            .filter_map(|b| if let Block::Center(w) = b { Some(*w) } else { None })
            .collect()
    }
    /// The monodromy multipliers in mode order.
    fn eigenvalues(&self) -> Vec<(f64, f64)> {
        self.multipliers.iter().map(|z| (z.re, z.im)).collect()
    }
    /// At the epoch c = V^-1 x (Eq. 42); at other times Psi(t) c = x is solved.
    fn constants(&self, x: &Vec6, t: f64) -> Result<Vec6> {
        if t == self.epoch() {
            return Ok(self.basis_inverse * x);
        }
        crate::astro::modes::psi_solve(&self.psi(t)?, x, t)
    }
}
