//! CR3BP families beyond the papers' examples (issue 12): named systems with the JPL
//! catalogue's constants, halo / Lyapunov / vertical / DRO families for every system checked
//! by invariants (closure of every member, Jacobi constant conservation, xz-symmetry), halos
//! started where the out-of-plane stability index is 1, family members against published
//! catalogue states (Earth-Moon and Sun-Earth), selection that refuses ambiguous criteria,
//! honest corrections (held quantity, no planar answer to a spatial guess, inside-primary
//! warnings, degenerate orbits refused) and perilune-dense sampling.

use crate::common::{dros, earth_moon, l2_north_halos};
use relmo::astro::constants::{cr3bp_system, CR3BP_SYSTEMS};
use relmo::astro::dynamics::cr3bp::Cr3bpModel;
use relmo::astro::integrate::{propagate, propagate_stm, Options};
use relmo::astro::periodic::corrector::CorrectorOptions;
use relmo::astro::periodic::families::{
    Branch, Family, FamilyEnd, FamilyMember, FamilyOptions, FamilyStart, Pick, Selector,
};
use relmo::astro::periodic::{FamilyKind, Hold, OrbitWarning, PeriodicOrbit, Sampling};
use relmo::astro::{Vec3, Vec6};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

fn model(name: &str) -> Cr3bpModel {
    Cr3bpModel::by_name(name).unwrap()
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Kind {
    Halo(usize),
    Lyapunov(usize),
    Vertical(usize),
    Dro,
}

/// A family built with the default options, once per test binary (northern halos); the
/// Earth-Moon L2 halos and DROs are the shared fixtures.
fn family(system: &str, kind: Kind) -> Family {
    match (system, kind) {
        ("earth-moon", Kind::Halo(2)) => return l2_north_halos().clone(),
        ("earth-moon", Kind::Dro) => return dros().clone(),
        _ => {}
    }
    static CACHE: OnceLock<Mutex<HashMap<(String, Kind), Family>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    let key = (system.to_string(), kind);
    if let Some(f) = cache.lock().unwrap().get(&key) {
        return f.clone();
    }
    let m = model(system);
    let o = FamilyOptions::default();
    let f = match kind {
        Kind::Halo(l) => Family::halo(m, l, Branch::North, &o, |_, _| {}),
        Kind::Lyapunov(l) => Family::lyapunov(m, l, &o, |_, _| {}),
        Kind::Vertical(l) => Family::vertical(m, l, &o, |_, _| {}),
        Kind::Dro => Family::dro(m, &o, |_, _| {}),
    }
    .unwrap_or_else(|e| panic!("{system} {kind:?}: {e}"));
    cache.lock().unwrap().insert(key, f.clone());
    f
}

/// G = diag(1, -1, 1, -1, 1, -1): the xz-plane symmetry x(-t) = G x(t).
fn mirror(x: &Vec6) -> Vec6 {
    Vec6::new(x[0], -x[1], x[2], -x[3], x[4], -x[5])
}

/// Invariants of every member of a family, checked by independent propagations: closure after
/// a full period, Jacobi constant conservation, and the xz-plane symmetry x(T - t) = G x(t)
/// (two forward integrations from the epoch state, compared at their end points).
/// Errors grow with the orbit's instability (|nu|, the closure is (M - I) times the corrector's
/// 1e-11 residual) and with the speed of a close pass by a primary: the tolerances scale with
/// both. The member's own record (Jacobi constant, closest approach at or above the surface
/// limit it was stopped by) is checked too.
fn check_members(system: &str, kind: Kind, f: &Family) {
    let cr = f.model.dynamics;
    assert!(f.members.len() >= 2, "{system} {kind:?}: {} members", f.members.len());
    let opts = Options::default();
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (i, m) in f.members.iter().enumerate() {
        let nu = m.stability.iter().map(|n| n.norm()).fold(1.0, f64::max);
        let speed = Vec3::new(m.state0[3], m.state0[4], m.state0[5]).norm();
        let fast = (m.u[2].abs() / speed.max(1e-12)).max(1.0);
        let scale = nu * fast * (1.0 + speed);
        let end = |t: f64| *propagate(&cr, 0.0, m.state0, t, &opts).unwrap().final_state();
        let closure = (end(m.period) - m.state0).amax() / scale;
        let c0 = cr.jacobi(&m.state0);
        let mut dj = 0.0f64;
        let mut sym = 0.0f64;
        for frac in [0.17, 0.5] {
            let (early, late) = (end(frac * m.period), end((1.0 - frac) * m.period));
            dj = dj.max((cr.jacobi(&early) - c0).abs() / scale);
            sym = sym.max((late - mirror(&early)).amax() / scale);
        }
        assert!(closure < 1e-9, "{system} {kind:?} member {i}: closure / scale {closure:e}");
        assert!(dj < 1e-10, "{system} {kind:?} member {i}: Jacobi drift / scale {dj:e}");
        assert!(sym < 1e-8, "{system} {kind:?} member {i}: symmetry / scale {sym:e}");
        let recorded = (m.jacobi - c0).abs() / scale;
        assert!(recorded < 1e-10, "{system} {kind:?} member {i}: recorded C {recorded:e}");
        worst = (worst.0.max(closure), worst.1.max(dj), worst.2.max(sym));
    }
    println!(
        "{system} {kind:?}: {} members, worst (scaled) closure {:.1e}, Jacobi drift {:.1e}, \
         symmetry {:.1e}; end: {}",
        f.members.len(),
        worst.0,
        worst.1,
        worst.2,
        f.end
    );
    // A family stopped at a surface ends with the orbit that grazes it (+ 3.6 %).
    if let FamilyEnd::Surface { primary, limit_km, .. } = &f.end {
        let last = f.members.last().unwrap();
        let d = f.model.lu_to_km(last.extents.closest[*primary - 1]);
        assert!((d - limit_km).abs() < 1e-6 * limit_km, "{system} {kind:?}: last {d} km");
        let r = f.model.system.radii[*primary - 1];
        assert!((limit_km / r - 1.036).abs() < 1e-9, "{system} {kind:?}: limit {limit_km} km");
        for m in &f.members {
            assert!(
                f.model.lu_to_km(m.extents.closest[*primary - 1]) >= limit_km * (1.0 - 1e-9),
                "{system} {kind:?}: a member inside the limit"
            );
        }
    }
}

/// The halo family starts at the planar Lyapunov orbit where the out-of-plane stability index
/// is 1: checked on a full-period monodromy of that orbit (not the half-period symmetry
/// formula the family used) and against the Lyapunov family itself.
fn check_halo_start(system: &str, l: usize) {
    let f = family(system, Kind::Halo(l));
    let m0 = &f.members[0];
    assert!(m0.amplitude == 0.0 && m0.u[1] == 0.0, "{system} L{l}: first member is planar");
    assert!(f.members[1].amplitude > 0.0, "{system} L{l}: second member is spatial");
    let cr = f.model.dynamics;
    let fine = Options::with_tol(1e-13, 1e-13);
    let tr = propagate_stm(&cr, 0.0, m0.state0, m0.period, &fine).unwrap();
    let mono = tr.final_stm();
    let nu_z = 0.5 * (mono[(2, 2)] + mono[(5, 5)]);
    // A full period of an in-plane saddle with |nu| up to 1000 carries 1e-8 of error into the
    // out-of-plane block (through U_zz along the perturbed in-plane path).
    assert!((nu_z - 1.0).abs() < 5e-8, "{system} L{l}: out-of-plane index {nu_z}");
    let FamilyStart::Bifurcation { from, index, period, jacobi } = f.start else {
        panic!("{system} L{l}: start {:?}", f.start)
    };
    assert_eq!(from, FamilyKind::PlanarLyapunov);
    assert!((index - 1.0).abs() < 1e-9 && (period - m0.period).abs() < 1e-14, "{index}");
    // The same orbit is a member of the planar Lyapunov family, and the out-of-plane index
    // of that family crosses 1 there.
    let lyap = family(system, Kind::Lyapunov(l));
    let o = lyap.select_with(&Selector::Jacobi(jacobi), Pick::Near(Selector::Period(period)));
    let o = o.unwrap_or_else(|e| panic!("{system} L{l}: {e}"));
    assert!((o.period - period).abs() < 1e-8, "{system} L{l}: {} vs {period}", o.period);
    assert!((o.state0 - m0.state0).amax() < 1e-8, "{system} L{l}: {:?}", o.state0 - m0.state0);
    let nu_z_of = |m: &FamilyMember| -> f64 {
        let tr = propagate_stm(&cr, 0.0, m.state0, m.period, &Options::default()).unwrap();
        let x = tr.final_stm();
        0.5 * (x[(2, 2)] + x[(5, 5)])
    };
    let before = lyap.members.iter().rev().find(|m| m.period < period - 1e-6).unwrap();
    let after = lyap.members.iter().find(|m| m.period > period + 1e-6).unwrap();
    let (a, b) = (nu_z_of(before) - 1.0, nu_z_of(after) - 1.0);
    assert!(a * b < 0.0, "{system} L{l}: out-of-plane index - 1 = {a:e}, {b:e} around it");
    println!(
        "{system} L{l} halo bifurcation: T = {:.6} d, C = {jacobi:.9}, nu_z - 1 = {:.1e}",
        f.model.tu_to_days(period),
        nu_z - 1.0
    );
}

macro_rules! system_families {
    ($test:ident, $name:literal) => {
        #[test]
        fn $test() {
            for kind in
                [Kind::Halo(1), Kind::Halo(2), Kind::Lyapunov(1), Kind::Lyapunov(2), Kind::Dro]
            {
                let f = family($name, kind);
                check_members($name, kind, &f);
            }
            check_halo_start($name, 1);
            check_halo_start($name, 2);
        }
    };
}

system_families!(earth_moon_families, "earth-moon");
system_families!(sun_earth_families, "sun-earth");
system_families!(sun_mars_families, "sun-mars");
system_families!(mars_phobos_families, "mars-phobos");
system_families!(jupiter_europa_families, "jupiter-europa");
system_families!(saturn_enceladus_families, "saturn-enceladus");
system_families!(saturn_titan_families, "saturn-titan");

#[test]
fn l3_and_vertical_families_of_earth_moon() {
    for kind in [Kind::Lyapunov(3), Kind::Vertical(1), Kind::Vertical(2)] {
        let f = family("earth-moon", kind);
        check_members("earth-moon", kind, &f);
    }
    // Vertical orbits are figure-eights: z symmetric about the plane, epoch at z > 0.
    let v = family("earth-moon", Kind::Vertical(1));
    assert_eq!(v.family, FamilyKind::VerticalLyapunov);
    for m in &v.members {
        assert!(m.state0[2] > 0.0 && (m.extents.max.z + m.extents.min.z).abs() < 1e-9);
    }
    assert_eq!(v.label(), "L1 vertical");
}

// ---------------------------------------------------------------------------------------------
// Named systems

#[test]
fn jpl_systems_reproduce_the_catalogue_collinear_points() {
    // L1 as served by the JPL catalogue with each system's constants.
    for (name, l1) in [
        ("earth-moon-jpl", 0.836915125772357),
        ("sun-mars", 0.995251326846092),
        ("mars-phobos", 0.998249821501471),
        ("jupiter-europa", 0.979764104589418),
        ("saturn-enceladus", 0.99601827654077),
        ("saturn-titan", 0.957496173324114),
    ] {
        let x = model(name).dynamics.collinear_point(1).unwrap().x;
        assert!((x - l1).abs() < 1e-13, "{name}: L1 {x} vs {l1}");
    }
    // Sun-Earth: the catalogue's 0.989970922056916 follows from the rounded mass ratio
    // 3.0542e-6 to 1.3e-12.
    let x = model("sun-earth").dynamics.collinear_point(1).unwrap().x;
    assert!((x - 0.989970922056916).abs() < 2e-12, "sun-earth L1 {x}");
}

#[test]
fn every_named_system_has_its_primaries_and_bad_parameters_are_refused() {
    assert!(CR3BP_SYSTEMS.len() >= 8);
    for s in CR3BP_SYSTEMS {
        let m = Cr3bpModel::from_system(*s).unwrap();
        assert!(s.radii[0] > s.radii[1] && s.radii[1] > 0.0, "{}: radii {:?}", s.name, s.radii);
        assert!(s.radii[0] + s.radii[1] < s.lu, "{}", s.name);
        assert!(m.mu() > 0.0 && m.mu() <= 0.5 && !s.primaries[1].is_empty());
    }
    assert_eq!(cr3bp_system("Mars-Phobos").unwrap().primaries, ["mars", "phobos"]);
    let e = Cr3bpModel::by_name("earth-mars").unwrap_err().to_string();
    for name in ["sun-mars", "mars-phobos", "saturn-enceladus", "saturn-titan"] {
        assert!(e.contains(name), "{e}");
    }
    for (mu, lu, tu, shown) in [
        (0.6, 384400.0, 375190.25, "0.6"),
        (0.0, 384400.0, 375190.25, "mu = 0"),
        (-1e-3, 384400.0, 375190.25, "-0.001"),
        (0.01, -5.0, 375190.25, "-5"),
        (0.01, 384400.0, 0.0, "0 must be > 0"),
        (f64::NAN, 384400.0, 375190.25, "NaN"),
    ] {
        let err = Cr3bpModel::custom(mu, lu, tu).unwrap_err().to_string();
        assert!(err.contains(shown), "mu {mu}, lu {lu}, tu {tu}: {err}");
    }
    assert!(Cr3bpModel::custom(0.5, 1.0, 1.0).is_ok());
    let err = Cr3bpModel::custom_with_radii(0.01, 1000.0, 1.0, [-1.0, 1.0]).unwrap_err();
    assert!(err.to_string().contains("-1 must be >= 0"), "{err}");
    let err = Cr3bpModel::custom_with_radii(0.01, 1000.0, 1.0, [800.0, 300.0]).unwrap_err();
    assert!(err.to_string().contains("1100"), "{err}");
    // A family of a system with mu = 0.5 (equal masses) builds too.
    let eq = Cr3bpModel::custom(0.5, 1.0, 1.0).unwrap();
    let f = Family::lyapunov(eq, 1, &FamilyOptions::default(), |_, _| {}).unwrap();
    check_members("mu = 0.5", Kind::Lyapunov(1), &f);
    assert!(Family::halo(eq, 4, Branch::North, &FamilyOptions::default(), |_, _| {})
        .unwrap_err()
        .to_string()
        .contains("L4"));
}

// ---------------------------------------------------------------------------------------------
// Published catalogue states

/// A published orbit: the state (x0, z0, vy0) at an xz-plane crossing, its period (TU) and,
/// where given, Jacobi constant and stability index (1/2 (|lambda_max| + 1/|lambda_max|)).
struct Published {
    id: &'static str,
    x0: f64,
    z0: f64,
    vy0: f64,
    period: f64,
    jacobi: Option<f64>,
    stability: Option<f64>,
}

/// The member of `f` at the published period (nearest in Jacobi constant, or z0, where the
/// period recurs), compared with the published state at either crossing of the orbit.
fn compare(f: &Family, p: &Published, tol_state: f64) {
    let near = match p.jacobi {
        Some(c) => Selector::Jacobi(c),
        None => Selector::Z0(p.z0),
    };
    let o = f.select_with(&Selector::Period(p.period), Pick::Near(near)).unwrap();
    let want = Vec6::new(p.x0, 0.0, p.z0, 0.0, p.vy0, 0.0);
    let half = o.dense.state_at(0.5 * o.period).unwrap();
    let d = (o.state0 - want).amax().min((half - want).amax());
    assert!(d < tol_state, "{}: state differs by {d:e} ({:?})", p.id, o.state0);
    if let Some(c) = p.jacobi {
        assert!((o.jacobi() - c).abs() < 1e-9, "{}: C {} vs {c}", p.id, o.jacobi());
    }
    if let Some(s) = p.stability {
        let nu = o.stability_indices().iter().map(|n| n.norm()).fold(0.0, f64::max);
        assert!((nu - s).abs() < 1e-5 * s, "{}: stability {nu} vs {s}", p.id);
    }
    println!("{}: state within {d:.1e}", p.id);
}

#[test]
#[allow(clippy::excessive_precision)] // the catalogue's digits, as served
fn earth_moon_family_members_are_jpl_catalogue_states() {
    // JPL Three-Body Periodic Orbits catalogue (https://ssd-api.jpl.nasa.gov/periodic_orbits.api,
    // sys=earth-moon) as collected in the project's published_orbits.json, with the
    // catalogue's Earth-Moon constants (earth-moon-jpl).
    let rows = [
        (
            Kind::Halo(1),
            Published {
                id: "JPL L1N halo #3",
                x0: 0.8279735162167183,
                z0: 0.09991400182670837,
                vy0: 0.21535645073113321,
                period: 2.7857622899062684,
                jacobi: Some(3.10327926695392),
                stability: Some(294.356283370431),
            },
        ),
        (
            Kind::Halo(2),
            Published {
                id: "JPL L2N halo #7",
                x0: 1.1693640722281695,
                z0: 0.0967601517779278,
                vy0: -0.19391736078339492,
                period: 3.333623559285899,
                jacobi: Some(3.11454583707881),
                stability: Some(297.067658194627),
            },
        ),
        (
            Kind::Halo(2),
            Published {
                id: "JPL L2N NRHO x0 = 1.0225",
                x0: 1.0225293572044083,
                z0: 0.1824445065992231,
                vy0: -0.10435995011600951,
                period: 1.5178035526683518,
                jacobi: Some(3.04599801919558),
                stability: Some(1.33678978716921),
            },
        ),
        (
            Kind::Lyapunov(1),
            Published {
                id: "JPL L1 Lyapunov #9",
                x0: 0.8007325761918545,
                z0: 0.0,
                vy0: 0.35248700747556716,
                period: 3.297097386764505,
                jacobi: Some(3.07728036254377),
                stability: Some(425.868250560381),
            },
        ),
        (
            Kind::Lyapunov(2),
            Published {
                id: "JPL L2 Lyapunov #11",
                x0: 1.1599891825364728,
                z0: 0.0,
                vy0: -0.023755466801822275,
                period: 3.3740716677049702,
                jacobi: Some(3.1717305860487),
                stability: Some(724.023759109433),
            },
        ),
        (
            Kind::Dro,
            Published {
                id: "JPL DRO perilune 19990 km",
                x0: 0.9365533473672659,
                z0: 0.0,
                vy0: 0.543422052357867,
                period: 0.6101931543722168,
                jacobi: Some(3.13809213281909),
                stability: None,
            },
        ),
    ];
    for (kind, p) in rows {
        compare(&family("earth-moon-jpl", kind), &p, 1e-11);
    }
    // The southern 9:2-class NRHO of the catalogue, from the mirrored family.
    let south = family("earth-moon-jpl", Kind::Halo(2)).mirrored();
    let nrho = Published {
        id: "JPL L2S NRHO 6.550 d",
        x0: 1.0194950346315226,
        z0: -0.18029589057453502,
        vy0: -0.09768627834860942,
        period: 1.4777635110415546,
        jacobi: Some(3.04908456998101),
        stability: None,
    };
    compare(&south, &nrho, 1e-11);
}

#[test]
#[allow(clippy::excessive_precision)] // the catalogue's digits, as served
fn sun_earth_family_members_are_jpl_catalogue_states() {
    // JPL Three-Body Periodic Orbits catalogue, sys=sun-earth (mass ratio 3.0542e-6):
    // family=halo, libr=1, branch=N, the orbit of period 177.47 d; and family=halo, libr=2,
    // branch=N, orbit id 1197 (T = 179.065 d, C = 3.0007124352932899).
    let l1 = Published {
        id: "JPL sun-earth L1N halo 177.47 d",
        x0: 0.98891420553289477,
        z0: 0.0030040412483433019,
        vy0: 0.010113524775185567,
        period: 3.0530728500125566,
        jacobi: None,
        stability: None,
    };
    compare(&family("sun-earth", Kind::Halo(1)), &l1, 1e-11);
    let l2 = Published {
        id: "JPL sun-earth L2N halo id 1197",
        x0: 1.0110059685997803,
        z0: 4.5638537751076817e-3,
        vy0: -1.1344790710813389e-2,
        period: 3.0803024932763416,
        jacobi: Some(3.0007124352932899),
        stability: None,
    };
    compare(&family("sun-earth", Kind::Halo(2)), &l2, 1e-11);
}

// ---------------------------------------------------------------------------------------------
// Selection

#[test]
fn a_criterion_met_twice_is_refused_with_the_matches() {
    // The Earth-Moon L1 halo period falls from 12.1 d to 7.83 d and rises again to 8.35 d at
    // the lunar surface: 8 d is met twice.
    let f = family("earth-moon", Kind::Halo(1));
    let m = f.model;
    let sel = Selector::Period(m.days_to_tu(8.0));
    let matches = f.matches(&sel);
    assert_eq!(matches.len(), 2, "{matches:?}");
    let err = f.select(&sel, None).unwrap_err().to_string();
    assert!(err.contains("matches 2 members") && err.contains("T = 8.0000 d"), "{err}");
    assert!(err.contains("C = ") && err.contains("amplitude"), "{err}");
    let a = f.select_with(&sel, Pick::Index(0)).unwrap();
    let b = f.select_with(&sel, Pick::Index(1)).unwrap();
    for o in [&a, &b] {
        assert!((o.period_days() - 8.0).abs() < 1e-9 && o.closure < 1e-10);
    }
    assert!((a.jacobi() - b.jacobi()).abs() > 1e-3, "two different orbits");
    assert!(b.perilune_radius().unwrap() < a.perilune_radius().unwrap());
    // near, in another quantity, picks one; in the same quantity it cannot.
    let rp = b.perilune_radius().unwrap();
    let c = f.select_with(&sel, Pick::Near(Selector::PeriluneRadius(rp))).unwrap();
    assert!((c.state0 - b.state0).amax() < 1e-9);
    let err = f.select_with(&sel, Pick::Near(sel)).unwrap_err().to_string();
    assert!(err.contains("does not tell the matches apart"), "{err}");
    assert!(f.select_with(&sel, Pick::Index(2)).unwrap_err().to_string().contains("index 2"));
    // A target met once is picked without help, by every quantity.
    let o = f.select(&Selector::Period(m.days_to_tu(10.0)), None).unwrap();
    for q in [
        Selector::Jacobi(o.jacobi()),
        Selector::Extent { axis: 2, value: o.extent().z },
        Selector::PeriluneRadius(o.perilune_radius().unwrap()),
        Selector::X0(o.state0[0]),
        Selector::Z0(o.state0[2]),
    ] {
        let p = f
            .select_with(&q, Pick::Near(Selector::Period(o.period)))
            .unwrap_or_else(|e| panic!("{q:?}: {e}"));
        assert!((p.state0 - o.state0).amax() < 1e-8, "{q:?}: {:?}", p.state0 - o.state0);
    }
}

#[test]
fn stability_indices_follow_their_pair_along_the_family() {
    // Earth-Moon L1 halos near 9.4 d: the two indices cross in magnitude (0.84 / -0.44 at
    // 9.59 d, -0.67 / 0.64 at 9.39 d); sorted by |nu| their labels would swap.
    let f = family("earth-moon", Kind::Halo(1));
    let m = f.model;
    let window: Vec<&FamilyMember> = f
        .members
        .iter()
        .filter(|x| (8.8..10.2).contains(&m.tu_to_days(x.period)) && x.stability[0].im == 0.0)
        .collect();
    let mut crossings = 0;
    for w in window.windows(2) {
        let (a, b) = (w[0].stability, w[1].stability);
        if (a[0].norm() > a[1].norm()) == (b[0].norm() > b[1].norm()) {
            continue;
        }
        // Where the magnitudes cross, each label keeps its value; swapped labels would jump.
        crossings += 1;
        let kept = (b[0] - a[0]).norm().max((b[1] - a[1]).norm());
        let swapped = (b[1] - a[0]).norm().max((b[0] - a[1]).norm());
        println!(
            "magnitude crossing at T = {:.4} d: steps {kept:.3} (vs {swapped:.3} if sorted)",
            m.tu_to_days(w[1].period)
        );
        assert!(kept < 0.25 && swapped > 1.0, "{a:?} -> {b:?}");
    }
    assert!(crossings >= 1, "the window holds the magnitude crossing near 9.4 d");
}

// ---------------------------------------------------------------------------------------------
// Honest orbits

fn em() -> Cr3bpModel {
    earth_moon()
}

#[test]
fn correct_holds_what_it_is_asked_to_hold() {
    let e = em();
    let o = family("earth-moon", Kind::Halo(2))
        .select(&Selector::Period(e.days_to_tu(9.504)), None)
        .unwrap();
    let mut guess = o.state0;
    guess[0] += 2e-4;
    guess[2] -= 3e-4;
    guess[4] += 1e-4;
    let t = o.period * (1.0 + 1e-4);
    let co = CorrectorOptions::default();
    let held = [
        (Hold::Period, t),
        (Hold::Jacobi, e.dynamics.jacobi(&guess)),
        (Hold::X0, guess[0]),
        (Hold::Z0, guess[2]),
    ];
    for (hold, value) in held {
        let c = PeriodicOrbit::correct(e, &guess, t, hold, &co).unwrap();
        let got = match hold {
            Hold::Period => c.period,
            Hold::Jacobi => c.jacobi(),
            Hold::X0 => c.state0[0],
            Hold::Z0 => c.state0[2],
        };
        assert!((got - value).abs() < 1e-10, "{hold:?}: {got} vs {value}");
        assert!(c.closure < 1e-10 && c.label() == "custom (north)", "{hold:?}: {}", c.label());
        assert!(c.warnings.is_empty());
    }
    let planar = Vec6::new(guess[0], 0.0, 0.0, 0.0, guess[4], 0.0);
    let err = PeriodicOrbit::correct(e, &planar, t, Hold::Z0, &co).unwrap_err();
    assert!(err.to_string().contains("planar guess"), "{err}");
}

#[test]
fn a_spatial_guess_that_collapses_onto_the_plane_is_refused() {
    // A planar L2 Lyapunov orbit below the halo bifurcation, lifted by 400 km: at its period
    // the corrector falls back onto the plane. Holding z0 instead keeps a spatial orbit.
    let e = em();
    let lyap = family("earth-moon", Kind::Lyapunov(2));
    let o = lyap.select(&Selector::Period(e.days_to_tu(14.7)), None).unwrap();
    let mut guess = o.state0;
    guess[2] = e.km_to_lu(400.0);
    let co = CorrectorOptions::default();
    let err = PeriodicOrbit::correct(e, &guess, o.period, Hold::Period, &co).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("converged onto a planar orbit") && text.contains("hold z0"), "{text}");
    let halo = family("earth-moon", Kind::Halo(2))
        .select(&Selector::Period(e.days_to_tu(14.0)), None)
        .unwrap();
    let mut g = halo.state0;
    g[4] *= 1.0 + 1e-4;
    let c = PeriodicOrbit::correct(e, &g, halo.period, Hold::Z0, &co).unwrap();
    assert!(c.state0[2] == g[2] && c.extent().z > 0.05 && !c.planar, "{:?}", c.state0);
    assert_eq!(c.branch, Some(Branch::North));
}

