//! Keplerian chiefs of every shape from scripts (issue 13): the default modes at the default
//! epoch for every e, circular chiefs with and without J2, every error that suggests an option
//! followed by that option, `propagate` against independent nonlinear references, plans that
//! know their chief and units, and the epoch keys.

use relmo::script::{Relmo, Settings};
use rhai::{Dynamic, Scope};

fn engine() -> Relmo {
    Relmo::new(Settings::default())
}

fn value(code: &str) -> Dynamic {
    engine().eval("<t>", &mut Scope::new(), code).unwrap_or_else(|e| panic!("{code}: {e}"))
}

fn float(code: &str) -> f64 {
    let v = value(code);
    v.as_float().unwrap_or_else(|_| panic!("{code} gave {v:?}"))
}

fn error(code: &str) -> String {
    match engine().eval("<t>", &mut Scope::new(), code) {
        Ok(v) => panic!("{code} gave {v:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_default_modes_work_at_the_default_epoch_for_every_e() {
    // f0 = 0 (the default) for e = 0 .. 0.95: modes() is the ROE basis, x = Psi c round-trips,
    // and the conditioning figures are reported (cancellation below the warning level).
    for e in [0.0, 1e-9, 1e-6, 1e-3, 0.1, 0.5, 0.95] {
        let a = if e > 0.9 { 127000.0 } else { 6878.0 + 20000.0 * e };
        let setup = format!(
            "let k = kepler(#{{ a: {a}, e: {e}, i: deg(97.4) }}); let m = k.modes(); \
             let x = vec([0.1, -0.2, 0.05, 1e-4, 2e-4, -1e-4]);"
        );
        let err = float(&format!("{setup} norm(m.state(m.constants(x), 0.0) - x)"));
        assert!(err < 1e-12, "e {e}: {err:e}");
        let kappa = float(&format!("{setup} m.cancellation"));
        assert!(kappa > 1.0 && kappa < 100.0, "e {e}: {kappa}");
        let cond = float(&format!("{setup} m.cond_scaled"));
        assert!(cond > 1.0 && cond.is_finite(), "e {e}: {cond}");
        assert_eq!(value(&format!("{setup} m.warnings.len()")).as_int().unwrap(), 0);
    }
    // The spherical modes at the user trial's LEO chief warn with the figure and the option.
    let w = value(
        "kepler(#{ a: 6878, e: 0.001, i: deg(97.4), f: deg(90) }).modes(\"spherical\").warnings[0]",
    )
    .into_string()
    .unwrap();
    assert!(w.contains("cancel by a factor 1681") && w.contains("modes(\"roe\")"), "{w}");
    // The paper's chief does not warn (kappa 12.8).
    let k = float("kepler(#{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) }).modes(\"spherical\").cancellation");
    assert!((k - 12.8).abs() < 0.1, "{k}");
}

#[test]
fn every_suggested_option_then_works() {
    // Spherical at e = 0 suggests roe, cw and epsilon.
    let circ = "let c = kepler(#{ a: 7000, e: 0.0, i: deg(50) });";
    let e = error(&format!("{circ} c.modes(\"spherical\")"));
    assert!(e.contains("modes(\"roe\")") && e.contains("modes(\"cw\")") && e.contains("epsilon"));
    for ok in ["c.modes(\"roe\")", "c.modes(\"cw\")", "c.modes(\"spherical\", #{ epsilon: 1e-6 })"]
    {
        let _ = value(&format!("{circ} {ok}.period"));
    }
    // Spherical at e sin f0 = 0 suggests moving the epoch, epsilon, roe, cartesian.
    let peri = "let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 0 });";
    let e = error(&format!("{peri} c.modes(\"spherical\")"));
    assert!(e.contains("f: deg(90)") && e.contains("epsilon") && e.contains("\"roe\""), "{e}");
    let _ =
        value("kepler(#{ a: 8600, e: 0.2, i: deg(25), f: deg(90) }).modes(\"spherical\").period");
    for ok in
        ["c.modes(\"roe\")", "c.modes(\"cartesian\")", "c.modes(\"spherical\", #{ epsilon: 1e-6 })"]
    {
        let _ = value(&format!("{peri} {ok}.period"));
    }
    // Cartesian at e = 0 suggests roe and cw.
    let e = error(&format!("{circ} c.modes(\"cartesian\")"));
    assert!(e.contains("\"roe\"") && e.contains("\"cw\""), "{e}");
    // CW at e > 1e-3 suggests roe, spherical, cartesian.
    let ecc = "let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), f: 1 });";
    let e = error(&format!("{ecc} c.modes(\"cw\")"));
    assert!(e.contains("modes(\"roe\")") && e.contains("modes(\"cartesian\")"), "{e}");
    for ok in ["roe", "spherical", "cartesian"] {
        let _ = value(&format!("{ecc} c.modes(\"{ok}\").period"));
    }
    // osculating with CW: refused for e > 0 and with re-initialisation, suggesting roe.
    let j2 = "let c = kepler(#{ a: 6878, e: 0.0, i: deg(97.4), j2: true }); let x = vec([0, 1, 0.5, 5e-4, 0, 0]);";
    let e =
        error(&format!("{j2} c.osculating(x, #{{ modes: \"cw\", orbits: 3, reinit_every: 1 }})"));
    assert!(e.contains("modes: \"roe\""), "{e}");
    let _ = value(&format!(
        "{j2} c.osculating(x, #{{ modes: \"roe\", orbits: 3, reinit_every: 1 }}).reinit.len()"
    ));
}

#[test]
fn circular_chiefs_work_with_and_without_j2() {
    // e = 0: osculating with the default (ROE) and the CW modes, two-body and J2. Two-body:
    // the constants stay put (Eq. 30 with no perturbation, truth to second order); J2: they
    // move by less than the relative distance (~1.1 km).
    for j2 in [false, true] {
        let setup = format!(
            "let c = kepler(#{{ a: 6878, e: 0.0, i: deg(97.4), j2: {j2} }}); \
             let x = vec([0, 1, 0.5, 5.5e-4, 0, 0]);"
        );
        for modes in ["roe", "cw"] {
            for model in ["linear", "truth"] {
                let dc = float(&format!(
                    "{setup} let h = c.osculating(x, #{{ modes: \"{modes}\", model: \"{model}\", orbits: 3, points: 50 }}); \
                     let m = 0.0; for v in h.max_abs_change() {{ if v > m {{ m = v; }} }} m"
                ));
                let bound = match (j2, model) {
                    (false, "linear") => 1e-9,
                    // Second order: ~ |rho|^2 / a per radian, 3 orbits of a 1.1 km formation.
                    (false, _) => 0.02,
                    _ => 1.1,
                };
                assert!(dc < bound, "j2 {j2} {modes} {model}: {dc}");
            }
        }
    }
}

#[test]
fn propagate_agrees_with_independent_nonlinear_references() {
    // Two-body: the deputy of element differences propagated by Kepler's equation
    // (`deputy(delta, t)`) vs `propagate` from its LVLH state (DOP853): same motion to 1e-8 km
    // over 3 orbits at e = 0.7 and e = 0.001. J2: `deputy(delta, t)` integrates both orbits
    // from elements; `propagate` from the LVLH state: 1e-7 km.
    for (chief, tol) in [
        ("a: 26600, e: 0.7, i: deg(63.4), argp: deg(270), f: deg(60)", 1e-8),
        ("a: 6878, e: 0.001, i: deg(97.4)", 1e-8),
        ("a: 6878, e: 0.001, i: deg(97.4), j2: true", 1e-7),
    ] {
        let code = format!(
            "let c = kepler(#{{ {chief} }}); let d = #{{ da: 0.1, de: 1e-5, di: 1e-5, df: 1e-5 }}; \
             let x0 = c.deputy(d); let t = 3.0 * c.period; \
             let p = c.propagate(x0, #{{ to: t, points: 7 }}); \
             let worst = 0.0; for k in 0..7 {{ let e = norm(p.states[k] - c.deputy(d, p.t[k])); if e > worst {{ worst = e; }} }} \
             let one = propagate(c, x0, t); worst + norm(one.state - p.last)"
        );
        let err = float(&code);
        assert!(err < tol, "{chief}: {err:e}");
    }
    // The STM alongside predicts the nonlinear motion to second order: 10x smaller offsets,
    // ~100x smaller miss.
    let miss = |s: f64| {
        float(&format!(
            "let c = kepler(#{{ a: 6878, e: 0.001, i: deg(97.4), j2: true }}); \
             let x0 = vec([0.0, 1.0, 0.5, 5.5e-4, 0.0, 0.0]) * {s}; \
             let p = c.propagate(x0, #{{ to: c.period, points: 2 }}); norm(p.stm[1] * x0 - p.last)"
        ))
    };
    let (m1, m01) = (miss(1.0), miss(0.1));
    assert!(m1 < 5e-3 && (m1 / m01 - 100.0).abs() < 5.0, "{m1:e} {m01:e}");
    // A bounded number of points; a span is needed.
    assert!(error("let c = kepler(#{ a: 7000, e: 0.0, i: 0.5 }); c.propagate(vec([0,1,0,0,0,0]), #{ to: 100, points: 1e9 })").contains("points"));
    assert!(error("let c = kepler(#{ a: 7000, e: 0.0, i: 0.5 }); c.propagate(vec([0,1,0,0,0,0]), #{ points: 10 })").contains("`to`"));
}

#[test]
fn plans_know_their_chief_and_their_units() {
    let setup =
        "let k = kepler(#{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) }); \
        let m = k.modes(); let c0 = m.constants(vec([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])); \
        let c1 = c0; c1[0] = 0.0; \
        let p = m.plan_impulsive(c0, c1, #{ from: 0, to: 2.0 * k.period, points: 60 });";
    let mps = float(&format!("{setup} p.total_dv_mps - 1000.0 * p.total_dv"));
    assert_eq!(mps, 0.0);
    let text = value(&format!("{setup} p.to_string()")).into_string().unwrap();
    assert!(text.contains("km/s") && text.contains("t [s]"), "{text}");
    // The same chief (also flown with J2) is accepted; another is refused.
    let _ = value(&format!("{setup} p.apply(k, #{{ points: 10 }}).position_residual"));
    let _ = value(&format!("{setup} let kj = kepler(#{{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90), j2: true }}); p.apply(kj, #{{ points: 10 }}).position_residual"));
    let e = error(&format!(
        "{setup} let other = kepler(#{{ a: 8700, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) }}); p.apply(other, #{{ points: 10 }})"
    ));
    assert!(e.contains("another chief") && e.contains("a = 8700"), "{e}");
    let e = error(&format!(
        "{setup} p.apply(cr3bp(\"earth-moon\"), vec([1.07, 0, 0.2, 0, -0.19, 0]), #{{}})"
    ));
    assert!(e.contains("Keplerian chief"), "{e}");
    // CR3BP: the plan's orbit closes in its system; another system refuses, the plan is in
    // LU/TU and its m/s total needs the system.
    let halo = "let em = cr3bp(\"earth-moon\"); let h = correct(em, vec([1.070065584137696, 0, 0.201560570477268, 0, -0.186035812031924, 0]), 2.188611244561926); \
        let m = h.modes(); let c0 = m.constants(vec([1e-4, 0, 0, 0, 0, 0])); let c1 = c0 * 0.5; \
        let p = m.plan_impulsive(c0, c1, #{ from: 0, to: h.period, points: 40 });";
    let _ = value(&format!("{halo} p.apply(em, h.state0, #{{ points: 10 }}).position_residual"));
    let vu = float(&format!("{halo} p.total_dv_mps(em) / p.total_dv"));
    assert!((vu - 1000.0 * float("cr3bp(\"earth-moon\").vu")).abs() < 1e-9 * vu);
    let e = error(&format!("{halo} p.apply(cr3bp(\"sun-earth\"), h.state0, #{{ points: 10 }})"));
    assert!(e.contains("cannot be flown in the"), "{e}");
    // Another orbit of the same system: its state does not return after the plan's period.
    let e = error(&format!("{halo} p.apply(em, h.state0 * 1.01, #{{ points: 10 }})"));
    assert!(e.contains("does not close") && e.contains("another orbit or system"), "{e}");
    let e = error(&format!("{halo} p.apply(kepler(#{{ a: 8600, e: 0.2, i: 0.4, f: 1 }}), #{{}})"));
    assert!(e.contains("not about a Keplerian chief"), "{e}");
    let e = error(&format!("{halo} p.total_dv_mps"));
    assert!(e.contains("total_dv_mps(plan, system)"), "{e}");
    let text = value(&format!("{halo} p.to_string()")).into_string().unwrap();
    assert!(text.contains("LU/TU") && text.contains("t [TU]"), "{text}");
}

#[test]
fn the_epoch_is_one_of_the_anomalies_or_the_time_since_periapsis() {
    // The same chief by f, m, E (and ecc_anomaly) and tp: the same true anomaly (1e-12).
    let (a, e): (f64, f64) = (26600.0, 0.7);
    let f = float(&format!("kepler(#{{ a: {a}, e: {e}, i: 1.1, f: 2.0 }}).f"));
    let ecc = 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * 1.0f64.tan()).atan();
    let m = ecc - e * ecc.sin();
    let n = (398600.4418f64 / (a * a * a)).sqrt();
    for key in [
        format!("m: {m}"),
        format!("E: {ecc}"),
        format!("ecc_anomaly: {ecc}"),
        format!("tp: {}", m / n),
    ] {
        let g = float(&format!("kepler(#{{ a: {a}, e: {e}, i: 1.1, {key} }}).f"));
        assert!((g - f).abs() < 1e-12, "{key}: {g} vs {f}");
    }
    let e = error("kepler(#{ a: 26600, e: 0.7, i: 1.1, f: 1, m: 1 })");
    assert!(e.contains("exactly one of") && e.contains("f, m"), "{e}");
    // A periapsis inside the Earth still builds (warned on stderr), a hyperbola does not.
    let _ = value("kepler(#{ a: 7000, e: 0.2, i: 1.1 }).period");
    assert!(error("kepler(#{ a: 7000, e: 1.2, i: 1.1, m: 0.3 })").contains("eccentricity"));
}

#[test]
fn lqr_weights_over_24_orders_of_magnitude_solve() {
    // r = 1 with s from 1e-12 to 1e12 (the issue's r: 1, s: 1e6 failed with a step-size
    // underflow), with and without a state weight: each solves, and the simulated cost equals
    // the Riccati prediction 1/2 dc0' K(t0) dc0 (the two integrations are independent) to 1e-6.
    let setup =
        "let k = kepler(#{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) }); \
        let m = k.modes(\"spherical\"); let T = k.period; \
        let c0 = m.constants(vec([0.1, 0.2, 0.05, 1e-5, -2e-5, 1e-5])); let cr = c0 * 0.0;";
    for q in ["0.0", "1e-6 / T"] {
        for e in (-12..=12).step_by(3) {
            let code = format!(
                "{setup} let l = m.lqr(c0, cr, #{{ from: 0, to: 2.0 * T, q: {q}, r: 1.0, s: 1e{e}, samples: 11 }}); \
                 (l.total_cost - l.predicted_cost) / l.predicted_cost"
            );
            let rel = engine().eval("<t>", &mut Scope::new(), &code).map(|v| v.as_float().unwrap());
            match rel {
                Ok(rel) => assert!(rel.abs() < 1e-6, "q {q} s 1e{e}: {rel:e}"),
                Err(err) => panic!("q {q} s 1e{e}: {err}"),
            }
        }
    }
}

#[test]
fn lqr_weights_within_1e12_of_each_other_all_solve() {
    // r from 1e-6 to 1e6, q / r and s / r each 0 or 1e-12 .. 1e12 (72 combinations). With u in
    // km/s^2 most have a closed loop far too fast for a Riccati sweep (q = r = 1 is
    // sqrt(|M| |Q|) (tf - t0) = 2.4e9): those are solved as the sampled-data LQR and say so.
    // Each must: return; simulate to its predicted cost (1e-6); cost no more than doing
    // nothing (J0 = 1/2 dc0' (S + Q (tf - t0)) dc0, the cost of u = 0); and with s / r = 1e12
    // (and q no heavier than r) end within 1e-6 of the reference.
    let setup =
        "let k = kepler(#{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) }); \
        let m = k.modes(\"spherical\"); let T = k.period; \
        let c0 = m.constants(vec([0.1, 0.2, 0.05, 1e-5, -2e-5, 1e-5])); let cr = c0 * 0.0;";
    let code = format!(
        "{setup} let out = []; \
         for r in [1e-6, 1.0, 1e6] {{ for qr in [0.0, 1e-12, 1e-6, 1.0, 1e6, 1e12] {{ \
           for sr in [0.0, 1e-12, 1.0, 1e12] {{ if qr == 0.0 && sr == 0.0 {{ continue; }} \
             let l = m.lqr(c0, cr, #{{ from: 0, to: 2.0 * T, q: qr * r, r: r, s: sr * r, samples: 21 }}); \
             let d0 = (c0 - cr).norm(); \
             out.push(#{{ r: r, qr: qr, sr: sr, method: l.method, note: l.note, \
               rel: (l.total_cost - l.predicted_cost) / l.predicted_cost, \
               ratio: l.predicted_cost / (0.5 * (sr * r + qr * r * 2.0 * T) * d0 * d0), \
               end: l.dc[l.dc.len() - 1].norm() / d0 }}); }} }} }} out"
    );
    let out = value(&code).into_array().unwrap();
    assert_eq!(out.len(), 3 * 23);
    let mut sampled = 0;
    for case in out {
        let c = case.cast::<rhai::Map>();
        let f = |k: &str| c[k].as_float().unwrap();
        let method = c["method"].clone().into_string().unwrap();
        let what = format!("r {} q/r {} s/r {}: {method}", f("r"), f("qr"), f("sr"));
        assert!(f("rel").abs() < 1e-6, "{what}: simulated vs predicted {:e}", f("rel"));
        assert!(f("ratio") > 0.0 && f("ratio") <= 1.0 + 1e-9, "{what}: J / J0 = {}", f("ratio"));
        if f("sr") == 1e12 && f("qr") <= 1.0 {
            assert!(f("end") < 1e-6, "{what}: |dc(tf)| / |dc0| = {:e}", f("end"));
        }
        if method == "sampled-data" {
            sampled += 1;
            let note = c["note"].clone().into_string().unwrap();
            assert!(note.contains("Riccati") && note.contains("diagonals q"), "{what}: {note}");
        } else {
            assert_eq!(method, "continuous", "{what}");
        }
    }
    assert!(sampled > 20, "{sampled}");
    // The issue's q = r = s = 1: the sampled-data LQR, said on stderr and in the result.
    let m = value(&format!(
        "{setup} let l = m.lqr(c0, cr, #{{ from: 0, to: 2.0 * T, q: 1, r: 1, s: 1 }}); \
         [l.method, l.hold / T, l.note]"
    ))
    .into_array()
    .unwrap();
    assert_eq!(m[0].clone().into_string().unwrap(), "sampled-data");
    assert!((m[1].as_float().unwrap() - 1e-3).abs() < 1e-4, "{}", m[1]);
    assert!(m[2].clone().into_string().unwrap().contains("give `hold`"));
    // Its suggested option: an explicit hold is taken (rounded to whole holds per sample).
    let h = float(&format!(
        "{setup} m.lqr(c0, cr, #{{ from: 0, to: 2.0 * T, q: 1, r: 1, s: 1, hold: 10.0, samples: 11 }}).hold"
    ));
    assert!(h <= 10.0 && h > 9.9, "{h}");
    for bad in ["0.0", "-1.0", "1e-9"] {
        let e = error(&format!(
            "{setup} m.lqr(c0, cr, #{{ from: 0, to: 2.0 * T, q: 1, r: 1, hold: {bad} }})"
        ));
        assert!(e.contains("hold"), "{bad}: {e}");
    }
}
