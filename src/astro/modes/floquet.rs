//! Real Floquet modes about a periodic CR3BP chief (B&S Eq. 35-46), numerically, for every
//! configuration of the multipliers: center pairs, positive saddles, negative-real (flip)
//! saddles (the NRHO), complex quartets, and pairs at or near +1 / -1.
//!
//! # The real Floquet form
//! From the monodromy M, a real basis V (columns: the trivial pair, then one block per
//! multiplier pair), a block-diagonal real generator L and a diagonal sign matrix K (+1, or -1
//! on the modes of a negative-real pair) with
//!
//! ```text
//! M V = V K exp(L T).                                                    (F1)
//! ```
//!
//! The modes psi(t) = Phi(t, t0) V are evaluated from one period of the STM as
//!
//! ```text
//! psi(t0 + k T + r) = Phi(t0 + r, t0) V K^k exp(L k T),  0 <= r < T,   (F2)
//! ```
//!
//! and psi = P(t) eta(t - t0) with eta(tau) = V exp(L tau) (B&S Eq. 41 / 45) and
//! P(t) = Phi(t0 + r, t0) V K^k exp(-L r) V^-1 (Eq. 5), so P(t + T) = P(t) V K V^-1 and
//! P(t + 2T) = P(t): P is T-periodic when K = I (every case B&S treat: their Eq. 7,
//! exp(Lambda T) = M, unchanged) and 2T-periodic when a negative-real pair is present.
//! **Departure from B&S:** a flip pair lambda_s, lambda_u < 0 (two distinct 1x1 Jordan blocks
//! of negative eigenvalues) has no real logarithm (Culver 1966), so Eq. 7 has no real Lambda;
//! Floquet's theorem then gives a real Lambda with a 2T-periodic P, the sign K living in P and
//! eta keeping B&S's shape (eta = v e^{tau ln|lambda| / T}).
//!
//! Blocks (columns; L on the block; K):
//! - trivial pair: v1 = +-f(x0) / |f(x0)|, v2 with (M - I) v2 = T v1, v1 . v2 = 0 (**printed
//!   Eq. 35 reads (M - I) v2 = v1**; with the Jordan block of Eq. 36 that contradicts Eq. 41b,
//!   scaling v2 by T makes Eq. 36-41 consistent); [[0, 1], [0, 0]]; +1;
//! - center e^{+-i theta}: 2 vR, -2 vI (the +i member); [[0, -w], [w, 0]], w = theta / T; +1;
//! - saddle lambda_s, lambda_u > 0: v_s, v_u; diag(ln lambda_s, ln lambda_u) / T; +1;
//! - flip saddle lambda_s, lambda_u < 0: v_s, v_u; diag(ln |lambda_s|, ln |lambda_u|) / T; -1;
//! - quartet rho^-1 e^{i theta}, rho e^{i theta}: 2 vR, -2 vI of each; [[s, -w], [w, s]] with
//!   s = -+ ln(rho) / T; +1;
//! - a pair within sigma of -1: an orthonormal basis of its invariant plane (the
//!   Omega-complement of every other block, [`crate::astro::monodromy::symplectic`]);
//!   ln(-C) / T with C = M on the plane; -1;
//! - a pair within sigma of +1: merged with the trivial pair into one 4D block (v1, v2, w3,
//!   w4), w the Omega-complement; ln(B) / T with the trivial rows forced to [[0, 1], [0, 0]];
//!   +1. At a fold of the family (a Jacobi extremum: Omega(v1, v2) = 0, a 4x4 Jordan chain) no
//!   invariant complement exists: w is completed orthogonally inside the invariant 4D space and
//!   L couples it into the drift (exact, not block diagonal);
//! - a resonant cluster (two pairs within sigma of each other): one 4D block on
//!   span(v1, v2)^Omega; ln(s B) / T with s = -1 on the negative side of the circle; s.
//!
//! Inside the bands ([`crate::astro::monodromy::spectrum`], sigma = 1e-2) the eigenvectors
//! merge and a construction from them loses accuracy like e_M / s^2 at a separation s; the
//! invariant subspaces are null spaces, as well conditioned as the other blocks, and the
//! 2x2 log / exp ([`log_2x2`], [`exp_2x2`]) stay finite where the eigenvalues meet.
//!
//! v2 solves the bordered system [[M - I, l], [v1^T, 0]] [v2; mu] = [T v1; 0] with the left
//! eigenvector l = Omega v1 (l^T M = l^T for a symplectic M): regular for the trivial Jordan
//! pair, even at a fold, so it goes through the checked solve; a second pair at +1 makes it
//! singular by design and a rank-revealing QR returns one of its (all valid) solutions. This
//! replaces a truncated SVD of M - I, which nalgebra 0.35 computes inaccurately on some DROs
//! (dimforge/nalgebra#1172): the former v2 missed (M - I) v2 = T v1 by 2.8e-5 on the 7.81 d
//! Earth-Moon DRO.
//!
//! Every block B&S treat is built as before (same eigenvectors, unit norm with the largest
//! entry real and positive, order, multipliers and frequencies), so their cases give the same
//! modes. Mode order: trivial, drift, (near +1), centers by decreasing w, blocks near -1 or
//! resonant, saddles and flips by decreasing |lambda_u|, the quartet. **Printed Eq. 45f reads
//! eta_6 = v5 exp(lambda_6 tau)**; v6 is meant (Eq. 46 has v6).

