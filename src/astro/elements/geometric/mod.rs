//! Elliott & Bosanac geometric relative elements about a CR3BP periodic orbit with an
//! oscillatory mode (E&B Eq. 18-51): the out-of-plane distance h from the center plane, the
//! ellipse size eps and the phase theta, with their rates, and the non-singular set
//! (h, alpha = eps cos theta, beta = eps sin theta) with rates.
//!
//! The construction, in order:
//! 1. the LVLH-frame monodromy M = Phi(T, 0) of the relative dynamics along the target (E&B Eq.
//!    18-19, [`Cr3bpRelative::propagate_stm`]), its multipliers on the unit circle and the
//!    complex eigenvector of the chosen oscillatory mode ([`oscillatory_modes`], [`select_mode`]);
//! 2. the normalisation of E&B Eq. 26-31 and the two sign checks ([`normalize_eigenvector`]);
//! 3. the eigenvector at any time by E&B Eq. 20, q~' = A q~, i.e. q~(t) = Phi(t, 0) q~(0); for t
//!    outside [0, T], q~(t + kT) = lambda^k q~(t) since M q~ = lambda q~ (so one period of STM
//!    serves any time, before or after the epoch);
//! 4. the center plane at t ([`CenterPlane`]): R = [n-hat r_r r_i] (E&B Eq. 41) and its rate,
//!    and the maps between the LVLH relative state q = (rho, rho') and the elements.
//!
//! Units: everything is nondimensional (LU, TU, rad); [`ElementSet::describe`] prints km, m/s,
//! rad, rad/s with a system's units. Times are measured from the orbit's epoch (t = 0 at the
//! state the orbit was given with).
//!
//! Readings of the OCR text (each verified numerically in tests/geometric_elements.rs):
//! * Eq. 22 prints q~ = q~_r +- i q~_i: one member of the conjugate pair; which one is fixed by
//!   the first sign check.
//! * Eq. 28: [Re q~_1, Im q~_1] = E R(Theta) with R(Theta) = [[cos, sin], [-sin, cos]] for
//!   q~_1 = e^{i Theta} q~_0, so R(Theta) = V of the SVD E = U Sigma V^T gives Re q~_1 = sigma_1 u_1
//!   (the semi-major axis). An SVD may return V with det V = -1 (a reflection, not of the form
//!   of Eq. 28): the sign of its second column (and of u_2) is free, and is flipped to make V a
//!   rotation.
//! * Eq. 31 divides by the norm of the *position* part r_r of Re q~_1, so |r_r| = 1 and eps has
//!   units of length.
//! * The sign checks: "a" is the semi-major axis r_r of q~_2; o_h and o_theta are the LVLH axes,
//!   (0, 0, 1) and (0, 1, 0) in LVLH components.
//! * Eq. 39 prints `eps theta sin theta`: the term is eps theta-dot sin theta.
//! * Eq. 46 prints `h-dot n-hat + h-dot n-hat-dot`: the second term is h n-hat-dot.
//! * Eq. 50 prints `alpha alpha-dot + beta beta`: the numerator is alpha alpha-dot + beta
//!   beta-dot.
//! * Eq. 45's tan^-1(beta / alpha) is the four-quadrant atan2(beta, alpha), theta in (-pi, pi].
//! * Eq. 48: n-hat-dot is the rate of the unit normal, (n' - n-hat (n-hat . n')) / |n| with
//!   n' = v_r x r_i + r_r x v_i (the position rates of q~ are its velocity parts, E&B Eq. 20).
//!
//! Round-off in the sign checks (REPRO.md): at a halo's apolune the semi-major axis lies in the
//! orbit's symmetry plane, so a . o_theta is zero up to round-off (~1e-11 for the NRHO). A check
//! whose value is within [`SIGN_CHECK_TOLERANCE`] of zero is decided by the next LVLH axis
//! instead, deterministically: for n-hat . o_h the order is o_h, o_r, o_theta; for a . o_theta it is
//! o_theta, o_r, o_h. [`SignChecks`] records which axis decided.
//!
//! | file | what it holds |
//! |---|---|
//! | `mod.rs` | [`GeometricElements`]: construction from an orbit, elements at any time, natural motion |
//! | `normalise.rs` | [`ModeChoice`], [`OscillatoryMode`], the eigenvector normalisation and [`SignChecks`] (Eq. 26-31) |
//! | `center_plane.rs` | [`CenterPlane`] (Eq. 41-51) |
//! | `sets.rs` | [`ElementSet`], [`Nonsingular`] and the polar maps (Eq. 32-40) |

