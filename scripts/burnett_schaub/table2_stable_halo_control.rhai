// Burnett & Schaub, Table 2 and Fig. 16: impulsive control near the stable northern L2 halo.
//
// Table 2 prints: c0 = (0, 0, 0.2, 0.1, 0.08, 0) alpha, alpha = 5.2e-6 -> c* = (0.2, 0, 0, 0,
// 0, 0) alpha (the bounded trivial mode); dx0 = (-0.01, 0.309, -0.005, 0.168, -0.002, 0.362)
// alpha; maneuver interval tau in [1.23, 3.29]; times tau = 1.37, 2.876, 3.013; maneuvers
// dv1 = (-0.281, 0.094, 0.161), dv2 = (-0.131, -0.027, 0.085), dv3 = (-0.221, -0.064, 0.121)
// alpha.
//
// Readings (REPRO.md): T = 9.504 d is rounded, the orbit is the member with omega1 = 1.2511;
// epoch at apolune; eigenvectors unit norm, largest entry real positive, v1 = -f/|f| here
// (`v1_sign: -1`, the sign the printed dx0 needs). Candidate burn times: 15 points
// t_k = k s T/16, k = 9..23.
//
// Two grids are run. s = 1 is the grid as the paper describes it. The stretched grid
// s = 1.00125 reproduces every printed burn time of Tables 2-4 to its last digit and the
// printed interval ends (3.29 = 24 s T/16 here, 5.08 for Tables 3-4), so the printed times
// are checked on it. What is known about the stretch: the printed times bound s to a narrow
// window (printed below); it is not a different period or mu, because the printed
// frequencies fix T: a period longer by s would give omega1 = 1.2511 / s = 1.2495 (printed
// 1.2511). What is not known: why the authors' grid is stretched.
//
// Table 2's dv are not reproduced at printed precision on either grid (relmo's optimum is
// printed against them below, with its cost); they are explained, not checked.

