//! Shared fixtures of the integration tests and the benches: the papers' chiefs and orbits, one
//! scratch-folder helper and one relative comparison. The benches include this file with
//! `#[path = "../tests/common/mod.rs"] mod common;`, so each uses only a few of its items.
#![allow(dead_code)]

use relmo::astro::control::shooting::{Quantity, ShootingProblem};
use relmo::astro::dynamics::cr3bp::Cr3bpModel;
use relmo::astro::elements::geometric::{ElementSet, Nonsingular};
use relmo::astro::elements::oe_diff::DeltaElements;
use relmo::astro::kepler::Elements;
use relmo::astro::periodic::corrector::{correct, Constraint, CorrectorOptions, Unknowns};
use relmo::astro::periodic::families::{Branch, Family, FamilyOptions};
use relmo::astro::{integrate, Vec6};
use std::path::Path;
use std::sync::OnceLock;

// ---------------------------------------------------------------------------------------------
// Keplerian chiefs of Burnett & Schaub (about `constants::EARTH`)

/// Elements from a (km), e and the angles in degrees.
pub fn elements(a: f64, e: f64, i: f64, raan: f64, argp: f64, f: f64) -> Elements {
    Elements::new(a, e, i.to_radians(), raan.to_radians(), argp.to_radians(), f.to_radians())
        .expect("valid elements")
}

/// B&S Table 1 chief: a = 8600 km, e = 0.2, i = 25 deg, raan = 0, argp = 270.001 deg, f = 90 deg.
pub fn table1_chief() -> Elements {
    elements(8600.0, 0.2, 25.0, 0.0, 270.001, 90.0)
}

/// B&S Table 1 deputy as element differences: de = 2e-4, di = 0.02 deg, df = 0.003 deg.
pub fn table1_delta() -> DeltaElements {
    DeltaElements::new(0.0, 0.0002, 0.02f64.to_radians(), 0.0, 0.0, 0.003f64.to_radians())
        .expect("valid differences")
}

/// B&S Fig. 2 chief: a = 12000 km, e = 0.4, the Table 1 angles.
pub fn fig2_chief() -> Elements {
    elements(12000.0, 0.4, 25.0, 0.0, 270.001, 90.0)
}

// ---------------------------------------------------------------------------------------------
// Earth-Moon CR3BP orbits

/// The Earth-Moon system of `constants::EARTH_MOON`.
pub fn earth_moon() -> Cr3bpModel {
    Cr3bpModel::by_name("earth-moon").expect("known system")
}

/// Period of the stable northern L2 halo of the B&S examples, exactly 9.504 d, in TU.
pub fn stable_l2_halo_period() -> f64 {
    earth_moon().days_to_tu(9.504)
}

/// A 5-digit guess (x0, z0, ydot0, T/2) of the stable northern L2 halo at apolune.
pub fn stable_l2_halo_guess() -> Unknowns {
    Unknowns::new(1.0701, 0.2016, -0.18604, 0.5 * stable_l2_halo_period())
}

/// The stable northern L2 halo at exactly T = 9.504 d: (state at apolune, period in TU),
/// corrected at fixed period from [`stable_l2_halo_guess`] by `periodic::corrector` (residual
/// 1e-12, integration tolerance 1e-13). Computed once per binary.
pub fn stable_l2_halo() -> (Vec6, f64) {
    static HALO: OnceLock<(Vec6, f64)> = OnceLock::new();
    *HALO.get_or_init(|| {
        let opts = CorrectorOptions {
            tol: 1e-12,
            integration: integrate::Options::with_tol(1e-13, 1e-13),
            ..CorrectorOptions::default()
        };
        let t = stable_l2_halo_period();
        let c = correct(
            &earth_moon().dynamics,
            stable_l2_halo_guess(),
            false,
            &Constraint::Period(t),
            &opts,
        )
        .expect("the stable L2 halo corrects");
        (c.state0(), c.period())
    })
}

