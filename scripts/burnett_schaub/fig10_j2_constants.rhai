// Burnett & Schaub, Fig. 10 (Sec. IV.B): the Keplerian modal constants under J2.
//
// The Table 1 chief (a 8600 km, e 0.2, i 25 deg, raan 0, argp 270.001 deg, f0 90 deg) and
// deputy (de 0.0002, di 0.02 deg, df 0.003 deg), normalised spherical modes (Eq. 26), Earth
// J2, 3 unperturbed periods. The modes are those of the unperturbed chief; Eq. 30,
// c' = Psi^-1 (A(t) - A*(t)) Psi c, is integrated with the J2 chief (A about the J2 chief,
// A* the Keplerian plant the modes solve). Readings:
// - x0 is the deputy's exact LVLH state in the J2 chief's frame (its omega_r moves c by
//   < 2e-3 km from the two-body Table 1 values);
// - the nonlinear J2 truth (chief and deputy propagated, c = Psi^-1 x) contains the
//   Keplerian nonlinearity as well; it is removed by subtracting the same truth with J2 off
//   (same x0), which leaves the J2 effect that Eq. 30 models;
// - "the range of each constant per orbit" is max - min over each unperturbed period;
//   "c5 and c6 move oppositely" is read as a correlation of their changes near -1.

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25), raan: 0, argp: deg(270.001), f: deg(90), j2: true });
let x0 = chief.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) });
let run = |model, j2| chief.osculating(x0, #{ model: model, j2: j2, orbits: 3, points: 1500, modes: "spherical" });

let lin = run.call("linear", true);       // Eq. 30
let stm = run.call("stm", true);          // linear STM about the J2 chief, mapped to c
let truth = run.call("truth", true);      // nonlinear J2 truth
let kepler_truth = run.call("truth", false);
let first = run.call("first_order", true);
let reinit = chief.osculating(x0, #{ orbits: 3, points: 1500, reinit_every: 1, modes: "spherical" });
print(lin);

// Range of each constant per orbit.
print("range of c_i over each unperturbed orbit [km] (Eq. 30):");
let ranges = lin.ranges();
for k in 0..ranges.len() {
    print("  orbit " + (k + 1) + ": " + ranges[k].map(|r| r.to_string().sub_string(0, 7)));
}
let growth = ranges[2][4] / ranges[0][4];
print("c5 range grows " + growth + "x from orbit 1 to orbit 3");

// c5 and c6 move oppositely.
let r56 = lin.correlation(4, 5);
let r56_steps = lin.increment_correlation(4, 5);
print("correlation of the changes of c5 and c6: " + r56 + " (increments: " + r56_steps + ")");

// Eq. 30 against the linear STM and against the truth.
let worst = |a| { let m = 0.0; for x in a { if x > m { m = x; } } m };
let vs_stm = worst.call((lin - stm).max_abs());
let j2_effect = truth - kepler_truth;                 // J2 truth, Keplerian nonlinearity removed
let vs_truth = (lin - lin.first - j2_effect).max_abs();
let raw = (lin - truth).max_abs();
print("max |Eq. 30 - STM| = " + vs_stm + " km");
print("max |Delta c (Eq. 30) - Delta c (J2 truth - two-body truth)| per constant [km]: " + vs_truth);
print("  (raw Eq. 30 - J2 truth, Keplerian nonlinearity included: " + raw + ")");
print("  J2 change of c (Eq. 30): " + lin.max_abs_change());
let vs_first = (first - lin).max_abs();
print("first-order expansion (Eq. 50) - Eq. 30 [km]: " + vs_first);
let re_ranges = reinit.ranges();
let re_growth = re_ranges[2][4] / re_ranges[0][4];
print("re-initialised every orbit: c5 range orbit 3 / orbit 1 = " + re_growth);

// Figures and data.
print("wrote " + plot_constants([lin, truth], "fig10_j2_constants.svg", #{
    title: "Fig. 10: modal constants with J2 (Table 1, 3 orbits)",
    labels: ["Eq. 30 (linear, J2 chief)", "nonlinear J2 truth"] }));
print("wrote " + plot_constants([lin - lin.first, j2_effect], "fig10_j2_effect.svg", #{
    title: "J2 change of c",
    labels: ["Eq. 30", "J2 truth - two-body truth"], changes: true }));
print("wrote " + plot_constants([lin, reinit], "fig10_reinit.svg", #{
    title: "Eq. 30, re-initialised modes",
    labels: ["one set of modes", "re-initialised every orbit"] }));
print("wrote " + lin.write_csv("fig10_j2_constants.csv"));

// Paper checks: Table 1 (the initial constants), half a unit of the last printed digit.
let c0 = lin.first;
check("Table 1 c1 [km]", c0[0], 4.3, 0.05);       // Table 1, "Modal Constants": c = (4.3, ...)
check("Table 1 c2 [km]", c0[1], 0.0, 0.05);       // Table 1, "Modal Constants": c = (., 0.0, ...)
check("Table 1 c3 [km]", c0[2], 7.07, 0.005);     // Table 1, "Modal Constants": c = (., ., 7.07, ...)
check("Table 1 c4 [km]", c0[3], 3.60, 0.005);     // Table 1, "Modal Constants": c = (..., 3.60, ., .)
check("Table 1 c5 [km]", c0[4], 3.61, 0.005);     // Table 1, "Modal Constants": c = (..., 3.61, .)
check("Table 1 c6 [km]", c0[5], -0.014, 0.0005);  // Table 1, "Modal Constants": c = (..., -0.014)
// Fig. 10 has no printed numbers: its prose ("small oscillations ... grow", "opposing
// behaviors of c5 and c6", re-initialisation) is restated as self-consistency checks.
invariant("c5, c6 move oppositely: corr(dc5, dc6) near -1", r56, -1.0, 0.1);
invariant("oscillations grow: c5 range orbit 3 > 2x orbit 1 (1 = yes)", if growth > 2.0 { 1 } else { 0 }, 1, 0);
invariant("Eq. 30 = linear STM about the J2 chief [km]", vs_stm, 0.0, 1e-7);
// Eq. 30 is linear in the J2 effect about the Keplerian relative motion; the cross terms it
// neglects (J2 x Keplerian nonlinearity) are of relative size (n t) rho / r_p over 3 orbits.
let changes = lin.max_abs_change();
let biggest = changes.reduce(|a, x| max(a, x), 0.0);
let cross = 3.0 * 2.0 * deg(180.0) * 6.5 / (chief.a * (1.0 - chief.e));
print("cross-term bound: " + cross + " x the largest J2 change " + biggest + " km");
invariant("Eq. 30 = J2 truth - two-body truth [km]", worst.call(vs_truth), 0.0, cross * biggest);
invariant("re-initialising every orbit stops the growth (c5 range ratio)", re_growth, 1.0, 0.05);