use crate::astro::integrate::Options;
use crate::astro::linalg::{self, range_basis, rank_gap, solve_rank_revealing};
use crate::astro::modes::{psi_solve, FundamentalSolutions, ModeKind};
use crate::astro::monodromy::logm::{exp_2x2, log_2x2, matrix_log};
use crate::astro::monodromy::spectrum::{
    classify, eigenvalues, eigenvector, multipliers_of, stability_indices, Configuration, Pair,
    SIGMA,
};
use crate::astro::monodromy::symplectic::{cr3bp_form, omega_complement, symplectic_defect};
use crate::astro::monodromy::{monodromy, Monodromy, PeriodicChief};
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::{Complex, DMatrix, DVector, Matrix2, SMatrix, SVector};

/// Settings of the modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetOptions {
    /// Sign of v1 relative to the state rate f(x0): +1 (default, B&S Table 4) or -1 (Table 2).
    pub v1_sign: f64,
    /// Integration settings of the one-period STM (default rtol = atol = 1e-12).
    pub integration: Options,
    /// Multiplier separation below which eigenvector blocks merge ([`classify`], default
    /// [`SIGMA`]).
    pub sigma: f64,
    /// The symplectic form the STM preserves (default: the CR3BP rotating frame).
    pub omega: Mat6,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        FloquetOptions {
            v1_sign: 1.0,
            integration: Options::default(),
            sigma: SIGMA,
            omega: cr3bp_form(),
        }
    }
}

/// Largest accepted |M^T Omega M - Omega| / max(1, |M|^2). Earth-Moon monodromies at 1e-12
/// give 1e-14 to 1e-11 (NOTES.md); a wrong form gives O(1).
pub const MAX_SYMPLECTIC_DEFECT: f64 = 1e-8;

/// Largest accepted construction residual max |M V - V K exp(L T)| / max |M V|. It includes
/// the trivial pair's |M v1 - v1|, i.e. the accuracy of the integrated monodromy itself (3e-10
/// on the 9:2 NRHO at rtol 1e-12, NOTES.md); every other block adds ~1e-15. A value above this
/// means a broken construction, not a loose orbit.
pub const MAX_RESIDUAL: f64 = 1e-6;

/// A block of the real modal form: a set of consecutive modes with its generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Block {
    /// The trivial and drift modes (v1, v2): L = [[0, 1], [0, 0]].
    Drift,
    /// A center pair: rotation rate w = theta / T (rad per time unit).
    Center(f64),
    /// A saddle pair: (ln lambda_s / T, ln lambda_u / T), lambda > 0.
    Saddle(f64, f64),
    /// A flip saddle pair: (ln |lambda_s| / T, ln |lambda_u| / T), lambda < 0; K = -1.
    Flip(f64, f64),
    /// One half of a quartet: exponent s +- i w (s < 0 stable, s > 0 unstable).
    Spiral(f64, f64),
    /// A block near a bifurcation (or a resonance) built on its invariant subspace: `dim`
    /// modes with a general generator (stored in [`FloquetModes::generator`]); `flip` if
    /// K = -1 on it; `with_trivial` if it starts with the trivial pair.
    Invariant {
        /// Number of modes.
        dim: usize,
        /// K = -1 on the block.
        flip: bool,
        /// The block holds the trivial pair as its first two modes.
        with_trivial: bool,
    },
}

impl Block {
    /// Number of modes of the block.
    pub fn dim(&self) -> usize {
        match *self {
            Block::Invariant { dim, .. } => dim,
            _ => 2,
        }
    }
    /// Whether K = -1 on the block.
    pub fn flips(&self) -> bool {
        matches!(self, Block::Flip(..) | Block::Invariant { flip: true, .. })
    }
}

/// One mode's description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// What it does.
    pub kind: ModeKind,
    /// Whether it changes sign every period (K = -1: P is 2T-periodic on it).
    pub flip: bool,
    /// Name for scripts and plots.
    pub name: &'static str,
    /// The monodromy multiplier behind the mode (for a center or spiral pair the +i member
    /// for the cos mode and its conjugate for the sin mode; for an invariant block the
    /// multipliers of its stability indices).
    pub multiplier: Complex<f64>,
}

/// Real Floquet modes of a periodic chief with one trivial (Jordan) pair.
#[derive(Debug, Clone)]
pub struct FloquetModes {
    /// The chief and its STM over one period.
    pub monodromy: Monodromy,
    /// The multiplier configuration.
    pub configuration: Configuration,
    /// The stability indices behind it.
    pub stability: [Complex<f64>; 2],
    /// The real modal basis V: column i is psi_i(t0).
    pub basis: Mat6,
    /// V^-1 (c = V^-1 dx0, Eq. 42).
    pub basis_inverse: Mat6,
    /// The blocks in mode order.
    pub blocks: Vec<Block>,
    /// The block-diagonal real generator L (Lambda = V L V^-1).
    pub generator: Mat6,
    /// The signs K (diagonal).
    pub signs: Vec6,
    /// Each mode.
    pub modes: [Mode; 6],
    /// The multipliers in mode order (the modes' `multiplier`).
    pub multipliers: [Complex<f64>; 6],
    /// |(M - I) v2 - T v1| (consistency of the generalised eigenvector).
    pub v2_residual: f64,
    /// max |M V - V K exp(L T)| / max |M V| (F1): the construction's own error.
    pub residual: f64,
    /// The same per column, relative to that column of M V.
    pub column_residuals: Vec6,
    /// Symplectic defect of M under the form used.
    pub symplectic_defect: f64,
}