mod center_plane;
mod normalise;
mod sets;

pub use center_plane::CenterPlane;
pub use normalise::{
    normalize_eigenvector, oscillatory_modes, select_mode, Axis, ModeChoice, OscillatoryMode,
    SignChecks, SIGN_CHECK_TOLERANCE,
};
pub use sets::{ElementSet, Nonsingular};

use crate::astro::dynamics::cr3bp_relative::{Cr3bpRelative, Vec12};
use crate::astro::frames::cr3bp_lvlh::Cr3bpLvlh;
use crate::astro::integrate::{Options, StmTrajectory};
use crate::astro::linalg::CVec6;
use crate::astro::monodromy::spectrum;
use crate::astro::periodic::PeriodicOrbit;
use crate::astro::{Error, Mat6, Result, Vec6};
use nalgebra::Complex;
use normalise::split;

/// The geometric element set of one periodic orbit and oscillatory mode: the normalised
/// eigenvector at the epoch and the LVLH STM over one period, so that the center plane is
/// available at any time.
#[derive(Debug, Clone)]
pub struct GeometricElements {
    relative: Cr3bpRelative,
    period: f64,
    stm: StmTrajectory,
    mode: OscillatoryMode,
    eigenvector0: CVec6,
    checks: SignChecks,
    modes: Vec<OscillatoryMode>,
}

impl GeometricElements {
    /// The LVLH STM of the relative dynamics over one period from the epoch state `target0`
    /// (E&B Eq. 18-19; its final value is the LVLH monodromy).
    pub fn one_period(
        relative: &Cr3bpRelative,
        target0: &Vec6,
        period: f64,
        opts: &Options,
    ) -> Result<StmTrajectory> {
        if !(period.is_finite() && period > 0.0) {
            return Err(Error::invalid("period", format!("T = {period} must be positive")));
        }
        Cr3bpLvlh::new(&relative.cr3bp, target0)?;
        relative.propagate_stm(0.0, *target0, period, opts)
    }

    /// Integration tolerance (rtol = atol) of the one-period LVLH STM of [`Self::new`]:
    /// tighter than the default 1e-12 because the eigenvector at any time comes from it (at
    /// the NRHO perilune, 1e-12 leaves ~5e-8 / TU in the element rates of exact linear
    /// quasi-periodic motion, 1e-13 ~1e-9 / TU; 1e-14 is no better, round-off).
    pub const STM_TOLERANCE: f64 = 1e-13;

    /// The element set of a corrected periodic orbit (epoch t = 0 at `orbit.state0`): the
    /// LVLH monodromy over one period (E&B Eq. 18-19, rtol = atol = [`Self::STM_TOLERANCE`]),
    /// its multipliers and eigenvectors ([`spectrum::eigenvalues`], [`spectrum::eigenvector`]),
    /// the oscillatory mode chosen by `choice`, normalised by E&B Eq. 26-31.
    pub fn new(orbit: &PeriodicOrbit, choice: ModeChoice) -> Result<Self> {
        let relative = Cr3bpRelative { cr3bp: orbit.model.dynamics };
        let opts = Options::with_tol(Self::STM_TOLERANCE, Self::STM_TOLERANCE);
        let stm = Self::one_period(&relative, &orbit.state0, orbit.period, &opts)?;
        let m = stm.final_stm();
        let multipliers = spectrum::eigenvalues(&m)?;
        let config = spectrum::classify(spectrum::stability_indices(&m), spectrum::SIGMA);
        let centers = spectrum::center_members(&config, &multipliers);
        let mut pairs = Vec::new();
        for (i, l) in multipliers.into_iter().enumerate() {
            // Only the oscillatory modes need eigenvectors (not the trivial Jordan pair at +1,
            // where inverse iteration is inaccurate).
            if centers.contains(&i) {
                pairs.push((l, spectrum::eigenvector(&m, l)?));
            } else {
                pairs.push((l, CVec6::zeros()));
            }
        }
        Self::from_eigenpairs(relative, orbit.period, stm, &pairs, choice)
    }