/// The northern L2 halo family (bifurcation to the NRHO), built once per binary.
pub fn l2_north_halos() -> &'static Family {
    static F: OnceLock<Family> = OnceLock::new();
    F.get_or_init(|| {
        Family::halo(earth_moon(), 2, Branch::North, &FamilyOptions::default(), |_, _| {})
            .expect("northern L2 halo family")
    })
}

/// The southern L2 halo family (E&B's NRHO and 14.47 d halo), built once per binary.
pub fn l2_south_halos() -> &'static Family {
    static F: OnceLock<Family> = OnceLock::new();
    F.get_or_init(|| {
        Family::halo(earth_moon(), 2, Branch::South, &FamilyOptions::default(), |_, _| {})
            .expect("southern L2 halo family")
    })
}

/// The DRO family (E&B's 4.77 d DRO), built once per binary.
pub fn dros() -> &'static Family {
    static F: OnceLock<Family> = OnceLock::new();
    F.get_or_init(|| {
        Family::dro(earth_moon(), &FamilyOptions::default(), |_, _| {}).expect("DRO family")
    })
}

/// Kilometres in Earth-Moon length units.
pub fn km(x: f64) -> f64 {
    x / earth_moon().lu()
}

/// E&B Example 1: halo reconfiguration eps 20 km -> 5 km in 0.1 T (h, eps-dot, theta-dot free
/// at the start; h, eps, eps-dot targeted).
pub fn eb_example1(period: f64) -> ShootingProblem {
    let tof = 0.1 * period;
    let dep = ElementSet { eps: km(20.0), ..Default::default() }.to_nonsingular();
    ShootingProblem::new(
        0.0,
        tof,
        dep,
        vec![Quantity::HDot, Quantity::EpsDot, Quantity::ThetaDot],
        vec![0.0, (km(5.0) - km(20.0)) / tof, 0.0],
        vec![(Quantity::H, 0.0), (Quantity::Eps, km(5.0)), (Quantity::EpsDot, 0.0)],
    )
}

/// E&B Example 2: deployment from the target to eps 30 km in 0.5 T with the non-singular free
/// rates (h-dot, alpha-dot, beta-dot).
pub fn eb_example2(period: f64) -> ShootingProblem {
    let tof = 0.5 * period;
    ShootingProblem::new(
        0.0,
        tof,
        Nonsingular::default(),
        vec![Quantity::HDot, Quantity::AlphaDot, Quantity::BetaDot],
        vec![0.0, km(30.0) / tof, 0.0],
        vec![(Quantity::H, 0.0), (Quantity::Eps, km(30.0)), (Quantity::EpsDot, 0.0)],
    )
}

// ---------------------------------------------------------------------------------------------
// Files and comparisons

/// A fresh, empty folder for one test's files, removed when the test passes (kept, and its
/// path printed, when it fails or when `RELMO_KEEP_TEST_FILES` is set, e.g. to look at plots).
pub struct Scratch(Option<tempfile::TempDir>);

/// A new scratch folder; `name` appears in its file name.
pub fn scratch(name: &str) -> Scratch {
    let dir = tempfile::Builder::new()
        .prefix(&format!("relmo-{name}-"))
        .tempdir()
        .expect("a temporary folder");
    Scratch(Some(dir))
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.as_ref().expect("present until dropped").path()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let dir = self.0.take().expect("present until dropped");
        if std::thread::panicking() || std::env::var_os("RELMO_KEEP_TEST_FILES").is_some() {
            eprintln!("test files kept in {}", dir.keep().display());
        }
    }
}

/// Assert |got - want| <= rel max(|got|, |want|) (or a difference of at most one ulp of 1).
#[track_caller]
pub fn assert_rel(got: f64, want: f64, rel: f64) {
    let d = (got - want).abs();
    assert!(
        d <= f64::EPSILON || d <= rel * got.abs().max(want.abs()),
        "{got:e} vs {want:e}: relative difference {:e} > {rel:e}",
        d / got.abs().max(want.abs())
    );
}