#[test]
fn orbits_inside_a_primary_carry_a_warning() {
    // The L2 halo family continued into the Moon (surface margin -50 %): a member with a
    // perilune of 1000 km warns about the Moon; the family ends at 868.7 km.
    let e = em();
    let opts = FamilyOptions { surface_margin: -0.5, ..Default::default() };
    let f = Family::halo(e, 2, Branch::South, &opts, |_, _| {}).unwrap();
    let FamilyEnd::Surface { primary: 2, name: "moon", limit_km } = f.end else {
        panic!("{}", f.end)
    };
    assert!((limit_km - 868.7).abs() < 1e-9, "{limit_km}");
    let o = f.select(&Selector::PeriluneRadius(e.km_to_lu(1000.0)), None).unwrap();
    let OrbitWarning::InsidePrimary { primary, name, closest_km, radius_km } = o.warnings[0];
    assert_eq!((primary, name, o.warnings.len()), (2, "moon", 1));
    assert!((closest_km - 1000.0).abs() < 1e-6 && radius_km == 1737.4, "{closest_km}");
    assert!(o.warnings[0].to_string().contains("inside its radius of 1737.4 km"));
    // P1 too: an L1 Lyapunov orbit corrected from its crossing near the Moon, in a custom
    // Earth-Moon whose P1 reaches halfway between that crossing and the orbit's closest
    // approach to P1. And a guess inside a primary is refused.
    let l1 = family("earth-moon", Kind::Lyapunov(1));
    let m = l1.members.iter().find(|m| e.lu_to_km(m.extents.closest[0]) < 300_000.0).unwrap();
    let sol = propagate(&e.dynamics, 0.0, m.state0, 0.5 * m.period, &Options::default()).unwrap();
    let mut near_moon = *sol.final_state();
    (near_moon[1], near_moon[3], near_moon[5]) = (0.0, 0.0, 0.0);
    let d_far = e.lu_to_km(near_moon[0] + e.mu());
    let r1 = 0.5 * (d_far + e.lu_to_km(m.extents.closest[0]));
    let big = Cr3bpModel::custom_with_radii(e.mu(), e.lu(), e.tu(), [r1, 1737.4]).unwrap();
    let o = PeriodicOrbit::correct_guess(big, &near_moon, m.period, &CorrectorOptions::default())
        .unwrap();
    assert!(
        matches!(o.warnings[..], [OrbitWarning::InsidePrimary { primary: 1, name: "P1", .. }]),
        "{:?}",
        o.warnings
    );
    let inside = Vec6::new(1.0 - e.mu() - e.km_to_lu(1000.0), 0.0, 0.0, 0.0, 2.0, 0.0);
    let err = PeriodicOrbit::correct_guess(e, &inside, 0.1, &CorrectorOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("1000.0 km from the centre of P2 (moon)"), "{err}");
}

