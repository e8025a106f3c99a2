// Elliott & Bosanac, Fig. 5-8: natural relative motion near the Earth-Moon L2 southern NRHO
// (T ~ 6.1 d). The chaser starts at the target's apoapsis (the orbit's epoch) with the
// geometric elements (h 0, eps 10 km, theta 0) and zero rates, i.e. on first-order
// quasi-periodic motion, and follows the nonlinear relative EOM (E&B Eq. 15-16) for two
// revolutions. Fig. 5: the orbit; Fig. 6: the relative trajectory in the LVLH frame; Fig. 7:
// the Cartesian relative state; Fig. 8: the elements, near-constant with a peak at each
// periapsis.
//
// Reading (REPRO.md): at the NRHO apolune the second sign check a . o_theta is ~1e-11, i.e.
// round-off; relmo decides it by the radial component of a (deterministic, see
// `g.sign_checks`). The element rates are in LU/TU and rad/TU inside relmo; the figures show
// km, m/s and rad/s.

let em = cr3bp("earth-moon");
let nrho = em.halo(#{ l: 2, branch: "south", period: days(6.1) });
print(nrho);
let g = nrho.geometric();
print(g);
let checks = g.sign_checks;
print("sign checks: " + checks);

let km = em.lu;
let mps = em.vu * 1000.0;
let eps0 = 10.0 / km;
let el0 = #{ h: 0.0, eps: eps0, theta: 0.0, hdot: 0.0, epsdot: 0.0, thetadot: 0.0 };
let x0 = nrho.state_from_elements(el0, 0.0);
print("chaser at apoapsis (LVLH, km): " + x0[0] * km + ", " + x0[1] * km + ", " + x0[2] * km);
let back = nrho.elements(x0, 0.0);
print("round trip: " + back);

// 40001 time-uniform samples resolve the perilune passages (where the relative motion is
// fastest); Fig. 6 then keeps a sample only when it has moved 0.05 km from the last one kept
// (or 1/400 of the run has passed), i.e. it is sampled by arc length, densely at perilune.
let run = g.natural(#{ from: el0, revs: 2, points: 40001 });
let t = run.t;
let days_of = t.map(|x| x * em.tu / 86400.0);
let q = run.states;
let el = run.elements;

// Fig. 5: the orbit in the rotating frame.
print("wrote " + plot_orbit(nrho, "eb_fig05_nrho.svg", #{ title: "Fig. 5: Earth-Moon L2 southern NRHO, T = 6.1 d" }));

// Fig. 6: the relative trajectory in the LVLH frame (km), target at the origin.
let qx = q.map(|s| s[0] * km);
let qy = q.map(|s| s[1] * km);
let qz = q.map(|s| s[2] * km);
let fx = [qx[0]]; let fy = [qy[0]]; let fz = [qz[0]];
let kept_at = 0;
for i in 1..qx.len() {
    let d = ((qx[i] - fx[fx.len() - 1]) ** 2 + (qy[i] - fy[fy.len() - 1]) ** 2 + (qz[i] - fz[fz.len() - 1]) ** 2).sqrt();
    if d > 0.05 || i - kept_at >= 100 || i == qx.len() - 1 { fx.push(qx[i]); fy.push(qy[i]); fz.push(qz[i]); kept_at = i; }
}
print(`Fig. 6: ${fx.len()} of ${qx.len()} samples kept (arc-length sampling)`);
print("wrote " + plot(#{ file: "eb_fig06_nrho_lvlh.svg", kind: "3d",
    title: "Fig. 6: chaser relative to the target, LVLH frame, two revolutions",
    x_label: "radial [km]", y_label: "along-track [km]", z_label: "cross-track [km]", equal: true,
    series: [#{ label: "chaser", x: fx, y: fy, z: fz }],
    markers: [#{ label: "target", x: [0.0], y: [0.0], z: [0.0], shape: "dot", color: "red", size: 6 },
              #{ label: "start", x: [qx[0]], y: [qy[0]], z: [qz[0]], shape: "triangle" }] }));

// Fig. 7: Cartesian relative state vs time.
let panel = |title, ylab, ys, labels| {
    let series = [];
    for i in 0..ys.len() { series.push(#{ label: labels[i], x: days_of, y: ys[i] }); }
    #{ title: title, x_label: "t [days]", y_label: ylab, series: series }
};
print("wrote " + plot(#{ file: "eb_fig07_nrho_cartesian.svg", grid: [2, 1], size: [900, 700],
    title: "Fig. 7: Cartesian relative state",
    panels: [
        panel.call("position", "[km]", [qx, qy, qz], ["radial", "along-track", "cross-track"]),
        panel.call("velocity", "[m/s]", [q.map(|s| s[3] * mps), q.map(|s| s[4] * mps), q.map(|s| s[5] * mps)],
            ["radial", "along-track", "cross-track"]),
    ] }));

// Fig. 8: the elements vs time.
let eps = el.map(|e| e.eps * km);
let theta = el.map(|e| e.theta);
let h = el.map(|e| e.h * km);
print("wrote " + plot(#{ file: "eb_fig08_nrho_elements.svg", grid: [3, 2], size: [1000, 900],
    title: "Fig. 8: relative elements",
    panels: [
        #{ title: "h", x_label: "t [days]", y_label: "[km]", legend: false, series: [#{ x: days_of, y: h }] },
        #{ title: "h-dot", x_label: "t [days]", y_label: "[m/s]", legend: false, series: [#{ x: days_of, y: el.map(|e| e.hdot * mps) }] },
        #{ title: "eps", x_label: "t [days]", y_label: "[km]", legend: false, series: [#{ x: days_of, y: eps }] },
        #{ title: "eps-dot", x_label: "t [days]", y_label: "[m/s]", legend: false, series: [#{ x: days_of, y: el.map(|e| e.epsdot * mps) }] },
        #{ title: "theta", x_label: "t [days]", y_label: "[rad]", legend: false, series: [#{ x: days_of, y: theta }] },
        #{ title: "theta-dot", x_label: "t [days]", y_label: "[rad/s]", legend: false, series: [#{ x: days_of, y: el.map(|e| e.thetadot / em.tu) }] },
    ] }));

// Where eps departs most from 10 km: at a periapsis (t = T/2 or 3T/2 from the apoapsis epoch).
let worst = 0;
for i in 0..eps.len() { if (eps[i] - 10.0).abs() > (eps[worst] - 10.0).abs() { worst = i; } }
let phase = t[worst] / nrho.period;
let from_periapsis = (phase - 0.5 - (phase - 0.5).round()).abs();
print("largest eps excursion " + eps[worst] + " km at t = " + phase + " T");
let n = eps.len();
let last = el[n - 1];
print("after two revolutions: " + last);

// The paper prints no numbers for Fig. 6-8 (only the inputs, 6.1 d and 10 km, and prose):
// self-consistency checks. "Near-constant" is read as within 1 % of eps0 and 0.01 rad.
invariant("chaser starts 10 km from the target [km]", (x0[0] * x0[0] + x0[1] * x0[1] + x0[2] * x0[2]).sqrt() * km, 10.0, 1e-9);
invariant("elements round trip at apoapsis: eps [km]", back.eps * km, 10.0, 1e-9);
invariant("second sign check is round-off at apolune (|a . o_theta| < 1e-9; 1 = yes)", if checks.a_dot_otheta.abs() < 1e-9 { 1 } else { 0 }, 1, 0);
invariant("eps after two revolutions [km] (near-constant)", last.eps * km, 10.0, 0.1);
invariant("theta after two revolutions [rad] (near-constant)", last.theta, 0.0, 0.01);
invariant("largest eps excursion near a periapsis [fraction of T]", from_periapsis, 0.0, 0.02);
