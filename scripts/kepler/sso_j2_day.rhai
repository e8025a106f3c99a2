// The LEO formation of leo_formation.rhai (a = 6878 km, e = 0.001, i = 97.4 deg, f0 = 0; 1 km
// passive-safety ellipse) over one sun-synchronous day with J2: its osculating modal
// constants (B&S Eq. 30 about the true J2 chief, and the nonlinear truth mapped to c) in the
// default ROE modes. Their variation stays of the order of the relative distance; the
// spherical modes (at f0 = 90 deg, where they exist) walk to tens of km for the same
// formation, because their constants cancel (cancellation factor ~1.7e3 at e = 0.001).

let chief = kepler(#{ a: 6878.0, e: 0.001, i: deg(97.4), j2: true });
let m = chief.modes();
let c = m.constants(vec([0, 0, 0, 0, 0, 0]));
c[2] = 1.0;
c[4] = 0.5;
let x0 = m.state(c, 0.0);
let orbits = days(1.0) / chief.period;
print(`one day = ${orbits} orbits`);

let lin = chief.osculating(x0, #{ orbits: orbits, points: 1500 });
let tru = chief.osculating(x0, #{ orbits: orbits, points: 1500, model: "truth" });
print(lin);
print(tru);
let rho = 0.0;
for s in tru.states { let r = norm(vec([s[0], s[1], s[2]])); if r > rho { rho = r; } }
let biggest = |h| { let b = 0.0; for v in h.max_abs_change() { if v > b { b = v; } } b };
let dl = biggest.call(lin);
let dt = biggest.call(tru);
print(`max |c_i(t) - c_i(t0)| over the day: Eq. 30 ${dl} km, truth ${dt} km; max relative distance ${rho} km`);
print(`per constant (Eq. 30): ${lin.max_abs_change()}`);

// The same formation in the spherical modes, at f0 = 90 deg.
let chief90 = kepler(#{ a: 6878.0, e: 0.001, i: deg(97.4), f: deg(90), j2: true });
let x90 = chief90.modes().state(c, 0.0);
let sph = chief90.osculating(x90, #{ orbits: orbits, points: 1500, modes: "spherical" });
print(`spherical modes at f0 = 90 deg: max |c_i(t) - c_i(t0)| = ${sph.max_abs_change()} km`);

// References: the relative distance (an invariant scale of the formation) and the nonlinear
// truth.
invariant("max |dc| over one day (Eq. 30, ROE) / max relative distance (in [0, 1])", dl / rho, 0.5, 0.5);
invariant("max |dc| over one day (truth, ROE) / max relative distance (in [0, 1])", dt / rho, 0.5, 0.5);
invariant("Eq. 30 vs truth: max |dc| difference [km]", (dl - dt).abs(), 0.0, 0.1);

let t_h = lin.t.map(|t| t / 3600.0);
let series = [];
for i in 0..6 {
    series.push(#{ label: `c${i + 1} (${m.names[i]})`, x: t_h, y: lin.changes(i) });
}
plot(#{ file: "sso_j2_day_constants.svg", title: "ROE constants over one day with J2: c_i(t) - c_i(t0)",
        x_label: "t [h]", y_label: "change [km]", series: series });
