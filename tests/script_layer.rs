//! The binding layer itself: typed errors across the edge, function names in messages, the
//! session's caches and output files, the options vocabulary.

use relmo::astro;
use relmo::script::errors::Cause;
use relmo::script::session::Held;
use relmo::script::{Relmo, ScriptError, Settings};
use rhai::Scope;

/// An engine for evaluations that fail or write nothing.
fn engine() -> Relmo {
    Relmo::new(Settings::default())
}

fn error(code: &str) -> ScriptError {
    match engine().eval("<t>", &mut Scope::new(), code) {
        Ok(v) => panic!("{code} gave {v:?}"),
        Err(e) => e,
    }
}

#[test]
fn a_core_error_reaches_rust_callers_typed() {
    let e = error("kepler(#{ a: 8600, e: 1.5, i: 0 })");
    match e.core_error() {
        Some(astro::Error::InvalidInput { name, .. }) => assert_eq!(*name, "eccentricity"),
        other => panic!("expected the core's InvalidInput, got {other:?} ({e})"),
    }
    let f = e.failure.as_ref().expect("a binding failure");
    assert_eq!(f.function, "kepler");
    // The core's words are kept as they are (scripts print them).
    assert!(e.message.starts_with("invalid eccentricity"), "{e}");
}

#[test]
fn binding_messages_name_the_function_once() {
    let e = error("let m = kepler(#{ a: 8600, e: 0.2, i: 0.4, f: 1 }).modes();\nm.trajectory([1, 0, 0, 0, 0, 0], #{ points: 1.5 })");
    assert_eq!(e.line, Some(2));
    assert!(e.message.starts_with("trajectory: "), "{e}");
    assert!(!e.message.starts_with("trajectory: trajectory"), "{e}");
    assert!(matches!(e.failure.map(|f| f.cause), Some(Cause::Usage(_))));
    // Operators keep their own subject.
    let e = error("vec([1, 2]) + vec([1, 2, 3])");
    assert!(e.message.starts_with("Vec + Vec: lengths differ"), "{e}");
}

#[test]
fn a_caught_error_is_a_value_with_the_message() {
    let out = engine()
        .eval(
            "<t>",
            &mut Scope::new(),
            "let m = \"\"; try { kepler(#{ a: -1, e: 0, i: 0 }); } catch (e) { m = e.function + \": \" + e; } m",
        )
        .unwrap();
    let text = out.into_string().unwrap();
    assert!(text.starts_with("kepler: invalid semi-major axis"), "{text}");
}

