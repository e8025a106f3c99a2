// A first tour of relmo. Run it with:  cargo run --release -- run scripts/tour.rhai
// Everything inside relmo is km, s, km/s and rad; helpers convert at the edges.

print("Units: deg(25) = " + deg(25) + " rad, days(1) = " + days(1) + " s, mps(2.7) = " + mps(2.7) + " km/s");

// Vectors and matrices index from 0 and print readably.
let r = vec([7000, 0, 0]);
let v = vec([0, 7.5, 1.0]);
let h = r.cross(v);
print("r x v = " + h + ", |h| = " + h.norm() + " km^2/s");

let m = mat([[2, 1], [1, 3]]);
print(m.inverse() * vec([1, 2]));

// Stdlib modules are imported by name; the prelude (linspace, clamp) needs no import.
import "units" as u;
print("150 m = " + u::m(150) + " km; five times: " + linspace(0, hours(1), 5));

// `check` compares relmo with a number printed in a paper (quote where, beside it);
// `invariant` records a self-consistency check. `relmo run` prints both tables at the end
// and exits 1 if any fails.
invariant("pi from deg(180)", deg(180), 3.14159, 1e-5);

// A Keplerian chief (Earth, two-body; add `j2: true` for J2) and the exact LVLH state of a
// deputy whose elements differ slightly (the Burnett & Schaub Table 1 pair).
let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25), raan: 0, argp: deg(270.001), f: deg(90) });
print(chief);
let x0 = chief.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) });
print("deputy in LVLH [km, km/s]: " + x0);
// The linear state transition matrix over one orbit predicts the deputy to second order.
let miss = (chief.stm(0, chief.period) * x0 - chief.deputy(#{ de: 0.0002, di: deg(0.02), df: deg(0.003) }, chief.period)).norm();
print("linear prediction after one orbit misses by " + miss + " km");
// Its modal constants in the B&S spherical modes (Eq. 26 normalisation, km; the default
// Kepler modes are the ROE ones).
let c = chief.modes("spherical").constants(x0);
print("modal constants: " + c);
check("B&S Table 1 c3 [km]", c[2], 7.07, 0.005);  // B&S Table 1, "Modal Constants": c3 = 7.07

// The Earth-Moon CR3BP (nondimensional: LU, TU) and the stable L2 halo of the papers.
let em = cr3bp("earth-moon");
print(em);
let halo0 = [1.070065584137696, 0, 0.201560570477268, 0, -0.186035812031924, 0];
let period = 2.188611244561926;
print("L2 at x = " + em.lpoint(2)[0] + " LU; halo period " + em.tu_to_days(period) + " d; Jacobi " + em.jacobi(halo0));
invariant("halo closes after one period [LU]", (em.propagate(halo0, period) - vec(halo0)).norm(), 0.0, 1e-9);

// Plots are SVG files in the output folder (--out DIR, default out/).
let states = em.trajectory(halo0, period, 300);
let xs = states.map(|s| s[0]);
let zs = states.map(|s| s[2]);
let file = plot(#{ file: "tour_halo_xz.svg", title: "Stable northern Earth-Moon L2 halo (T = 9.504 d)",
    x_label: "x (rotating) [LU]", y_label: "z (rotating) [LU]", equal: true,
    series: [#{ label: "halo", x: xs, y: zs }],
    markers: [#{ label: "L2", x: [em.lpoint(2)[0]], y: [0.0], shape: "x" },
              #{ label: "apolune (epoch)", x: [halo0[0]], y: [halo0[2]], shape: "dot" }] });
print("wrote " + file);
