// The Earth-Moon L2 northern halo family, from its bifurcation with the planar Lyapunov
// family (T = 14.83 d, located where the out-of-plane stability index crosses +1) through the
// near-rectilinear range to the lunar surface (perilune radius 1800 km), by pseudo-arclength
// continuation. Period vs Jacobi constant and the two stability indices
// nu = (lambda + 1/lambda)/2, with the linearly stable members (both |nu| <= 1) marked, and
// the B&S stable halo (omega1 = 1.2511) starred. The ends of the stable bands (|nu| = 1) are
// members of the family, located by root-finding.
//
// Checked against published numbers: members of the JPL Three-Body Periodic Orbits
// catalogue (shared data file published_orbits.json, same mass ratio; the period in TU is
// unit-free), picked by their published period: relmo's apolune state and JPL's stability
// index (the largest |nu|) must agree. Tolerances: 1e-8 LU / LU/TU for the states (relmo's
// corrector closes orbits to 1e-10; JPL's states come from their own corrector), 1e-6
// relative for the index (it is ~ |lambda_max| / 2, which amplifies state differences).
//
// The stable band: its ends are defined by the largest |nu| = 1, so at each end that is a
// self-consistency check of the root-finding, not a paper row. No published value of the
// band ends is available here; they are printed, and held as invariants at the values located
// here (9.4192 and 10.3445 d) so that a change in the family core shows.

let em = cr3bp("earth-moon");
let fam = em.family("halo", #{ l: 2, branch: "north" });
print(fam);
let p = fam.periods_days;
let stable = fam.stable;
let nu = fam.stability;
let ilo = -1;
let ihi = -1;
for i in 0..p.len() {
    if stable[i] && p[i] > 8.0 {
        if ilo < 0 || p[i] < p[ilo] { ilo = i; }
        if ihi < 0 || p[i] > p[ihi] { ihi = i; }
    }
}
let lo = p[ilo];
let hi = p[ihi];
let edge = |i| { let a = nu[i][0].abs(); let b = nu[i][1].abs(); if a > b { a } else { b } };
print("stable band (T > 8 d, ends where the largest |nu| = 1): " + lo + " to " + hi + " d");
let bs = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
let nrho = em.halo(#{ l: 2, branch: "south", period: days(6.1) });
print("southern NRHO 6.1 d: " + nrho + ", perilune " + nrho.perilune + " km");
print("wrote " + plot_family(fam, "earth_moon_l2_halo_family.svg", #{ mark: bs }));
print("wrote " + plot_orbit(nrho, "earth_moon_l2_nrho_6p1d.svg", #{ title: "Earth-Moon southern L2 NRHO, T = 6.1 d" }));

// Published JPL members, selected by their published period (TU).
let near_bif = em.halo(#{ l: 2, branch: "north", period_tu: 3.4122877697103866 });
let mid = em.halo(#{ l: 2, branch: "north", period_tu: 2.789849359755705 });
let nrho_n = em.halo(#{ l: 2, branch: "north", period_tu: 1.5178035526683518 });
let index = |o| max(abs(o.stability[0]), abs(o.stability[1]));
// published: JPL L2N halo #5 (near the bifurcation), published_orbits.json "JPL L2N halo #5 (allgo)"
check("JPL L2N halo #5: x0 [LU]", near_bif.state0[0], 1.180506824843928, 1e-8);     // published: x0 = 1.180506824843928
check("JPL L2N halo #5: z0 [LU]", near_bif.state0[2], 0.01990687479633898, 1e-8);   // published: z0 = 0.01990687479633898
check("JPL L2N halo #5: stability index", index.call(near_bif), 588.198937534318, 588.198937534318 * 1e-6);  // published: 588.198937534318
// published: published_orbits.json "JPL L2N halo x0=1.1113 (monodromy test)"
check("JPL L2N halo x0=1.1113: x0 [LU]", mid.state0[0], 1.111343996268567, 1e-8);    // published: x0 = 1.111343996268567
check("JPL L2N halo x0=1.1113: z0 [LU]", mid.state0[2], 0.1933928533064504, 1e-8);   // published: z0 = 0.1933928533064504
check("JPL L2N halo x0=1.1113: vy0 [LU/TU]", mid.state0[4], -0.22201580631068876, 1e-8);  // published: vy0 = -0.22201580631068876
check("JPL L2N halo x0=1.1113: stability index", index.call(mid), 12.870946871458, 12.870946871458 * 1e-6);  // published: 12.870946871458
// published: published_orbits.json "JPL L2N NRHO x0=1.0225 (Moran; C, stab from cislab)"
check("JPL L2N NRHO x0=1.0225: x0 [LU]", nrho_n.state0[0], 1.0225293572044083, 1e-8);  // published: x0 = 1.0225293572044083
check("JPL L2N NRHO x0=1.0225: z0 [LU]", nrho_n.state0[2], 0.1824445065992231, 1e-8);  // published: z0 = 0.1824445065992231
check("JPL L2N NRHO x0=1.0225: stability index", index.call(nrho_n), 1.33678978716921, 1.33678978716921 * 1e-6);  // published: 1.33678978716921
// B&S Sec. V text: "Consider a stable northern L2 halo orbit with an orbit period of
// T = 9.504 days" (1 = relmo finds it inside the stable band).
check("B&S 9.504 d halo is linearly stable (1 = yes)", if bs.period_days > lo && bs.period_days < hi { 1 } else { 0 }, 1, 0);

// Self-consistency.
invariant("members (about 110)", fam.len, 110, 40);
invariant("stable band lower end: largest |nu| there", edge.call(ilo), 1.0, 1e-6);
invariant("stable band upper end: largest |nu| there", edge.call(ihi), 1.0, 1e-6);
invariant("stable band lower end [d] (as located here)", lo, 9.42, 0.01);
invariant("stable band upper end [d] (as located here)", hi, 10.34, 0.01);
invariant("period at the Lyapunov bifurcation [d] (out-of-plane index = +1)", p[0], 14.83, 0.01);
invariant("NRHO 6.1 d closes [LU]", nrho.closure, 0.0, 1e-10);
