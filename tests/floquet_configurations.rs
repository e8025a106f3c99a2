//! Every multiplier configuration of the real Floquet form on synthetic periodic Hamiltonian
//! systems whose STM is known exactly: the construction reproduces the monodromy, psi = Phi
//! psi(0) over three periods against the exact Phi, P is 2T-periodic (T-periodic without
//! flips), and the B&S properties hold. Centers, saddles, flip saddles, quartets, pairs at and
//! near -1 and +1 (pitchfork and fold), resonances, a Keplerian six-fold +1 cluster.

use nalgebra::Matrix2;
use relmo::astro::dynamics::Dynamics;
use relmo::astro::integrate::Options;
use relmo::astro::modes::floquet::{Block, FloquetModes, FloquetOptions};
use relmo::astro::modes::{FundamentalSolutions, ModeKind};
use relmo::astro::monodromy::spectrum::{Configuration, Pair};
use relmo::astro::monodromy::symplectic::canonical_form;
use relmo::astro::monodromy::{monodromy, NumericalChief};
use relmo::astro::{Mat6, Vec6};
use std::f64::consts::PI;

/// x' = A(t) x in canonical coordinates (q1, q2, q3, p1, p2, p3) with
/// A(t) = G + Q(t) A0 Q(t)^-1, G rotating the (q2, p2) and (q3, p3) planes by alpha2 and
/// alpha3 per period T (Q(t) = exp(G t)). Q(T) = +-I on each plane commutes with A0, so A is
/// T-periodic and Phi(t) = Q(t) exp(A0 t) exactly: M = Q(T) exp(A0 T). alpha = pi puts a
/// sign -1 on a degree of freedom: negative multipliers that no LTI system has.
#[derive(Debug, Clone, Copy)]
pub struct Synthetic {
    pub a0: Mat6,
    pub alpha: [f64; 2],
    pub period: f64,
}

const Q: [usize; 3] = [0, 1, 2];
const P: [usize; 3] = [3, 4, 5];

impl Synthetic {
    fn g(&self) -> Mat6 {
        let mut g = Mat6::zeros();
        for (k, dof) in [1usize, 2].iter().enumerate() {
            let w = self.alpha[k] / self.period;
            g[(Q[*dof], P[*dof])] = w;
            g[(P[*dof], Q[*dof])] = -w;
        }
        g
    }
    fn q_closed(&self, t: f64) -> Mat6 {
        let mut q = Mat6::identity();
        for (k, dof) in [1usize, 2].iter().enumerate() {
            let (s, c) = (self.alpha[k] * t / self.period).sin_cos();
            q[(Q[*dof], Q[*dof])] = c;
            q[(Q[*dof], P[*dof])] = s;
            q[(P[*dof], Q[*dof])] = -s;
            q[(P[*dof], P[*dof])] = c;
        }
        q
    }
    pub fn a(&self, t: f64) -> Mat6 {
        let q = self.q_closed(t);
        let qi = self.q_closed(-t);
        self.g() + q * self.a0 * qi
    }
    /// Phi(t, 0) exactly.
    pub fn phi(&self, t: f64) -> Mat6 {
        self.q_closed(t) * (self.a0 * t).exp()
    }
    /// The chief: x0 = e_p1 so f(x0) = e_q1 (the free particle of degree of freedom 1).
    pub fn chief(self) -> NumericalChief<Synthetic> {
        let mut x0 = Vec6::zeros();
        x0[3] = 1.0;
        NumericalChief { model: self, x0, t0: 0.0, period: self.period }
    }
}

impl Dynamics for Synthetic {
    fn derivative(&self, t: f64, x: &Vec6) -> Vec6 {
        self.a(t) * x
    }
    fn jacobian(&self, t: f64, _x: &Vec6) -> Mat6 {
        self.a(t)
    }
}

