// The 9:2 southern L2 NRHO of Earth-Moon (the Gateway orbit class): nine revolutions in two
// synodic months (29.530589 d / 4.5 = 6.5624 d). Its Floquet multipliers, its B&S Floquet
// modes (the flip pair lambda < 0 needs the real Floquet form with P(t) periodic over 2T), a
// plot of the modes over two periods, the modal constants of a deputy 1 km from the chief,
// and an impulsive plan that removes the deputy's unstable (flip) component within one period.
//
// Published reference: Zimovan-Spreen's 9:2 L2 southern NRHO (Purdue PhD dissertation 2021,
// pp. 245-246, the same mu): x0 = 1.02134, z0 = -0.18162, vy0 = -0.10176 at apolune,
// T = 1.50206 TU, C = 3.04719 (five digits as printed, checked to one unit of the last; the
// dissertation's TU gives 6.5556 d, ours 6.5227 d: the member is selected by the printed
// period in TU). The 9:2 orbit itself is then selected by its resonant period in days.
let em = cr3bp("earth-moon");
let LU = em.lu;
let spreen = #{ x0: 1.02134, z0: -0.18162, vy0: -0.10176, period_tu: 1.50206, jacobi: 3.04719 };
let ref = em.halo(#{ l: 2, branch: "south", period_tu: spreen.period_tu });
print(`Zimovan-Spreen 9:2 member: ${ref}`);
let nrho = em.halo(#{ l: 2, branch: "south", period: days(29.530589 / 4.5) });
print(nrho);
let T = nrho.period;
print(`9:2 NRHO: T = ${nrho.period_days} d, C = ${nrho.jacobi}, perilune ${nrho.perilune} km, apolune ${nrho.apolune} km, stability ${nrho.stability}`);
let mult = nrho.eigenvalues;
print(`multipliers: ${mult}`);

// The real multipliers below zero: the flip pair (period doubling).
let flips = mult.filter(|z| z.im.abs() < 1e-9 && z.re < 0.0).map(|z| z.re);
print(`flip pair: ${flips}`);

let m = nrho.modes();
print(m);
print(`mode names: ${m.names}`);
let ku = -1; let ks = -1;
for k in 0..6 {
    if m.names[k].starts_with("unstable") { ku = k + 1; }
    if m.names[k].starts_with("stable") { ks = k + 1; }
}
let lu = if flips[0].abs() > flips[1].abs() { flips[0] } else { flips[1] };
// A mode is a solution of the variational equations: the unstable flip mode is multiplied
// by lambda_u < 0 over one period, and Psi(2T) = M^2 Psi(0) (P(t0 + 2T) = P(t0)).
let v0 = m.mode(ku, 0.0);
let vT = m.mode(ku, T);
let M = nrho.monodromy();
let rel2 = 0.0;
for k in 1..=6 {
    let want = M * (M * m.mode(k, 0.0));
    let r = norm(m.mode(k, 2.0 * T) - want) / norm(want);
    if r > rel2 { rel2 = r; }
}
print("wrote " + plot_modes(m, "nrho_9_2_modes.svg", #{ orbits: 2, plane: "3d", title: "9:2 L2 southern NRHO: Floquet modes over two periods" }));

// A deputy 1 km from the chief along the rotating x axis, at rest relative to it.
let dx = vec([1.0 / LU, 0.0, 0.0, 0.0, 0.0, 0.0]);
let c0 = m.constants(dx);
print(`modal constants of the 1 km deputy: ${c0}`);
// Linear prediction after one period against the nonlinear CR3BP.
let lin = m.state(c0, T);
let nl = em.propagate(nrho.state0 + dx, T) - em.propagate(nrho.state0, T);
let pos = |x| vec([x[0], x[1], x[2]]);
let lin_err = norm(pos.call(nl) - pos.call(lin)) * LU;
print(`after one period: nonlinear offset ${norm(pos.call(nl)) * LU} km, linear - nonlinear ${lin_err} km`);

// Impulsive plan: remove the flip pair's components (no growth), keep the rest.
let ct = c0.to_array();
ct[ku - 1] = 0.0;
ct[ks - 1] = 0.0;
let plan = m.plan_impulsive(c0, ct, #{ from: 0.0, to: T, points: 64 });
print(plan);
for b in plan.burns { print(`  burn at ${em.tu_to_days(b.t)} d: ${b.dv_norm * em.vu * 1e6} mm/s`); }
let applied = plan.apply(em, nrho.state0, #{ from: 0.0, to: 2.0 * T, points: 400 });
print(`plan applied in the nonlinear CR3BP over two periods: final position residual ${applied.position_residual * LU} km`);
let cf = plan.c_final.to_array();

check("9:2 member at Zimovan-Spreen's T: x0 [LU]", ref.state0[0], 1.02134, 1e-5);  // published: Zimovan-Spreen 2021 pp. 245-246, x0 = 1.02134
check("9:2 member at Zimovan-Spreen's T: z0 [LU]", ref.state0[2], -0.18162, 1e-5);  // published: Zimovan-Spreen 2021 pp. 245-246, z0 = -0.18162
check("9:2 member at Zimovan-Spreen's T: vy0 [LU/TU]", ref.state0[4], -0.10176, 1e-5);  // published: Zimovan-Spreen 2021 pp. 245-246, vy0 = -0.10176
check("9:2 member at Zimovan-Spreen's T: C", ref.jacobi, 3.04719, 1e-5);  // published: Zimovan-Spreen 2021 pp. 245-246, jacobi = 3.04719
invariant("9:2 NRHO closes after one period [LU]", nrho.closure, 0.0, 1e-10);
invariant("flip pair: two negative real multipliers", flips.len(), 2, 0);
invariant("flip pair: lambda_s lambda_u = 1", flips[0] * flips[1], 1.0, 1e-8);
invariant("stability index of the flip pair (lambda + 1/lambda)/2", nrho.stability[0], 0.5 * (lu + 1.0 / lu), 1e-8);
invariant("unstable flip mode: psi(T) = lambda_u psi(0)", norm(vT - lu * v0) / norm(lu * v0), 0.0, 1e-8);
invariant("unstable flip mode: psi(T) = M psi(0) (monodromy from a full propagation)", norm(vT - M * v0) / norm(M * v0), 0.0, 1e-8);
invariant("Psi(2T) = M^2 Psi(0), largest relative column error (P periodic over 2T)", rel2, 0.0, 1e-8);
// Second order in the offset: the error is of the order |dx|^2 / (perilune radius) times the
// growth over the period; 1 km^2 / 3250 km x |lambda_u| = 7e-4 km; the tolerance is 10 x that.
invariant("1 km deputy: linear vs nonlinear after T [km]", lin_err, 0.0, 10.0 * lu.abs() / nrho.perilune);
invariant("plan applied in the nonlinear CR3BP: |nonlinear - linear| after 2T [km]", applied.position_residual * LU, 0.0, 10.0 * lu.abs() / nrho.perilune);
invariant("plan removes the unstable constant (linear)", cf[ku - 1] * LU, 0.0, 1e-9);
invariant("plan: final constants meet the target (relative)", plan.target_error, 0.0, 1e-6);
