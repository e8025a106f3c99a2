// Elliott & Bosanac, Example 1 (Fig. 9-10): formation reconfiguration about the Earth-Moon L2
// southern halo (T ~ 14.4 d). The chaser starts at the target's apoapsis on first-order
// quasi-periodic motion with (h 0, eps 20 km, theta 0) and zero rates; two impulses move it
// to eps 5 km in a time of flight of 0.1 T. Single shooting (E&B Eq. 52-55): constraints
// F = (h_f, eps_f - 5 km, epsdot_f) at arrival, free variables V = (hdot0, epsdot0,
// thetadot0), guess (0, (5 km - 20 km) / TOF, 0) (Eq. 55), |F| < 1e-11 (nondimensional).
// The second impulse puts the chaser on first-order quasi-periodic motion (all element rates
// zero), so it cancels the arrival hdot and thetadot.
//
// Reading (REPRO.md): "~14.4 d" is approximate. 14.40 d gives 0.141 + 0.149 m/s; relmo gets
// all three printed numbers for 14.45-14.48 d (14.49 d gives a total of 0.2884, printed
// 0.288). The checks run at 14.47 d. Iterations: the paper reports 5; relmo counts Newton
// updates (4 here; 5 constraint evaluations) with forward differences (the paper's method)
// and with the analytic STM Jacobian. Not tuned.

let em = cr3bp("earth-moon");
let halo = em.halo(#{ l: 2, branch: "south", period: days(14.47) });
print(halo);
let g = halo.geometric();
print(g);

let km = em.lu;
let T = halo.period;
let tof = 0.1 * T;
let eps0 = 20.0 / km;
let epsf = 5.0 / km;
let problem = #{
    tof: tof,
    from: #{ h: 0.0, eps: eps0, theta: 0.0 },
    free: ["hdot", "epsdot", "thetadot"],
    guess: [0.0, (epsf - eps0) / tof, 0.0],
    constraints: #{ h: 0.0, eps: epsf, epsdot: 0.0 },
    tol: 1e-11,
};
let tr = g.shoot(problem);
print(tr);
for it in tr.history { print("  |F| = " + it.norm + ", V = " + it.free); }
problem.jacobian = "stm";
let tr_stm = g.shoot(problem);
print("with the STM Jacobian: " + tr_stm);
let dv1 = tr.burns[0].dv_mps;
let dv2 = tr.burns[1].dv_mps;

// Fig. 9: the halo in the rotating frame.
print("wrote " + plot_orbit(halo, "eb_fig09_halo.svg", #{ title: "Fig. 9: L2 southern halo, T = " + halo.period_days + " d" }));

// Fig. 10: the transfer in the LVLH frame with the initial and final relative ellipses.
let arc = tr.trajectory(400);
let e0 = g.ellipse(eps0, 0.0, 200);
let e1 = g.ellipse(epsf, tof, 200);
let xs = |pts, i| pts.map(|p| p[i] * km);
let start = tr.departure_state;
let end = tr.arrival_state;
print("wrote " + plot(#{ file: "eb_fig10_halo_transfer.svg", kind: "3d",
    title: "Fig. 10: eps 20 -> 5 km, TOF 0.1 T, " + ((dv1 + dv2) * 1000.0).round() / 1000.0 + " m/s",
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
print("iterations: " + tr.iterations + " (forward differences), " + tr_stm.iterations + " (STM); paper: 5");

check("Ex. 1 first impulse [m/s]", dv1, 0.140, 0.0005);
check("Ex. 1 second impulse [m/s]", dv2, 0.149, 0.0005);
check("Ex. 1 total [m/s]", dv1 + dv2, 0.289, 0.0005);
check("Ex. 1 STM Jacobian: same total [m/s]", tr_stm.total_dv_mps, dv1 + dv2, 1e-9);
check("Ex. 1 arrival eps [km]", arrival.eps * km, 5.0, 1e-6);
check("Ex. 1 converged |F| below 1e-11", tr.history[tr.history.len() - 1].norm, 0.0, 1e-11);
