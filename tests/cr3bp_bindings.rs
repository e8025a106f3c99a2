//! The CR3BP family bindings (issue 12) through the script surface: bad input is a clear,
//! positioned error naming the value (mass ratio, system name, a state inside a primary,
//! options that do not apply to a family kind, an ambiguous selection with its matches);
//! selection keys and picks, `orbit.correct` holding what it is asked to, samples with
//! their times, and custom systems with radii, each checked against the core or an identity.

use relmo::script::{Relmo, ScriptError, Settings};
use rhai::{Array, Dynamic, Map, Scope};

fn run(code: &str) -> Result<Dynamic, ScriptError> {
    Relmo::new(Settings::default()).eval("<t>", &mut Scope::new(), code)
}

fn value(code: &str) -> Dynamic {
    run(code).unwrap_or_else(|e| panic!("{code}: {e}"))
}

fn float(code: &str) -> f64 {
    let v = value(code);
    v.as_float().unwrap_or_else(|_| panic!("{code} gave {v:?}"))
}

const EM: &str = "let em = cr3bp(\"earth-moon\");";

#[test]
fn bad_input_names_the_value() {
    let cases = [
        ("cr3bp(#{ mu: 0.0, lu: 1, tu: 1 })", "mu = 0 must satisfy 0 < mu <= 0.5"),
        ("cr3bp(#{ mu: -0.1, lu: 1, tu: 1 })", "mu = -0.1 must satisfy 0 < mu <= 0.5"),
        ("cr3bp(#{ mu: 0.5000001, lu: 1, tu: 1 })", "mu = 0.5000001 must satisfy 0 < mu <= 0.5"),
        ("cr3bp(#{ mu: 0.01, lu: 1000, tu: 1, r1: 600, r2: 500 })", "r1 + r2 = 1100 km"),
        ("cr3bp(\"sun-pluto\")", "unknown system \"sun-pluto\"; known systems: earth-moon"),
        // A guess 1000 km from the Moon's centre, inside its 1737.4 km radius.
        (
            "let em = cr3bp(\"earth-moon\");\nem.correct([1.0 - em.mu + 1000.0 / em.lu, 0, 0, 0, 1.0, 0], 1.0)",
            "inside its radius of 1737.4 km",
        ),
        ("let em = cr3bp(\"earth-moon\");\nem.family(\"dro\", #{ l: 1 })", "option `l` = 1 does not apply to dro families"),
        (
            "let em = cr3bp(\"earth-moon\");\nem.family(\"lyapunov\", #{ branch: \"south\" })",
            "option `branch` = south does not apply to lyapunov families",
        ),
        (
            "let em = cr3bp(\"earth-moon\");\nem.family(\"vertical\", #{ branch: \"north\" })",
            "option `branch` = north does not apply to vertical families",
        ),
        ("let em = cr3bp(\"earth-moon\");\nem.family(\"halo\", #{ l: 4 })", "option `l` = 4"),
        ("let em = cr3bp(\"earth-moon\");\nem.family(\"torus\")", "unknown family kind \"torus\""),
        ("let em = cr3bp(\"earth-moon\");\nem.dro(#{ l: 2, period: days(4.8) })", "option `l` = 2 does not apply to dro families"),
        ("let em = cr3bp(\"earth-moon\");\nem.halo(#{ period: days(10.0), stable: true })", "unknown option `stable`"),
        ("let em = cr3bp(\"earth-moon\");\nem.halo(#{ period: days(10.0), jacobi: 3.0 })", "give only one selection key"),
        (
            "let em = cr3bp(\"earth-moon\");\nem.halo(#{ l: 1, period: days(10.0), near: 1.0, index: 0 })",
            "give near or index, not both",
        ),
        (
            "let em = cr3bp(\"earth-moon\");\nem.halo(#{ l: 1, period: days(30.0) })",
            "period = 6.908495 TU (30.0000 d) is outside the family",
        ),
        (
            "let em = cr3bp(\"earth-moon\");\nlet h = em.halo(#{ l: 2, period: days(9.0) });\nh.correct(#{ hold: \"apsis\" })",
            "option `hold` = \"apsis\": period, jacobi, x0 or z0",
        ),
        (
            "let em = cr3bp(\"earth-moon\");\nlet h = em.halo(#{ l: 2, period: days(9.0) });\nh.correct(#{ hold: \"z0\", jacobi: 3.0 })",
            "option `jacobi` does not apply when holding z0",
        ),
        (
            "let em = cr3bp(\"earth-moon\");\nlet h = em.halo(#{ l: 2, period: days(9.0) });\nh.samples(10, #{ sampling: \"random\" })",
            "option `sampling` = \"random\"",
        ),
    ];
    for (code, text) in cases {
        let err = run(code).expect_err(code);
        let lines = code.lines().count();
        assert_eq!(err.line, Some(lines), "{code}: {err}");
        assert!(err.column.is_some(), "{code}: {err}");
        assert!(err.message.contains(text), "{code}:\n{err}\nshould contain: {text}");
    }
}