#[test]
fn degenerate_orbits_are_refused() {
    let e = em();
    let co = CorrectorOptions::default();
    let l1 = e.dynamics.collinear_point(1).unwrap();
    let at_l1 = Vec6::new(l1.x, 0.0, 0.0, 0.0, 0.0, 0.0);
    let err = PeriodicOrbit::correct_guess(e, &at_l1, 2.0, &co).unwrap_err().to_string();
    assert!(err.contains("equilibrium point"), "{err}");
    let g = Vec6::new(1.1, 0.0, 0.0, 0.0, 0.1, 0.0);
    let err = PeriodicOrbit::correct_guess(e, &g, 1e-12, &co).unwrap_err().to_string();
    assert!(err.contains("below the minimum"), "{err}");
    let opts = FamilyOptions {
        continuation: relmo::astro::periodic::continuation::ContinuationOptions {
            max_members: 0,
            ..Default::default()
        },
        ..Default::default()
    };
    let err = Family::lyapunov(e, 1, &opts, |_, _| {}).unwrap_err().to_string();
    assert!(err.contains("fewer than 2") && err.contains("member limit (0)"), "{err}");
}

#[test]
fn labels_and_branches_match_what_was_found() {
    let e = em();
    let north = family("earth-moon", Kind::Halo(2));
    let south = north.mirrored();
    for m in &north.members[1..] {
        assert!(m.state0[2] > 0.0, "northern member with z0 = {}", m.state0[2]);
    }
    for m in &south.members[1..] {
        assert!(m.state0[2] < 0.0, "southern member with z0 = {}", m.state0[2]);
    }
    let sel = Selector::Period(e.days_to_tu(12.0));
    let n = north.select(&sel, None).unwrap();
    let s = south.select(&sel, None).unwrap();
    assert_eq!((n.label().as_str(), n.branch), ("halo L2 north", Some(Branch::North)));
    assert_eq!((s.label().as_str(), s.branch), ("halo L2 south", Some(Branch::South)));
    assert!((n.state0 - mirror_z(&s.state0)).amax() < 1e-9);
    let l = family("earth-moon", Kind::Lyapunov(1)).select(&sel, None).unwrap();
    assert_eq!((l.label().as_str(), l.branch, l.planar), ("lyapunov L1", None, true));
    let d = family("earth-moon", Kind::Dro).select(&sel, None).unwrap();
    assert_eq!(d.label(), "dro");
    let v = family("earth-moon", Kind::Vertical(1))
        .select_with(&Selector::Period(e.days_to_tu(13.0)), Pick::Index(0))
        .unwrap();
    assert_eq!((v.label().as_str(), v.branch), ("vertical L1", None));
}