fn c(x: f64) -> Complex<f64> {
    Complex::new(x, 0.0)
}

/// A block being assembled: its columns, its generator, its modes.
struct Piece {
    block: Block,
    cols: Vec<Vec6>,
    gen: Option<DMatrix<f64>>,
    modes: Vec<Mode>,
    /// Sort key (see `order`).
    order: (u8, f64),
}

const CENTER_NAMES: [[&str; 2]; 2] =
    [["center 1 (cos)", "center 1 (sin)"], ["center 2 (cos)", "center 2 (sin)"]];
const SADDLE_NAMES: [[&str; 2]; 3] =
    [["stable", "unstable"], ["stable 1", "unstable 1"], ["stable 2", "unstable 2"]];
const FLIP_NAMES: [[&str; 2]; 3] = [
    ["stable (flip)", "unstable (flip)"],
    ["stable 1 (flip)", "unstable 1 (flip)"],
    ["stable 2 (flip)", "unstable 2 (flip)"],
];
const SPIRAL_NAMES: [[&str; 2]; 2] = [
    ["stable spiral (cos)", "stable spiral (sin)"],
    ["unstable spiral (cos)", "unstable spiral (sin)"],
];
const NEAR_PLUS: [&str; 4] = ["near +1 (a)", "near +1 (b)", "near +1 (c)", "near +1 (d)"];
const NEAR_MINUS: [&str; 4] =
    ["near -1 (a, flip)", "near -1 (b, flip)", "near -1 (c, flip)", "near -1 (d, flip)"];
const RESONANT: [&str; 4] = ["resonant (a)", "resonant (b)", "resonant (c)", "resonant (d)"];

/// The Schur eigenvalue nearest `target` not yet used (relmo's values, so B&S's cases
/// report the same multipliers and frequencies).
fn take_nearest(ev: &mut Vec<Complex<f64>>, target: Complex<f64>) -> Complex<f64> {
    let (i, _) = ev
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - target).norm().total_cmp(&(b.1 - target).norm()))
        .expect("six eigenvalues");
    ev.swap_remove(i)
}

/// v2 with (M - I) v2 = T v1 and v1 . v2 = 0 (see [`FloquetModes::new`]), and the residual
/// |(M - I) v2 - T v1|. `plus_one`: a second pair is within sigma of +1, where the bordered
/// system is singular by design (rank 6) and any of its solutions is valid.
fn generalised_eigenvector(
    m: &Mat6,
    v1: &Vec6,
    period: f64,
    omega: &Mat6,
    plus_one: bool,
) -> Result<(Vec6, f64)> {
    let l = omega * v1;
    let l = l / l.norm();
    let mut a = SMatrix::<f64, 7, 7>::zeros();
    a.fixed_view_mut::<6, 6>(0, 0).copy_from(&(m - Mat6::identity()));
    for i in 0..6 {
        a[(i, 6)] = l[i];
        a[(6, i)] = v1[i];
    }
    let mut rhs = SVector::<f64, 7>::zeros();
    rhs.fixed_rows_mut::<6>(0).copy_from(&(v1 * period));
    // One step of iterative refinement either way.
    let x = if plus_one {
        let ad = DMatrix::from_column_slice(7, 7, a.as_slice());
        let bd = DVector::from_column_slice(rhs.as_slice());
        let (mut x, _) = solve_rank_revealing(&ad, &bd, 1e-12);
        let r = &bd - &ad * &x;
        x += solve_rank_revealing(&ad, &r, 1e-12).0;
        SVector::<f64, 7>::from_column_slice(x.as_slice())
    } else {
        let what = "bordered system of the generalised eigenvector v2";
        let x = linalg::solve(&a, &rhs, what)?;
        x + linalg::solve(&a, &(rhs - a * x), what)?
    };
    let v2 = Vec6::from_fn(|i, _| x[i]);
    let residual = ((m - Mat6::identity()) * v2 - v1 * period).norm();
    Ok((v2, residual))
}