#[test]
fn an_ambiguous_selection_lists_its_matches_and_near_or_index_picks_one() {
    // The Earth-Moon L1 northern halo family rises from its bifurcation (11.91 d) to 12.10 d and
    // falls again: 12.0 d is met twice, at C = 3.1471 (Az 22,440 km) and C = 3.0518 (54,000 km).
    let err = run(&format!("{EM} em.halo(#{{ l: 1, period: days(12.0) }})")).unwrap_err();
    assert!(err.message.contains("matches 2 members"), "{err}");
    assert!(err.message.contains("[0] T = 12.0000 d, C = 3.1471"), "{err}");
    assert!(err.message.contains("[1] T = 12.0000 d, C = 3.0518"), "{err}");
    let matches =
        value(&format!("{EM} em.family(\"halo\", #{{ l: 1 }}).matches(#{{ period: days(12.0) }})"))
            .cast::<Array>();
    assert_eq!(matches.len(), 2);
    let c: Vec<f64> =
        matches.iter().map(|m| m.clone().cast::<Map>()["jacobi"].as_float().unwrap()).collect();
    // index and near in another quantity pick the same orbit, at the asked period.
    let by_index = format!("{EM} let o = em.halo(#{{ l: 1, period: days(12.0), index: 1 }});");
    let by_near =
        format!("{EM} let o = em.halo(#{{ l: 1, period: days(12.0), near: #{{ jacobi: 3.0 }} }});");
    for code in [&by_index, &by_near] {
        assert!((float(&format!("{code} o.period_days")) - 12.0).abs() < 1e-9, "{code}");
        // The interpolated Jacobi constant of the match is within the bracket's spread.
        assert!((float(&format!("{code} o.jacobi")) - c[1]).abs() < 1e-3, "{code}");
    }
    let near_first = format!(
        "{EM} em.halo(#{{ l: 1, period: days(12.0), near: #{{ amplitude: 20000.0 }} }}).amplitude"
    );
    assert!((float(&near_first) - 22_440.0).abs() < 100.0);
}

