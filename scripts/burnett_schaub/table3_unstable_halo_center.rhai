// Burnett & Schaub, Table 3 and Fig. 18: from the chief (dx = 0) to the center mode psi3 near
// the unstable northern L2 halo.
//
// Table 3 prints: c0 = 0 -> c* = (0, 0, 0.3, 0, 0, 0) alpha, alpha = 5.2e-6; maneuver interval
// tau in [1.90, 5.08]; times 1.903, 2.538, 3.595, 3.807, 4.864; maneuvers (alpha)
// (-0.035, -0.007, 0.052), (-0.148, 0.278, 0.052), (0.028, 0.002, -0.068),
// (0.028, -0.035, -0.101), (-0.001, 0, 0.0005).
//
// Readings (REPRO.md): T = 14.676 d is rounded: the member with omega1 = 0.1288; modes ordered
// trivial, drift, center, center, stable, unstable; v1 = +f/|f| (relmo's default); epoch at
// apolune. Candidate times t_k = k s T/16, k = 9..23, on two grids: s = 1 as the paper
// describes it, and the stretched s = 1.00125, which reproduces every printed time and every
// printed dv component to its last digit, and the interval ends (5.08 = 24 s T/16). The
// printed digits are checked on the stretched grid. Known about the stretch: the printed
// times bound s to a narrow window (printed below); a different period would move omega1
// (0.1288 / s = 0.1286). Not known: why the authors' grid is stretched.
//
// Fig. 18: the paper says the control reaches psi3 "but small residual error projected into
// the unstable subspace results in a subsequent need for correction, so the trajectory
// departs from the target mode". The nonlinear CR3BP run is drawn long enough (2.8 T) for
// that departure to show; the linear model stays on psi3 by construction.

