// Burnett & Schaub, Fig. 4: the Table 1 relative orbit in 3D (LVLH, km), over one orbit.
//
// Chief and deputy of Table 1 (see table1_constants.rhai). The orbit is drawn from the modes,
// x(t) = Psi(t) c, with the chief (star) at the origin; the check compares it with the exact
// nonlinear deputy: they differ by the second-order terms only (about 14 m at most for this
// ~6.5 km orbit).

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let delta = #{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) };
let modes = chief.modes("spherical");
let c = modes.constants(chief.deputy(delta));

let orbit = modes.trajectory(c, #{ orbits: 1, points: 400 });
plot(#{ file: "fig04_relative_orbit.svg", kind: "3d", title: "B&S Fig. 4: Table 1 relative orbit",
    x_label: "x [km]", y_label: "y [km]", z_label: "z [km]", equal: true,
    series: [#{ label: "relative orbit", x: orbit.x, y: orbit.y, z: orbit.z, color: "blue" }],
    markers: [#{ label: "chief", x: [0.0], y: [0.0], z: [0.0], shape: "star", size: 8 },
              #{ label: "initial point", x: [orbit.x[0]], y: [orbit.y[0]], z: [orbit.z[0]], shape: "dot" }] });

// Linear vs nonlinear over the orbit, every T/20.
let worst = 0.0;
for k in 0..=20 {
    let t = chief.period * k / 20.0;
    let d = chief.deputy(delta, t) - modes.state(c, t);
    let e = vec([d[0], d[1], d[2]]).norm();
    if e > worst { worst = e }
}
// The paper prints no number for Fig. 4. Self-consistency: the linear orbit misses the exact
// deputy by second-order terms, bounded over one orbit by (n T) rho_max^2 / r_p (as in
// tests/control.rs), rho_max the largest separation.
let rho = 0.0;
for k in 0..orbit.x.len() { rho = max(rho, vec([orbit.x[k], orbit.y[k], orbit.z[k]]).norm()); }
let rp = chief.a * (1.0 - chief.e);
invariant("Fig. 4: |Psi c - nonlinear deputy| over one orbit [km] (second order)", worst, 0.0, 2.0 * deg(180.0) * rho * rho / rp);