impl FloquetModes {
    /// Decompose the chief's monodromy (module doc). Errors if M does not preserve the
    /// symplectic form of the options (another coordinate system, or a loose integration),
    /// or if the construction's own residual exceeds [`MAX_RESIDUAL`].
    pub fn new<C: PeriodicChief + ?Sized>(chief: &C, opts: &FloquetOptions) -> Result<Self> {
        if opts.v1_sign != 1.0 && opts.v1_sign != -1.0 {
            return Err(Error::invalid("v1 sign", format!("{} must be +1 or -1", opts.v1_sign)));
        }
        if !(opts.sigma.is_finite() && opts.sigma > 0.0 && opts.sigma < 0.1) {
            return Err(Error::invalid(
                "multiplier separation sigma",
                format!("{} must be in (0, 0.1)", opts.sigma),
            ));
        }
        let mono = monodromy(chief, &opts.integration)?;
        let m = mono.matrix;
        let period = mono.period;
        let defect = symplectic_defect(&m, &opts.omega);
        if defect.is_nan() || defect > MAX_SYMPLECTIC_DEFECT {
            return Err(Error::Singular {
                what: "Floquet modes",
                reason: format!(
                    "the monodromy does not preserve the symplectic form (defect {defect:.1e}): \
                     a chief in other coordinates needs its own form (FloquetOptions::omega), \
                     a loose integration a tighter tolerance; a Keplerian chief can use \
                     LyapunovFloquet::from_log"
                ),
            });
        }
        let nu = stability_indices(&m);
        let configuration = classify(nu, opts.sigma);
        let mut ev: Vec<Complex<f64>> = eigenvalues(&m)?.to_vec();

        // Trivial pair (B&S Eq. 35 with the T): v1 along the flow, v2 from (M - I) v2 = T v1
        // with v2 orthogonal to v1 (relmo's normalisation), as the bordered system
        // [[M - I, l], [v1^T, 0]] [v2; mu] = [T v1; 0] with the left eigenvector l = Omega v1
        // (l^T M = l^T for a symplectic M): non-singular for the trivial Jordan pair (l is not
        // in the range of M - I, v1 not in its row space), even for a 4x4 chain at a fold of
        // the family. A second pair at +1 leaves it rank 6: the rank-revealing QR then returns
        // one of the solutions, all valid. One step of refinement.
        let f = chief.rate0();
        let v1 = f * (opts.v1_sign / f.norm());
        let plus_one = match configuration {
            Configuration::Pairs(p) => p.iter().any(|q| matches!(q, Pair::AtPlusOne { .. })),
            Configuration::Resonant { with_trivial, .. } => with_trivial,
            Configuration::Quartet { .. } => false,
        };
        let (v2, v2_residual) = generalised_eigenvector(&m, &v1, period, &opts.omega, plus_one)?;

        // Regular blocks from eigenvectors, degenerate ones collected for the complement.
        let mut pieces: Vec<Piece> = Vec::new();
        let mut plus_dim = 0usize; // modes merged with the trivial pair
        let mut minus_dim = 0usize; // modes in a K = -1 invariant block
        let mut resonant: Option<bool> = None;
        let center_piece = |z: Complex<f64>| -> Result<Piece> {
            let v = eigenvector(&m, z)?;
            let (vr, vi) = (v.map(|x| x.re), v.map(|x| x.im));
            Ok(Piece {
                block: Block::Center(z.arg() / period),
                cols: vec![vr * 2.0, vi * -2.0],
                gen: None,
                modes: [z, z.conj()]
                    .map(|mu| Mode {
                        kind: ModeKind::Center,
                        flip: false,
                        name: "",
                        multiplier: mu,
                    })
                    .to_vec(),
                order: (0, -z.arg()),
            })
        };
        let saddle_piece = |ls: f64, lu: f64| -> Result<Piece> {
            let flip = lu < 0.0;
            // The Schur value of lambda_s carries an error ~ eps |M| (2.7e-8 on an L2
            // Lyapunov orbit with |M| = 3e6) that inverse iteration cannot reach; the
            // symplectic reciprocal 1 / lambda_u is accurate to eps relative. relmo's value
            // first (the same modes wherever relmo's construction succeeds), then that.
            let (vs, ls) = match eigenvector(&m, c(ls)) {
                Ok(v) => (v, ls),
                Err(_) => (eigenvector(&m, c(1.0 / lu))?, 1.0 / lu),
            };
            let cols = vec![vs.map(|x| x.re), eigenvector(&m, c(lu))?.map(|x| x.re)];
            let (a, b) = (ls.abs().ln() / period, lu.abs().ln() / period);
            Ok(Piece {
                block: if flip { Block::Flip(a, b) } else { Block::Saddle(a, b) },
                cols,
                gen: None,
                modes: vec![
                    Mode { kind: ModeKind::Stable, flip, name: "", multiplier: c(ls) },
                    Mode { kind: ModeKind::Unstable, flip, name: "", multiplier: c(lu) },
                ],
                order: (2, -b),
            })
        };
        // Trivial multipliers: the two Schur values closest to 1 (relmo's report) unless
        // another pair shares +1.
        let trivial_mult = |ev: &mut Vec<Complex<f64>>| -> [Complex<f64>; 2] {
            ev.sort_by(|a, b| (a - 1.0).norm().total_cmp(&(b - 1.0).norm()));
            let t = [ev[0], ev[1]];
            ev.drain(0..2);
            t
        };
        let mut trivial = [c(1.0), c(1.0)];
        match configuration {
            Configuration::Pairs(pairs) => {
                if pairs.iter().all(|p| !matches!(p, Pair::AtPlusOne { .. })) {
                    trivial = trivial_mult(&mut ev);
                }
                for p in pairs {
                    match p {
                        Pair::Center { theta, .. } => {
                            let z = take_nearest(&mut ev, Complex::from_polar(1.0, theta));
                            let _ = take_nearest(&mut ev, z.conj());
                            let z = if z.im >= 0.0 { z } else { z.conj() };
                            pieces.push(center_piece(z)?);
                        }
                        Pair::Saddle { lambda, .. } | Pair::Flip { lambda, .. } => {
                            let lu = take_nearest(&mut ev, c(lambda)).re;
                            let ls = take_nearest(&mut ev, c(1.0 / lambda)).re;
                            pieces.push(saddle_piece(ls, lu)?);
                        }
                        Pair::AtPlusOne { .. } => plus_dim += 2,
                        Pair::AtMinusOne { .. } => minus_dim += 2,
                    }
                }
            }
            Configuration::Quartet { lambda, .. } => {
                trivial = trivial_mult(&mut ev);
                let lu = take_nearest(&mut ev, lambda);
                let _ = take_nearest(&mut ev, lambda.conj());
                let ls = take_nearest(&mut ev, lambda.conj().inv());
                let lu = if lu.im >= 0.0 { lu } else { lu.conj() };
                let ls = if ls.im >= 0.0 { ls } else { ls.conj() };
                for (k, z) in [ls, lu].into_iter().enumerate() {
                    let v = eigenvector(&m, z)?;
                    let (vr, vi) = (v.map(|x| x.re), v.map(|x| x.im));
                    let kind = if k == 0 { ModeKind::Stable } else { ModeKind::Unstable };
                    pieces.push(Piece {
                        block: Block::Spiral(z.norm().ln() / period, z.arg() / period),
                        cols: vec![vr * 2.0, vi * -2.0],
                        gen: None,
                        modes: [z, z.conj()]
                            .map(|mu| Mode { kind, flip: false, name: "", multiplier: mu })
                            .to_vec(),
                        order: (3, k as f64),
                    });
                }
            }
            Configuration::Resonant { flip, with_trivial, .. } => {
                resonant = Some(flip);
                if with_trivial {
                    plus_dim = 4;
                } else {
                    trivial = trivial_mult(&mut ev);
                }
            }
        }
        let degenerate_multipliers: Vec<Complex<f64>> = match configuration {
            Configuration::Pairs(p) => p
                .iter()
                .filter(|q| !q.is_regular())
                .flat_map(|q| multipliers_of(c(q.nu())))
                .collect(),
            Configuration::Resonant { nu: rn, .. } => {
                rn.iter().flat_map(|n| multipliers_of(*n)).collect()
            }
            _ => Vec::new(),
        };

        // Invariant subspaces of the degenerate clusters (module doc of `symplectic`).
        let mut known: Vec<Vec6> = vec![v1, v2];
        for p in &pieces {
            known.extend(p.cols.iter().copied());
        }
        let mut minus_cols: Vec<Vec6> = Vec::new();
        let mut plus_cols: Vec<Vec6> = Vec::new();
        let mut resonant_cols: Vec<Vec6> = Vec::new();
        if resonant.is_some() && plus_dim == 0 {
            resonant_cols = omega_complement(&known, &opts.omega);
        }
        if minus_dim > 0 && plus_dim > 0 {
            // One pair at -1, one at +1: the -1 plane is the range of (M - I)^4, which
            // annihilates the whole +1 cluster and maps the -1 pair to ~16.
            let q = m - Mat6::identity();
            let q4 = (q * q) * (q * q);
            let q4d = DMatrix::from_fn(6, 6, |i, j| q4[(i, j)]);
            minus_cols = range_basis(&q4d, 2)
                .iter()
                .map(|c| Vec6::from_column_slice(c.as_slice()))
                .collect();
            known.extend(minus_cols.iter().copied());
        } else if minus_dim > 0 {
            minus_cols = omega_complement(&known, &opts.omega);
        }
        if plus_dim > 0 {
            plus_cols = omega_complement(&known, &opts.omega);
            // At a fold of the family Omega(v1, v2) = 0 and the complement contains v1:
            // complete span(v1, v2) Euclidean-orthogonally inside the invariant subspace
            // span(other blocks)^Omega instead.
            let mut test = Mat6::zeros();
            test.set_column(0, &(v1 / v1.norm()));
            test.set_column(1, &(v2 / v2.norm()));
            for (i, w) in plus_cols.iter().enumerate() {
                test.set_column(2 + i, w);
            }
            let nt = 2 + plus_cols.len();
            let td = DMatrix::from_fn(6, nt, |i, j| test[(i, j)]);
            if rank_gap(&td) < 1e-6 {
                let others: Vec<Vec6> = known[2..].to_vec();
                let g = if others.is_empty() {
                    Mat6::identity()
                } else {
                    let cols = omega_complement(&others, &opts.omega);
                    let mut g = Mat6::zeros();
                    for (i, w) in cols.iter().enumerate() {
                        g.set_column(i, w);
                    }
                    g
                };
                let gd = 6 - others.len();
                // Project G onto the Euclidean complement of span(v1, v2) and keep the
                // dominant directions.
                let t2 = nalgebra::Matrix6x2::from_columns(&[v1, v2]);
                let qr = t2.qr();
                let qt = qr.q();
                let proj = Mat6::identity() - qt * qt.transpose();
                let pg = proj * g.columns(0, gd);
                let pgd = DMatrix::from_fn(6, gd, |i, j| pg[(i, j)]);
                plus_cols = range_basis(&pgd, gd - 2)
                    .iter()
                    .map(|c| Vec6::from_column_slice(c.as_slice()))
                    .collect();
            }
        }

        let multiplier_at = |ms: &[Complex<f64>], k: usize| -> Complex<f64> {
            ms.get(k).copied().unwrap_or(c(1.0))
        };
        if !minus_cols.is_empty() {
            let d = minus_cols.len();
            let ms: Vec<Complex<f64>> =
                degenerate_multipliers.iter().copied().filter(|z| z.re < 0.0).collect();
            pieces.push(Piece {
                block: Block::Invariant { dim: d, flip: true, with_trivial: false },
                cols: minus_cols,
                gen: None,
                modes: (0..d)
                    .map(|k| Mode {
                        kind: ModeKind::Degenerate,
                        flip: true,
                        name: NEAR_MINUS[k],
                        multiplier: multiplier_at(&ms, k),
                    })
                    .collect(),
                order: (1, 0.0),
            });
        }
        if !resonant_cols.is_empty() {
            let flip = resonant == Some(true);
            pieces.push(Piece {
                block: Block::Invariant { dim: 4, flip, with_trivial: false },
                cols: resonant_cols,
                gen: None,
                modes: (0..4)
                    .map(|k| Mode {
                        kind: ModeKind::Degenerate,
                        flip,
                        name: if flip { NEAR_MINUS[k] } else { RESONANT[k] },
                        multiplier: multiplier_at(&degenerate_multipliers, k),
                    })
                    .collect(),
                order: (1, 0.0),
            });
        }

        // Mode order: trivial (and what shares +1), centers by decreasing rate, blocks near
        // -1 or resonant, saddles and flips by decreasing growth, the quartet.
        pieces.sort_by(|a, b| a.order.0.cmp(&b.order.0).then(a.order.1.total_cmp(&b.order.1)));
        let mut basis = Mat6::zeros();
        basis.set_column(0, &v1);
        basis.set_column(1, &v2);
        let mut col = 2;
        for w in &plus_cols {
            basis.set_column(col, w);
            col += 1;
        }
        for p in &pieces {
            for v in &p.cols {
                basis.set_column(col, v);
                col += 1;
            }
        }
        if col != 6 {
            return Err(Error::Singular {
                what: "Floquet modes",
                reason: format!("the blocks have {col} columns, not 6 ({configuration:?})"),
            });
        }
        let basis_inverse = linalg::inverse(&basis, "Floquet modal basis [V] (Eq. 43)")?;
        // M in the modal basis: block diagonal up to rounding; the invariant blocks take
        // their generator from it.
        let bm = basis_inverse * m * basis;

        let mut blocks: Vec<Block> = Vec::new();
        let mut generator = Mat6::zeros();
        let mut signs = Vec6::from_element(1.0);
        let mut modes: Vec<Mode> = Vec::new();
        let head = 2 + plus_cols.len();
        if plus_cols.is_empty() {
            blocks.push(Block::Drift);
            generator[(0, 1)] = 1.0;
        } else {
            let mut b = bm.view((0, 0), (head, head)).into_owned();
            // The trivial pair is invariant exactly: (M - I) v2 = T v1, M v1 = v1.
            for i in 0..head {
                for j in 0..2 {
                    b[(i, j)] = 0.0;
                }
            }
            b[(0, 0)] = 1.0;
            b[(1, 1)] = 1.0;
            b[(0, 1)] = period;
            let mut big = Mat6::identity();
            big.view_mut((0, 0), (head, head)).copy_from(&b);
            let mut l = matrix_log(&big)? / period;
            for i in 0..head {
                for j in 0..2 {
                    l[(i, j)] = 0.0;
                }
            }
            l[(0, 1)] = 1.0;
            generator.view_mut((0, 0), (head, head)).copy_from(&l.view((0, 0), (head, head)));
            blocks.push(Block::Invariant { dim: head, flip: false, with_trivial: true });
        }
        modes.push(Mode {
            kind: ModeKind::Periodic,
            flip: false,
            name: "trivial (periodic)",
            multiplier: trivial[0],
        });
        modes.push(Mode {
            kind: ModeKind::Drift,
            flip: false,
            name: "drift",
            multiplier: trivial[1],
        });
        let plus_ms: Vec<Complex<f64>> =
            degenerate_multipliers.iter().copied().filter(|z| z.re > 0.0).collect();
        for (k, name) in NEAR_PLUS.iter().take(plus_cols.len()).enumerate() {
            modes.push(Mode {
                kind: ModeKind::Degenerate,
                flip: false,
                name,
                multiplier: multiplier_at(&plus_ms, k),
            });
        }

        // Names: numbered when there are two pairs of a kind (relmo's convention).
        let n_hyp = pieces
            .iter()
            .filter(|p| matches!(p.block, Block::Saddle(..) | Block::Flip(..)))
            .count();
        let (mut ic, mut ih) = (0usize, 0usize);
        let mut start = head;
        for p in pieces.iter_mut() {
            let d = p.block.dim();
            match p.block {
                Block::Center(w) => {
                    p.modes[0].name = CENTER_NAMES[ic][0];
                    p.modes[1].name = CENTER_NAMES[ic][1];
                    ic += 1;
                    generator
                        .fixed_view_mut::<2, 2>(start, start)
                        .copy_from(&Matrix2::new(0.0, -w, w, 0.0));
                }
                Block::Saddle(a, b) | Block::Flip(a, b) => {
                    let row = if n_hyp == 1 { 0 } else { ih + 1 };
                    let names =
                        if matches!(p.block, Block::Flip(..)) { FLIP_NAMES } else { SADDLE_NAMES };
                    p.modes[0].name = names[row][0];
                    p.modes[1].name = names[row][1];
                    ih += 1;
                    generator
                        .fixed_view_mut::<2, 2>(start, start)
                        .copy_from(&Matrix2::new(a, 0.0, 0.0, b));
                }
                Block::Spiral(s, w) => {
                    let k = if s < 0.0 { 0 } else { 1 };
                    p.modes[0].name = SPIRAL_NAMES[k][0];
                    p.modes[1].name = SPIRAL_NAMES[k][1];
                    generator
                        .fixed_view_mut::<2, 2>(start, start)
                        .copy_from(&Matrix2::new(s, -w, w, s));
                }
                Block::Invariant { dim, flip, .. } => {
                    let sgn = if flip { -1.0 } else { 1.0 };
                    let b = bm.view((start, start), (dim, dim)).into_owned() * sgn;
                    let l = if dim == 2 {
                        let b2 = Matrix2::new(b[(0, 0)], b[(0, 1)], b[(1, 0)], b[(1, 1)]);
                        let l2 = log_2x2(&b2).ok_or_else(|| Error::Singular {
                            what: "Floquet modes",
                            reason: format!(
                                "no real logarithm of the block {b2:?} near a bifurcation"
                            ),
                        })?;
                        DMatrix::from_fn(2, 2, |i, j| l2[(i, j)] / period)
                    } else {
                        let mut big = Mat6::identity();
                        big.view_mut((0, 0), (dim, dim)).copy_from(&b);
                        let l = matrix_log(&big)? / period;
                        DMatrix::from_fn(dim, dim, |i, j| l[(i, j)])
                    };
                    generator.view_mut((start, start), (dim, dim)).copy_from(&l);
                    p.gen = Some(l);
                }
                Block::Drift => unreachable!("the trivial block is not a piece"),
            }
            if p.block.flips() {
                for i in start..start + d {
                    signs[i] = -1.0;
                }
            }
            blocks.push(p.block);
            modes.extend(p.modes.iter().copied());
            start += d;
        }
        let modes: [Mode; 6] = modes.try_into().map_err(|v: Vec<Mode>| Error::Singular {
            what: "Floquet modes",
            reason: format!("{} modes described, not 6", v.len()),
        })?;

        let mut out = FloquetModes {
            monodromy: mono,
            configuration,
            stability: nu,
            basis,
            basis_inverse,
            blocks,
            generator,
            signs,
            multipliers: modes.map(|md| md.multiplier),
            modes,
            v2_residual,
            residual: 0.0,
            column_residuals: Vec6::zeros(),
            symplectic_defect: defect,
        };
        let mv = m * basis;
        let rhs = basis * Mat6::from_diagonal(&signs) * out.modal_exp(period);
        out.residual = (mv - rhs).amax() / mv.amax();
        for i in 0..6 {
            out.column_residuals[i] = (mv.column(i) - rhs.column(i)).norm() / mv.column(i).norm();
        }
        if out.residual.is_nan() || out.residual > MAX_RESIDUAL {
            return Err(Error::Singular {
                what: "Floquet modes",
                reason: format!(
                    "the real Floquet form does not reproduce the monodromy (residual {:.1e}, {:?})",
                    out.residual, out.configuration
                ),
            });
        }
        Ok(out)
    }