/// Degree of freedom 1 is the free particle q1' = p1 (the trivial Jordan pair).
pub fn a0_with(dof2: Matrix2<f64>, dof3: Matrix2<f64>) -> Mat6 {
    let mut a = Mat6::zeros();
    a[(0, 3)] = 1.0;
    for (dof, b) in [(1usize, dof2), (2, dof3)] {
        a[(Q[dof], Q[dof])] = b[(0, 0)];
        a[(Q[dof], P[dof])] = b[(0, 1)];
        a[(P[dof], Q[dof])] = b[(1, 0)];
        a[(P[dof], P[dof])] = b[(1, 1)];
    }
    a
}

/// H = w (q^2 + p^2) / 2 in (q, p): q' = w p, p' = -w q.
pub fn center(w: f64) -> Matrix2<f64> {
    Matrix2::new(0.0, w, -w, 0.0)
}
/// H = s q p: q' = s q, p' = -s p.
pub fn saddle(s: f64) -> Matrix2<f64> {
    Matrix2::new(s, 0.0, 0.0, -s)
}
/// H = p^2 / 2 - c q^2 / 2: q' = p, p' = c q. c > 0 saddle, c < 0 center, c = 0 Jordan;
/// the eigenvectors (1, +-sqrt(c)) merge as c -> 0 (the generic bifurcation).
pub fn jordanish(c: f64) -> Matrix2<f64> {
    Matrix2::new(0.0, 1.0, c, 0.0)
}

pub fn opts() -> FloquetOptions {
    FloquetOptions { omega: canonical_form(), ..FloquetOptions::default() }
}

/// What the generic checks measured.
#[derive(Debug, Clone, Copy)]
pub struct Metrics {
    /// max over modes and t in (0, 3T] of |psi_i(t) - Phi(t) psi_i(0)| / max(|psi_i(t)|, |psi_i(0)|).
    pub psi_vs_phi: f64,
    /// max |P(t + 2T) - P(t)| / max|P(t)| over t in [0, 2T] with P from the exact Phi.
    pub p_2t: f64,
    /// max |P(t + T) - P(t) V K V^-1| / max|P|.
    pub p_t_flip: f64,
    /// max |P(t + T) - P(t)| / max|P| (0 without flips, O(1) with).
    pub p_t: f64,
    /// The wrapped P(t) of the modes against the exact one over [0, 3T].
    pub p_wrapped: f64,
    /// |psi(T) - M psi(0)| / |M psi(0)| column-wise.
    pub psi_t: f64,
    /// |state(constants(x, t), t) - x| / |x| over several t.
    pub round_trip: f64,
    /// cond(V).
    pub cond: f64,
}

/// The checks every construction must pass, against an exact Phi(t).
pub fn measure(m: &FloquetModes, phi: &dyn Fn(f64) -> Mat6) -> Metrics {
    let t1 = m.period();
    let psi0 = m.psi(0.0).unwrap();
    assert_eq!(psi0, m.basis * Mat6::identity(), "psi(t0) = V");
    let mut psi_vs_phi: f64 = 0.0;
    for k in 1..=48 {
        let t = 3.0 * t1 * k as f64 / 48.0;
        let direct = phi(t) * psi0;
        let modal = m.psi(t).unwrap();
        for i in 0..6 {
            let scale = modal.column(i).norm().max(psi0.column(i).norm());
            psi_vs_phi = psi_vs_phi.max((modal.column(i) - direct.column(i)).norm() / scale);
        }
    }
    let pd = |t: f64| phi(t) * m.basis * m.modal_exp(-t) * m.basis_inverse;
    let q = m.basis * Mat6::from_diagonal(&m.signs) * m.basis_inverse;
    let (mut p_2t, mut p_t_flip, mut p_t, mut p_wrapped): (f64, f64, f64, f64) =
        (0.0, 0.0, 0.0, 0.0);
    for k in 0..=16 {
        let t = 2.0 * t1 * k as f64 / 16.0;
        let (a, b, c2) = (pd(t), pd(t + t1), pd(t + 2.0 * t1));
        let s = a.amax();
        p_2t = p_2t.max((c2 - a).amax() / s);
        p_t_flip = p_t_flip.max((b - a * q).amax() / s);
        p_t = p_t.max((b - a).amax() / s);
        for tt in [t, t + t1 * 0.5] {
            let w = m.p(tt).unwrap();
            let e = pd(tt);
            p_wrapped = p_wrapped.max((w - e).amax() / e.amax());
        }
    }
    let mono = phi(t1);
    let mv = mono * psi0;
    let pt = m.psi(t1).unwrap();
    let mut psi_t: f64 = 0.0;
    for i in 0..6 {
        psi_t = psi_t.max((pt.column(i) - mv.column(i)).norm() / mv.column(i).norm());
    }
    let x = Vec6::new(1e-3, -2e-3, 5e-4, 3e-4, 1e-3, -7e-4);
    let mut round_trip: f64 = 0.0;
    for t in [0.0, 0.3 * t1, t1, 1.7 * t1, 2.5 * t1] {
        let cst = m.constants(&x, t).unwrap();
        let back = m.state(&cst, t).unwrap();
        round_trip = round_trip.max((back - x).norm() / x.norm());
    }
    let sv = m.basis.singular_values();
    Metrics {
        psi_vs_phi,
        p_2t,
        p_t_flip,
        p_t,
        p_wrapped,
        psi_t,
        round_trip,
        cond: sv.max() / sv.min(),
    }
}