#[test]
fn every_selection_key_returns_the_orbit_it_names() {
    // Each key, asked for the value of a reference orbit (the 9.0 d L2 northern halo), returns
    // an orbit with that value.
    // (Stability indices by the family's continuity order: `f.stability`, not the orbit's,
    // which orders them by size.)
    let o = format!(
        "{EM} let f = em.family(\"halo\", #{{ l: 2 }}); let h = em.halo(#{{ l: 2, period: days(9.0) }}); let nu = f.stability[f.matches(#{{ period: days(9.0) }})[0].bracket];"
    );
    let cases = [
        ("jacobi: h.jacobi", "o.jacobi", "h.jacobi", 1e-10),
        ("z_extent: h.extents[2]", "o.extents[2]", "h.extents[2]", 1e-3),
        ("x_extent: h.extents[0]", "o.extents[0]", "h.extents[0]", 1e-3),
        ("amplitude: h.amplitude", "o.amplitude", "h.amplitude", 1e-3),
        ("x0: h.state0[0]", "o.state0[0]", "h.state0[0]", 1e-10),
        ("z0: h.state0[2]", "o.state0[2]", "h.state0[2]", 1e-10),
        ("perilune: h.perilune", "o.perilune", "h.perilune", 1e-3),
    ];
    for (key, got, want, tol) in cases {
        let code = format!(
            "{o} let o = em.halo(#{{ l: 2, {key}, near: #{{ period: days(9.0) }} }}); [{got}, {want}, o.period_days]"
        );
        let v = value(&code).cast::<Array>();
        let f = |i: usize| v[i].as_float().unwrap();
        assert!((f(0) - f(1)).abs() <= tol * f(1).abs().max(1.0), "{key}: {} vs {}", f(0), f(1));
        assert!((f(2) - 9.0).abs() < 1e-4, "{key}: T = {} d", f(2));
    }
    // A stability index of a member (index 2 in the family's order), asked near that member:
    // the orbit returned has that index (the orbit's own indices are ordered by size).
    let code = format!(
        "{o} let o = em.halo(#{{ l: 2, stability: nu[1], stability_index: 2, near: #{{ period: days(9.0) }} }}); [o.stability[0], o.stability[1], nu[1], o.period_days]"
    );
    let v = value(&code).cast::<Array>();
    let f = |i: usize| v[i].as_float().unwrap();
    let d = (f(0) - f(2)).abs().min((f(1) - f(2)).abs());
    assert!(d < 1e-7, "stability {} {} vs {}", f(0), f(1), f(2));
    assert!((f(3) - 9.0).abs() < 0.2, "T = {} d", f(3));
}

#[test]
fn correct_holds_what_it_is_asked_to_hold() {
    let h = format!("{EM} let h = em.halo(#{{ l: 2, period: days(9.0) }});");
    // Jacobi held at a new value: the orbit has it and closes; a halo stays a halo.
    let v = value(&format!(
        "{h} let o = h.correct(#{{ hold: \"jacobi\", jacobi: h.jacobi + 1e-3 }}); [o.jacobi, h.jacobi, o.closure, o.branch]"
    ))
    .cast::<Array>();
    assert!((v[0].as_float().unwrap() - v[1].as_float().unwrap() - 1e-3).abs() < 1e-10);
    assert!(v[2].as_float().unwrap() < 1e-9);
    assert_eq!(v[3].clone().into_string().unwrap(), "north");
    // z0 held at a new value.
    let z = float(&format!(
        "{h} h.correct(#{{ hold: \"z0\", z0: h.state0[2] * 0.99 }}).state0[2] / h.state0[2]"
    ));
    assert!((z - 0.99).abs() < 1e-12);
    // Period held in TU (period_tu) and in s (period).
    let t =
        float(&format!("{h} h.correct(#{{ hold: \"period\", period: days(9.1) }}).period_days"));
    assert!((t - 9.1).abs() < 1e-9);
    // The system-level form with the same options.
    let x = float(&format!(
        "{h} em.correct(h.state0, h.period, #{{ hold: \"x0\", x0: h.state0[0] + 1e-4 }}).state0[0] - h.state0[0]"
    ));
    assert!((x - 1e-4).abs() < 1e-13);
}

