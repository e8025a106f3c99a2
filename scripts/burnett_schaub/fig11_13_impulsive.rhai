// Burnett & Schaub, Section IV.C, Fig. 11-13: fuel-optimal impulsive transfer in c-space.
//
// From the Table 1 relative orbit to the planar non-drifting orbit c* = (0, 0, 0, 0, 3.61, 0)
// (normalised spherical modes, km); 100 candidate burn times on [t0 + 1590.6 s,
// t0 + 12724.7 s]. Printed: 5 maneuvers, 2.7 m/s; "7.0 m/s for a two-burn transfer in the
// same interval".
//
// Reading (REPRO.md): B_c(t) = Psi(t)^-1 [0; I]; the primal (min sum |dv_j|,
// sum B_c(t_j) dv_j = dc*) and the dual (Eq. 61) must agree. The optimum has 5 burns: one
// burn of the continuous problem falls between two grid points and is split across them
// (t = 8226 s and 8339 s); a sixth active time (12500 s) carries ~5e-7 of J and is dropped.
//
// The two-burn number is NOT reproducible as printed: burns at the interval end points sit
// near a singular two-burn geometry (the cost falls from 1500 m/s to 50 m/s as the end time
// moves by 40 s), so relmo reports the end-point cost with its conditioning warning, the end
// time at which the end-point transfer would cost 7.0 m/s, and a scan over all grid pairs
// (whose best pair costs about the same as the optimal plan).

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let delta = #{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) };
let modes = chief.modes("spherical");
let c0 = modes.constants(chief.deputy(delta));
let target = [0.0, 0.0, 0.0, 0.0, 3.61, 0.0];
let t1 = 1590.6;
let t2 = 12724.7;

