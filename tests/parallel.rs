//! Batch work on all cores gives the serial numbers bit for bit, and the budget of the calling
//! thread (flag, operation limit) stops it: the same calls in a 1-thread and a 4-thread rayon
//! pool, compared by the bits of every f64.

use crate::common;
use relmo::astro::constants::EARTH;
use relmo::astro::control::grid;
use relmo::astro::control::two_burn::two_burn_scan;
use relmo::astro::interrupt::{self, Budget};
use relmo::astro::modes::cw::CwModes;
use relmo::astro::modes::floquet::{FloquetModes, FloquetOptions};
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::sweep::sweep;
use relmo::astro::modes::Normalized;
use relmo::astro::periodic::families::{Family, FamilyOptions};
use relmo::astro::{Error, Vec6};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool")
}

/// The same bits from a 1-thread and a 4-thread pool.
fn same_bits(what: &str, run: impl Fn() -> Vec<f64> + Sync) {
    let one = pool(1).install(&run);
    let four = pool(4).install(&run);
    assert_eq!(one.len(), four.len(), "{what}");
    assert!(!one.is_empty(), "{what}");
    for (k, (a, b)) in one.iter().zip(&four).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "{what}: value {k}: {a:e} (1 thread) vs {b:e}");
    }
}

#[test]
fn two_burn_scan_is_the_serial_scan_bit_for_bit() {
    let cw = CwModes::new((EARTH.mu / 8600f64.powi(3)).sqrt(), 0.0).expect("valid mean motion");
    let n = cw.n;
    let c0 = Vec6::new(1.0, 2e-4, 0.6 * n, -0.3 * n, 0.5 * n, 0.2 * n);
    let c1 = Vec6::new(0.0, 0.0, 0.3 * n, 0.0, 0.0, 0.0);
    let times = grid(1590.6, 12724.7, 60).expect("grid");
    same_bits("two_burn_scan", || {
        let (all, best) = two_burn_scan(&cw, &c0, &c1, &times).expect("scan");
        let best = best.expect("a best pair");
        assert_eq!(all.len(), 60 * 59 / 2);
        let mut v: Vec<f64> =
            all.iter().flat_map(|p| [p.t1, p.t2, p.total_dv, p.condition]).collect();
        v.extend([best.t1, best.t2, best.total_dv]);
        v
    });
}

#[test]
fn a_sweep_is_the_serial_sweep_bit_for_bit() {
    let chief = common::table1_chief();
    let modes = Normalized::new(SphericalModes::new(&chief, EARTH.mu, 0.0).expect("modes"))
        .expect("normalised");
    let c0 = Vec6::new(0.5, 1.0, 0.2, -0.3, 2.0, 0.7);
    same_bits("sweep", || {
        let s = sweep(&modes, &c0, 2, &[-1.0, 0.0, 0.5, 2.0], true, 1.0, 200).expect("sweep");
        s.curves.iter().flat_map(|c| c.states.iter().flat_map(|x| x.iter().copied())).collect()
    });
}

#[test]
fn family_members_and_their_modes_are_the_serial_ones_bit_for_bit() {
    let em = common::earth_moon();
    let mut opts = FamilyOptions::default();
    opts.continuation.max_members = 12;
    let family = Family::lyapunov(em, 1, &opts, |_, _| {}).expect("the L1 Lyapunov family");
    let picks: Vec<usize> = (0..family.members.len()).step_by(3).collect();
    assert!(picks.len() >= 3);
    same_bits("family orbits", || {
        let orbits = family.orbits(&picks).expect("members");
        let mut v = Vec::new();
        for o in &orbits {
            v.extend(o.state0.iter().copied());
            v.push(o.period);
            v.extend(o.monodromy.iter().copied());
            let m = FloquetModes::new(o, &FloquetOptions::default()).expect("modes");
            v.extend(m.p(0.3 * o.period).expect("P(t)").iter().copied());
        }
        v
    });
    // One member alone is the same orbit as in the batch.
    let alone = family.orbit(picks[1]).expect("member");
    let batch = family.orbits(&picks).expect("members");
    assert_eq!(alone.monodromy, batch[1].monodromy);
    assert!(family.orbits(&[family.members.len()]).is_err(), "an index out of range is refused");
}

