// Burnett & Schaub, Fig. 2: the normalised in-plane spherical Keplerian modes 1, 3, 5, 6.
//
// Chief a = 12000 km, e = 0.4, i = 25 deg, Omega = 0, omega = 270.001 deg, f0 = 90 deg.
// Modes are normalised by Eq. 26 (largest position norm over exactly one orbit = 1).
// What the figure shows (Sec. II.A): mode 1 a line in y (drawn flipped about y = 0, as the
// paper does), mode 3 the teardrop, mode 5 an offset circle whose radius over centre distance
// is e, mode 6 the drift; mode 1 spans the same y bounds as the circle. Initial points: dots.
// Reading: omega = 270.001 deg is the paper's way round the q1 = 0 singularity of its printed
// Eq. 20; relmo's modes are regular there (omega = 270 deg gives the same picture).

let chief = kepler(#{ a: 12000.0, e: 0.4, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let modes = chief.modes("spherical");
print(modes);

plot_modes(modes, "fig02_modes.svg", #{ orbits: 1, modes: [1, 3, 5, 6], flip: [1],
    title: "B&S Fig. 2: normalised in-plane modes (a 12000 km, e 0.4)" });

// Checks against the prose of Fig. 2: sample one orbit.
let circle = modes.mode_trajectory(5, #{ orbits: 1, points: 2001 });
let line = modes.mode_trajectory(1, #{ orbits: 1, points: 2001 });
let ymin = 1e9; let ymax = -1e9; let lmin = 1e9; let lmax = -1e9; let xline = 0.0;
for k in 0..circle.y.len() {
    let y = circle.y[k].abs(); if y < ymin { ymin = y } if y > ymax { ymax = y }
    let l = line.y[k].abs(); if l < lmin { lmin = l } if l > lmax { lmax = l }
    if line.x[k].abs() > xline { xline = line.x[k].abs() }
}
let radius = (ymax - ymin) / 2.0;
let centre = (ymax + ymin) / 2.0;
// Sec. II.A text: "the chief eccentricity dictates the ratio of the offset circle's radius to
// its distance from the origin", with e = 0.4 printed for Fig. 2 (half a unit: 0.05).
check("Fig. 2 mode 5: radius / centre distance (= e)", radius / centre, 0.4, 0.05);
// Self-consistency: the same statements against relmo's own numbers, at the sampling's
// resolution (2001 points per orbit: ~1e-6 of the extremes).
invariant("Fig. 2 mode 5: radius / centre distance = chief.e", radius / centre, chief.e, 1e-5);
invariant("Fig. 2 mode 1: x = 0 (a line in y)", xline, 0.0, 1e-9);
invariant("Fig. 2 mode 1 and mode 5: same max |y|", lmax, ymax, 1e-5);
invariant("Fig. 2 mode 1 and mode 5: same min |y|", lmin, ymin, 1e-5);