let em = cr3bp("earth-moon");
let alpha = 5.2e-6;
let halo = em.halo(#{ l: 2, branch: "north", frequency: 0.1288 });
let modes = halo.modes();
let T = halo.period;
print(halo);
let c0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
let ct = [0.0, 0.0, 0.3 * alpha, 0.0, 0.0, 0.0];
let s = 1.00125;
fn grid(T, s) { let t = []; for k in 9..=23 { t.push(k * s * T / 16.0); } t }
let plain = modes.plan_impulsive(c0, ct, #{ times: grid(T, 1.0) });
let plan = modes.plan_impulsive(c0, ct, #{ times: grid(T, s) });
plan.to_json("table3_plan.json");

// Both grids against the print.
fn r4(x) { (x * 10000.0).round() / 10000.0 }
fn v4(v) { `(${r4(v[0])}, ${r4(v[1])}, ${r4(v[2])})` }
fn pad(x, n) { let t = `${x}`; while t.len() < n { t += " "; } t }
let tp = [1.903, 2.538, 3.595, 3.807, 4.864];
let dvp = [[-0.035, -0.007, 0.052], [-0.148, 0.278, 0.052], [0.028, 0.002, -0.068],
           [0.028, -0.035, -0.101], [-0.001, 0.0, 0.0005]];
print(`${pad("Table 3", 14)} | ${pad("paper", 24)} | ${pad("grid s = 1", 28)} | grid s = ${s}`);
for i in 0..5 {
    let a = plain.burns[i]; let b = plan.burns[i];
    print(`${pad("tau" + (i + 1), 14)} | ${pad(tp[i], 24)} | ${pad(r4(a.t) + " (" + r4(a.t - tp[i]) + ")", 28)} | ${r4(b.t)} (${r4(b.t - tp[i])})`);
    print(`${pad("dv" + (i + 1) + " / alpha", 14)} | ${pad(v4(dvp[i]), 24)} | ${pad(v4(a.dv / alpha), 28)} | ${v4(b.dv / alpha)}`);
}
print(`${pad("interval", 14)} | ${pad("[1.90, 5.08]", 24)} | ${pad("[" + r4(9.0 * T / 16.0) + ", " + r4(24.0 * T / 16.0) + "]", 28)} | [${r4(9.0 * s * T / 16.0)}, ${r4(24.0 * s * T / 16.0)}]`);
let worst1 = 0.0;
for i in 0..5 { let d = plain.burns[i].dv / alpha; for j in 0..3 { worst1 = max(worst1, abs(d[j] - dvp[i][j])); } }
print(`on s = 1 the times are ${r4(tp[0] - plain.burns[0].t)} to ${r4(tp[4] - plain.burns[4].t)} early and dv misses by up to ${r4(worst1)} alpha`);
let lo = 0.0; let hi = 10.0;
for i in 0..5 {
    let k = (tp[i] / (T / 16.0)).round();
    lo = max(lo, (tp[i] - 0.0005) / (k * T / 16.0));
    hi = min(hi, (tp[i] + 0.0005) / (k * T / 16.0));
}
print(`the printed times bound the stretch to s in [${lo}, ${hi}]`);

// Fig. 18 (rotating frame, LU about the chief), with the nonlinear CR3BP run.
let tf = 2.8 * T;
let applied = plan.apply(em, halo.state0, #{ from: 0.0, to: tf, points: 1400 });
let nl = applied.nonlinear.map(|x| [x[0], x[1], x[2]]);
let lin = applied.linear;
let depart = ();
for i in 0..lin.len() {
    let d = applied.nonlinear[i] - lin[i];
    if depart == () && vec([d[0], d[1], d[2]]).norm() > 0.03 * alpha { depart = applied.times[i]; }
}
print(`nonlinear CR3BP - linear at tau = ${r4(tf)}: ${r4(applied.position_residual / alpha)} alpha; it exceeds 0.03 alpha (10 % of c3*) from tau = ${r4(depart)} (${r4(depart / T)} T) on`);
let ts = linspace(0.0, tf, 1400);
let tgt = [];
for t in ts { let b = modes.state(ct, t); tgt.push([b[0], b[1], b[2]]); }
let ctl = plan.states(ts).map(|x| [x[0], x[1], x[2]]);
let bx = plan.states(plan.burns.map(|b| b.t)).map(|x| [x[0], x[1], x[2]]);
print("wrote " + plot(#{ kind: "3d", file: "fig18_center_mode_control.svg",
    title: "Fig. 18: control to psi3, unstable L2 halo (Earth-Moon), 2.8 orbits",
    x_label: "x (rotating) [LU]", y_label: "y (rotating) [LU]", z_label: "z (rotating) [LU]", equal: true,
    series: [#{ label: "target psi3", points: tgt, color: "orange", width: 3 },
             #{ label: "controlled (linear)", points: ctl, style: "dashed", color: "black" },
             #{ label: "controlled (nonlinear CR3BP)", points: nl, color: "#9467bd", width: 1 }],
    markers: [#{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 6 },
              #{ label: "burns", points: bx, shape: "dot", color: "red", size: 5 }] }));

// Paper checks on the stretched grid: half a unit of the last printed digit. A printed "0"
// is checked at the 3-decimal precision of its neighbours (tighter than its own digit).
let d = plan.burns.map(|b| b.dv / alpha);
check("Table 3: number of burns", plan.count, 5, 0);  // Table 3, "Maneuver times": 5 times tau_1..tau_5
check("Table 3 interval start (9 s T/16)", 9.0 * s * T / 16.0, 1.90, 0.005);  // Table 3, "Maneuver interval": 1.90
check("Table 3 interval end (24 s T/16)", 24.0 * s * T / 16.0, 5.08, 0.005);  // Table 3, "Maneuver interval": 5.08
check("Table 3 tau1", plan.burns[0].t, 1.903, 0.0005);  // Table 3, "Maneuver times": tau_1 = 1.903
check("Table 3 tau2", plan.burns[1].t, 2.538, 0.0005);  // Table 3, "Maneuver times": tau_2 = 2.538
check("Table 3 tau3", plan.burns[2].t, 3.595, 0.0005);  // Table 3, "Maneuver times": tau_3 = 3.595
check("Table 3 tau4", plan.burns[3].t, 3.807, 0.0005);  // Table 3, "Maneuver times": tau_4 = 3.807
check("Table 3 tau5", plan.burns[4].t, 4.864, 0.0005);  // Table 3, "Maneuver times": tau_5 = 4.864
check("Table 3 dv1[0] / alpha", d[0][0], -0.035, 0.0005);  // Table 3, "Resulting maneuvers": dv1 = (-0.035, ., .)
check("Table 3 dv1[1] / alpha", d[0][1], -0.007, 0.0005);  // Table 3, "Resulting maneuvers": dv1 = (., -0.007, .)
check("Table 3 dv1[2] / alpha", d[0][2], 0.052, 0.0005);   // Table 3, "Resulting maneuvers": dv1 = (., ., 0.052)
check("Table 3 dv2[0] / alpha", d[1][0], -0.148, 0.0005);  // Table 3, "Resulting maneuvers": dv2 = (-0.148, ., .)
check("Table 3 dv2[1] / alpha", d[1][1], 0.278, 0.0005);   // Table 3, "Resulting maneuvers": dv2 = (., 0.278, .)
check("Table 3 dv2[2] / alpha", d[1][2], 0.052, 0.0005);   // Table 3, "Resulting maneuvers": dv2 = (., ., 0.052)
check("Table 3 dv3[0] / alpha", d[2][0], 0.028, 0.0005);   // Table 3, "Resulting maneuvers": dv3 = (0.028, ., .)
check("Table 3 dv3[1] / alpha", d[2][1], 0.002, 0.0005);   // Table 3, "Resulting maneuvers": dv3 = (., 0.002, .)
check("Table 3 dv3[2] / alpha", d[2][2], -0.068, 0.0005);  // Table 3, "Resulting maneuvers": dv3 = (., ., -0.068)
check("Table 3 dv4[0] / alpha", d[3][0], 0.028, 0.0005);   // Table 3, "Resulting maneuvers": dv4 = (0.028, ., .)
check("Table 3 dv4[1] / alpha", d[3][1], -0.035, 0.0005);  // Table 3, "Resulting maneuvers": dv4 = (., -0.035, .)
check("Table 3 dv4[2] / alpha", d[3][2], -0.101, 0.0005);  // Table 3, "Resulting maneuvers": dv4 = (., ., -0.101)
check("Table 3 dv5[0] / alpha", d[4][0], -0.001, 0.0005);  // Table 3, "Resulting maneuvers": dv5 = (-0.001, ., .)
check("Table 3 dv5[1] / alpha", d[4][1], 0, 0.0005);       // Table 3, "Resulting maneuvers": dv5 = (., 0, .)
check("Table 3 dv5[2] / alpha", d[4][2], 0.0005, 0.00005); // Table 3, "Resulting maneuvers": dv5 = (., ., 0.0005)

// Self-consistency.
let printed_total = dvp.reduce(|a, v| a + vec(v).norm(), 0.0);
// The printed components carry +-0.0005 each: 5 x sqrt(3) x 0.0005 on the sum of norms.
invariant("Table 3 total dv / alpha vs the sum of the printed |dv| (derived)", plan.total_dv / alpha, printed_total, 5.0 * sqrt(3.0) * 0.0005);
invariant("same burn count on the grid s = 1", plain.count, 5, 0);
invariant("primal - dual [relative]", plan.gap, 0.0, 1e-6);
invariant("linear model reaches c* [relative]", plan.target_error, 0.0, 1e-7);
// Fig. 18's departure: the nonlinear run leaves psi3 within the 2.8 orbits drawn, after the
// last burn (tau = 4.86) and not before 2 orbits (where it is still ~1e-3 alpha).
invariant("Fig. 18: nonlinear run departs (> 0.03 alpha) after 2 T [T]", if depart == () { 0.0 } else { depart / T }, 2.5, 0.5);
