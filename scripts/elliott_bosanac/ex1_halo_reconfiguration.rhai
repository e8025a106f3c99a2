// Elliott & Bosanac, Example 1 (Fig. 9-10): formation reconfiguration about the Earth-Moon L2
// southern halo (T ~ 14.4 d). The chaser starts at the target's apoapsis on first-order
// quasi-periodic motion with (h 0, eps 20 km, theta 0) and zero rates; two impulses move it
// to eps 5 km in a time of flight of 0.1 T. Single shooting (E&B Eq. 52-55): constraints
// F = (h_f, eps_f - 5 km, epsdot_f) at arrival, free variables V = (hdot0, epsdot0,
// thetadot0), guess (0, (5 km - 20 km) / TOF, 0) (Eq. 55), |F| < 1e-11 (nondimensional).
// The second impulse puts the chaser on first-order quasi-periodic motion (all element rates
// zero), so it cancels the arrival hdot and thetadot.
//
// The paper gives the period as "approximately 14.4 days" (text and Fig. 9 caption). The
// example is run first at 14.4 d, as stated, and checked against the printed dv: relmo's
// values there round to within one unit of the printed last digit, so those checks use a
// tolerance of 1.5 units (a value that rounds to one unit off). Then, separately and labelled
// as a fit, a scan over the period shows the window in which relmo reproduces every printed
// digit (14.45-14.48 d for relmo; REPRO.md says 14.45-14.49 d, but at 14.49 d relmo's total
// is 0.2884, printed 0.289), and the printed values are checked at half a unit at 14.47 d. Iterations: the paper reports 5; relmo counts Newton updates (4 here; 5
// evaluations of F); how the paper counts is not stated, so it is reported, not checked.
// Jacobian: forward differences (the paper's method) and the analytic STM.

let em = cr3bp("earth-moon");
let km = em.lu;
let eps0 = 20.0 / km;
let epsf = 5.0 / km;
// The example at period `p` days: the halo, its geometric elements and the transfer.
fn example(em, p, jacobian) {
    let halo = em.halo(#{ l: 2, branch: "south", period: days(p) });
    let g = halo.geometric();
    let tof = 0.1 * halo.period;
    let eps0 = 20.0 / em.lu;
    let epsf = 5.0 / em.lu;
    let tr = g.shoot(#{
        tof: tof,
        from: #{ h: 0.0, eps: eps0, theta: 0.0 },
        free: ["hdot", "epsdot", "thetadot"],
        guess: [0.0, (epsf - eps0) / tof, 0.0],
        constraints: #{ h: 0.0, eps: epsf, epsdot: 0.0 },
        tol: 1e-11,
        jacobian: jacobian,
    });
    #{ halo: halo, g: g, tof: tof, tr: tr, dv1: tr.burns[0].dv_mps, dv2: tr.burns[1].dv_mps }
}

// At the stated period.
let ex = example(em, 14.4, "fd");
let halo = ex.halo; let g = ex.g; let tr = ex.tr; let tof = ex.tof;
print(halo);
print(g);
print(tr);
for it in tr.history { print("  |F| = " + it.norm + ", V = " + it.free); }
let tr_stm = example(em, 14.4, "stm").tr;
print("with the STM Jacobian: " + tr_stm);
let dv1 = ex.dv1;
let dv2 = ex.dv2;
print(`at 14.4 d: ${dv1} + ${dv2} = ${dv1 + dv2} m/s (printed 0.140 + 0.149 = 0.289), TOF ${em.tu_to_days(tof)} d`);
print("iterations: " + tr.iterations + " Newton updates (" + tr.history.len() + " evaluations of F) with forward differences, " + tr_stm.iterations + " with the STM; paper: \"5 iterations\", counting not stated");

// The fit: the periods at which every printed digit comes out.
let fit = [];
for p in [14.40, 14.44, 14.45, 14.46, 14.47, 14.48, 14.49, 14.50] {
    let e = example(em, p, "fd");
    let r = |x| (x * 1000.0).round() / 1000.0;
    let all = r.call(e.dv1) == 0.140 && r.call(e.dv2) == 0.149 && r.call(e.dv1 + e.dv2) == 0.289;
    if all { fit.push(p); }
    print(`  fit scan: T = ${p} d: ${e.dv1} + ${e.dv2} = ${e.dv1 + e.dv2} m/s ${if all { "(all three printed digits)" } else { "" }}`);
}
print(`fit: every printed digit at T = ${fit} d`);
let fitted = example(em, 14.47, "fd");