    /// The element set from the one-period LVLH STM `stm` (from [`Self::one_period`]) and the
    /// eigenpairs (multiplier, eigenvector) of its monodromy `stm.final_stm()`, choosing the
    /// oscillatory mode by `choice` ([`select_mode`]) and normalising it (E&B Eq. 26-31).
    pub fn from_eigenpairs(
        relative: Cr3bpRelative,
        period: f64,
        stm: StmTrajectory,
        eigenpairs: &[(Complex<f64>, CVec6)],
        choice: ModeChoice,
    ) -> Result<Self> {
        let target0 = stm.initial_state();
        let frame0 = Cr3bpLvlh::new(&relative.cr3bp, &target0)?;
        let stability = spectrum::stability_indices(&stm.final_stm());
        let modes = oscillatory_modes(eigenpairs, stability, &frame0);
        let multipliers: Vec<Complex<f64>> = eigenpairs.iter().map(|(l, _)| *l).collect();
        let mode = select_mode(&modes, choice, &multipliers)?;
        let (eigenvector0, checks) = normalize_eigenvector(&mode.eigenvector)?;
        // The conjugated eigenvector (first sign check) belongs to the conjugate multiplier.
        let mut mode = mode;
        if checks.conjugated {
            mode.multiplier = mode.multiplier.conj();
            mode.eigenvector = mode.eigenvector.map(|z| z.conj());
        }
        let ge = GeometricElements { relative, period, stm, mode, eigenvector0, checks, modes };
        // Reject a degenerate center plane now (e.g. the out-of-plane mode of a planar orbit).
        ge.center_plane(0.0)?;
        Ok(ge)
    }

    /// The orbit's period T, TU.
    pub fn period(&self) -> f64 {
        self.period
    }
    /// The relative dynamics.
    pub fn relative(&self) -> &Cr3bpRelative {
        &self.relative
    }
    /// The chosen oscillatory mode: the multiplier of the normalised eigenvector (the
    /// conjugate of the Im > 0 one if the first sign check conjugated) and the raw eigenvector
    /// (conjugated likewise).
    pub fn mode(&self) -> &OscillatoryMode {
        &self.mode
    }
    /// All oscillatory modes of the orbit, in-plane first.
    pub fn modes(&self) -> &[OscillatoryMode] {
        &self.modes
    }
    /// The normalised eigenvector q~ at the epoch (E&B Eq. 31 after the sign checks).
    pub fn eigenvector0(&self) -> CVec6 {
        self.eigenvector0
    }
    /// The sign checks applied.
    pub fn sign_checks(&self) -> SignChecks {
        self.checks
    }
    /// The LVLH monodromy M = Phi(T, 0).
    pub fn monodromy(&self) -> Mat6 {
        self.stm.final_stm()
    }
    /// The LVLH STM over one period.
    pub fn stm(&self) -> &StmTrajectory {
        &self.stm
    }

    /// Split t into k periods and tau in [0, T].
    fn reduce(&self, t: f64) -> Result<(i32, f64)> {
        if !t.is_finite() {
            return Err(Error::invalid("time", format!("t = {t} is not finite")));
        }
        let k = (t / self.period).floor();
        if k.abs() > 1e6 {
            return Err(Error::invalid("time", format!("t = {t} is more than 1e6 periods away")));
        }
        let tau = (t - k * self.period).clamp(0.0, self.period);
        Ok((k as i32, tau))
    }

    /// The target's rotating-frame state at t (periodic).
    pub fn target_at(&self, t: f64) -> Result<Vec6> {
        let (_, tau) = self.reduce(t)?;
        self.stm.state_at(tau)
    }

