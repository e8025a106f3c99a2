// A LEO formation (issue 13): chief a = 6878 km, e = 0.001, i = 97.4 deg at the default epoch
// f0 = 0, and a 1 km passive-safety ellipse designed from modal constants of the default (ROE)
// modes, checked against the nonlinear relative motion (`propagate`) over 10 orbits, two-body
// and with J2.
//
// Design: in the Eq. 26-normalised ROE modes a constant is the largest distance its mode
// reaches over one orbit. c3 (relative eccentricity dex) = 1 km is a 2:1 ellipse with a 1 km
// along-track and 0.5 km radial semi-axis; c5 (cross-track dix) = 0.5 km is a 0.5 km
// cross-track oscillation 90 deg out of phase with the radial one (parallel relative e and i
// vectors): the deputy never crosses the along-track axis, so the radial / cross-track
// distance stays near 0.5 km (passive safety). c1 = 0: no drift.
//
// Checks (references are design values and nonlinear propagation, not relmo's own numbers):
// the nonlinear minimum radial/cross-track distance against the 0.5 km design, the linear
// model against `propagate` (second order: ~ size^2 / a per orbit), the nonlinear along-track
// drift (zero for the drift-free design, up to second order).

let chief = kepler(#{ a: 6878.0, e: 0.001, i: deg(97.4) });
let chief_j2 = kepler(#{ a: 6878.0, e: 0.001, i: deg(97.4), j2: true });
print(chief);
let m = chief.modes();
print(m);
print(`conditioning: cond(Psi(t0)) = ${m.cond}, unit-free ${m.cond_scaled}, cancellation factor ${m.cancellation}`);

let c = m.constants(vec([0, 0, 0, 0, 0, 0]));
c[2] = 1.0;   // relative eccentricity: 1 km along-track, 0.5 km radial
c[4] = 0.5;   // cross-track, 90 deg from the radial motion
let x0 = m.state(c, 0.0);
print(`designed constants ${c}`);
print(`initial LVLH state [km, km/s]: ${x0}`);

let T = chief.period;
let N = 2001;
let lin = m.trajectory(c, #{ orbits: 10, points: N });
let tb = chief.propagate(x0, #{ to: 10.0 * T, points: N });
let j2 = chief_j2.propagate(x0, #{ to: 10.0 * T, points: N });

let err = 0.0;
let rn_tb = 1e9;
let rn_j2 = 1e9;
for k in 0..N {
    let d = vec([tb.x[k] - lin.x[k], tb.y[k] - lin.y[k], tb.z[k] - lin.z[k]]);
    if norm(d) > err { err = norm(d); }
    let r = (tb.x[k] * tb.x[k] + tb.z[k] * tb.z[k]).sqrt();
    if r < rn_tb { rn_tb = r; }
    let r = (j2.x[k] * j2.x[k] + j2.z[k] * j2.z[k]).sqrt();
    if r < rn_j2 { rn_j2 = r; }
}
// Along-track drift: the mean of y over the last orbit minus over the first.
let per = (N - 1) / 10;
let mean_y = |s, k0| { let acc = 0.0; for k in k0..(k0 + per) { acc += s.y[k]; } acc / per };
let drift_tb = (mean_y.call(tb, N - 1 - per) - mean_y.call(tb, 0)) / 9.0;
let drift_j2 = (mean_y.call(j2, N - 1 - per) - mean_y.call(j2, 0)) / 9.0;
print(`max |linear - nonlinear| position over 10 orbits (two-body): ${err * 1000.0} m`);
print(`min radial/cross-track distance: two-body ${rn_tb * 1000.0} m, J2 ${rn_j2 * 1000.0} m`);
print(`along-track drift per orbit: two-body ${drift_tb * 1000.0} m, J2 ${drift_j2 * 1000.0} m`);
print(`J2 - two-body after 10 orbits: ${norm(j2.last - tb.last) * 1000.0} m`);

// Second-order effects of a 1 km formation at a = 6878 km: (1 km)^2 / a = 0.15 m per radian.
invariant("min radial/cross-track distance over 10 orbits, two-body [km] vs the 0.5 km design", rn_tb, 0.5, 0.01);
invariant("min radial/cross-track distance over 10 orbits, J2 [km] vs the 0.5 km design", rn_j2, 0.5, 0.05);
invariant("max |Psi(t) c - propagate| over 10 orbits, two-body [km] (second order)", err, 0.0, 0.001);
invariant("nonlinear along-track drift per orbit, two-body [km] (drift-free design)", drift_tb, 0.0, 1e-4);

plot(#{ file: "leo_formation_yx.svg", title: "LEO passive-safety ellipse, 10 orbits (f0 = 0, ROE modes)",
        x_label: "y along-track [km]", y_label: "x radial [km]", equal: true,
        series: [ #{ label: "linear Psi(t) c", x: lin.y, y: lin.x },
                  #{ label: "propagate, two-body", x: tb.y, y: tb.x, style: "dashed" },
                  #{ label: "propagate, J2", x: j2.y, y: j2.x, style: "dotted" } ],
        markers: [ #{ label: "chief", x: [0], y: [0], shape: "star" } ] });
plot(#{ file: "leo_formation_zx.svg", title: "Radial / cross-track projection (passive safety)",
        x_label: "z cross-track [km]", y_label: "x radial [km]", equal: true,
        series: [ #{ label: "propagate, two-body", x: tb.z, y: tb.x },
                  #{ label: "propagate, J2", x: j2.z, y: j2.x, style: "dashed" } ],
        markers: [ #{ label: "chief", x: [0], y: [0], shape: "star" } ] });