// Fig. 9: the halo in the rotating frame.
print("wrote " + plot_orbit(halo, "eb_fig09_halo.svg", #{ title: "Fig. 9: Earth-Moon L2 southern halo, T = 14.4 d" }));

// Fig. 10: the transfer in the LVLH frame with the initial and final relative ellipses.
let arc = tr.trajectory(400);
let e0 = g.ellipse(eps0, 0.0, 200);
let e1 = g.ellipse(epsf, tof, 200);
let xs = |pts, i| pts.map(|p| p[i] * km);
let start = tr.departure_state;
let end = tr.arrival_state;
print("wrote " + plot(#{ file: "eb_fig10_halo_transfer.svg", kind: "3d",
    title: "Fig. 10: eps 20 -> 5 km, T = 14.4 d, TOF 0.1 T, " + ((dv1 + dv2) * 1000.0).round() / 1000.0 + " m/s",
    x_label: "radial [km]", y_label: "along-track [km]", z_label: "cross-track [km]", equal: true,
    series: [#{ label: "transfer", x: xs.call(arc, 0), y: xs.call(arc, 1), z: xs.call(arc, 2), color: "blue" },
             #{ label: "initial ellipse (t0)", x: xs.call(e0, 0), y: xs.call(e0, 1), z: xs.call(e0, 2), style: "dotted", color: "black" },
             #{ label: "final ellipse (tf)", x: xs.call(e1, 0), y: xs.call(e1, 1), z: xs.call(e1, 2), style: "dotted", color: "gray" }],
    markers: [#{ label: "target", x: [0.0], y: [0.0], z: [0.0], shape: "dot", color: "red", size: 6 },
              #{ label: "start", x: [start[0] * km], y: [start[1] * km], z: [start[2] * km], shape: "triangle" },
              #{ label: "end", x: [end[0] * km], y: [end[1] * km], z: [end[2] * km], shape: "cross" }] }));

let arrival = g.elements(tr.arrival_state, tof);
let after = g.elements(tr.final_state, tof);
print("arrival (before the second burn): " + arrival);
print("after the second burn: " + after);

// Paper checks at the stated period 14.4 d: relmo rounds to within one unit of each printed
// value, so the tolerance is 1.5 units of the last digit (see the header).
check("Ex. 1 first impulse at 14.4 d [m/s]", dv1, 0.140, 0.0015);    // Ex. 1 text: "0.140 m/s for the first impulsive maneuver"
check("Ex. 1 second impulse at 14.4 d [m/s]", dv2, 0.149, 0.0015);   // Ex. 1 text: "0.149 m/s for the second maneuver"
check("Ex. 1 total at 14.4 d [m/s]", dv1 + dv2, 0.289, 0.0015);      // Ex. 1 text: "a total transfer dv of 0.289 m/s"
check("Ex. 1 TOF 0.1 T at 14.4 d [d]", em.tu_to_days(tof), 1.4, 0.05);    // Ex. 1 text: "0.1 T, or approximately 1.4 days"
// The fit (period chosen inside the window that reproduces every digit): half a unit.
check("Ex. 1 (fit, T = 14.47 d) first impulse [m/s]", fitted.dv1, 0.140, 0.0005);          // Ex. 1 text: 0.140 m/s
check("Ex. 1 (fit, T = 14.47 d) second impulse [m/s]", fitted.dv2, 0.149, 0.0005);         // Ex. 1 text: 0.149 m/s
check("Ex. 1 (fit, T = 14.47 d) total [m/s]", fitted.dv1 + fitted.dv2, 0.289, 0.0005);     // Ex. 1 text: 0.289 m/s

// Self-consistency.
invariant("Ex. 1 STM Jacobian: same total [m/s]", tr_stm.total_dv_mps, dv1 + dv2, 1e-9);
invariant("Ex. 1 arrival eps [km]", arrival.eps * km, 5.0, 1e-6);
invariant("Ex. 1 converged: |F| below the tolerance 1e-11", tr.history[tr.history.len() - 1].norm, 0.0, 1e-11);
invariant("Ex. 1 fit window: 14.45-14.48 d give every printed digit (count of 8 scanned)", fit.len(), 4, 0);
