//! No silent NaN (issue 14, item 3): the bad-input campaign's NaN, infinity and out-of-range
//! reproducers give errors naming the function and the argument, and every number a function
//! returns is finite.

use relmo::script::{Relmo, Settings};
use rhai::Scope;

/// The campaign's prelude: the B&S Table 1 chief, its modes and the deputy's constants.
const P: &str = "let NAN = 0.0/0.0; let INF = 1.0/0.0;
let ch = kepler(#{ a: 8600.0, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90) });
let m = ch.modes();
let x0 = ch.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) });
let c0 = m.constants(x0);
let em = cr3bp(\"earth-moon\");
let halo = em.halo(#{ l: 2, branch: \"north\", period: days(9.504) });
let g = halo.geometric();
";

thread_local! {
    /// One engine per test thread with the prelude evaluated once (the halo's family takes
    /// a few tenths of a second to build).
    static ENGINE: (Relmo, Scope<'static>) = {
        let relmo = Relmo::new(Settings::default());
        let mut scope = Scope::new();
        let _ = relmo.eval("<prelude>", &mut scope, P).expect("the prelude runs");
        (relmo, scope)
    };
}

/// `code` evaluated after the prelude: its value shown, or the error message.
fn eval(code: &str) -> Result<String, String> {
    ENGINE.with(|(relmo, scope)| {
        let mut scope = scope.clone();
        relmo.eval("<test>", &mut scope, code).map(|v| relmo.show(&v)).map_err(|e| e.message)
    })
}

/// The error message of `code` (panics if it succeeds).
fn error(code: &str) -> String {
    eval(code).map(|v| panic!("`{code}` returned {v} instead of an error")).unwrap_or_else(|e| e)
}

/// The value of `code`, shown (panics on an error).
fn value(code: &str) -> String {
    eval(code).unwrap_or_else(|e| panic!("`{code}` failed: {e}"))
}

fn assert_error(code: &str, words: &[&str]) {
    let e = error(code);
    for w in words {
        assert!(e.contains(w), "`{code}`: {e:?} should contain {w:?}");
    }
}

#[test]
fn a_non_finite_result_is_an_error_naming_the_function_and_the_place() {
    assert_error(
        "vec([1.5e308, 1.5e308]).norm()",
        &["norm: the result is not finite: result = inf"],
    );
    assert_error("(c0 * 1e308) * 1e308", &["`*`: the result is not finite: result["]);
    assert_error("days(1e305)", &["days: the result is not finite"]);
    // The same functions return ordinary values when they can.
    assert_eq!(value("vec([3e100, 4e100]).norm() / 1e100"), "5.0");
}

#[test]
fn non_finite_arguments_are_refused_with_their_name() {
    assert_error("m.constants([NAN, 0, 0, 0, 0, 0])", &["constants: x[0] must be finite, got NaN"]);
    assert_error("m.constants([0, 0, INF, 0, 0, 0])", &["x[2] must be finite, got inf"]);
    assert_error("m.state(c0, NAN)", &["state: t must be finite, got NaN"]);
    assert_error("deg(NAN)", &["deg: degrees must be finite"]);
    assert_error("let c = c0; c[3] = NAN; c", &["c[3] must be finite, got NaN"]);
    assert_error(
        "m.sweep([1, 1, 1, 1, 1, 1], #{ index: 0, values: [NAN], points: 3 })",
        &["sweep: option `values`[0] must be finite, got NaN"],
    );
    assert_error(
        "em.propagate([1.1, NAN, 0, 0, 0, 0], 1.0)",
        &["propagate: state[1] must be finite"],
    );
    assert_error("em.jacobi([NAN, 0, 0, 0, 0, 0])", &["jacobi: state[0] must be finite"]);
    assert_error("g.ellipse(NAN, 0.0, 10)", &["ellipse: eps must be finite, got NaN"]);
    assert_error(
        "m.lqr(c0, c0, #{ from: 0.0, to: 100.0, r: NAN })",
        &["lqr: r must be finite, got NaN"],
    );
}

#[test]
fn times_beyond_a_million_periods_are_refused_before_any_work() {
    // psi(1e308) returned inf entries, constants(x, 1e305) never returned, propagate(.., 1e308)
    // reported a step-size underflow at t = 0.
    let far = ["is more than 1e6 periods", "from the epoch 0 s"];
    assert_error("m.psi(1e308)", &[&["psi: t = 1e308 s"], &far[..]].concat());
    assert_error("m.state(c0, 1e300)", &far);
    assert_error("m.constants([0.1, 0, 0, 0, 0, 0], 1e305)", &far);
    assert_error("m.constants([0.1, 0, 0, 0, 0, 0], -1e305)", &far);
    assert_error("m.trajectory(c0, #{ orbits: 1e300, points: 3 })", &["`orbits` = 1e300"]);
    assert_error("em.propagate([1.1, 0, 0, 0, 0, 0], 1e308)", &["propagate: t = 1e308 TU"]);
    assert_error("em.correct(halo.state0, 1e308)", &["correct: period_tu = 1e308 TU"]);
    assert_error("g.target(1e300)", &["target: t = 1e300 TU"]);
    // Inside the span the functions answer: a thousand orbits of the chief.
    assert_eq!(value("m.psi(1000.0 * ch.period).to_array().len()"), "6");
}

#[test]
fn geometry_out_of_range_is_refused() {
    assert_error("g.ellipse(-1.0, 0.0, 3)", &["ellipse: eps = -1 is a size"]);
    let from = "#{ from: #{ eps: 1e-4 }";
    assert_error(&format!("g.natural({from}, revs: -1 }})"), &["natural: option `revs` = -1"]);
    assert_error(&format!("g.natural({from}, revs: 0 }})"), &["must be positive"]);
    assert_error(&format!("g.natural({from}, t1: 0.0 }})"), &["is t0: no motion"]);
    assert_error("em.jacobi([1.0 - em.mu, 0, 0, 0, 0, 0])", &["jacobi: state", "at a primary"]);
}

#[test]
fn inverses_are_judged_by_conditioning_not_by_scale() {
    // Scaled identities invert exactly whatever their scale; the product is the identity.
    for s in ["1e155", "1e-170", "3.0"] {
        let v = value(&format!(
            "let a = identity(4) * {s}; let b = inverse(a) * a; b[0][0] + b[3][3] - 2.0"
        ));
        assert_eq!(v.trim().parse::<f64>().unwrap(), 0.0, "scale {s}");
    }
    assert_error("inverse(mat([[1, 2], [2, 4]]))", &["singular matrix", "condition number"]);
    assert_error("inverse(identity(0))", &["non-empty square"]);
    // A NaN cannot enter a matrix to begin with.
    assert_error("let a = identity(3); a[1][1] = NAN; a", &["must be finite", "NaN"]);
    for code in ["identity(2) / INF", "identity(2) / 0", "vec([1, 2]) / 0.0", "vec([1, 2]) / INF"] {
        assert_error(code, &["divisor must be finite and nonzero"]);
    }
}

#[test]
fn chiefs_whose_period_overflows_or_whose_angles_are_absurd_are_refused() {
    let k = |extra: &str| {
        let a = if extra.starts_with("a:") { "" } else { "a: 8600.0," };
        format!("kepler(#{{ {a} e: 0.2, i: 0.3, f: 0.0, {extra} }})")
    };
    assert_error(&k("a: 1e308"), &["semi-major axis", "period inf s", "finite and nonzero"]);
    assert_error(&k("a: 1e-308"), &["semi-major axis", "mean motion inf rad/s"]);
    assert_error(&k("raan: 1e308"), &["raan = 1e308 rad is beyond +-1e7 rad"]);
    assert_error(&k("argp: -2e7"), &["argp = -2e7 rad"]);
    // Large but meaningful values still build: a geostationary-graveyard 1e6 km orbit and an
    // angle of a thousand turns, whose period and state are those of the wrapped angle.
    let t = value(&format!("{}.period", k("a: 1e6")));
    let expect = std::f64::consts::TAU * (1e18_f64 / 398600.4418).sqrt();
    assert!((t.parse::<f64>().unwrap() / expect - 1.0).abs() < 1e-12, "{t} vs {expect}");
    let d = value(&format!(
        "let a = {}; let b = {}; (a.state0 - b.state0).norm()",
        k("raan: 0.5 + deg(360000.0)"),
        k("raan: 0.5")
    ));
    assert!(d.parse::<f64>().unwrap() < 1e-6, "{d}");
}

#[test]
fn chief_and_plan_times_past_a_million_periods_are_refused() {
    let words = ["more than 1e6 periods", "from the epoch"];
    assert_error("ch.state_at(1e300)", &["state_at: t = 1e300 s"]);
    assert_error("ch.deputy(#{ de: 0.001 }, 1e308)", &["deputy: t = 1e308 s"]);
    assert_error("ch.stm(0, 1e308)", &["stm: t = 1e308 s"]);
    assert_error("ch.stm(-1e300, 0)", &["stm: t0 = -1e300 s"]);
    assert_error("propagate(ch, x0, #{ to: 1e300 })", &["option `to` = 1e300 s"]);
    let plan = "let p = m.two_burn(c0, c0 + [0, 0, 0, 0, 0.01, 0], 1000.0, 5000.0);";
    assert_error(&format!("{plan} p.apply(ch, #{{ to: 1e308 }})"), &["option `to` = 1e308 s"]);
    assert_error("m.two_burn(c0, c0, 0.0, 1e300)", &["t2 = 1e300 s"]);
    for code in ["ch.state_at(1e300)", "m.two_burn(c0, c0, 0.0, 1e300)"] {
        assert_error(code, &words);
    }
    // Within the span the answers are ordinary: a whole number of periods returns the epoch.
    let d = value("(ch.state_at(1000.0 * ch.period) - ch.state0).norm()");
    assert!(d.parse::<f64>().unwrap() < 1e-4, "{d} km after 1000 periods");
}

#[test]
fn absurd_targets_and_overflowing_spans_are_refused_by_the_planners() {
    let big = "[1e200, 0, 0, 0, 0, 0]";
    let span = "#{ from: 0.0, to: 10000.0, points: 20 }";
    assert_error(&format!("m.plan_impulsive(c0, {big}, {span})"), &["c_target[0] = 1e200"]);
    assert_error("m.two_burn(c0, [1e300, 0, 0, 0, 0, 0], 1000.0, 5000.0)", &["beyond +-1e12"]);
    assert_error("m.two_burn(c0 * 1e13, c0, 1000.0, 5000.0)", &["c0["]);
    assert_error(
        "m.plan_impulsive(c0, c0, #{ from: -1e308, to: 1e308, points: 20 })",
        &["the span to - from of from = -1e308 and to = 1e308 overflows"],
    );
    assert_error("m.plan_impulsive(c0, c0, #{ from: 0.0, to: 1e300, points: 20 })", &["1e6"]);
}

#[test]
fn singular_pairs_of_a_two_burn_scan_are_listed_apart() {
    // t2 - t1 one period: the position rows of the STM lose rank (B&S Section III.C).
    let scan = "let ms = ch.modes(\"spherical\"); let ct = [0.0, 0.0, 0.0, 0.0, 3.61, 0.0];
        let s = ms.two_burn_scan(c0, ct, #{ times: [1000.0, 1000.0 + ch.period, 2500.0] });";
    assert_eq!(value(&format!("{scan} s.total_dv.len()")), "2");
    assert_eq!(value(&format!("{scan} s.singular.len()")), "1");
    let t2 = value(&format!("{scan} s.singular[0].t2 - s.singular[0].t1 - ch.period"));
    assert!(t2.parse::<f64>().unwrap().abs() < 1e-9, "{t2}");
    // The best pair is a finite solve, equal to two_burn at its times.
    let best = value(&format!(
        "{scan} ms.two_burn(c0, ct, s.best.t1, s.best.t2).total_dv - s.best.total_dv"
    ));
    assert!(best.parse::<f64>().unwrap().abs() < 1e-12, "{best}");
}

#[test]
fn norms_do_not_underflow_and_tiny_inverses_say_they_overflow() {
    let n: f64 = value("vec([1e-200, 1e-200]).norm()").parse().unwrap();
    assert!((n / (2f64.sqrt() * 1e-200) - 1.0).abs() < 1e-15, "{n}");
    let n: f64 = value("vec([3e-320, 4e-320]).norm()").parse().unwrap();
    assert!((n / 5e-320 - 1.0).abs() < 1e-3, "{n}");
    assert_eq!(value("vec([3, 4]).norm()"), "5.0");
    assert_error("mat([[1e-320]]).inverse()", &["inverse: the inverse overflows", "row 0"]);
    assert_error("inverse(mat([[0, 0], [0, 1]]))", &["singular matrix"]);
}

#[test]
fn plot_series_need_arrays_and_tiny_mass_ratios_print_short() {
    assert_error(
        "plot(#{ file: \"never.svg\", series: [#{ x: 5, y: [6] }] })",
        &["series[0]: `x` = 5 is a number; a series needs an array or a Vec"],
    );
    assert_error(
        "plot(#{ file: \"never.svg\", series: [#{ x: [5], y: 6.0 }] })",
        &["`y` = 6.0 is a number"],
    );
    let s = value("cr3bp(#{ mu: 1e-300, lu: 384400.0, tu: 375190.0 }).to_string()");
    assert!(s.contains("mu = 1e-300,") && s.len() < 120, "{s}");
    assert!(value("em.to_string()").contains("mu = 0.0121505"), "{}", value("em.to_string()"));
}