const T: f64 = 2.0;

fn run(name: &str, sys: Synthetic) -> (FloquetModes, Metrics) {
    let chief = sys.chief();
    let m = FloquetModes::new(&chief, &opts()).unwrap_or_else(|e| panic!("{name}: {e}"));
    // The integrated monodromy against the exact one.
    let exact = sys.phi(T);
    let mono_err = (m.monodromy() - exact).amax() / exact.amax();
    assert!(mono_err < 1e-10, "{name}: monodromy error {mono_err:e}");
    let mt = measure(&m, &|t| sys.phi(t));
    eprintln!(
        "{name:32} {:?}\n    residual {:.1e} psi-Phi {:.1e} P(2T)-P {:.1e} P(T)-P.VKV^-1 {:.1e} P(T)-P {:.1e} wrapped {:.1e} psi(T) {:.1e} round trip {:.1e} cond {:.1e}",
        m.configuration, m.residual, mt.psi_vs_phi, mt.p_2t, mt.p_t_flip, mt.p_t, mt.p_wrapped, mt.psi_t, mt.round_trip, mt.cond
    );
    assert!(m.residual < 1e-12, "{name}: residual {:e}", m.residual);
    assert!(mt.psi_vs_phi < 1e-9, "{name}: psi vs Phi {:e}", mt.psi_vs_phi);
    // P from the exact Phi and the computed V, L over t in [0, 4T]: an error eps in a
    // stable column of V (along an unstable direction) grows like Lambda^k through Phi and
    // again like Lambda^k through exp(-L t): eps Lambda^(2 t / T), eps ~ 1e-11.
    let big = m.modes.iter().map(|x| x.multiplier.norm()).fold(1.0, f64::max);
    let p_tol = 1e-10 + 1e-11 * big.powi(8);
    assert!(mt.p_2t < p_tol, "{name}: P(t + 2T) - P(t) {:e} (bound {p_tol:e})", mt.p_2t);
    assert!(mt.p_t_flip < p_tol, "{name}: P(t + T) - P(t) V K V^-1 {:e}", mt.p_t_flip);
    assert!(mt.p_wrapped < 1e-9, "{name}: wrapped P {:e}", mt.p_wrapped);
    assert!(mt.psi_t < 1e-9, "{name}: psi(T) - M psi(0) {:e}", mt.psi_t);
    assert!(mt.round_trip < 1e-9 * mt.cond.max(1.0), "{name}: round trip {:e}", mt.round_trip);
    let flips = m.signs.iter().any(|s| *s < 0.0);
    if flips {
        assert!(mt.p_t > 1e-3, "{name}: P should not be T-periodic with a flip block");
        assert_eq!(m.p_period(), 2.0 * T);
    } else {
        assert!(mt.p_t < p_tol, "{name}: P(t + T) - P(t) {:e}", mt.p_t);
        assert_eq!(m.p_period(), T);
    }
    // Mode 1 and 2: B&S's trivial and drift modes in every configuration.
    assert_eq!(m.modes[0].kind, ModeKind::Periodic, "{name}");
    assert_eq!(m.modes[1].kind, ModeKind::Drift, "{name}");
    let psi2t = m.psi(T).unwrap().column(1).into_owned();
    let mpsi2 = m.monodromy() * m.basis.column(1);
    assert!((psi2t - mpsi2).norm() < 1e-10 * mpsi2.norm(), "{name}: psi_2(T) = M psi_2(0)");
    // Lambda: exp(Lambda T) = M V K V^-1.
    let lhs = (m.lambda() * T).exp();
    let rhs = m.monodromy() * m.basis * Mat6::from_diagonal(&m.signs) * m.basis_inverse;
    assert!((lhs - rhs).amax() < 1e-9 * rhs.amax(), "{name}: exp(Lambda T)");
    (m, mt)
}