#[test]
fn the_calling_threads_budget_stops_parallel_work() {
    let cw = CwModes::new((EARTH.mu / 8600f64.powi(3)).sqrt(), 0.0).expect("valid mean motion");
    let c0 = Vec6::new(1.0, 2e-4, 0.0, 0.0, 0.0, 0.0);
    let times = grid(0.0, 5000.0, 200).expect("grid");
    // `install` runs the closure on a thread of the pool: the budget goes on that thread, the
    // one that starts the batch (the script's thread in relmo).
    let stopped = |budget: &Budget| {
        pool(4).install(|| {
            let _on = interrupt::install(budget);
            two_burn_scan(&cw, &c0, &Vec6::zeros(), &times)
        })
    };
    let flag = Budget::default();
    flag.flag.raise();
    assert!(matches!(stopped(&flag), Err(Error::Stopped(_))), "a raised flag stops the scan");
    // 200 rows charge 200 each: 40000 operations; a limit of 10000 stops the batch.
    let limited = Budget { max_operations: Some(10_000), ..Budget::default() };
    assert!(matches!(stopped(&limited), Err(Error::Stopped(_))), "the operation limit holds");
    let enough = Budget { max_operations: Some(100_000), ..Budget::default() };
    assert!(stopped(&enough).is_ok());
}

#[test]
fn a_plan_applied_to_many_deputies_is_each_apply_bit_for_bit() {
    // The Table 1 chief and deputy, the B&S planar non-drifting target; the plan flown by its
    // own deputy (given as its modal constants) and by five dispersed deputies (LVLH states,
    // 10 m and 1 cm/s apart), in a 1-thread and a 4-thread pool.
    let code = "let k = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), argp: deg(270.001), f: deg(90.0) }); \
        let m = k.modes(\"spherical\"); let T = k.period; \
        let c0 = m.constants(k.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) })); \
        let plan = m.plan_impulsive(c0, [0.0, 0.0, 0.0, 0.0, 3.61, 0.0], #{ from: 0.0, to: 2.0 * T, points: 40 }); \
        let x0 = m.state(c0, 0.0); \
        let deputies = [c0]; \
        for i in 0..5 { let d = x0; d[i] += if i < 3 { 0.01 } else { 1e-5 }; deputies.push(d); } \
        let o = #{ to: 3.0 * T, points: 30 }; \
        let all = plan.apply_all(k, deputies, o); \
        let one = plan.apply(k, o); \
        let out = [one.position_residual, one.max_position_error]; \
        for x in one.nonlinear { for v in x { out.push(v); } } \
        for a in all { out.push(a.position_residual); out.push(a.max_position_error); \
          for x in a.nonlinear { for v in x { out.push(v); } } \
          for x in a.linear { for v in x { out.push(v); } } } \
        out";
    let run = || -> Vec<f64> {
        let engine = relmo::script::Relmo::new(relmo::script::Settings::default());
        let v = engine.eval("<t>", &mut rhai::Scope::new(), code).unwrap_or_else(|e| panic!("{e}"));
        v.into_array().unwrap().into_iter().map(|x| x.as_float().unwrap()).collect()
    };
    same_bits("apply_all", run);
    let v = run();
    // The plan's own deputy through apply_all: apply's numbers, bit for bit.
    let per = 2 + 30 * 6;
    let own = &v[per..2 * per];
    for (k, (a, b)) in v[..per].iter().zip(own).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "value {k}: apply {a:e}, apply_all {b:e}");
    }
    // Dispersed deputies end elsewhere, but near: 1 cm/s over three orbits is tens of meters.
    let stride = per + 30 * 6;
    for d in 1..6 {
        let start = per + d * stride;
        let miss = v[start + 1];
        assert!(miss.is_finite() && miss < 1.0, "deputy {d}: max |x_nonlinear - x_linear| {miss}");
        let end_own = &v[per + 2 + 29 * 6..per + 2 + 29 * 6 + 3];
        let end_d = &v[start + 2 + 29 * 6..start + 2 + 29 * 6 + 3];
        let dist = (0..3).map(|i| (end_own[i] - end_d[i]).powi(2)).sum::<f64>().sqrt();
        assert!(dist > 1e-3 && dist < 100.0, "deputy {d} ends {dist} km from the plan's own");
    }
}
