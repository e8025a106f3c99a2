// The Earth-Moon L2 northern halo family, from its bifurcation with the planar Lyapunov
// family (T = 14.83 d, located where the out-of-plane stability index crosses +1) through the
// near-rectilinear range to the lunar surface (perilune radius 1800 km), by pseudo-arclength
// continuation. Period vs Jacobi constant and the two stability indices
// nu = (lambda + 1/lambda)/2, with the linearly stable members (both |nu| <= 1) marked, and
// the B&S stable halo (omega1 = 1.2511) starred. The ends of the stable bands (|nu| = 1) are
// members of the family, located by root-finding.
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
print("stable band (T > 8 d): " + lo + " to " + hi + " d");
let bs = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
let nrho = em.halo(#{ l: 2, branch: "south", period: days(6.1) });
print("southern NRHO 6.1 d: " + nrho + ", perilune " + nrho.perilune + " km");
print("wrote " + plot_family(fam, "earth_moon_l2_halo_family.svg", #{ mark: bs }));
print("wrote " + plot_orbit(nrho, "earth_moon_l2_nrho_6p1d.svg", #{ title: "southern L2 NRHO, T = 6.1 d" }));

check("members (about 110)", fam.len, 110, 40);
check("B&S stable halo inside the stable band (1 = yes)", if bs.period_days > lo && bs.period_days < hi { 1 } else { 0 }, 1, 0);
check("stable band lower end: largest |nu| there", edge.call(ilo), 1.0, 1e-6);
check("stable band upper end: largest |nu| there", edge.call(ihi), 1.0, 1e-6);
// The band edges as located here (9.4192 and 10.3445 d), not published values.
check("stable band lower end [d]", lo, 9.42, 0.01);
check("stable band upper end [d]", hi, 10.34, 0.01);
check("period at the Lyapunov bifurcation [d]", p[0], 14.83, 0.01);
check("NRHO 6.1 d closes [LU]", nrho.closure, 0.0, 1e-10);