fn sys(dof2: Matrix2<f64>, dof3: Matrix2<f64>, alpha: [f64; 2]) -> Synthetic {
    Synthetic { a0: a0_with(dof2, dof3), alpha, period: T }
}

fn kinds(m: &FloquetModes) -> Vec<ModeKind> {
    m.modes.iter().map(|x| x.kind).collect()
}
fn names(m: &FloquetModes) -> Vec<&'static str> {
    m.modes.iter().map(|x| x.name).collect()
}

#[test]
fn two_centers() {
    let (m, _) = run("two centers", sys(center(0.9), center(1.3), [0.0, 0.0]));
    assert!(matches!(
        m.configuration,
        Configuration::Pairs([Pair::Center { .. }, Pair::Center { .. }])
    ));
    assert_eq!(
        names(&m)[2..],
        ["center 1 (cos)", "center 1 (sin)", "center 2 (cos)", "center 2 (sin)"]
    );
    // Frequencies: arg(lambda) / T, decreasing; the multipliers e^{-i w T}: rates 1.3 and 0.9
    // as rotation angles 2.6 and 1.8 rad per period.
    let w = m.frequencies();
    assert!((w[0] - 1.3).abs() < 1e-10 && (w[1] - 0.9).abs() < 1e-10, "{w:?}");
}

#[test]
fn center_and_saddle_and_two_saddles() {
    let (m, _) = run("center + saddle", sys(saddle(0.4), center(0.7), [0.0, 0.0]));
    assert_eq!(
        kinds(&m)[2..],
        [ModeKind::Center, ModeKind::Center, ModeKind::Stable, ModeKind::Unstable]
    );
    assert_eq!(names(&m)[4..], ["stable", "unstable"]);
    let (lu, ls) = (m.modes[5].multiplier.re, m.modes[4].multiplier.re);
    assert!((lu - (0.8f64).exp()).abs() < 1e-10 && (ls * lu - 1.0).abs() < 1e-10);
    let (m, _) = run("two saddles", sys(saddle(0.4), saddle(0.15), [0.0, 0.0]));
    assert_eq!(names(&m)[2..], ["stable 1", "unstable 1", "stable 2", "unstable 2"]);
    assert!(m.modes[3].multiplier.re > m.modes[5].multiplier.re, "most unstable first");
}

