//! The numerical core through the script surface: `kepler(#{...})` and `cr3bp(name)`,
//! with values checked against the core and errors checked for their positions.

use relmo::script::{Relmo, ScriptError, Settings};
use rhai::{Dynamic, Scope};

fn run(code: &str) -> Result<Dynamic, ScriptError> {
    Relmo::new(Settings::default()).eval("<t>", &mut Scope::new(), code)
}

fn float(code: &str) -> f64 {
    match run(code) {
        Ok(v) => v.as_float().unwrap_or_else(|_| panic!("{code} gave {v:?}")),
        Err(e) => panic!("{code}: {e}"),
    }
}

const CHIEF: &str =
    "let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), raan: 0, argp: deg(270.001), f: deg(90) });";

#[test]
fn kepler_period_and_states() {
    // T = 2 pi sqrt(a^3 / mu) with the Earth of REPRO.md.
    let expected = 2.0 * std::f64::consts::PI * (8600f64.powi(3) / 398_600.441_8).sqrt();
    assert!((float(&format!("{CHIEF} c.period")) - expected).abs() < 1e-9);
    // One period later the two-body chief is back where it started (Kepler's equation).
    let back = float(&format!("{CHIEF} (c.state_at(c.period) - c.state0).norm()"));
    assert!(back < 1e-8, "{back}");
    // With J2 the orbit does not close after one osculating period (nodal regression,
    // apsidal drift): the miss is kilometres, not round-off.
    let j2 = float(
        "let c = kepler(#{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90), j2: true }); (c.state_at(c.period) - c.state0).norm()",
    );
    assert!(j2 > 1.0 && j2 < 200.0, "{j2}");
}

#[test]
fn the_table1_deputy_and_the_stm() {
    // The Table 1 deputy's exact LVLH state: radial offset and along-track of a few hundred
    // metres, as the core tests state (-0.6018, 0.4323, 2.0e-4) km.
    let x = format!("{CHIEF} let x = c.deputy(#{{ de: 0.0002, di: deg(0.02), df: deg(0.003) }});");
    assert!((float(&format!("{x} x[0]")) + 0.6018).abs() < 1e-4);
    assert!((float(&format!("{x} x[1]")) - 0.4323).abs() < 1e-4);
    // The linear STM over one orbit maps the deputy close to its exact state one orbit later:
    // the residual is the second-order term (~1e-2 km for this deputy).
    let miss = float(&format!(
        "{x} let xt = c.deputy(#{{ de: 0.0002, di: deg(0.02), df: deg(0.003) }}, c.period); (c.stm(0, c.period) * x - xt).norm()"
    ));
    assert!(miss > 1e-4 && miss < 5e-2, "{miss}");
    // Phi(t, t0) Phi(t0, t) = I.
    let id = float(&format!("{CHIEF} let p = c.stm(0, 1000) * c.stm(1000, 0); (p - identity(6)).to_array().reduce(|s, r| s + r.reduce(|a, x| a + x.abs(), 0.0), 0.0)"));
    assert!(id < 1e-9, "{id}");
}

#[test]
fn cr3bp_systems_points_and_jacobi() {
    assert!((float("cr3bp(\"earth-moon\").lpoint(1)[0]") - 0.836915125772357).abs() < 1e-12);
    assert!((float("cr3bp(\"earth-moon\").lpoint(2)[0]") - 1.155682165444884).abs() < 1e-12);
    assert!((float("cr3bp(\"earth-moon\").tu") - 375_190.25).abs() < 1e-9);
    // The stable L2 halo of B&S (T = 9.504 d) closes after one period, with its Jacobi constant.
    let halo = "let em = cr3bp(\"earth-moon\"); let x0 = [1.070065584137696, 0, 0.201560570477268, 0, -0.186035812031924, 0];";
    assert!(
        float(&format!("{halo} (em.propagate(x0, 2.188611244561926) - vec(x0)).norm()")) < 1e-9
    );
    assert!((float(&format!("{halo} em.jacobi(x0)")) - 3.016808001123355).abs() < 1e-12);
    assert!((float(&format!("{halo} em.tu_to_days(2.188611244561926)")) - 9.504).abs() < 5e-4);
    let n = float(&format!("{halo} em.trajectory(x0, 2.188611244561926, 50).len().to_float()"));
    assert_eq!(n, 50.0);
}

#[test]
fn bad_input_is_a_positioned_error() {
    let cases = [
        (
            "let x = 1;\nkepler(#{ a: 8600, e: 1.0, i: 0 })",
            2,
            "eccentricity e = 1 must satisfy 0 <= e < 1",
        ),
        ("kepler(#{ a: 0, e: 0.1, i: 0 })", 1, "semi-major axis a = 0 km must be positive"),
        (
            "kepler(#{ a: 7000, e: 0.1, i: -0.1 })",
            1,
            "inclination i = -0.1 rad must satisfy 0 <= i <= pi",
        ),
        ("let n = 0.0 / 0.0;\nkepler(#{ a: n, e: 0.1, i: 0 })", 2, "must be finite"),
        ("kepler(#{ a: 7000, e: 0.1, i: 0, body: \"mars\" })", 1, "unknown body \"mars\""),
        ("kepler(#{ a: 7000, i: 0 })", 1, "missing option `e`"),
        ("cr3bp(\"earth-mars\")", 1, "unknown system \"earth-mars\""),
        ("cr3bp(#{ mu: 0.7, lu: 1, tu: 1 })", 1, "mu = 0.7 must satisfy 0 < mu <= 0.5"),
        ("cr3bp(\"earth-moon\").lpoint(6)", 1, "k = 6 must be 1..5"),
        ("cr3bp(\"earth-moon\").jacobi([1, 2])", 1, "must have 6 components, got 2"),
    ];
    for (code, line, text) in cases {
        let err = run(code).expect_err(code);
        assert_eq!(err.line, Some(line), "{code}: {err}");
        assert!(err.column.is_some(), "{code}: {err}");
        assert!(err.message.contains(text), "{code}: {err}");
    }
}
