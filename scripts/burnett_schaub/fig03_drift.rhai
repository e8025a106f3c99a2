// Burnett & Schaub, Fig. 3: the drift mode (mode 6) over 3 chief orbits.
//
// Same chief as Fig. 2 (a 12000 km, e 0.4, i 25 deg, omega 270.001 deg, f0 90 deg), normalised
// by Eq. 26 over the first orbit. Sec. II.A: the drift behaves as a secularly expanding mode 5
// plus a translation along y (the last term of Eq. 17): psi6(theta) - (theta - theta0) psi5(theta)
// is periodic. The check below measures that: after each orbit mode 6 has moved by exactly
// 2 pi k times mode 5 (normalisation factors included). The paper prints no number for
// Fig. 3, so these are self-consistency checks (identities of Eq. 17).

let chief = kepler(#{ a: 12000.0, e: 0.4, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let modes = chief.modes("spherical");
let raw = chief.modes("spherical", #{ normalize: false });

plot_modes(modes, "fig03_drift.svg", #{ orbits: 3, modes: [6], points: 1200,
    title: "B&S Fig. 3: drift mode, 3 orbits" });

// Jordan form of Eq. 17 (unnormalised modes): psi6(t0 + k T) - psi6(t0) = 2 pi k psi5(t0).
let T = chief.period;
for k in [1, 2, 3] {
    let jump = raw.mode(6, k * T) - raw.mode(6, 0.0);
    let expected = raw.mode(5, 0.0) * (2.0 * deg(180.0) * k);
    invariant(`Fig. 3 drift after ${k} orbit(s): |jump - 2 pi k psi5| / |jump|`, (jump - expected).norm() / jump.norm(), 0.0, 1e-9);
}
