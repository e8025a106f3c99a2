// Burnett & Schaub Fig. 17 and Table 4 (initial state): the unstable northern L2 halo and
// its center mode psi3 over many orbits.
//
// Reading (REPRO.md): T = 14.676 d is rounded; the member is selected by its center
// frequency omega1 = 0.1288 (T = 14.6756 d). Modes ordered trivial, drift, center, center,
// stable, unstable (Eq. 45-46; printed Eq. 45f has v5 where v6 is meant). Table 4 uses
// v1 = +f/|f|, relmo's default. Epoch at apolune, as for Fig. 14.
let em = cr3bp("earth-moon");
let halo = em.halo(#{ l: 2, branch: "north", frequency: 0.1288 });
print(halo);
let modes = halo.modes();
print(modes);
let kinds = modes.kinds;
let ev = modes.eigenvalues;
print("saddle multipliers: " + ev[4].re + ", " + ev[5].re);

// Table 4: dx0 = V c0 with c0 = (0.2, 0, 0, 0, 0, 0) alpha.
let dx0 = modes.state([0.2, 0, 0, 0, 0, 0], 0.0);
print("Table 4 dx0 / alpha = " + dx0);

let f = [
    plot_orbit(halo, "fig17_unstable_halo.svg", #{ title: "Fig. 17: unstable northern L2 halo (Earth-Moon), T = 14.676 d" }),
    plot_orbit(halo, "fig17_unstable_halo_xz.svg", #{ plane: "xz", title: "Fig. 17: unstable L2 halo, xz projection" }),
];
// The center mode psi3 over 40 orbits (rotating frame, LU).
let pts = [];
for i in 0..=8000 {
    let x = modes.mode(3, 40 * halo.period * i / 8000);
    pts.push([x[0], x[1], x[2]]);
}
f.push(plot(#{ kind: "3d", file: "fig17_center_mode.svg",
    title: "Fig. 17: center mode psi3 (omega1 = 0.1288), 40 orbits",
    x_label: "x (rotating) [LU]", y_label: "y (rotating) [LU]", z_label: "z (rotating) [LU]", equal: true,
    series: [#{ label: "psi3 (rotating frame)", points: pts, width: 1 }],
    markers: [#{ label: "chief", points: [[0.0, 0.0, 0.0]], shape: "star", size: 9 },
              #{ label: "psi3(0)", points: [pts[0]], shape: "dot", color: "red" }] }));
print("wrote " + f);

// Paper checks, half a unit of the last printed digit. Printed zeros of dx0 are exactly 0
// (the xz-plane symmetry of the epoch state) and checked at the neighbours' precision.
check("Fig. 17 period [d]", halo.period_days, 14.676, 0.0005);  // Sec. V text: "a period of T = 14.676 days"
// Sec. V text: "trivial bounded and drift modes psi1 and psi2, two center modes psi3 and psi4,
// a stable mode psi5, and an unstable mode psi6" (1 = that order).
check("mode kinds: trivial, drift, center, center, stable, unstable (1 = yes)",
      if kinds == ["trivial", "drift", "center", "center", "stable", "unstable"] { 1 } else { 0 }, 1, 0);
check("Table 4 dx0[0] / alpha", dx0[0], 0, 0.0005);       // Table 4, "Initial state": 0.
check("Table 4 dx0[1] / alpha", dx0[1], -0.127, 0.0005);  // Table 4, "Initial state": -0.127
check("Table 4 dx0[2] / alpha", dx0[2], 0, 0.0005);       // Table 4, "Initial state": 0
check("Table 4 dx0[3] / alpha", dx0[3], -0.117, 0.0005);  // Table 4, "Initial state": -0.117
check("Table 4 dx0[4] / alpha", dx0[4], 0, 0.0005);       // Table 4, "Initial state": 0
check("Table 4 dx0[5] / alpha", dx0[5], -0.1, 0.05);      // Table 4, "Initial state": -0.1

// Self-consistency: omega1 = 0.1288 is the selection input.
invariant("omega1 [rad/TU] (the selection input)", modes.frequencies[0], 0.1288, 0.00005);
invariant("saddle pair lambda_s lambda_u = 1", ev[4].re * ev[5].re, 1.0, 1e-6);
invariant("orbit closes after one period [LU]", halo.closure, 0.0, 1e-10);
