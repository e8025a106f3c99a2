// Burnett & Schaub, Table 4 and Fig. 19: regulation from the trivial mode to the chief near
// the unstable northern L2 halo.
//
// Table 4 prints: c0 = (0.2, 0, 0, 0, 0, 0) alpha, dx0 = (0., -0.127, 0, -0.117, 0, -0.1)
// alpha -> c* = 0; maneuver interval tau in [1.90, 5.08]; times 1.903, 2.538, 2.749, 4.018,
// 4.230, 4.864; maneuvers (alpha) (-0.008, 0.0005, -0.004), (-0.002, -0.003, 0.002),
// (-0.044, 0.084, 0.081), (-0.045, -0.086, 0.081), (-0.0007, -0.001, 0.0006),
// (-0.008, -0.0004, -0.004).
//
// Readings (REPRO.md): as Table 3 (omega1 = 0.1288 member), with v1 = +f/|f| (relmo's
// default; Table 2 needs the opposite sign). Candidate times t_k = k s T/16, k = 9..23, on
// the grid as described (s = 1) and on the stretched grid s = 1.00125 that reproduces the
// printed times (see table3_unstable_halo_center.rhai for what is and is not known about the
// stretch); the printed digits are checked on the stretched grid. There every time and
// dv1, dv3, dv6 reproduce at printed precision. Not reproduced, and explained below with
// relmo's numbers: dv4 (off by up to 1.4 units of the last digit on the stretched grid) and
// the two small burns dv2 and dv5 (together ~2 % of the total): on s = 1 relmo's optimum is
// mirror-symmetric (dv2 and dv5, dv1 and dv6, dv3 and dv4 mirror each other in dy), the
// printed ones are not, and the printed dv2 has the opposite dy sign on both grids.
//
// Fig. 19: burns 4-6 lie within ~0.01 alpha of the chief, so the chief is drawn small and
// first, and a second figure zooms on the approach.

