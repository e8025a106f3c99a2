// Elliott & Bosanac, Example 2 (Fig. 11-12): deployment from an Earth-Moon DRO (T ~ 4.8 d,
// epoch on the x axis between L1 and the Moon with ydot > 0). The chaser starts coincident
// with the target, where the geometric elements are singular (eps = 0), so the free
// variables are the non-singular rates V = (hdot0, alphadot0, betadot0) (Eq. 56) with the
// guess (0, 30 km / TOF, 0) (Eq. 57); constraints F = (h_f, eps_f - 30 km, epsdot_f) (Eq. 52),
// TOF 0.5 T, |F| < 1e-11.
//
// Reading (REPRO.md): use the DRO's in-plane oscillatory mode; for this planar orbit the
// out-of-plane mode's real and imaginary positions are collinear, so its center plane is
// undefined and relmo says so (the paper's solver did not converge with it). "~4.8 d" is
// approximate: 4.80 d gives 0.188 m/s in total; 4.765-4.775 d give the printed numbers. The
// checks run at 4.77 d. Iterations: reported, not tuned (paper: 5).

let em = cr3bp("earth-moon");
let dro = em.dro(#{ period: days(4.77) });
print(dro);
let g = dro.geometric(#{ mode: "in-plane" });
print(g);

let km = em.lu;
let T = dro.period;
let tof = 0.5 * T;
let epsf = 30.0 / km;
let problem = #{
    tof: tof,
    from: #{ h: 0.0, alpha: 0.0, beta: 0.0 },
    free: ["hdot", "alphadot", "betadot"],
    guess: [0.0, epsf / tof, 0.0],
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

// The geometric set is singular at the target: a clear error pointing to the non-singular set.
let msg = "";
try { dro.elements([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0); } catch (e) { msg = "" + e; }
print("elements at the target: " + msg);
// The out-of-plane mode of this planar orbit has no center plane.
let oop = "";
try { dro.geometric(#{ mode: "out-of-plane" }); } catch (e) { oop = "" + e; }
print("out-of-plane mode: " + oop);

// Fig. 11: the DRO in the rotating frame.
print("wrote " + plot_orbit(dro, "eb_fig11_dro.svg", #{ plane: "xy", title: "Fig. 11: Earth-Moon DRO, T = " + dro.period_days + " d" }));

// Fig. 12: the deployment in the LVLH frame with the final relative ellipse (planar: the
// radial / along-track plane).
let arc = tr.trajectory(400);
let e1 = g.ellipse(epsf, tof, 200);
let xs = |pts, i| pts.map(|p| p[i] * km);
let end = tr.arrival_state;
print("wrote " + plot(#{ file: "eb_fig12_dro_deployment.svg", equal: true,
    title: "Fig. 12: deployment to eps 30 km, TOF 0.5 T, " + ((dv1 + dv2) * 1000.0).round() / 1000.0 + " m/s",
    x_label: "along-track [km]", y_label: "radial [km]",
    series: [#{ label: "transfer", x: xs.call(arc, 1), y: xs.call(arc, 0), color: "blue" },
             #{ label: "final ellipse (tf)", x: xs.call(e1, 1), y: xs.call(e1, 0), style: "dotted", color: "black" }],
    markers: [#{ label: "target (start)", x: [0.0], y: [0.0], shape: "dot", color: "red", size: 6 },
              #{ label: "start", x: [0.0], y: [0.0], shape: "triangle" },
              #{ label: "end", x: [end[1] * km], y: [end[0] * km], shape: "cross" }] }));

let arrival = g.elements(tr.arrival_state, tof);
print("arrival (before the second burn): " + arrival);
print("iterations: " + tr.iterations + " (forward differences), " + tr_stm.iterations + " (STM); paper: 5");

check("Ex. 2 first impulse [m/s]", dv1, 0.126, 0.0005);
check("Ex. 2 second impulse [m/s]", dv2, 0.064, 0.0005);
check("Ex. 2 total [m/s]", dv1 + dv2, 0.190, 0.0005);
check("Ex. 2 STM Jacobian: same total [m/s]", tr_stm.total_dv_mps, dv1 + dv2, 1e-9);
check("Ex. 2 arrival eps [km]", arrival.eps * km, 30.0, 1e-6);
check("Ex. 2 eps = 0 error points to the non-singular set (1 = yes)", if msg.contains("non-singular") { 1 } else { 0 }, 1, 0);
check("Ex. 2 out-of-plane mode rejected (1 = yes)", if oop.contains("collinear") { 1 } else { 0 }, 1, 0);
