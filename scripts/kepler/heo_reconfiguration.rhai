// A highly eccentric chief (e = 0.7, a = 26600 km, i = 63.4 deg) with a deputy 100 m away
// (60 m radial, 80 m along-track, no LVLH velocity): it drifts by ~25 km per orbit. A
// fuel-optimal impulsive reconfiguration (B&S Eq. 56-63) to a drift-free relative orbit, with
// a per-burn dv cap, verified nonlinearly: the plan flown in the nonlinear two-body motion
// (`apply`), then the deputy propagated for three more orbits without control (`propagate`).
// Checks: the cap (an invariant of the plan), the nonlinear end state against the linear one,
// and the nonlinear drift after the burns (zero for the target, up to second order).

let chief = kepler(#{ a: 26600.0, e: 0.7, i: deg(63.4), raan: deg(40), argp: deg(270), f: deg(60) });
print(chief);
let T = chief.period;
let m = chief.modes();
print(m);
let x0 = vec([0.06, 0.08, 0.0, 0.0, 0.0, 0.0]);
let c0 = m.constants(x0);
print(`c0 = ${c0}`);
let free = chief.propagate(x0, #{ to: T, points: 2 });
print(`uncontrolled: after one orbit the deputy is ${norm(free.last - x0)} km from its start`);

// Target: no drift (c1 = 0), the other constants kept.
let ct = c0;
ct[0] = 0.0;
let p = m.plan_impulsive(c0, ct, #{ from: 0.0, to: 2.0 * T, points: 200 });
print(p);
let bmax = 0.0;
for b in p.burns { if b.dv_norm > bmax { bmax = b.dv_norm; } }
let cap = 0.4 * bmax;
let pc = m.plan_impulsive(c0, ct, #{ from: 0.0, to: 2.0 * T, points: 200, max_dv: cap, merge: true });
print(pc);
print(`uncapped ${p.total_dv_mps} m/s; capped at ${to_mps(cap)} m/s per burn: ${pc.total_dv_mps} m/s in ${pc.count} burns`);
let worst = 0.0;
for b in pc.burns { if b.dv_norm / cap > worst { worst = b.dv_norm / cap; } }

let t_end = 2.0 * T;
let a = pc.apply(chief, #{ from: 0.0, to: t_end, points: 800 });
print(`nonlinear vs linear at the end: ${a.position_residual * 1000.0} m, ${to_mps(a.velocity_residual)} m/s`);
let x_end = a.nonlinear[a.nonlinear.len() - 1];
// After the burns: three free orbits in the nonlinear motion, from the epoch-aligned time 2T.
let after = chief.propagate(x_end, #{ from: t_end, to: t_end + 3.0 * T, points: 4 });
let drift = norm(after.states[3] - after.states[0]) / 3.0;
print(`nonlinear drift after the reconfiguration: ${drift * 1000.0} m per orbit (before: ${norm(free.last - x0) * 1000.0} m)`);

invariant("largest capped burn / cap", worst, 1.0, 1e-6);
invariant("nonlinear - linear end position [km] (100 m deputy: second order)", a.position_residual, 0.0, 0.002);
invariant("nonlinear drift per orbit after the burns [km]", drift, 0.0, 0.002);

let lx = []; let ly = []; let nx = []; let ny = [];
for s in a.linear { lx.push(s[0]); ly.push(s[1]); }
for s in a.nonlinear { nx.push(s[0]); ny.push(s[1]); }
let bx = []; let by = [];
for b in pc.burns { let s = m.state(pc.constants_at(b.t), b.t); bx.push(s[0]); by.push(s[1]); }
plot(#{ file: "heo_reconfiguration.svg", title: "e = 0.7: capped fuel-optimal reconfiguration (100 m deputy)",
        x_label: "y along-track [km]", y_label: "x radial [km]", equal: true,
        series: [ #{ label: "linear", x: ly, y: lx }, #{ label: "nonlinear (apply)", x: ny, y: nx, style: "dashed" } ],
        markers: [ #{ label: "burns", x: by, y: bx, shape: "triangle", color: "red" },
                   #{ label: "chief", x: [0], y: [0], shape: "star" } ] });