#[test]
fn flip_saddles() {
    // A saddle on a plane rotated by pi per period: multipliers -e^{+-sT}.
    let (m, _) = run("flip + center", sys(saddle(0.4), center(0.7), [PI, 0.0]));
    assert!(matches!(
        m.configuration,
        Configuration::Pairs([Pair::Flip { .. }, Pair::Center { .. }])
    ));
    assert_eq!(
        names(&m)[2..],
        ["center 1 (cos)", "center 1 (sin)", "stable (flip)", "unstable (flip)"]
    );
    assert_eq!(kinds(&m)[4..], [ModeKind::Stable, ModeKind::Unstable]);
    assert!(m.modes[4].flip && m.modes[5].flip && !m.modes[2].flip);
    let lu = m.modes[5].multiplier.re;
    assert!((lu + (0.8f64).exp()).abs() < 1e-10, "lambda_u = {lu}");
    assert!(
        matches!(m.blocks[2], Block::Flip(a, b) if (a + 0.4).abs() < 1e-10 && (b - 0.4).abs() < 1e-10)
    );
    // eigenvalues(): the negative multipliers as they are; frequencies(): the center only.
    let ev = m.eigenvalues();
    assert!(ev[4].0 < 0.0 && ev[5].0 < -1.0);
    assert_eq!(m.frequencies().len(), 1);
    let (m, _) = run("flip + flip", sys(saddle(0.4), saddle(0.1), [PI, PI]));
    assert_eq!(
        names(&m)[2..],
        ["stable 1 (flip)", "unstable 1 (flip)", "stable 2 (flip)", "unstable 2 (flip)"]
    );
    let (m, _) = run("saddle + flip", sys(saddle(0.4), saddle(0.6), [0.0, PI]));
    assert_eq!(names(&m)[2..], ["stable 1 (flip)", "unstable 1 (flip)", "stable 2", "unstable 2"]);
    // A center rotated by pi stays a center (T-periodic P).
    let (m, _) = run("center rotated by pi", sys(center(0.3), center(0.7), [PI, 0.0]));
    assert_eq!(m.p_period(), T);
}

fn quartet_a0(s: f64, w: f64) -> Mat6 {
    // H = s (q2 p2 + q3 p3) + w (q2 p3 - q3 p2): exponents +-s +- i w.
    let mut a = a0_with(Matrix2::zeros(), Matrix2::zeros());
    let (q2, q3, p2, p3) = (1, 2, 4, 5);
    a[(q2, q2)] = s;
    a[(q3, q3)] = s;
    a[(p2, p2)] = -s;
    a[(p3, p3)] = -s;
    a[(q2, q3)] = -w;
    a[(q3, q2)] = w;
    a[(p2, p3)] = -w;
    a[(p3, p2)] = w;
    a
}

#[test]
fn complex_quartet() {
    for alpha in [0.0, PI, 2.0 * PI] {
        let (m, _) = run(
            &format!("quartet, alpha {alpha:.2}"),
            Synthetic { a0: quartet_a0(0.2, 0.7), alpha: [alpha; 2], period: T },
        );
        assert!(matches!(m.configuration, Configuration::Quartet { .. }), "{:?}", m.configuration);
        assert_eq!(
            names(&m)[2..],
            [
                "stable spiral (cos)",
                "stable spiral (sin)",
                "unstable spiral (cos)",
                "unstable spiral (sin)"
            ]
        );
        assert_eq!(
            kinds(&m)[2..],
            [ModeKind::Stable, ModeKind::Stable, ModeKind::Unstable, ModeKind::Unstable]
        );
        let (s1, s2) = match (m.blocks[1], m.blocks[2]) {
            (Block::Spiral(a, _), Block::Spiral(b, _)) => (a, b),
            b => panic!("{b:?}"),
        };
        assert!((s1 + 0.2).abs() < 1e-10 && (s2 - 0.2).abs() < 1e-10);
        assert_eq!(m.frequencies().len(), 2);
        assert_eq!(m.p_period(), T, "a quartet never needs the sign");
    }
}