    /// exp(L s): the modal evolution, block by block (closed forms for B&S's blocks).
    pub fn modal_exp(&self, s: f64) -> Mat6 {
        let mut e = Mat6::zeros();
        let mut start = 0;
        for blk in &self.blocks {
            let d = blk.dim();
            match *blk {
                Block::Drift => {
                    e.fixed_view_mut::<2, 2>(start, start)
                        .copy_from(&Matrix2::new(1.0, s, 0.0, 1.0));
                }
                Block::Center(w) => {
                    let (sn, cs) = (w * s).sin_cos();
                    e.fixed_view_mut::<2, 2>(start, start)
                        .copy_from(&Matrix2::new(cs, -sn, sn, cs));
                }
                Block::Saddle(a, b) | Block::Flip(a, b) => {
                    e.fixed_view_mut::<2, 2>(start, start).copy_from(&Matrix2::new(
                        (a * s).exp(),
                        0.0,
                        0.0,
                        (b * s).exp(),
                    ));
                }
                Block::Spiral(a, w) => {
                    let (sn, cs) = (w * s).sin_cos();
                    let g = (a * s).exp();
                    e.fixed_view_mut::<2, 2>(start, start)
                        .copy_from(&(Matrix2::new(cs, -sn, sn, cs) * g));
                }
                Block::Invariant { dim, .. } => {
                    if dim == 2 {
                        let g = &self.generator;
                        let l2 = Matrix2::new(
                            g[(start, start)],
                            g[(start, start + 1)],
                            g[(start + 1, start)],
                            g[(start + 1, start + 1)],
                        );
                        e.fixed_view_mut::<2, 2>(start, start).copy_from(&exp_2x2(&l2, s));
                    } else {
                        let mut big = Mat6::zeros();
                        big.view_mut((0, 0), (dim, dim))
                            .copy_from(&self.generator.view((start, start), (dim, dim)));
                        let x = (big * s).exp();
                        e.view_mut((start, start), (dim, dim))
                            .copy_from(&x.view((0, 0), (dim, dim)));
                    }
                }
            }
            start += d;
        }
        e
    }