let plan = modes.plan_impulsive(c0, target, #{ from: t1, to: t2, points: 100 });
print(plan);
print(`active times (|B_c^T eta| = 1): ${plan.active_times}`);
print(`burns (m/s): ${plan.burns.map(|b| to_mps(b.dv_norm))}`);
plan.to_csv("fig11_13_plan.csv");
plan.to_json("fig11_13_plan.json");

// Two-burn comparison.
let ends = modes.two_burn(c0, target, t1, t2);
print("two burns at the interval end points:");
print(ends);
let scan = modes.two_burn_scan(c0, target, #{ from: t1, to: t2, points: 100 });
print(`best two-burn pair on the grid: t1 = ${scan.best.t1} s, t2 = ${scan.best.t2} s, ${to_mps(scan.best.total_dv)} m/s (condition ${scan.best.condition})`);
// The end time at which the end-point two-burn transfer costs 7.0 m/s (bisection on t2).
let lo = t2;
let hi = t2 + 600.0;
for i in 0..60 {
    let mid = 0.5 * (lo + hi);
    if to_mps(modes.two_burn(c0, target, t1, mid).total_dv) > 7.0 { lo = mid } else { hi = mid }
}
print(`the end-point two-burn transfer costs 7.0 m/s for t2 = t0 + ${lo} s (${lo - t2} s after the printed end)`);

// Linear vs nonlinear two-body: the burns applied to the exact deputy.
let t_end = t2 + chief.period;
let applied = plan.apply(chief, #{ from: 0.0, to: t_end, points: 600 });
print(`nonlinear - linear at t0 + ${t_end} s: ${applied.position_residual} km, ${applied.velocity_residual} km/s`);

// Fig. 11: c(t), dotted lines at the burns.
let ts = linspace(0.0, t_end, 600);
let hist = plan.history(ts);
let series = [];
for k in 0..6 {
    let ys = [];
    for c in hist { ys.push(c[k]); }
    series.push(#{ label: `c${k + 1}`, x: ts, y: ys });
}
let burn_lines = plan.burns.map(|b| #{ x: b.t, style: "dotted", color: "gray" });
let files = [];
files.push(plot(#{ file: "fig11_constants.svg", title: "B&S Fig. 11: modal constants with the five burns",
    x_label: "t - t0 [s]", y_label: "c [km]", series: series, vlines: burn_lines }));
// Fig. 12: position components of the controlled trajectory (nonlinear truth dashed).
let lin = applied.linear;
let nl = applied.nonlinear;
let names = ["x", "y", "z"];
let s12 = [];
for k in 0..3 {
    let ys = [];
    for x in lin { ys.push(x[k]); }
    s12.push(#{ label: names[k], x: applied.times, y: ys });
}
for k in 0..3 {
    let ys = [];
    for x in nl { ys.push(x[k]); }
    s12.push(#{ label: names[k] + " (nonlinear)", x: applied.times, y: ys, style: "dashed", width: 1, color: "black" });
}
files.push(plot(#{ file: "fig12_positions.svg", title: "B&S Fig. 12: five-burn maneuver, LVLH position",
    x_label: "t - t0 [s]", y_label: "position [km]", series: s12, vlines: burn_lines }));
// Fig. 13: initial, transfer and final relative orbits.
let init = modes.trajectory(c0, #{ orbits: 1, points: 400 });
let fin = modes.trajectory(target, #{ orbits: 1, points: 400 });
let tr = plan.states(linspace(plan.burns[0].t, plan.burns[plan.count - 1].t, 400));
let bx = plan.states(plan.burns.map(|b| b.t));
files.push(plot(#{ file: "fig13_transfer.svg", kind: "3d", title: "B&S Fig. 13: relative orbit transfer using the modal constants",
    x_label: "x [km]", y_label: "y [km]", z_label: "z [km]", equal: true,
    series: [#{ label: "initial", x: init.x, y: init.y, z: init.z, color: "blue" },
             #{ label: "final", x: fin.x, y: fin.y, z: fin.z, color: "orange" },
             #{ label: "transfer", points: tr.map(|x| [x[0], x[1], x[2]]), style: "dashed", color: "black" }],
    markers: [#{ label: "burns", points: bx.map(|x| [x[0], x[1], x[2]]), shape: "dot", color: "red", size: 6 },
              #{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 9 }] }));
print("wrote " + files);

// The printed two-burn cost is explained, not checked (see the header).
print(`Sec. IV.C "7.0 m/s for a two-burn transfer in the same interval": NOT reproduced. Burns at the interval end points`);
print(`  cost ${to_mps(ends.total_dv)} m/s here (near-singular geometry, flagged above); the end-point transfer costs 7.0 m/s only`);
print(`  for t2 = t0 + ${lo} s, and the best grid pair costs ${to_mps(scan.best.total_dv)} m/s.`);

// Paper checks (Sec. IV.C text): 5 burns and 2.7 m/s (one decimal: 0.05 m/s).
check("Fig. 11-13: number of burns", plan.count, 5, 0);              // Sec. IV.C text: "5 maneuvers"
check("Fig. 11-13: total dv [m/s]", to_mps(plan.total_dv), 2.7, 0.05);  // Sec. IV.C text: "a combined delta-V of only 2.7 m/s"

// Self-consistency.
invariant("primal - dual (Eq. 61) [relative]", plan.gap, 0.0, 1e-6);
invariant("linear model reaches c* [relative]", plan.target_error, 0.0, 1e-7);
invariant("Eq. 63 residual on the active times", plan.eq63_residual, 0.0, 1e-6);
// Second-order bound (tests/control.rs): (n tau) rho_max^2 / r_p, rho_max ~ 6.5 km.
let rp = chief.a * (1.0 - chief.e);
invariant("nonlinear two-body residual [km] (second order)", applied.position_residual, 0.0,
      chief.mean_motion * t_end * 6.5 * 6.5 / rp);
invariant("end-point two-burn flagged near-singular (warnings)", ends.warnings.len(), 1, 0);
invariant("best two-burn pair - optimum >= 0 (1 = yes)", if scan.best.total_dv >= plan.total_dv * (1.0 - 1e-9) { 1 } else { 0 }, 1, 0);
