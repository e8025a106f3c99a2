// Burnett & Schaub, Table 3 and Fig. 18: from the chief (dx = 0) to the center mode psi3 near
// the unstable northern L2 halo.
//
// c0 = 0 -> c* = (0, 0, 0.3, 0, 0, 0) alpha, alpha = 5.2e-6; tau in [1.90, 5.08]. Printed:
// 5 burns at 1.903, 2.538, 3.595, 3.807, 4.864 with dv (alpha) (-0.035, -0.007, 0.052),
// (-0.148, 0.278, 0.052), (0.028, 0.002, -0.068), (0.028, -0.035, -0.101), (-0.001, 0, 0.0005).
//
// Readings (REPRO.md): T = 14.676 d is rounded: the member with omega1 = 0.1288; modes
// ordered trivial, drift, center, center, stable, unstable; v1 = +f/|f| (relmo's default);
// epoch at apolune; candidate times k T/16, k = 9..23. The printed times are ~0.1 % later
// than k T/16 (tolerance 0.007 TU). Components: half a unit of the printed digit plus 2 % of
// the burn's magnitude (a 0.1 % later grid, ~0.004 TU, turns B_c(t)^T eta by up to ~0.02
// rad where the switching function moves fastest); total: 5 x sqrt(3) x 0.0005 alpha of
// rounding.
// In the nonlinear CR3BP the small error projected on the unstable mode grows (the paper's
// remark on Fig. 18): the residual is reported, and bounded by the growth e^(lambda t).

let em = cr3bp("earth-moon");
let alpha = 5.2e-6;
let halo = em.halo(#{ l: 2, branch: "north", frequency: 0.1288 });
let modes = halo.modes();
let T = halo.period;
print(halo);
let c0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
let ct = [0.0, 0.0, 0.3 * alpha, 0.0, 0.0, 0.0];
let times = [];
for k in 9..=23 { times.push(k * T / 16.0); }
let plan = modes.plan_impulsive(c0, ct, #{ times: times });
print(plan);
for b in plan.burns { print(`burn at tau = ${b.t}: dv / alpha = ${b.dv / alpha}`); }
plan.to_json("table3_plan.json");
let tf = 2.0 * T;
let applied = plan.apply(em, halo.state0, #{ from: 0.0, to: tf, points: 600 });
print(`nonlinear CR3BP - linear at tau = ${tf}: ${applied.position_residual / alpha} alpha (position)`);

// Fig. 18 (rotating frame, LU about the chief).
let ts = linspace(0.0, tf, 600);
let tgt = [];
for t in ts { let b = modes.state(ct, t); tgt.push([b[0], b[1], b[2]]); }
let ctl = plan.states(ts).map(|x| [x[0], x[1], x[2]]);
let nl = applied.nonlinear.map(|x| [x[0], x[1], x[2]]);
let bx = plan.states(plan.burns.map(|b| b.t)).map(|x| [x[0], x[1], x[2]]);
print("wrote " + plot(#{ kind: "3d", file: "fig18_center_mode_control.svg",
    title: "Fig. 18: unstable L2 halo, control to psi3",
    x_label: "dx [LU]", y_label: "dy [LU]", z_label: "dz [LU]", equal: true,
    series: [#{ label: "target psi3", points: tgt, color: "orange" },
             #{ label: "controlled (linear)", points: ctl, style: "dashed", color: "black" },
             #{ label: "controlled (nonlinear CR3BP)", points: nl, style: "dotted", color: "gray", width: 1 }],
    markers: [#{ label: "burns", points: bx, shape: "dot", color: "red", size: 6 },
              #{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 9 }] }));

check("Table 3: number of burns", plan.count, 5, 0);
let tp = [1.903, 2.538, 3.595, 3.807, 4.864];
let paper = [[-0.035, -0.007, 0.052], [-0.148, 0.278, 0.052], [0.028, 0.002, -0.068],
             [0.028, -0.035, -0.101], [-0.001, 0.0, 0.0005]];
let total = 0.0;
for i in 0..5 {
    check(`Table 3 tau${i + 1}`, plan.burns[i].t, tp[i], 0.007);
    let dv = plan.burns[i].dv / alpha;
    let tol = 0.0005 + 0.02 * vec(paper[i]).norm();
    for j in 0..3 { check(`Table 3 dv${i + 1}[${j}] / alpha`, dv[j], paper[i][j], tol); }
    total += vec(paper[i]).norm();
}
check("Table 3 total dv / alpha", plan.total_dv / alpha, total, 5.0 * 0.0005 * sqrt(3.0));
check("primal - dual [relative]", plan.gap, 0.0, 1e-6);
check("linear model reaches c* [relative]", plan.target_error, 0.0, 1e-7);
// Second-order terms ~ (0.3 alpha)^2 / 0.2 LU ~ 1e-11 LU, amplified by the unstable mode
// (multiplier ~ 1e3 per period at most for this orbit) over two periods: bound 0.05 alpha.
check("nonlinear CR3BP residual / alpha (2 orbits)", applied.position_residual / alpha, 0.0, 0.05);