    /// (k, r) with t - t0 = k T + r, 0 <= r < T.
    fn split(&self, t: f64) -> (i64, f64) {
        let period = self.monodromy.period;
        let tau = t - self.monodromy.t0;
        let mut k = (tau / period).floor();
        let mut r = tau - k * period;
        if r >= period {
            r -= period;
            k += 1.0;
        }
        (k as i64, r.max(0.0))
    }

    /// K^k as a diagonal.
    fn signs_pow(&self, k: i64) -> Vec6 {
        if k.rem_euclid(2) == 0 {
            Vec6::from_element(1.0)
        } else {
            self.signs
        }
    }

    /// Phi(t0 + r, t0) for r in [0, T] from the one-period trajectory.
    pub fn stm(&self, r: f64) -> Result<Mat6> {
        self.monodromy.trajectory.stm_at(self.monodromy.t0 + r)
    }

    /// eta(tau) = V exp(L tau) (B&S Eq. 41 / 45; K is not in eta, it lives in P).
    pub fn eta(&self, tau: f64) -> Mat6 {
        self.basis * self.modal_exp(tau)
    }

    /// P(t) = Phi(t0 + r, t0) V K^k exp(-L r) V^-1 (Eq. 5 with t - t0 = k T + r): T-periodic
    /// without flip blocks, 2T-periodic with.
    pub fn p(&self, t: f64) -> Result<Mat6> {
        let (k, r) = self.split(t);
        let kk = Mat6::from_diagonal(&self.signs_pow(k));
        Ok(self.stm(r)? * self.basis * kk * self.modal_exp(-r) * self.basis_inverse)
    }