#[test]
fn clear_forgets_the_checks_every_cache_and_the_modules() {
    let relmo = engine();
    let code = "import \"units\" as u;
        let em = cr3bp(\"earth-moon\");
        let orbit = em.family(\"dro\", #{}).at(10);
        orbit.geometric();
        check(\"one\", 1, 1, 0);";
    let _ = relmo.eval("<t>", &mut Scope::new(), code).unwrap();
    let held = relmo.session.held();
    assert_eq!(held, Held { checks: 1, families: 1, geometric: 1, modules: 1 });
    // A second request is served from the cache, not rebuilt.
    let _ =
        relmo.eval("<t>", &mut Scope::new(), "cr3bp(\"earth-moon\").family(\"dro\", #{})").unwrap();
    assert_eq!(relmo.session.held().families, 1);
    relmo.clear();
    assert_eq!(relmo.session.held(), Held { checks: 0, families: 0, geometric: 0, modules: 0 });
}

#[test]
fn the_repl_clear_command_resets_the_session() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let out = crate::common::scratch("script-layer-repl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .args(["repl", "--out"])
        .arg(&*out)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let input = "check(\"a\", 1, 1, 0);\nchecks_table()\n:clear\nchecks_table()\n";
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let (before, after) = stdout.split_once("cleared").expect("the REPL says cleared");
    assert!(before.contains("checks: 1 of 1 within tolerance"), "{stdout}");
    assert!(after.contains("checks: 0 of 0 within tolerance"), "{stdout}");
}

fn value(code: &str) -> rhai::Dynamic {
    engine().eval("<t>", &mut Scope::new(), code).unwrap_or_else(|e| panic!("{code}: {e}"))
}

const MODES: &str =
    "let m = kepler(#{ a: 8600, e: 0.2, i: 0.4, f: 1 }).modes(); let c = [1, 0, 0, 0, 0, 0];";

#[test]
fn a_count_is_a_whole_number_in_its_range_everywhere() {
    for ok in ["400", "400.0"] {
        let n = value(&format!("{MODES} m.trajectory(c, #{{ points: {ok} }}).t.len()"));
        assert_eq!(n.as_int().unwrap(), 400, "points: {ok}");
    }
    for bad in ["400.5", "-3", "1", "2000000"] {
        let e = error(&format!("{MODES} m.trajectory(c, #{{ points: {bad} }})"));
        assert!(e.message.starts_with("trajectory: option `points` = "), "{e}");
        assert!(e.message.ends_with("must be a whole number in 2..=1000000"), "{e}");
    }
    // The plan options and the positional forms read counts the same way (they used to refuse
    // 11.0, or accept 2.5 by truncation).
    let lqr = format!("{MODES} m.lqr(c, [0, 0, 0, 0, 0, 0], #{{ from: 0, to: 100, r: 1, samples: 11.0 }}).times.len()");
    assert_eq!(value(&lqr).as_int().unwrap(), 11);
    let x0 = "[1.070065584137696, 0, 0.201560570477268, 0, -0.186035812031924, 0]";
    let n = value(&format!("cr3bp(\"earth-moon\").trajectory({x0}, 1.0, 10.0).len()"));
    assert_eq!(n.as_int().unwrap(), 10);
    let e = error(&format!("cr3bp(\"earth-moon\").trajectory({x0}, 1.0, 2.5)"));
    assert!(e.message.contains("points = 2.5 must be a whole number in 2..=1000000"), "{e}");
}

#[test]
fn a_figure_size_is_whole_pixels_in_one_range() {
    let series = "series: [#{ x: [0, 1], y: [0, 1] }]";
    for size in ["[640.5, 480]", "[50, 480]", "[640]"] {
        let e = error(&format!("plot(#{{ file: \"s.svg\", size: {size}, {series} }})"));
        assert!(
            e.message
                .contains("option `size` must be [width, height], whole pixels in 100..=20000"),
            "{size}: {e}"
        );
    }
    let e = error(&format!("{MODES} plot_modes(m, \"s.svg\", #{{ size: [640.5, 480] }})"));
    assert!(e.message.starts_with("plot_modes: option `size` must be"), "{e}");
}

#[test]
fn modal_constants_divide_by_an_integer_as_by_a_float() {
    let c =
        "let c = kepler(#{ a: 8600, e: 0.2, i: 0.4, f: 1 }).modes().constants([1, 2, 3, 4, 5, 6]);";
    let a = value(&format!("{c} (c / 2)[3]")).as_float().unwrap();
    let b = value(&format!("{c} (c / 2.0)[3]")).as_float().unwrap();
    assert_eq!(a, b);
    assert!(a != 0.0);
}

#[test]
fn vec_and_mat_sizes_are_capped_by_the_array_limit() {
    assert!(error("zeros(20000000)").message.contains("n = 20000000 must be in 0..=10000000"));
    assert!(error("identity(100000)").message.contains("n = 100000 must be in 0..=3162"));
    assert_eq!(value("identity(3).rows()").as_int().unwrap(), 3);
}

#[test]
fn the_figure_recipes_take_domain_types() {
    use crate::common::{earth_moon, stable_l2_halo};
    use relmo::astro::periodic::corrector::CorrectorOptions;
    use relmo::astro::periodic::PeriodicOrbit;
    use relmo::figures::orbit::{orbit, OrbitFigure, View};
    use relmo::plot::render_svg;
    // The stable L2 halo of B&S (T = 9.504 d), corrected by the core, drawn without the
    // script layer.
    let (x0, period) = stable_l2_halo();
    let corrector = CorrectorOptions::default();
    let halo = PeriodicOrbit::correct_guess(earth_moon(), &x0, period, &corrector).unwrap();
    let xz = OrbitFigure { view: View::Plane(0, 2), points: 50, ..OrbitFigure::default() };
    let svg = render_svg(&orbit(&halo, &xz).unwrap()).unwrap();
    for text in ["x [LU]", "z [LU]", "L1, L2", "Moon", "epoch", "T = 9.5040 d"] {
        assert!(svg.contains(text), "missing {text}");
    }
}

#[test]
fn the_mode_figure_takes_its_axis_unit_from_the_modes_not_their_label() {
    let dir = crate::common::scratch("script-layer-units");
    let relmo = Relmo::new(Settings { out_dir: dir.to_path_buf(), ..Settings::default() });
    let chief = "let k = kepler(#{ a: 8600, e: 0.2, i: 0.4, f: 1 });";
    for (modes, unit) in [
        ("k.modes()", "[normalised]"),
        ("k.modes(\"spherical\", #{ normalize: false })", "[km]"),
        ("k.modes(\"cartesian\", #{ normalize: false })", "[km]"),
    ] {
        let code = format!("{chief} plot_modes({modes}, \"u.svg\")");
        let path = relmo.eval("<t>", &mut Scope::new(), &code).unwrap().into_string().unwrap();
        let svg = std::fs::read_to_string(path).unwrap();
        assert!(svg.contains(&format!("x (radial) {unit}")), "{modes}: {unit}");
    }
}

#[test]
fn floquet_modes_and_an_impulsive_plan_on_the_9_2_nrho() {
    // JPL catalogue state of the 6.550 d L2 southern NRHO (9:2), earth-moon-jpl units. Its
    // flip pair (multipliers -0.4997, -2.0011) used to stop modes() with "no real Lambda".
    let code = "let em = cr3bp(\"earth-moon-jpl\");
        let o = em.correct([1.0194950346315226, 0.0, -0.18029589057453502, 0.0,
            -0.09768627834860942, 0.0], 1.4777635110415546);
        let m = o.modes();
        let T = o.period;
        let dx = em.from_km([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let c = m.constants(dx);
        let back = m.state(c, 0.0) - dx;
        let later = m.state(c, 2.3 * T);
        let c_later = m.constants(later, 2.3 * T);
        let psi = m.psi(0.7 * T);
        let times = [];
        for k in 1..=8 { times.push(k * T / 8.0); }
        let plan = m.plan_impulsive(c, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], #{ times: times });
        let mn = o.modes(#{ normalized: true });
        let cn = mn.constants(dx, 0.3 * T);
        #{ kinds: m.kinds, names: m.names, ev: m.eigenvalues, back: back.norm() / dx.norm(),
           c_err: (c_later - c).norm() / c.norm(), psi00: psi[0][0],
           burns: plan.burns.len(), dv: plan.total_dv,
           normalised_back: (mn.state(cn, 0.3 * T) - dx).norm() / dx.norm() }";
    let out = engine().eval("<t>", &mut Scope::new(), code).unwrap();
    let map = out.cast::<rhai::Map>();
    let strings = |k: &str| -> Vec<String> {
        map[k].clone().into_array().unwrap().into_iter().map(|v| v.into_string().unwrap()).collect()
    };
    let f = |k: &str| map[k].as_float().unwrap();
    assert_eq!(strings("kinds"), ["trivial", "drift", "center", "center", "stable", "unstable"]);
    assert_eq!(strings("names")[4..], ["stable (flip)", "unstable (flip)"]);
    let ev = map["ev"].clone().into_array().unwrap();
    let re = |i: usize| ev[i].clone().cast::<rhai::Map>()["re"].as_float().unwrap();
    assert!((re(4) + 0.4997).abs() < 1e-3 && (re(5) + 2.0011).abs() < 1e-3, "{ev:?}");
    assert!(f("back") < 1e-12, "round trip at t0: {}", f("back"));
    // The constants of a state propagated by the modes over 2.3 periods are the same.
    assert!(f("c_err") < 1e-9, "constants after 2.3 T: {}", f("c_err"));
    assert!(f("psi00").is_finite() && f("normalised_back") < 1e-10);
    // Back to the chief from 1 km: a finite plan with burns.
    assert!(map["burns"].as_int().unwrap() >= 1 && f("dv") > 0.0 && f("dv") < 1e-4, "{map:?}");
}
