// Burnett & Schaub, Fig. 5 and 6: the in-plane Table 1 relative orbit (black) as the sum of
// its weighted modes c_k psi_k, in the Cartesian (Fig. 5) and the spherical (Fig. 6) modes.
//
// Fig. 6 (spherical, Eq. 17-25): a line (mode 1), a distorted ellipse (3) and the offset circle
// (5). Fig. 5 (Cartesian): the Cartesian modes are defined in the authors' Ref. 13, not in this
// paper; relmo's reading (src/astro/modes/cartesian.rs) is the Jordan basis on the Cartesian
// unit vectors (x, xdot with the no-drift ydot, the circle forced by the Jordan chain, and
// ydot for the drift): three non-trivial planar modes, as the text says. The drift constant
// is ~0, so mode 6 stays near the origin. Initial points are dots. The paper prints no
// numbers for these figures: the checks are identities (self-consistency).

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let x0 = chief.deputy(#{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) });

for family in ["cartesian", "spherical"] {
    let modes = chief.modes(family);
    let c = modes.constants(x0);
    print(`${family}: ${c}`);
    let fig = if family == "cartesian" { "fig05_cartesian_decomposition.svg" } else { "fig06_spherical_decomposition.svg" };
    plot_modes(modes, fig, #{ c: c, modes: [1, 3, 5, 6], total: true,
        title: `B&S Fig. ${if family == "cartesian" { 5 } else { 6 }}: ${family} modal decomposition (Table 1)` });
    // The in-plane modes sum to the relative orbit (x, y) at every time: modes 2 and 4 have no
    // in-plane part.
    let worst = 0.0;
    for k in 0..=50 {
        let t = chief.period * k / 50.0;
        let sum = modes.mode(1, t) * c[0] + modes.mode(3, t) * c[2] + modes.mode(5, t) * c[4] + modes.mode(6, t) * c[5];
        let x = modes.state(c, t);
        let e = vec([sum[0] - x[0], sum[1] - x[1]]).norm();
        if e > worst { worst = e }
    }
    invariant(`Fig. ${if family == "cartesian" { 5 } else { 6 }}: in-plane modes sum to the orbit [km]`, worst, 0.0, 1e-9);
}
