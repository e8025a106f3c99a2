// Elliott & Bosanac, Example 2 (Fig. 11-12): deployment from an Earth-Moon DRO (T ~ 4.8 d,
// epoch on the x axis between L1 and the Moon with ydot > 0). The chaser starts coincident
// with the target, where the geometric elements are singular (eps = 0), so the free
// variables are the non-singular rates V = (hdot0, alphadot0, betadot0) (Eq. 56) with the
// guess (0, 30 km / TOF, 0) (Eq. 57); constraints F = (h_f, eps_f - 30 km, epsdot_f) (Eq. 52),
// TOF 0.5 T, |F| < 1e-11.
//
// Reading (REPRO.md): use the DRO's in-plane oscillatory mode; for this planar orbit the
// out-of-plane mode's real and imaginary positions are collinear, so its center plane is
// undefined and relmo says so (the paper's solver did not converge with it).
// The paper gives the period as "approximately 4.8 days" (text). The example is run first at
// 4.8 d, as stated, and checked against the printed dv: relmo's values there round to within
// one unit of each printed last digit (0.125 + 0.063 = 0.189), so those checks use a
// tolerance of 1.5 units. Then, separately and labelled as a fit, a scan shows the window in
// which every printed digit comes out (4.76-4.775 d for relmo; REPRO.md: 4.765-4.775 d) and
// the values are checked at half a unit at 4.77 d. Iterations: reported, not checked (paper: 5; its counting is not stated).