#[test]
fn exactly_at_minus_one() {
    // Jordan block at -1 (the generic period-doubling point) and -I (semisimple).
    for (label, b) in [("Jordan at -1", jordanish(0.0)), ("-I", Matrix2::zeros())] {
        let (m, _) = run(label, sys(b, center(0.7), [PI, 0.0]));
        assert!(
            matches!(
                m.configuration,
                Configuration::Pairs([Pair::AtMinusOne { .. }, Pair::Center { .. }])
            ),
            "{:?}",
            m.configuration
        );
        assert_eq!(names(&m)[4..], ["near -1 (a, flip)", "near -1 (b, flip)"]);
        assert_eq!(kinds(&m)[4..], [ModeKind::Degenerate, ModeKind::Degenerate]);
        assert_eq!(m.p_period(), 2.0 * T);
        // The generator on the block: nilpotent (Jordan) or zero (semisimple).
        let l = m.generator.fixed_view::<2, 2>(4, 4).into_owned();
        assert!(l.trace().abs() < 1e-9 && l.determinant().abs() < 1e-9, "{l}");
        if label == "-I" {
            assert!(l.amax() < 1e-9, "{l}");
        } else {
            assert!(l.amax() > 0.1, "a Jordan block has a nilpotent generator: {l}");
        }
    }
}

/// c with nu = -cosh(sqrt(c) T) (or -cos) at -1 - d.
fn c_for(d: f64) -> f64 {
    // nu = -cosh(sqrt(c) T) = -1 - d => sqrt(c) T = acosh(1 + d) (c < 0 for d < 0).
    if d >= 0.0 {
        ((1.0 + d).acosh() / T).powi(2)
    } else {
        -((1.0 + d).acos() / T).powi(2)
    }
}

#[test]
fn near_minus_one_on_both_sides_and_at_the_band_edges() {
    // The band is |lambda + 1| <= sigma = 1e-2, i.e. |nu + 1| <~ 5e-5.
    for d in [1e-9, -1e-9, 1e-6, -1e-6, 3e-5, -3e-5, 8e-5, -8e-5, 1e-3, -1e-3] {
        let (m, mt) =
            run(&format!("nu = -1 - {d:e}"), sys(jordanish(c_for(d)), center(0.7), [PI, 0.0]));
        let nu = m.stability.iter().map(|z| z.re).find(|x| *x < -0.5).unwrap();
        assert!((nu + 1.0 + d).abs() < 1e-11, "nu {nu} for d {d}");
        let lam =
            relmo::astro::monodromy::spectrum::multipliers_of(nalgebra::Complex::new(nu, 0.0))[0];
        let expect_band = (lam + 1.0).norm() <= relmo::astro::monodromy::spectrum::SIGMA;
        let in_band = m.blocks.iter().any(|b| matches!(b, Block::Invariant { .. }));
        assert_eq!(in_band, expect_band, "d = {d}: {:?}", m.blocks);
        if !expect_band {
            // Just outside the band: the eigenvector blocks, cond ~ 1 / sqrt(8 d).
            if d > 0.0 {
                assert!(m.blocks.iter().any(|b| matches!(b, Block::Flip(..))));
            } else {
                assert_eq!(m.blocks.iter().filter(|b| matches!(b, Block::Center(..))).count(), 2);
            }
            assert!(mt.cond < 10.0 / (8.0 * d.abs()).sqrt(), "cond {:e} at d {d}", mt.cond);
        }
    }
}

