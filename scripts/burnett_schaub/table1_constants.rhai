// Burnett & Schaub, Table 1: the modal constants of a bounded relative orbit.
//
// Chief (a, e, i, Omega, omega, f0) = (8600 km, 0.2, 25 deg, 0, 270.001 deg, 90 deg); deputy
// delta-elements (0, 0.0002, 0.02 deg, 0, 0, 0.003 deg). Readings (REPRO.md): the last
// difference is delta f (true anomaly); the deputy state is the exact nonlinear LVLH state;
// normalisation is Eq. 26 over exactly one orbit from the epoch; c in km.
// Printed: c = (4.3, 0.0, 7.07, 3.60, 3.61, -0.014). c6 != 0 although delta a = 0: the exact
// state carries second-order terms the linear no-drift condition does not cancel; the linear
// map of the same element differences gives c6 = 0 (checked below).

let chief = kepler(#{ a: 8600.0, e: 0.2, i: deg(25.0), raan: 0.0, argp: deg(270.001), f: deg(90.0) });
let delta = #{ da: 0.0, de: 0.0002, di: deg(0.02), draan: 0.0, dargp: 0.0, df: deg(0.003) };
let modes = chief.modes("spherical");
let x0 = chief.deputy(delta);
let c = modes.constants(x0);
print(`deputy x0 = ${x0}`);
print(c);

// The linear map of the element differences: central difference of the exact map
// (step 1e-2 of delta; its cubic remainder is ~1e-9 km).
let h = 0.01;
let scaled = |s| #{ da: 0.0, de: 0.0002 * s, di: deg(0.02) * s, draan: 0.0, dargp: 0.0, df: deg(0.003) * s };
let x_lin = (chief.deputy(scaled.call(h)) - chief.deputy(scaled.call(-h))) / (2.0 * h);
let c_lin = modes.constants(x_lin);
print(`linear map: ${c_lin}`);

// Tolerances: half a unit of the last printed digit.
check("Table 1 c1 [km]", c[0], 4.3, 0.05);       // Table 1, "Modal Constants": c = (4.3, ...)
check("Table 1 c2 [km]", c[1], 0.0, 0.05);       // Table 1, "Modal Constants": c = (., 0.0, ...)
check("Table 1 c3 [km]", c[2], 7.07, 0.005);     // Table 1, "Modal Constants": c = (., ., 7.07, ...)
check("Table 1 c4 [km]", c[3], 3.60, 0.005);     // Table 1, "Modal Constants": c = (..., 3.60, ., .)
check("Table 1 c5 [km]", c[4], 3.61, 0.005);     // Table 1, "Modal Constants": c = (..., 3.61, .)
check("Table 1 c6 [km]", c[5], -0.014, 0.0005);  // Table 1, "Modal Constants": c = (..., -0.014)
// The prose (Sec. IV.A: c6 != 0 only because delta a = 0 is the nonlinear no-drift condition)
// restated on relmo's linear map: ~1e-9 km of central-difference remainder.
invariant("c6 of the linear element map [km]", c_lin[5], 0.0, 1e-6);