    /// The period of P: T, or 2T if a block flips.
    pub fn p_period(&self) -> f64 {
        let t = self.monodromy.period;
        if self.signs.iter().any(|s| *s < 0.0) {
            2.0 * t
        } else {
            t
        }
    }

    /// The LTI plant Lambda = V L V^-1 (exp(Lambda T) = M V K V^-1; = M without flips, Eq. 37).
    pub fn lambda(&self) -> Mat6 {
        self.basis * self.generator * self.basis_inverse
    }

    /// The monodromy matrix.
    pub fn monodromy(&self) -> Mat6 {
        self.monodromy.matrix
    }

    /// The Floquet exponents of the real construction, one per mode (eigenvalue of L on the
    /// block, +i pi / T on a flip block: exp(exponent T) is then the multiplier).
    pub fn exponents(&self) -> [Complex<f64>; 6] {
        let t = self.monodromy.period;
        self.modes.map(|md| {
            let z = md.multiplier;
            Complex::new(z.norm().ln() / t, z.arg() / t)
        })
    }
}

impl FundamentalSolutions for FloquetModes {
    /// psi(t) = Phi(t0 + r, t0) V K^k exp(L k T) (= P(t) eta(t - t0), Eq. 40b).
    fn psi(&self, t: f64) -> Result<Mat6> {
        let (k, r) = self.split(t);
        let kt = k as f64 * self.monodromy.period;
        let mut right = self.modal_exp(kt);
        let s = self.signs_pow(k);
        for i in 0..6 {
            right.row_mut(i).scale_mut(s[i]);
        }
        Ok(self.stm(r)? * self.basis * right)
    }
    fn epoch(&self) -> f64 {
        self.monodromy.t0
    }
    fn period(&self) -> f64 {
        self.monodromy.period
    }
    fn kinds(&self) -> [ModeKind; 6] {
        self.modes.map(|m| m.kind)
    }
    fn names(&self) -> [&'static str; 6] {
        self.modes.map(|m| m.name)
    }
    fn frame(&self) -> &'static str {
        "rotating"
    }
    /// The rotation rates w (rad per time unit) of the center pairs (decreasing) and then of
    /// the two spirals of a quartet; a flip pair has none (its half turn per period is the
    /// sign in P), nor does a block in a bifurcation band.
    fn frequencies(&self) -> Vec<f64> {
        self.blocks
            .iter()
            .filter_map(|b| match b {
                Block::Center(w) | Block::Spiral(_, w) => Some(*w),
                _ => None,
            })
            .collect()
    }
    /// The multipliers in mode order (negative reals for a flip pair).
    fn eigenvalues(&self) -> Vec<(f64, f64)> {
        self.modes.iter().map(|m| (m.multiplier.re, m.multiplier.im)).collect()
    }
    /// At the epoch c = V^-1 x (Eq. 42); at other times Psi(t) c = x is solved.
    fn constants(&self, x: &Vec6, t: f64) -> Result<Vec6> {
        if t == self.epoch() {
            return Ok(self.basis_inverse * x);
        }
        psi_solve(&self.psi(t)?, x, t)
    }
}