#[test]
fn samples_return_their_times_and_arc_length_resolves_perilune() {
    // 200 samples of the 9:2 NRHO: the smallest distance to the Moon by arc length is within
    // 1 % of the orbit's perilune radius; evenly in time it is more than 5 % off (user trial:
    // 3654 vs 3249 km).
    let code = format!(
        "{EM} let o = em.halo(#{{ l: 2, branch: \"south\", period: days(29.530589 / 4.5) }});
         let p2 = vec([1.0 - em.mu, 0.0, 0.0]);
         let rmin = |s| {{ let m = 1e9; for x in s.states {{ let r = norm(vec([x[0], x[1], x[2]]) - p2) * em.lu; if r < m {{ m = r; }} }} m }};
         let a = o.samples(200, #{{ sampling: \"arclength\" }});
         let t = o.samples(200, #{{ sampling: \"time\" }});
         let st = o.samples(2, #{{ sampling: \"steps\" }});
         [rmin.call(a) / o.perilune, rmin.call(t) / o.perilune, a.t.len(), a.t[0], a.t[199] - o.period, st.t.len(), o.trajectory(50, #{{ sampling: \"arclength\" }}).len()]"
    );
    let v = value(&code).cast::<Array>();
    let f = |i: usize| v[i].as_float().unwrap();
    let n = |i: usize| v[i].as_int().unwrap();
    assert!(f(0) - 1.0 < 0.01 && f(0) >= 1.0 - 1e-9, "arc length: {}", f(0));
    assert!(f(1) - 1.0 > 0.05, "uniform time: {}", f(1));
    assert_eq!(n(2), 200);
    assert_eq!(f(3), 0.0);
    assert!(f(4).abs() < 1e-12);
    assert!(n(5) > 20, "the integrator's steps over a period: {}", n(5));
    assert_eq!(n(6), 50);
}

#[test]
fn custom_systems_carry_their_radii_and_families_name_their_ends() {
    // The Earth-Moon constants as a custom system with the bodies' radii: the L2 halo family
    // ends at the lunar surface (+ 3.6 %) as the named system's does; without radii it cannot.
    let custom = "let c = cr3bp(#{ mu: 0.012150585609624, lu: 384400.0, tu: 375190.25, r1: 6378.1366, r2: 1737.4 });";
    let v = value(&format!(
        "{custom} let f = c.family(\"halo\", #{{ l: 2 }}); [c.radii[1], f.end, f.complete, f.len, c.primaries[1]]"
    ))
    .cast::<Array>();
    assert_eq!(v[0].as_float().unwrap(), 1737.4);
    let end = v[1].clone().into_string().unwrap();
    assert!(end.contains("surface of P2 (P2)") && end.contains("1799.9 km"), "{end}");
    assert!(v[2].as_bool().unwrap());
    let named = float(&format!("{EM} em.family(\"halo\", #{{ l: 2 }}).len.to_float()"));
    assert_eq!(v[3].as_int().unwrap() as f64, named);
    assert_eq!(v[4].clone().into_string().unwrap(), "P2");
    // A member limit is reported as such, not as a natural end; a halo family that cannot
    // reach its bifurcation within it says so.
    let v = value(&format!(
        "{EM} let f = em.family(\"lyapunov\", #{{ l: 2, max_members: 10 }}); [f.end, f.complete, f.len]"
    ))
    .cast::<Array>();
    assert!(v[0].clone().into_string().unwrap().contains("member limit (10)"));
    assert!(!v[1].as_bool().unwrap());
    assert!(v[2].as_int().unwrap() <= 12);
    let err = run(&format!("{EM} em.family(\"halo\", #{{ l: 2, max_members: 10 }})")).unwrap_err();
    assert!(
        err.message
            .contains("reached 10 members before its out-of-plane stability index reached +1"),
        "{err}"
    );
}

#[test]
fn orbits_inside_a_primary_say_so() {
    // The southern L2 halo family continued into the Moon (surface margin -50 %): the member
    // with a 1000 km perilune is returned with a warning naming the Moon and its radius; a
    // guess inside Europa is refused.
    let code = format!(
        "{EM} let o = em.halo(#{{ l: 2, branch: \"south\", surface_margin: -0.5, perilune: 1000.0 }}); [o.perilune, o.warnings, o.to_string()]"
    );
    let v = value(&code).cast::<Array>();
    assert!((v[0].as_float().unwrap() - 1000.0).abs() < 1e-6);
    let w = v[1].clone().cast::<Array>();
    assert_eq!(w.len(), 1, "{w:?}");
    let text = w[0].clone().into_string().unwrap();
    assert!(
        text.contains("P2 (moon)") && text.contains("inside its radius of 1737.4 km"),
        "{text}"
    );
    assert!(v[2].clone().into_string().unwrap().contains("WARNING: the orbit passes 1000.0 km"));
    let err = run("let je = cr3bp(\"jupiter-europa\");\nje.correct([1.0 - je.mu - 1200.0 / je.lu, 0, 0, 0, 0.5, 0], 0.1)")
        .unwrap_err();
    assert_eq!(err.line, Some(2));
    assert!(
        err.message
            .contains("1200.0 km from the centre of P2 (europa), inside its radius of 1562.6 km"),
        "{err}"
    );
}