let em = cr3bp("earth-moon");
let km = em.lu;
let epsf = 30.0 / km;
// The example at period `p` days: the DRO, its in-plane geometric elements and the transfer.
fn example(em, p, jacobian) {
    let dro = em.dro(#{ period: days(p) });
    let g = dro.geometric(#{ mode: "in-plane" });
    let tof = 0.5 * dro.period;
    let epsf = 30.0 / em.lu;
    let tr = g.shoot(#{
        tof: tof,
        from: #{ h: 0.0, alpha: 0.0, beta: 0.0 },
        free: ["hdot", "alphadot", "betadot"],
        guess: [0.0, epsf / tof, 0.0],
        constraints: #{ h: 0.0, eps: epsf, epsdot: 0.0 },
        tol: 1e-11,
        jacobian: jacobian,
    });
    #{ dro: dro, g: g, tof: tof, tr: tr, dv1: tr.burns[0].dv_mps, dv2: tr.burns[1].dv_mps }
}

// At the stated period.
let ex = example(em, 4.8, "fd");
let dro = ex.dro; let g = ex.g; let tr = ex.tr; let tof = ex.tof;
print(dro);
print(g);
print(tr);
for it in tr.history { print("  |F| = " + it.norm + ", V = " + it.free); }
let tr_stm = example(em, 4.8, "stm").tr;
print("with the STM Jacobian: " + tr_stm);
let dv1 = ex.dv1;
let dv2 = ex.dv2;
print(`at 4.8 d: ${dv1} + ${dv2} = ${dv1 + dv2} m/s (printed 0.126 + 0.064 = 0.190), TOF ${em.tu_to_days(tof)} d`);
print("iterations: " + tr.iterations + " Newton updates (" + tr.history.len() + " evaluations of F) with forward differences, " + tr_stm.iterations + " with the STM; paper: \"5 iterations\", counting not stated");

// The fit: the periods at which every printed digit comes out.
let fit = [];
for p in [4.750, 4.755, 4.760, 4.765, 4.770, 4.775, 4.780, 4.800] {
    let e = example(em, p, "fd");
    let r = |x| (x * 1000.0).round() / 1000.0;
    let all = r.call(e.dv1) == 0.126 && r.call(e.dv2) == 0.064 && r.call(e.dv1 + e.dv2) == 0.190;
    if all { fit.push(p); }
    print(`  fit scan: T = ${p} d: ${e.dv1} + ${e.dv2} = ${e.dv1 + e.dv2} m/s ${if all { "(all three printed digits)" } else { "" }}`);
}
print(`fit: every printed digit at T = ${fit} d`);
let fitted = example(em, 4.77, "fd");

// The geometric set is singular at the target: a clear error pointing to the non-singular set.
let msg = "";
try { dro.elements([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0); } catch (e) { msg = "" + e; }
print("elements at the target: " + msg);
// The out-of-plane mode of this planar orbit has no center plane.
let oop = "";
try { dro.geometric(#{ mode: "out-of-plane" }); } catch (e) { oop = "" + e; }
print("out-of-plane mode: " + oop);

// Fig. 11: the DRO in the rotating frame.
print("wrote " + plot_orbit(dro, "eb_fig11_dro.svg", #{ plane: "xy", title: "Fig. 11: Earth-Moon DRO, T = 4.8 d" }));

// Fig. 12: the deployment in the LVLH frame with the final relative ellipse (planar: the
// radial / along-track plane).
let arc = tr.trajectory(400);
let e1 = g.ellipse(epsf, tof, 200);
let xs = |pts, i| pts.map(|p| p[i] * km);
let end = tr.arrival_state;
print("wrote " + plot(#{ file: "eb_fig12_dro_deployment.svg", equal: true,
    title: "Fig. 12: deployment to eps 30 km, T = 4.8 d, TOF 0.5 T, " + ((dv1 + dv2) * 1000.0).round() / 1000.0 + " m/s",
    x_label: "along-track [km]", y_label: "radial [km]",
    series: [#{ label: "transfer", x: xs.call(arc, 1), y: xs.call(arc, 0), color: "blue" },
             #{ label: "final ellipse (tf)", x: xs.call(e1, 1), y: xs.call(e1, 0), style: "dotted", color: "black" }],
    markers: [#{ label: "target (start)", x: [0.0], y: [0.0], shape: "dot", color: "red", size: 6 },
              #{ label: "start", x: [0.0], y: [0.0], shape: "triangle" },
              #{ label: "end", x: [end[1] * km], y: [end[0] * km], shape: "cross" }] }));

let arrival = g.elements(tr.arrival_state, tof);
print("arrival (before the second burn): " + arrival);

// Paper checks at the stated period 4.8 d: relmo rounds to within one unit of each printed
// value, so the tolerance is 1.5 units of the last digit (see the header).
check("Ex. 2 first impulse at 4.8 d [m/s]", dv1, 0.126, 0.0015);    // Ex. 2 text: "0.126 m/s for the first impulsive maneuver"
check("Ex. 2 second impulse at 4.8 d [m/s]", dv2, 0.064, 0.0015);   // Ex. 2 text: "0.064 m/s for the second maneuver"
check("Ex. 2 total at 4.8 d [m/s]", dv1 + dv2, 0.190, 0.0015);      // Ex. 2 text: "a total transfer dv of 0.190 m/s"
check("Ex. 2 TOF 0.5 T at 4.8 d [d]", em.tu_to_days(tof), 2.4, 0.05);  // Ex. 2 text: "0.5 T, or approximately 2.4 days"
// The fit (period chosen inside the window that reproduces every digit): half a unit.
check("Ex. 2 (fit, T = 4.77 d) first impulse [m/s]", fitted.dv1, 0.126, 0.0005);       // Ex. 2 text: 0.126 m/s
check("Ex. 2 (fit, T = 4.77 d) second impulse [m/s]", fitted.dv2, 0.064, 0.0005);      // Ex. 2 text: 0.064 m/s
check("Ex. 2 (fit, T = 4.77 d) total [m/s]", fitted.dv1 + fitted.dv2, 0.190, 0.0005);  // Ex. 2 text: 0.190 m/s

// Self-consistency.
invariant("Ex. 2 STM Jacobian: same total [m/s]", tr_stm.total_dv_mps, dv1 + dv2, 1e-9);
invariant("Ex. 2 arrival eps [km]", arrival.eps * km, 30.0, 1e-6);
invariant("Ex. 2 converged: |F| below the tolerance 1e-11", tr.history[tr.history.len() - 1].norm, 0.0, 1e-11);
invariant("Ex. 2 fit window: 4.76-4.775 d give every printed digit (count of 8 scanned)", fit.len(), 4, 0);
invariant("Ex. 2 eps = 0 error points to the non-singular set (1 = yes)", if msg.contains("non-singular") { 1 } else { 0 }, 1, 0);
invariant("Ex. 2 out-of-plane mode rejected (1 = yes)", if oop.contains("collinear") { 1 } else { 0 }, 1, 0);
