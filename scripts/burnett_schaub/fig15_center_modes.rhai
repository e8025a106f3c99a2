// Burnett & Schaub Fig. 15: the center modes psi3 and psi5 of the stable northern L2 halo
// (T = 9.504 d, omega1 = 1.2511) over 240 chief orbits, rotating frame, LU, chief at the origin
// (star).
//
// Reading (REPRO.md): psi(tau) = P(tau mod T) eta(tau) (Eq. 40b, 41c, 41e): one period of the
// STM serves the 240 orbits; eta is analytic. The modes are built from unit-norm eigenvectors
// (as in Table 2); the paper says "the scale shown corresponds to relative motion on the km
// scale, but is plotted in the dimensionless CR3BP length scale", so the figures draw
// alpha psi_k with the tables' alpha = 5.2e-6 (c_k = alpha: a few km, in LU). Sampling: 200.03
// samples per orbit (48007 over 240 orbits), so the samples do not fall on the same phases
// of P(t) every orbit and each orbit is drawn as a curve, not a 50-gon.
let em = cr3bp("earth-moon");
let halo = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
let modes = halo.modes();
let T = halo.period;
let orbits = 240;

// The center modes stay bounded: the largest position norm over orbits 120-240 equals the
// one over orbits 0-120 (no growth), and both are of the order of the epoch's.
let first3 = 0.0; let second3 = 0.0; let first5 = 0.0; let second5 = 0.0;
let n = 2400;
for k in 0..=n {
    let p = modes.psi(orbits * T * k / n);
    let r3 = vec([p[0][2], p[1][2], p[2][2]]).norm();
    let r5 = vec([p[0][4], p[1][4], p[2][4]]).norm();
    if k <= n / 2 { first3 = max(first3, r3); first5 = max(first5, r5); }
    else { second3 = max(second3, r3); second5 = max(second5, r5); }
}
print("max |r(psi3)| [LU] over orbits 0-120: " + first3 + ", 120-240: " + second3);
print("max |r(psi5)| [LU] over orbits 0-120: " + first5 + ", 120-240: " + second5);

// psi(240 T) from one period of P equals the modal evolution: the drift mode has moved by
// 240 T v1, the center modes have rotated.
let v1 = modes.mode(1, 0.0);
let d2 = modes.mode(2, orbits * T) - modes.mode(2, 0.0) - v1 * (orbits * T);

let alpha = 5.2e-6;
let f = [];
for k in [3, 5] {
    let tr = modes.mode_trajectory(k, #{ orbits: orbits, points: 48007 });
    let xs = tr.x.map(|v| v * alpha); let ys = tr.y.map(|v| v * alpha); let zs = tr.z.map(|v| v * alpha);
    f.push(plot(#{ kind: "3d", file: "fig15_psi" + k + ".svg",
        title: "Fig. 15: center mode psi" + k + ", stable L2 halo (Earth-Moon), 240 orbits",
        x_label: "x (rotating) [LU]", y_label: "y (rotating) [LU]", z_label: "z (rotating) [LU]", equal: true,
        series: [#{ label: "alpha psi" + k + ", alpha = 5.2e-6", x: xs, y: ys, z: zs, width: 1 }],
        markers: [#{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 6 },
                  #{ label: "psi" + k + "(0)", points: [[xs[0], ys[0], zs[0]]], shape: "dot", color: "red" }] }));
}
print("wrote " + f);

check("omega2 [rad/TU]", modes.frequencies[1], 0.7604, 0.00005);  // Sec. V text (Fig. 15): "omega_2 = 0.7604"
// Self-consistency: omega1 is the selection input; boundedness and the drift identity.
invariant("omega1 [rad/TU] (the selection input)", modes.frequencies[0], 1.2511, 0.00005);
invariant("psi3 bounded: max over orbits 120-240 / 0-120", second3 / first3, 1.0, 0.1);
invariant("psi5 bounded: max over orbits 120-240 / 0-120", second5 / first5, 1.0, 0.1);
invariant("drift mode after 240 orbits: psi2 - psi2(0) - 240 T v1", d2.norm(), 0.0, 1e-7);
