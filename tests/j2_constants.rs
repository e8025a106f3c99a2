//! B&S Sec. II.B, III.A, IV.B (Eq. 29-33, 47-51; Fig. 10): modal constants as osculating
//! states under J2, for the Table 1 chief and deputy over 3 unperturbed periods.

use crate::common::{table1_chief, table1_delta};
use relmo::astro::constants::EARTH;
use relmo::astro::dynamics::j2::J2Gravity;
use relmo::astro::dynamics::relative::plant_at;
use relmo::astro::dynamics::twobody::TwoBody;
use relmo::astro::dynamics::Dynamics;
use relmo::astro::dynamics::GravityModel;
use relmo::astro::elements::oe_diff::{deputy_lvlh_at_epoch, DeltaElements};
use relmo::astro::integrate::Options;
use relmo::astro::kepler::chief::KeplerChief;
use relmo::astro::kepler::Elements;
use relmo::astro::modes::kepler::SphericalModes;
use relmo::astro::modes::osculating::history::{
    history, ConstantsHistory, HistorySpec, ModesFactory,
};
use relmo::astro::modes::osculating::{Model, Osculating};
use relmo::astro::modes::{FundamentalSolutions, Normalized};
use relmo::astro::{Result, Vec3, Vec6};

fn modes_about(el: &Elements, t0: f64) -> Result<Box<dyn FundamentalSolutions>> {
    Ok(Box::new(Normalized::new(SphericalModes::new(el, EARTH.mu, t0)?)?))
}

const FACTORY: &ModesFactory = &modes_about;

fn period() -> f64 {
    table1_chief().period(EARTH.mu)
}

/// The deputy of Table 1 in the LVLH frame of the chief under `g` (J2 adds omega_r).
fn x0<G: GravityModel>(g: &G) -> Vec6 {
    deputy_lvlh_at_epoch(g, &table1_chief(), &table1_delta()).unwrap()
}

fn run<G: GravityModel + Dynamics>(
    g: &G,
    x0: &Vec6,
    model: Model,
    reinit: Vec<f64>,
) -> ConstantsHistory {
    let spec = HistorySpec {
        model,
        t_end: 3.0 * period(),
        points: 600,
        reinit,
        opts: Options::with_tol(1e-13, 1e-13),
    };
    history(g, &table1_chief(), 0.0, x0, FACTORY, &spec).unwrap()
}

fn max_of(v: &Vec6) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

#[test]
fn reference_plant_is_the_two_body_plant_at_the_kepler_chief() {
    let r = KeplerChief::two_body(&table1_chief(), EARTH.mu, 0.0).unwrap();
    for k in 0..7 {
        let t = k as f64 * 0.47 * period();
        let a = r.plant(t).unwrap();
        let b = plant_at(&TwoBody::new(EARTH.mu), &r.state_at(t).unwrap());
        // Round-off of the rotation-matrix route (entries ~ n^2 ~ 1e-6 s^-2).
        assert!((a - b).abs().max() < 1e-18, "t = {t}: {:e}", (a - b).abs().max());
    }
}

#[test]
fn constants_stay_constant_without_j2() {
    let g = TwoBody::new(EARTH.mu);
    let x = x0(&g);
    let h = run(&g, &x, Model::Linear, vec![]);
    let drift = max_of(&h.max_abs_change());
    println!("J2 off, Eq. 30: max |c(t) - c0| over 3 orbits = {drift:.3e} km");
    // c changes only through the integration error of the chief (rtol 1e-13).
    assert!(drift < 1e-10, "{drift:e}");
    // c-dot vanishes along the (integrated) Keplerian chief.
    let m = modes_about(&table1_chief(), 0.0).unwrap();
    let reference = KeplerChief::two_body(&table1_chief(), EARTH.mu, 0.0).unwrap();
    let osc =
        Osculating::new(m.as_ref(), reference, &g, &table1_chief().to_state(EARTH.mu)).unwrap();
    let c0 = osc.constants0(&x).unwrap();
    let sol = osc.linear(&c0, 3.0 * period(), &Options::with_tol(1e-13, 1e-13), None).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..=60 {
        let t = k as f64 * period() / 20.0;
        let cd = osc.rate_linear(t, &sol.chief_at(t).unwrap(), &c0, &Vec3::zeros()).unwrap();
        worst = worst.max(cd.norm());
    }
    println!("J2 off: max |c-dot| = {worst:.3e} km/s");
    // The natural scale of c-dot is |c| n ~ 1e-2 km/s; round-off of A - A* leaves ~1e-16.
    assert!(worst < 1e-14, "{worst:e}");
}

