// Burnett & Schaub, Section III.B (Eq. 52-55): LQR tracking of a natural reference in c-space.
//
// The deputy of Table 1 tracks the planar non-drifting relative orbit of Section IV.C,
// c_r = (0, 0, 0, 0, 3.61, 0) km (normalised spherical modes). In c-space the error
// dc = c - c_r has no plant matrix (Eq. 52), so the LQT problem in x becomes an LQR in c
// with the Riccati equation K' = K B_c R^-1 B_c^T K - Q, K(tf) = S (Eq. 55), integrated
// backward; u = -R^-1 B_c^T K dc (Eq. 54). The paper gives no numbers for this; the checks
// are the properties of the solution: the simulated cost (Eq. 53) equals the Riccati
// prediction 1/2 dc0^T K(t0) dc0, the closed loop converges to the reference, and the
// continuous control costs more velocity than the fuel-optimal impulsive plan. These are
// self-consistency checks: the paper prints no number for Eq. 52-55.
//
// Weights (units of c: km; of u: km/s^2; over two orbits T): Q = I / T km^-2 s^-1,
// S = 100 I km^-2, R = 1e10 I (km/s^2)^-2 s^-1 -- the control term then weighs about as much
// as the state term (the cost breakdown is printed).

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let modes = chief.modes("spherical");
let c0 = modes.constants(chief.deputy(#{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) }));
let cr = [0.0, 0.0, 0.0, 0.0, 3.61, 0.0];
let T = chief.period;
let l = modes.lqr(c0, cr, #{ from: 0.0, to: 2.0 * T, q: 1.0 / T, s: 100.0, r: 1e10, samples: 401 });
print(l);
let k0 = l.k0;
let dc = l.dc;
let ts = l.times;

// Figures: dc(t) and the tracking error |x - x_r|.
let series = [];
for k in 0..6 {
    let ys = [];
    for d in dc { ys.push(d[k]); }
    series.push(#{ label: `dc${k + 1}`, x: ts, y: ys });
}
let xs = l.states();
let xr = l.reference();
let err = [];
for i in 0..xs.len() {
    let d = xs[i] - xr[i];
    err.push(vec([d[0], d[1], d[2]]).norm());
}
let umag = l.u.map(|u| u.norm() * 1e6);
let files = [
    plot(#{ file: "lqr_constants.svg", title: "LQR in c-space: dc(t) = c(t) - c_r",
        x_label: "t - t0 [s]", y_label: "dc [km]", series: series }),
    plot(#{ file: "lqr_tracking_error.svg", title: "LQR in c-space: tracking error and control",
        x_label: "t - t0 [s]", y_label: "|x - x_r| [km], |u| [mm/s^2]",
        series: [#{ label: "|r - r_ref| [km]", x: ts, y: err }, #{ label: "|u| [mm/s^2]", x: ts, y: umag }] }),
];
print("wrote " + files);

// The fuel-optimal impulsive plan over the same interval, for comparison.
let imp = modes.plan_impulsive(c0, cr, #{ from: 0.0, to: 2.0 * T, points: 200 });
print(`int |u| dt = ${to_mps(l.delta_v)} m/s (LQR) vs ${to_mps(imp.total_dv)} m/s (impulsive optimum, ${imp.count} burns)`);

let asym = 0.0;
for i in 0..6 { for j in 0..6 { asym = max(asym, abs(k0[i][j] - k0[j][i])); } }
invariant("Riccati K(t0) symmetric [relative]", asym / abs(k0[0][0]), 0.0, 1e-10);
invariant("Riccati K(t0) positive: dc0^T K dc0 > 0", if l.predicted_cost > 0.0 { 1 } else { 0 }, 1, 0);
invariant("simulated cost = 1/2 dc0^T K(t0) dc0 [relative]", (l.total_cost - l.predicted_cost) / l.predicted_cost, 0.0, 1e-6);
invariant("closed loop converges: |dc(tf)| / |dc(t0)|", dc[dc.len() - 1].norm() / dc[0].norm(), 0.0, 1e-2);
invariant("LQR velocity >= impulsive optimum", if l.delta_v >= imp.total_dv { 1 } else { 0 }, 1, 0);