let em = cr3bp("earth-moon");
let alpha = 5.2e-6;
let halo = em.halo(#{ l: 2, branch: "north", frequency: 0.1288 });
let modes = halo.modes();
let T = halo.period;
let c0 = [0.2 * alpha, 0.0, 0.0, 0.0, 0.0, 0.0];
let ct = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
let s = 1.00125;
fn grid(T, s) { let t = []; for k in 9..=23 { t.push(k * s * T / 16.0); } t }
let plain = modes.plan_impulsive(c0, ct, #{ times: grid(T, 1.0) });
let plan = modes.plan_impulsive(c0, ct, #{ times: grid(T, s) });
plan.to_json("table4_plan.json");

// Both grids against the print.
fn r4(x) { (x * 10000.0).round() / 10000.0 }
fn v4(v) { `(${r4(v[0])}, ${r4(v[1])}, ${r4(v[2])})` }
fn pad(x, n) { let t = `${x}`; while t.len() < n { t += " "; } t }
let tp = [1.903, 2.538, 2.749, 4.018, 4.230, 4.864];
let dvp = [[-0.008, 0.0005, -0.004], [-0.002, -0.003, 0.002], [-0.044, 0.084, 0.081],
           [-0.045, -0.086, 0.081], [-0.0007, -0.001, 0.0006], [-0.008, -0.0004, -0.004]];
print(`${pad("Table 4", 14)} | ${pad("paper", 26)} | ${pad("grid s = 1", 28)} | grid s = ${s}`);
for i in 0..6 {
    let a = plain.burns[i]; let b = plan.burns[i];
    print(`${pad("tau" + (i + 1), 14)} | ${pad(tp[i], 26)} | ${pad(r4(a.t) + " (" + r4(a.t - tp[i]) + ")", 28)} | ${r4(b.t)} (${r4(b.t - tp[i])})`);
    print(`${pad("dv" + (i + 1) + " / alpha", 14)} | ${pad(v4(dvp[i]), 26)} | ${pad(v4(a.dv / alpha), 28)} | ${v4(b.dv / alpha)}`);
}
print(`${pad("interval", 14)} | ${pad("[1.90, 5.08]", 26)} | ${pad("[" + r4(9.0 * T / 16.0) + ", " + r4(24.0 * T / 16.0) + "]", 28)} | [${r4(9.0 * s * T / 16.0)}, ${r4(24.0 * s * T / 16.0)}]`);
let d = plan.burns.map(|b| b.dv / alpha);
let miss = |i| { let m = 0.0; for j in 0..3 { m = max(m, abs(d[i][j] - dvp[i][j])); } m };
print(`Table 4 dv4: NOT reproduced at printed precision: relmo ${v4(d[3])} on s = ${s} (largest miss ${r4(miss.call(3))} alpha, half a unit is 0.0005);`);
let lo = 0.0; let hi = 10.0;
for i in 0..6 {
    let k = (tp[i] / (T / 16.0)).round();
    lo = max(lo, (tp[i] - 0.0005) / (k * T / 16.0));
    hi = min(hi, (tp[i] + 0.0005) / (k * T / 16.0));
}
let d_lo = modes.plan_impulsive(c0, ct, #{ times: grid(T, lo) }).burns[3].dv / alpha;
let d_hi = modes.plan_impulsive(c0, ct, #{ times: grid(T, hi) }).burns[3].dv / alpha;
print(`  over the window s in [${r4(lo)}, ${r4(hi)}] that the printed times allow it runs from ${v4(d_lo)} to ${v4(d_hi)}: cause not known.`);
print(`Table 4 dv2, dv5: NOT reproduced: relmo ${v4(d[1])} and ${v4(d[4])} on s = ${s},`);
print(`  ${v4(plain.burns[1].dv / alpha)} and ${v4(plain.burns[4].dv / alpha)} (mirror images in dy) on s = 1; printed (-0.002, -0.003, 0.002) and`);
print(`  (-0.0007, -0.001, 0.0006): relmo's dv2 has dy > 0 on both grids. They carry ${r4((vec(dvp[1]).norm() + vec(dvp[4]).norm()) / plan.total_dv * alpha * 100.0)} % of the total.`);

let tf = 1.6 * T;
let applied = plan.apply(em, halo.state0, #{ from: 0.0, to: tf, points: 600 });
print(`nonlinear CR3BP - linear at tau = ${r4(tf)}: ${applied.position_residual / alpha} alpha (position)`);

// Fig. 19 (rotating frame, LU about the chief).
let ts = linspace(0.0, tf, 1200);
let unc = [];
for t in linspace(0.0, T, 300) { let a = modes.state(c0, t); unc.push([a[0], a[1], a[2]]); }
let ctl = plan.states(ts).map(|x| [x[0], x[1], x[2]]);
let bx = plan.states(plan.burns.map(|b| b.t)).map(|x| [x[0], x[1], x[2]]);
let fig = |file, title, series, burns| plot(#{ kind: "3d", file: file, title: title,
    x_label: "x (rotating) [LU]", y_label: "y (rotating) [LU]", z_label: "z (rotating) [LU]", equal: true,
    series: series,
    markers: [#{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 4 },
              #{ label: "burns", points: burns, shape: "dot", color: "red", size: 4 }] });
let files = [
    fig.call("fig19_regulation.svg", "Fig. 19: regulation to the unstable L2 halo (Earth-Moon)",
        [#{ label: "initial trivial mode", points: unc, color: "blue" },
         #{ label: "controlled", points: ctl, style: "dashed", color: "black" }], bx),
];
// The approach: from burn 4 on, where burns 4-6 sit next to the chief.
let near = plan.states(linspace(plan.burns[3].t, tf, 600)).map(|x| [x[0], x[1], x[2]]);
files.push(fig.call("fig19_regulation_zoom.svg", "Fig. 19 (zoom): burns 4-6 next to the chief",
    [#{ label: "controlled", points: near, style: "dashed", color: "black" }], [bx[3], bx[4], bx[5]]));
print("wrote " + files);

// Paper checks on the stretched grid: half a unit of the last printed digit. A printed 0 in
// dx0 is exactly 0 in relmo (the xz-plane symmetry of the epoch state) and is checked at the
// precision of its neighbours, tighter than its own digit.
let dx0 = modes.state(c0, 0.0) / alpha;
check("Table 4 dx0[0] / alpha", dx0[0], 0, 0.0005);       // Table 4, "Initial state": 0.
check("Table 4 dx0[1] / alpha", dx0[1], -0.127, 0.0005);  // Table 4, "Initial state": -0.127
check("Table 4 dx0[2] / alpha", dx0[2], 0, 0.0005);       // Table 4, "Initial state": 0
check("Table 4 dx0[3] / alpha", dx0[3], -0.117, 0.0005);  // Table 4, "Initial state": -0.117
check("Table 4 dx0[4] / alpha", dx0[4], 0, 0.0005);       // Table 4, "Initial state": 0
check("Table 4 dx0[5] / alpha", dx0[5], -0.1, 0.05);      // Table 4, "Initial state": -0.1
check("Table 4: number of burns", plan.count, 6, 0);      // Table 4, "Maneuver times": 6 times tau_1..tau_6
check("Table 4 interval start (9 s T/16)", 9.0 * s * T / 16.0, 1.90, 0.005);  // Table 4, "Maneuver interval": 1.90
check("Table 4 interval end (24 s T/16)", 24.0 * s * T / 16.0, 5.08, 0.005);  // Table 4, "Maneuver interval": 5.08
check("Table 4 tau1", plan.burns[0].t, 1.903, 0.0005);  // Table 4, "Maneuver times": tau_1 = 1.903
check("Table 4 tau2", plan.burns[1].t, 2.538, 0.0005);  // Table 4, "Maneuver times": tau_2 = 2.538
check("Table 4 tau3", plan.burns[2].t, 2.749, 0.0005);  // Table 4, "Maneuver times": tau_3 = 2.749
check("Table 4 tau4", plan.burns[3].t, 4.018, 0.0005);  // Table 4, "Maneuver times": tau_4 = 4.018
check("Table 4 tau5", plan.burns[4].t, 4.230, 0.0005);  // Table 4, "Maneuver times": tau_5 = 4.230
check("Table 4 tau6", plan.burns[5].t, 4.864, 0.0005);  // Table 4, "Maneuver times": tau_6 = 4.864
check("Table 4 dv1[0] / alpha", d[0][0], -0.008, 0.0005);   // Table 4, "Resulting maneuvers": dv1 = (-0.008, ., .)
check("Table 4 dv1[1] / alpha", d[0][1], 0.0005, 0.00005);  // Table 4, "Resulting maneuvers": dv1 = (., 0.0005, .)
check("Table 4 dv1[2] / alpha", d[0][2], -0.004, 0.0005);   // Table 4, "Resulting maneuvers": dv1 = (., ., -0.004)
check("Table 4 dv3[0] / alpha", d[2][0], -0.044, 0.0005);   // Table 4, "Resulting maneuvers": dv3 = (-0.044, ., .)
check("Table 4 dv3[1] / alpha", d[2][1], 0.084, 0.0005);    // Table 4, "Resulting maneuvers": dv3 = (., 0.084, .)
check("Table 4 dv3[2] / alpha", d[2][2], 0.081, 0.0005);    // Table 4, "Resulting maneuvers": dv3 = (., ., 0.081)
check("Table 4 dv6[0] / alpha", d[5][0], -0.008, 0.0005);   // Table 4, "Resulting maneuvers": dv6 = (-0.008, ., .)
check("Table 4 dv6[1] / alpha", d[5][1], -0.0004, 0.00005); // Table 4, "Resulting maneuvers": dv6 = (., -0.0004, .)
check("Table 4 dv6[2] / alpha", d[5][2], -0.004, 0.0005);   // Table 4, "Resulting maneuvers": dv6 = (., ., -0.004)

// Self-consistency.
let printed_total = dvp.reduce(|a, v| a + vec(v).norm(), 0.0);
// The printed components carry +-0.0005 each: 6 x sqrt(3) x 0.0005 on the sum of norms.
invariant("Table 4 total dv / alpha vs the sum of the printed |dv| (derived)", plan.total_dv / alpha, printed_total, 6.0 * sqrt(3.0) * 0.0005);
invariant("same burn count on the grid s = 1", plain.count, 6, 0);
invariant("primal - dual [relative]", plan.gap, 0.0, 1e-6);
invariant("linear model reaches c* = 0 [|c_final| / |dc*|]", plan.target_error, 0.0, 1e-7);
// Second order ~1e-11 LU, amplified by the unstable mode over 1.6 orbits: 0.05 alpha bounds it.
invariant("nonlinear CR3BP residual / alpha (1.6 orbits)", applied.position_residual / alpha, 0.0, 0.05);