let em = cr3bp("earth-moon");
let alpha = 5.2e-6;
let halo = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
let modes = halo.modes(#{ v1_sign: -1 });
let T = halo.period;
print(halo);
let c0 = [0.0, 0.0, 0.2 * alpha, 0.1 * alpha, 0.08 * alpha, 0.0];
let ct = [0.2 * alpha, 0.0, 0.0, 0.0, 0.0, 0.0];
let s = 1.00125;
fn grid(T, s) { let t = []; for k in 9..=23 { t.push(k * s * T / 16.0); } t }
let plain = modes.plan_impulsive(c0, ct, #{ times: grid(T, 1.0) });
let plan = modes.plan_impulsive(c0, ct, #{ times: grid(T, s) });
plan.to_json("table2_plan.json");

// Both grids against the print.
fn r4(x) { (x * 10000.0).round() / 10000.0 }
fn v4(v) { `(${r4(v[0])}, ${r4(v[1])}, ${r4(v[2])})` }
fn pad(x, n) { let t = `${x}`; while t.len() < n { t += " "; } t }
let tp = [1.37, 2.876, 3.013];
let dvp = [[-0.281, 0.094, 0.161], [-0.131, -0.027, 0.085], [-0.221, -0.064, 0.121]];
let printed_total = dvp.reduce(|a, v| a + vec(v).norm(), 0.0);
print(`${pad("Table 2", 14)} | ${pad("paper", 24)} | ${pad("grid s = 1", 28)} | grid s = ${s}`);
for i in 0..3 {
    let a = plain.burns[i]; let b = plan.burns[i];
    print(`${pad("tau" + (i + 1), 14)} | ${pad(tp[i], 24)} | ${pad(r4(a.t) + " (" + r4(a.t - tp[i]) + ")", 28)} | ${r4(b.t)} (${r4(b.t - tp[i])})`);
    print(`${pad("dv" + (i + 1) + " / alpha", 14)} | ${pad(v4(dvp[i]), 24)} | ${pad(v4(a.dv / alpha), 28)} | ${v4(b.dv / alpha)}`);
}
print(`${pad("interval", 14)} | ${pad("[1.23, 3.29]", 24)} | ${pad("[" + r4(9.0 * T / 16.0) + ", " + r4(24.0 * T / 16.0) + "]", 28)} | [${r4(9.0 * s * T / 16.0)}, ${r4(24.0 * s * T / 16.0)}]`);
print(`${pad("total / alpha", 14)} | ${pad("(sum of |dv|: " + r4(printed_total) + ")", 24)} | ${pad(r4(plain.total_dv / alpha), 28)} | ${r4(plan.total_dv / alpha)}`);

// The window of s that puts every printed time within half a unit of its last digit.
let half = [0.005, 0.0005, 0.0005];
let lo = 0.0; let hi = 10.0;
for i in 0..3 {
    let k = (tp[i] / (T / 16.0)).round();
    lo = max(lo, (tp[i] - half[i]) / (k * T / 16.0));
    hi = min(hi, (tp[i] + half[i]) / (k * T / 16.0));
}
print(`the printed times bound the stretch to s in [${lo}, ${hi}]`);
print(`a period longer by s would give omega1 = ${modes.frequencies[0] / s} (printed 1.2511)`);

// The dv are explained, not checked.
let worst = 0.0;
for i in 0..3 { let d = plan.burns[i].dv / alpha; for j in 0..3 { worst = max(worst, abs(d[j] - dvp[i][j])); } }
let at_printed = modes.plan_impulsive(c0, ct, #{ times: tp });
// Where a set of burns takes c0: c0 + sum B_c(t_i) dv_i, with B_c(t) dv = Psi(t)^-1 (0, dv).
fn reached(modes, c0, times, dvs) {
    let c = vec(c0);
    for i in 0..times.len() { c = c + vec(to_array(modes.constants(vec([0.0, 0.0, 0.0, dvs[i][0], dvs[i][1], dvs[i][2]]), times[i]))); }
    c
}
let miss_printed = (reached(modes, c0, tp, dvp.map(|v| vec(v) * alpha)) - vec(ct)).norm() / alpha;
let rounded = plan.burns.map(|b| { let d = b.dv / alpha; vec([(d[0] * 1000.0).round(), (d[1] * 1000.0).round(), (d[2] * 1000.0).round()]) * (alpha / 1000.0) });
let miss_rounded = (reached(modes, c0, plan.burns.map(|b| b.t), rounded) - vec(ct)).norm() / alpha;
print(`Table 2 dv: NOT reproduced at printed precision on either grid (largest component miss ${r4(worst)} alpha on s = ${s}).`);
print(`  With the printed times as the only candidate times relmo gets ${v4(at_printed.burns[0].dv / alpha)}, ${v4(at_printed.burns[1].dv / alpha)},`);
print(`  ${v4(at_printed.burns[2].dv / alpha)}: the burn times do not explain the difference. The printed vectors cost ${r4(printed_total)} alpha,`);
print(`  relmo's optimum ${r4(plan.total_dv / alpha)} alpha. Three decimals do not pin the transfer down: the printed burns miss c* by`);
print(`  ${r4(miss_printed)} alpha and relmo's own burns rounded to three decimals by ${r4(miss_rounded)} alpha (|c* - c0| = 0.3105 alpha).`);
print("  Why the paper's solver returned this split is not known.");

let applied = plan.apply(em, halo.state0, #{ from: 0.0, to: 2.0 * T, points: 600 });
print(`nonlinear CR3BP - linear after two orbits: ${applied.position_residual / alpha} alpha (position)`);

// Fig. 16 (rotating frame, LU about the chief).
let ts = linspace(0.0, 2.0 * T, 600);
let unc = []; let tgt = [];
for t in ts {
    let a = modes.state(c0, t); unc.push([a[0], a[1], a[2]]);
    let b = modes.state(ct, t); tgt.push([b[0], b[1], b[2]]);
}
let ctl = plan.states(ts).map(|x| [x[0], x[1], x[2]]);
let bx = plan.states(plan.burns.map(|b| b.t)).map(|x| [x[0], x[1], x[2]]);
print("wrote " + plot(#{ kind: "3d", file: "fig16_stable_halo_control.svg",
    title: "Fig. 16: stable L2 halo, impulsive control (Earth-Moon)",
    x_label: "x (rotating) [LU]", y_label: "y (rotating) [LU]", z_label: "z (rotating) [LU]", equal: true,
    series: [#{ label: "uncontrolled (2 orbits)", points: unc, color: "blue" },
             #{ label: "target", points: tgt, color: "orange" },
             #{ label: "controlled", points: ctl, style: "dashed", color: "black" }],
    markers: [#{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 6 },
              #{ label: "burns", points: bx, shape: "dot", color: "red", size: 5 }] }));

// Paper checks: half a unit of the last printed digit.
let dx0 = modes.state(c0, 0.0) / alpha;
check("Table 2 dx0[0] / alpha", dx0[0], -0.01, 0.005);    // Table 2, "Initial state": -0.01
check("Table 2 dx0[1] / alpha", dx0[1], 0.309, 0.0005);   // Table 2, "Initial state": 0.309
check("Table 2 dx0[2] / alpha", dx0[2], -0.005, 0.0005);  // Table 2, "Initial state": -0.005
check("Table 2 dx0[3] / alpha", dx0[3], 0.168, 0.0005);   // Table 2, "Initial state": 0.168
check("Table 2 dx0[4] / alpha", dx0[4], -0.002, 0.0005);  // Table 2, "Initial state": -0.002
check("Table 2 dx0[5] / alpha", dx0[5], 0.362, 0.0005);   // Table 2, "Initial state": 0.362
check("Table 2: number of burns", plan.count, 3, 0);      // Table 2, "Maneuver times": 3 times tau_1..tau_3
// On the stretched grid s = 1.00125 (see the header):
check("Table 2 interval start (9 s T/16)", 9.0 * s * T / 16.0, 1.23, 0.005);  // Table 2, "Maneuver interval": 1.23
check("Table 2 interval end (24 s T/16)", 24.0 * s * T / 16.0, 3.29, 0.005);  // Table 2, "Maneuver interval": 3.29
check("Table 2 tau1", plan.burns[0].t, 1.37, 0.005);     // Table 2, "Maneuver times": tau_1 = 1.37
check("Table 2 tau2", plan.burns[1].t, 2.876, 0.0005);   // Table 2, "Maneuver times": tau_2 = 2.876
check("Table 2 tau3", plan.burns[2].t, 3.013, 0.0005);   // Table 2, "Maneuver times": tau_3 = 3.013

// Self-consistency.
// The printed components carry +-0.0005 each: 3 x sqrt(3) x 0.0005 on the sum of norms.
invariant("Table 2 total dv / alpha vs the sum of the printed |dv| (derived)", plan.total_dv / alpha, printed_total, 3.0 * sqrt(3.0) * 0.0005);
invariant("same burn count on the grid s = 1", plain.count, 3, 0);
invariant("primal - dual [relative]", plan.gap, 0.0, 1e-6);
invariant("linear model reaches c* [relative]", plan.target_error, 0.0, 1e-7);
// Second order: |dx|^2 / |x - P2| ~ (0.4 alpha)^2 / 0.2 ~ 1e-11 LU, grown by the center
// modes over 2 orbits; 1e-3 alpha bounds it with margin (measured ~8e-5, printed above).
invariant("nonlinear CR3BP residual / alpha (2 orbits)", applied.position_residual / alpha, 0.0, 1e-3);