    /// E&B Eq. 20: the eigenvector at t, q~(t) = lambda^k Phi(tau, 0) q~(0) with t = kT + tau.
    /// Returns (Re q~(t), Im q~(t)).
    pub fn eigenvector_at(&self, t: f64) -> Result<(Vec6, Vec6)> {
        let (k, tau) = self.reduce(t)?;
        let phi = self.stm.stm_at(tau)?;
        let q = self.eigenvector0.map(|z| z * self.mode.multiplier.powi(k));
        let (re, im) = split(&q);
        Ok((phi * re, phi * im))
    }

    /// The center plane (E&B Eq. 41, 48) at t.
    pub fn center_plane(&self, t: f64) -> Result<CenterPlane> {
        let (k, tau) = self.reduce(t)?;
        let (target, phi) = self.stm.state_and_stm_at(tau)?;
        let q = self.eigenvector0.map(|z| z * self.mode.multiplier.powi(k));
        let (re, im) = split(&q);
        CenterPlane::new(t, target, phi * re, phi * im)
    }

    /// Geometric elements of the LVLH relative state q at t (E&B Eq. 43-45, 49-51).
    pub fn elements(&self, q: &Vec6, t: f64) -> Result<ElementSet> {
        self.center_plane(t)?.elements(q)
    }

    /// Non-singular elements of q at t (E&B Eq. 43, 49).
    pub fn nonsingular(&self, q: &Vec6, t: f64) -> Result<Nonsingular> {
        Ok(self.center_plane(t)?.nonsingular(q))
    }

    /// The LVLH relative state of the elements at t (E&B Eq. 34, 46).
    pub fn state(&self, el: &ElementSet, t: f64) -> Result<Vec6> {
        Ok(self.center_plane(t)?.state(el))
    }

    /// The LVLH relative state of the non-singular elements at t (E&B Eq. 42, 47).
    pub fn state_from_nonsingular(&self, w: &Nonsingular, t: f64) -> Result<Vec6> {
        Ok(self.center_plane(t)?.state_from_nonsingular(w))
    }

    /// Natural motion from the elements `w0` at `t0`: (t, q, non-singular elements) at
    /// `points` evenly spaced times over [t0, t1], from the nonlinear relative EOM (E&B Eq.
    /// 15-16) or, with `linear`, the linearised q' = A(target) q (Eq. 19), rtol = atol = 1e-12.
    pub fn natural_motion(
        &self,
        w0: &Nonsingular,
        t0: f64,
        t1: f64,
        points: usize,
        linear: bool,
    ) -> Result<Vec<(f64, Vec6, Nonsingular)>> {
        let q0 = self.state_from_nonsingular(w0, t0)?;
        let target0 = self.target_at(t0)?;
        let opts = Options::default();
        let rel = *self.relative();
        let sol = if linear {
            let rhs = |_t: f64, x: &Vec12, dx: &mut Vec12| {
                let tg = x.fixed_rows::<6>(0).into_owned();
                let q = x.fixed_rows::<6>(6).into_owned();
                let a = rel.plant(&tg);
                let mut d = Vec12::zeros();
                rel.rhs(0.0, x, &mut d);
                dx.fixed_rows_mut::<6>(0).copy_from(&d.fixed_rows::<6>(0));
                dx.fixed_rows_mut::<6>(6).copy_from(&(a * q));
            };
            let mut x0 = Vec12::zeros();
            x0.fixed_rows_mut::<6>(0).copy_from(&target0);
            x0.fixed_rows_mut::<6>(6).copy_from(&q0);
            crate::astro::integrate::solve(rhs, t0, x0, t1, &opts)?
        } else {
            rel.propagate(t0, target0, q0, t1, &opts)?.solution
        };
        let n = points.max(2);
        let mut out = Vec::with_capacity(n);
        let mut x = Vec12::zeros();
        for k in 0..n {
            let t = t0 + (t1 - t0) * k as f64 / (n - 1) as f64;
            sol.state_at_into(t, &mut x)?;
            let q = x.fixed_rows::<6>(6).into_owned();
            out.push((t, q, self.nonsingular(&q, t)?));
        }
        Ok(out)
    }
}