#[test]
fn at_and_near_plus_one() {
    // A second pair at +1: Jordan (the generic pitchfork / tangent point), identity, and near.
    for (label, b, alpha) in [
        ("Jordan at +1", jordanish(0.0), 0.0),
        ("Jordan at +1, rotated 2 pi", jordanish(0.0), 2.0 * PI),
        ("I at +1, rotated 2 pi", Matrix2::zeros(), 2.0 * PI),
        ("nu = 1 + 1e-8", jordanish(((1.0 + 1e-8f64).acosh() / T).powi(2)), 0.0),
        ("nu = 1 - 1e-8", jordanish(-((1.0 - 1e-8f64).acos() / T).powi(2)), 0.0),
        ("nu = 1 + 1e-4", jordanish(((1.0 + 1e-4f64).acosh() / T).powi(2)), 0.0),
    ] {
        let (m, _) = run(label, sys(b, center(0.7), [alpha, 0.0]));
        let band = label.contains("1e-4");
        if !band {
            assert!(
                matches!(m.blocks[0], Block::Invariant { dim: 4, flip: false, with_trivial: true }),
                "{label}: {:?}",
                m.blocks
            );
            assert_eq!(names(&m)[2..4], ["near +1 (a)", "near +1 (b)"]);
            // The trivial pair keeps B&S's form inside the merged block.
            let l = m.generator;
            assert_eq!((l[(0, 0)], l[(0, 1)], l[(1, 0)], l[(1, 1)]), (0.0, 1.0, 0.0, 0.0));
            for i in 2..4 {
                assert_eq!((l[(i, 0)], l[(i, 1)]), (0.0, 0.0));
            }
            // Omega(v1, v2) != 0 here: the near-+1 plane is the invariant Omega-complement of
            // the trivial pair, so nothing feeds the drift from it.
            let coupling = l.view((0, 2), (2, 2)).amax();
            assert!(coupling < 1e-9, "{label}: coupling {coupling:e}");
        } else {
            assert!(matches!(m.blocks[2], Block::Saddle(..)), "{label}: {:?}", m.blocks);
        }
        assert_eq!(m.p_period(), T);
    }
}

#[test]
fn fold_with_a_four_by_four_jordan_block() {
    // H = p1^2 / 2 + p2 q1: q1' = p1, p1' = -p2, q2' = q1: a Jordan chain of length 4 at +1
    // (a family's Jacobi extremum), Omega(v1, v2) = 0.
    let mut a0 = a0_with(Matrix2::zeros(), center(0.7));
    a0[(3, 4)] = -1.0;
    a0[(1, 0)] = 1.0;
    let s = Synthetic { a0, alpha: [0.0, 0.0], period: T };
    let mut x0 = relmo::astro::Vec6::zeros();
    x0[0] = 1.0; // f(x0) = e_q2, the eigenvector
    let chief = relmo::astro::monodromy::NumericalChief { model: s, x0, t0: 0.0, period: T };
    let m = FloquetModes::new(&chief, &opts()).unwrap();
    let mt = measure(&m, &|t| s.phi(t));
    eprintln!("fold: {:?} residual {:.1e} {mt:?}", m.blocks, m.residual);
    assert!(matches!(m.blocks[0], Block::Invariant { dim: 4, with_trivial: true, .. }));
    // The chain q2 <- q1 <- p1 <- p2: the block's generator is nilpotent of index 4 and feeds
    // the drift from the near-+1 modes.
    let l = nalgebra::Matrix4::from_fn(|i, j| m.generator[(i, j)]);
    assert!((l * l * l * l).amax() < 1e-9 && (l * l * l).amax() > 0.1, "{l}");
    assert!(m.generator.view((0, 2), (2, 2)).amax() > 0.1);
    assert!(mt.psi_vs_phi < 1e-9 && mt.p_t < 1e-9 && mt.round_trip < 1e-9 * mt.cond);
}

#[test]
fn resonances() {
    // 1:1 resonance of two equal centers (semisimple), the Krein collision (Hamiltonian-Hopf
    // point: e^{+-i w T} double, non-semisimple), -I4 (two pairs at -1), I4 (both at +1),
    // one pair at +1 and one at -1.
    let mut krein = a0_with(Matrix2::zeros(), Matrix2::zeros());
    let (q2, q3, p2, p3) = (1, 2, 4, 5);
    krein[(q2, q3)] = -0.7;
    krein[(q3, q2)] = 0.7;
    krein[(p2, p3)] = -0.7;
    krein[(p3, p2)] = 0.7;
    krein[(q2, p2)] = 1.0;
    krein[(q3, p3)] = 1.0;
    let cases: Vec<(&str, Synthetic)> = vec![
        ("1:1 resonance", sys(center(0.7), center(0.7), [0.0, 0.0])),
        ("Krein collision", Synthetic { a0: krein, alpha: [0.0; 2], period: T }),
        ("-I4", sys(Matrix2::zeros(), Matrix2::zeros(), [PI, PI])),
        ("two Jordan at -1", sys(jordanish(0.0), jordanish(0.0), [PI, PI])),
        ("I4 (Keplerian-like)", sys(Matrix2::zeros(), Matrix2::zeros(), [0.0, 0.0])),
        ("Jordan +1 and Jordan -1", sys(jordanish(0.0), jordanish(0.0), [0.0, PI])),
        ("two equal saddles", sys(saddle(0.3), saddle(0.3), [0.0, 0.0])),
        ("two equal flips", sys(saddle(0.3), saddle(0.3), [PI, PI])),
    ];
    for (label, s) in cases {
        let (m, _) = run(label, s);
        eprintln!("    blocks {:?}\n    names {:?}", m.blocks, names(&m));
    }
}