#[test]
fn eq30_agrees_with_the_linear_stm_about_the_j2_chief() {
    let g = J2Gravity::earth();
    let x = x0(&g);
    let lin = run(&g, &x, Model::Linear, vec![]);
    let stm = run(&g, &x, Model::Stm, vec![]);
    let d = max_of(&lin.difference(&stm).unwrap().max_abs());
    println!("Eq. 30 vs STM mapped to c: {d:.3e} km");
    assert!(d < 1e-7, "{d:e}");
}

/// Delta c of Eq. 30 and of the J2 truth with the Keplerian nonlinearity removed
/// ((c_truth,J2 - c_truth,two-body), both from the same x0), and their largest difference.
fn j2_effects(scale: f64) -> (ConstantsHistory, ConstantsHistory, f64) {
    let g = J2Gravity::earth();
    let d = table1_delta();
    let d = DeltaElements::new(0.0, d.de * scale, d.di * scale, 0.0, 0.0, d.df * scale).unwrap();
    let x = deputy_lvlh_at_epoch(&g, &table1_chief(), &d).unwrap();
    let lin = run(&g, &x, Model::Linear, vec![]);
    let truth = run(&g, &x, Model::Truth, vec![]);
    let kepler = run(&TwoBody::new(EARTH.mu), &x, Model::Truth, vec![]);
    let c0 = lin.constants[0];
    let lin_effect =
        ConstantsHistory { constants: lin.constants.iter().map(|c| c - c0).collect(), ..lin };
    let truth_effect = truth.difference(&kepler).unwrap();
    let err = max_of(&lin_effect.difference(&truth_effect).unwrap().max_abs());
    (lin_effect, truth_effect, err)
}

#[test]
fn eq30_agrees_with_the_j2_truth_once_the_keplerian_nonlinearity_is_removed() {
    let (lin, truth, err) = j2_effects(1.0);
    let change = max_of(&lin.max_abs());
    println!(
        "Table 1, 3 orbits: J2 change of c up to {change:.4} km; Eq. 30 vs truth {err:.3e} km"
    );
    // Measured: 0.0222 km (in c5) against a J2 change of 2.62 km (0.85 %).
    assert!(err < 0.03, "{err:e}");
    // The residual is the J2 x Keplerian-nonlinearity cross term: second order in the
    // separation (half the separation, a quarter of the residual; measured ratio 4.00).
    let (_, _, err_half) = j2_effects(0.5);
    let ratio = err / err_half;
    println!("residual ratio for half the separation: {ratio:.3}");
    assert!((3.6..4.4).contains(&ratio), "{ratio}");
    // B&S Fig. 10: c5 and c6 move oppositely, in the linear model and in the truth.
    for (what, h) in [("Eq. 30", &lin), ("truth", &truth)] {
        let r = h.correlation(4, 5).unwrap();
        let ri = h.increment_correlation(4, 5).unwrap();
        println!("{what}: corr(dc5, dc6) = {r:.4}, increments {ri:.4}");
        assert!(r < -0.95 && ri < -0.95, "{what}: {r} {ri}");
    }
}

#[test]
fn initial_constants_are_table_1() {
    let g = J2Gravity::earth();
    let c0 = run(&g, &x0(&g), Model::Linear, vec![]).constants[0];
    // Printed digits of Table 1; the J2 frame (omega_r) moves c by < 2e-3 km.
    let table = [4.3, 0.0, 7.07, 3.60, 3.61, -0.014];
    let tol = [0.05, 0.005, 0.005, 0.005, 0.005, 0.0005];
    for k in 0..6 {
        assert!((c0[k] - table[k]).abs() <= tol[k], "c{} = {} vs {}", k + 1, c0[k], table[k]);
    }
}

#[test]
fn eq29_integrated_is_the_nonlinear_truth() {
    let g = J2Gravity::earth();
    let x = x0(&g);
    let nl = run(&g, &x, Model::Nonlinear, vec![]);
    let truth = run(&g, &x, Model::Truth, vec![]);
    let d = max_of(&nl.difference(&truth).unwrap().max_abs());
    println!("Eq. 29 vs truth: {d:.3e} km");
    // Two independent integrations at rtol 1e-13 of 8600 km orbits: ~1e-13 * 8600 km * growth.
    assert!(d < 1e-6, "{d:e}");
}

#[test]
fn first_order_expansion_error_is_second_order_in_j2() {
    let err = |f: f64| {
        let g = J2Gravity { j2: EARTH.j2 * f, ..J2Gravity::earth() };
        let x = x0(&g);
        let lin = run(&g, &x, Model::Linear, vec![]);
        let fo = run(&g, &x, Model::FirstOrder, vec![]);
        (max_of(&fo.difference(&lin).unwrap().max_abs()), max_of(&lin.max_abs_change()))
    };
    let (e1, change) = err(1.0);
    let (e2, _) = err(2.0);
    println!(
        "first order vs Eq. 30: {e1:.4} km of a {change:.3} km change; ratio at 2 J2 {:.3}",
        e2 / e1
    );
    // Measured 0.103 km (in c5, 4 % of the change) and ratio 3.98.
    assert!(e1 < 0.15 && (3.6..4.4).contains(&(e2 / e1)), "{e1} {e2}");
}

