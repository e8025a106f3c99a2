// Burnett & Schaub, Table 2 and Fig. 16: impulsive control near the stable northern L2 halo.
//
// c0 = (0, 0, 0.2, 0.1, 0.08, 0) alpha -> c* = (0.2, 0, 0, 0, 0, 0) alpha (the bounded trivial
// mode), alpha = 5.2e-6; maneuver interval tau in [1.23, 3.29]. Printed: burns at 1.37,
// 2.876, 3.013 with dv1 = (-0.281, 0.094, 0.161), dv2 = (-0.131, -0.027, 0.085),
// dv3 = (-0.221, -0.064, 0.121) alpha.
//
// Readings (REPRO.md): T = 9.504 d is rounded, the orbit is the member with omega1 = 1.2511;
// epoch at apolune; eigenvectors unit norm, largest entry real positive, v1 = -f/|f| here
// (`v1_sign: -1`, the sign the printed dx0 needs). Candidate burn times on the grid k T/16,
// k = 9..23 (15 points). The printed times are ~0.1 % later than k T/16 (a slightly different
// period). The dv2/dv3 split sits in a flat valley of the cost (moving 0.035 alpha between
// them costs ~1e-3 alpha), so the checks are the times, dv1 and the total. Tolerances: times
// 0.1 % of tau (0.005 TU); components half a unit of the printed digit plus the valley's
// tilt of dv1 (0.01 alpha); the total: the printed digits of the three burns, 3 x sqrt(3) x
// 0.0005 alpha.

let em = cr3bp("earth-moon");
let alpha = 5.2e-6;
let halo = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
let modes = halo.modes(#{ v1_sign: -1 });
let T = halo.period;
print(halo);
let c0 = [0.0, 0.0, 0.2 * alpha, 0.1 * alpha, 0.08 * alpha, 0.0];
let ct = [0.2 * alpha, 0.0, 0.0, 0.0, 0.0, 0.0];
let times = [];
for k in 9..=23 { times.push(k * T / 16.0); }
let plan = modes.plan_impulsive(c0, ct, #{ times: times });
print(plan);
for b in plan.burns { print(`burn at tau = ${b.t}: dv / alpha = ${b.dv / alpha}`); }
plan.to_json("table2_plan.json");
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
    title: "Fig. 16: stable L2 halo, impulsive control",
    x_label: "dx [LU]", y_label: "dy [LU]", z_label: "dz [LU]", equal: true,
    series: [#{ label: "uncontrolled (2 orbits)", points: unc, color: "blue" },
             #{ label: "target", points: tgt, color: "orange" },
             #{ label: "controlled", points: ctl, style: "dashed", color: "black" }],
    markers: [#{ label: "burns", points: bx, shape: "dot", color: "red", size: 6 },
              #{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 9 }] }));

let dx0 = modes.state(c0, 0.0) / alpha;
let printed_dx0 = [-0.01, 0.309, -0.005, 0.168, -0.002, 0.362];
for i in 0..6 { check(`Table 2 dx0[${i}] / alpha`, dx0[i], printed_dx0[i], 0.0005); }
check("Table 2: number of burns", plan.count, 3, 0);
let tp = [1.37, 2.876, 3.013];
for i in 0..3 { check(`Table 2 tau${i + 1}`, plan.burns[i].t, tp[i], 0.005); }
let dv1 = plan.burns[0].dv / alpha;
let p1 = [-0.281, 0.094, 0.161];
for i in 0..3 { check(`Table 2 dv1[${i}] / alpha`, dv1[i], p1[i], 0.01); }
let paper = [[-0.281, 0.094, 0.161], [-0.131, -0.027, 0.085], [-0.221, -0.064, 0.121]];
let total = 0.0;
for v in paper { total += vec(v).norm(); }
check("Table 2 total dv / alpha", plan.total_dv / alpha, total, 3.0 * 0.0005 * sqrt(3.0));
check("primal - dual [relative]", plan.gap, 0.0, 1e-6);
check("linear model reaches c* [relative]", plan.target_error, 0.0, 1e-7);
// Second order: |dx|^2 / |x - P2| ~ (0.4 alpha)^2 / 0.2 ~ 1e-11 LU, grown by the center
// modes over 2 orbits; 1e-3 alpha is a generous bound (measured above).
check("nonlinear CR3BP residual / alpha (2 orbits)", applied.position_residual / alpha, 0.0, 1e-3);
