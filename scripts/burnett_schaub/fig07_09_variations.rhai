// Burnett & Schaub, Fig. 7-9: design sweeps of the planar Table 1 relative orbit.
//
// Fig. 7 varies c1 (no re-scaling); Fig. 8 varies c3 and Fig. 9 varies c5, each re-scaled so
// that norm(c) equals the original norm(c) (Sec. IV.A). The original orbit is black; the
// initial point (t0) is a dot and the mid-orbit point (t0 + T/2) an x. The ranges are this
// script's choice (the paper does not print them); the checks state the prose: c1 shifts the
// orbit along-track and leaves the x extent unchanged; re-scaling keeps norm(c). These hold
// by construction (mode 1 has no x part; the re-scaling is relmo's): self-consistency checks,
// not paper numbers (the paper prints none for Fig. 7-9).

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let modes = chief.modes("spherical");
let c = modes.constants(chief.deputy(#{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) }));
let original = modes.trajectory(c, #{ points: 300 });

fn figure(file, title, curves, original, symbol) {
    let series = [#{ label: "original (Table 1)", x: original.x, y: original.y, color: "black", width: 3 }];
    let dots = #{ label: "t0", x: [], y: [], shape: "dot" };
    let crosses = #{ label: "t0 + T/2", x: [], y: [], shape: "x" };
    for cv in curves {
        series.push(#{ label: `${symbol} = ${cv.value}`, x: cv.x, y: cv.y });
        dots.x.push(cv.start[0]); dots.y.push(cv.start[1]);
        crosses.x.push(cv.mid[0]); crosses.y.push(cv.mid[1]);
    }
    plot(#{ file: file, title: title, x_label: "x (radial) [km]", y_label: "y (along-track) [km]",
            equal: true, series: series, markers: [dots, crosses] })
}

let c1 = modes.sweep(c, #{ index: 0, values: [-4.0, -2.0, 0.0, 2.0, 6.0, 8.0], points: 300 });
figure("fig07_c1.svg", "B&S Fig. 7: variations with c1", c1, original, "c1");
let c3 = modes.sweep(c, #{ index: 2, values: [7.07, 3.5, 0.0, -3.5, -7.07], rescale: true, points: 300 });
figure("fig08_c3_rescaled.svg", "B&S Fig. 8: variations with c3 (re-scaled)", c3, original, "c3");
let c5 = modes.sweep(c, #{ index: 4, values: [-3.61, 0.0, 3.61, 7.0, 14.0], rescale: true, points: 300 });
figure("fig09_c5_rescaled.svg", "B&S Fig. 9: variations with c5 (re-scaled)", c5, original, "c5");

// Prose checks. The x extent is the same for every c1 (mode 1 has no x component).
fn extent(v) { let lo = 1e9; let hi = -1e9; for a in v { if a < lo { lo = a } if a > hi { hi = a } } hi - lo }
let dx = extent(original.x);
for cv in c1 { invariant(`Fig. 7 c1 = ${cv.value}: x extent unchanged [km]`, extent(cv.x), dx, 1e-9); }
// Increasing c1 shifts the motion along-track: the mean y grows with c1 (by the mean of mode 1).
fn mean(v) { let s = 0.0; for a in v { s += a } s / v.len() }
let m1 = modes.mode_trajectory(1, #{ points: 300 });
invariant("Fig. 7: along-track shift per unit c1 = mean y of mode 1 (> 0)", (mean(c1[5].y) - mean(c1[0].y)) / 12.0, mean(m1.y), 1e-9);
for cv in c3 { invariant(`Fig. 8 c3 = ${cv.value}: norm(c) kept [km]`, cv.c.norm(), c.norm(), 1e-12); }
for cv in c5 { invariant(`Fig. 9 c5 = ${cv.value}: norm(c) kept [km]`, cv.c.norm(), c.norm(), 1e-12); }