#[test]
fn the_integrated_monodromy_is_symplectic_under_the_canonical_form() {
    let s = sys(saddle(0.4), center(0.7), [PI, 0.0]);
    let mono = monodromy(&s.chief(), &Options::default()).unwrap();
    let d = relmo::astro::monodromy::symplectic::symplectic_defect(
        &mono.matrix,
        &relmo::astro::monodromy::symplectic::canonical_form(),
    );
    assert!(d < 1e-12, "{d:e}");
    // And not under the CR3BP form: the construction refuses with the reason.
    let e = FloquetModes::new(&s.chief(), &FloquetOptions::default()).unwrap_err();
    assert!(e.to_string().contains("symplectic form"), "{e}");
}

#[test]
fn a_keplerian_chief_is_the_six_fold_plus_one_cluster() {
    // The B&S Table 1 chief in the two-body model (inertial, p = v: the canonical form):
    // M - I has rank 1, all six multipliers are 1. relmo's FloquetModes refuses it (it points
    // to LyapunovFloquet::from_log); here it is the merged 6D block: B&S's trivial and drift
    // modes and four modes with a (numerically) zero generator, i.e. exactly periodic.
    use relmo::astro::dynamics::twobody::TwoBody;
    use relmo::astro::integrate::propagate_stm;
    use relmo::astro::kepler::Elements;
    use relmo::astro::monodromy::NumericalChief;
    let two = TwoBody::earth();
    let el = Elements::new(
        8600.0,
        0.2,
        25f64.to_radians(),
        0.0,
        270.001f64.to_radians(),
        90f64.to_radians(),
    )
    .unwrap();
    let period = el.period(two.mu);
    let chief = NumericalChief { model: two, x0: el.to_state(two.mu), t0: 0.0, period };
    let m = FloquetModes::new(&chief, &opts()).unwrap();
    assert!(
        matches!(m.configuration, Configuration::Resonant { with_trivial: true, .. }),
        "{:?}",
        m.configuration
    );
    assert!(matches!(m.blocks[0], Block::Invariant { dim: 6, with_trivial: true, .. }));
    assert!(m.residual < 1e-10, "{:e}", m.residual);
    let l = m.generator;
    assert_eq!((l[(0, 1)], l[(1, 0)]), (1.0, 0.0));
    assert!(l.view((0, 2), (6, 4)).amax() < 1e-10 * period.recip().max(1.0), "{l}");
    let long = propagate_stm(&two, 0.0, chief.x0, 3.0 * period, &Options::default()).unwrap();
    let mut worst: f64 = 0.0;
    for k in 1..=48 {
        let t = 3.0 * period * k as f64 / 48.0;
        let (a, b) = (m.psi(t).unwrap(), long.stm_at(t).unwrap() * m.basis);
        for i in 0..6 {
            worst = worst.max(
                (a.column(i) - b.column(i)).norm() / a.column(i).norm().max(b.column(i).norm()),
            );
        }
    }
    eprintln!("Keplerian chief: psi vs Phi over 3 T {worst:.1e}");
    // The STM in km and s has dr/dv ~ T = 7.9e3 s: relative 1e-7 is its integration error.
    assert!(worst < 1e-6, "{worst:e}");
}