#[test]
fn reinitialisation_maps_c_across_and_stops_the_growth() {
    let g = J2Gravity::earth();
    let x = x0(&g);
    let t = period();
    let plain = run(&g, &x, Model::Linear, vec![]);
    let re = run(&g, &x, Model::Linear, vec![t, 2.0 * t]);
    // The relative state is the same: only its decomposition changed.
    let dx = re.states.iter().zip(&plain.states).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    println!("state difference with re-initialisation: {dx:.3e} km");
    assert!(dx < 1e-9, "{dx:e}");
    assert_eq!(re.segment.last(), Some(&2));
    // Without re-initialisation the c5 oscillation grows (0.47, 1.45, 2.99 km per orbit);
    // with new modes every orbit it stays at the first orbit's size.
    let (p, r) = (plain.per_orbit_ranges(), re.per_orbit_ranges());
    println!(
        "c5 range per orbit: plain {:.3} {:.3} {:.3}; re-initialised {:.3} {:.3} {:.3}",
        p[0][4], p[1][4], p[2][4], r[0][4], r[1][4], r[2][4]
    );
    assert!(p[2][4] > 5.0 * p[0][4]);
    assert!(r.iter().all(|o| o[4] < 1.05 * r[0][4]));
}

mod bindings {
    use relmo::script::{Relmo, Settings};
    use rhai::Scope;

    const SETUP: &str = "let chief = kepler(#{ a: 8600, e: 0.2, i: deg(25), argp: deg(270.001), f: deg(90), j2: true });
        let x0 = chief.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) });";

    fn eval(code: &str) -> Result<String, String> {
        let out = crate::common::scratch("j2");
        let r = Relmo::new(Settings { out_dir: out.to_path_buf(), ..Settings::default() });
        r.eval("<t>", &mut Scope::new(), &format!("{SETUP} {code}"))
            .map(|v| r.show(&v))
            .map_err(|e| e.to_string())
    }

    #[test]
    fn osculating_history_from_a_script() {
        let corr =
            eval("chief.osculating(x0, #{ orbits: 3, points: 300, modes: \"spherical\" }).correlation(4, 5)").unwrap();
        assert!(corr.parse::<f64>().unwrap() < -0.95, "{corr}");
        let csv = eval("chief.osculating(x0, #{ points: 3 }).to_csv()").unwrap();
        assert!(
            csv.starts_with(
                "t_s,c1_km,c2_km,c3_km,c4_km,c5_km,c6_km,x_km,y_km,z_km,xdot_km_s,ydot_km_s,\
                 zdot_km_s,segment\n"
            ),
            "{csv}"
        );
        assert_eq!(csv.lines().count(), 4, "{csv}");
        assert!(!csv.contains('#'), "{csv}");
        let n = eval(
            "let h = chief.osculating(x0, #{ reinit_every: 0.5, points: 11 }); h.reinit.len()",
        );
        assert_eq!(n.unwrap(), "1");
    }

    #[test]
    fn bad_options_are_refused_with_the_reason() {
        let e = eval("chief.osculating(x0, #{ orbit: 3 })").unwrap_err();
        assert!(e.contains("unknown option `orbit`") && e.contains("<t>:"), "{e}");
        let e = eval("chief.osculating(x0, #{ model: \"exact\" })").unwrap_err();
        assert!(e.contains("unknown model \"exact\"") && e.contains("truth"), "{e}");
        let e = eval("chief.osculating(x0, #{ modes: \"cw\" })").unwrap_err();
        assert!(e.contains("modes: \"roe\""), "{e}");
        // The option the message suggests then works.
        assert!(eval("chief.osculating(x0, #{ modes: \"roe\" })").is_ok());
        let e = eval("chief.osculating(x0, #{ modes: \"sph\" })").unwrap_err();
        assert!(e.contains("known: roe, spherical, cartesian, cw"), "{e}");
        let e = eval("chief.osculating(x0, #{ reinit: [1e9] })").unwrap_err();
        assert!(e.contains("re-initialisation time"), "{e}");
        let e = eval("chief.osculating(x0).write_csv(\"../x.csv\")").unwrap_err();
        assert!(e.contains("`..` is refused"), "{e}");
        let e =
            eval("chief.osculating(x0, #{ points: 10 }) - chief.osculating(x0, #{ points: 11 })")
                .unwrap_err();
        assert!(e.contains("same sample times"), "{e}");
    }
}