fn mirror_z(x: &Vec6) -> Vec6 {
    Vec6::new(x[0], x[1], -x[2], x[3], x[4], -x[5])
}

#[test]
fn samples_resolve_the_perilune_of_the_9_2_nrho() {
    // 200 samples of the 9:2 southern L2 NRHO (T = 6.56 d): evenly in time they miss the
    // perilune by hundreds of km; evenly in arc length they land within 1 %.
    let e = em();
    let o = family("earth-moon", Kind::Halo(2))
        .mirrored()
        .select(&Selector::Period(e.days_to_tu(6.56)), None)
        .unwrap();
    let rp = e.lu_to_km(o.perilune_radius().unwrap());
    assert!((rp - 3250.0).abs() < 25.0, "9:2 NRHO perilune {rp} km");
    let p2 = e.dynamics.primary2();
    let min_radius = |s: &[(f64, Vec6)]| {
        s.iter()
            .map(|(_, x)| e.lu_to_km((Vec3::new(x[0], x[1], x[2]) - p2).norm()))
            .fold(f64::INFINITY, f64::min)
    };
    let uniform = o.samples(200, Sampling::UniformTime).unwrap();
    let arc = o.samples(200, Sampling::ArcLength).unwrap();
    let steps = o.samples(0, Sampling::Steps).unwrap();
    println!(
        "9:2 NRHO perilune {rp:.1} km; 200 samples: uniform {:.1} km, arc length {:.1} km; \
         {} integrator steps {:.1} km",
        min_radius(&uniform),
        min_radius(&arc),
        steps.len(),
        min_radius(&steps)
    );
    assert!(min_radius(&uniform) > rp + 200.0);
    assert!((min_radius(&arc) - rp).abs() < 0.01 * rp);
    for s in [&uniform, &arc, &steps] {
        assert_eq!(s[0].0, 0.0);
        assert!((s[s.len() - 1].0 - o.period).abs() < 1e-12);
        assert!(s.windows(2).all(|w| w[1].0 > w[0].0), "times increase");
    }
    // Samples are states of the orbit at their times.
    let sol = propagate(&e.dynamics, 0.0, o.state0, o.period, &Options::default()).unwrap();
    for (t, x) in arc.iter().step_by(37) {
        assert!((sol.state_at(*t).unwrap() - x).amax() < 1e-9, "t = {t}");
    }
    // Arc-length samples are evenly spaced in position.
    let gaps: Vec<f64> = arc
        .windows(2)
        .map(|w| (w[1].1.fixed_rows::<3>(0) - w[0].1.fixed_rows::<3>(0)).norm())
        .collect();
    let (lo, hi) = gaps.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &g| (a.min(g), b.max(g)));
    assert!(hi < 1.05 * lo, "chords {lo} to {hi} LU");
    // The orbit's extents and apolune are consistent with its samples.
    let ra = e.lu_to_km(o.apolune_radius());
    assert!((ra - 71_000.0).abs() < 1500.0, "apolune {ra} km");
    assert!(o.closest_approach(3).is_err());
}
