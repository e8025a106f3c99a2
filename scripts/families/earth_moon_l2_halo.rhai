// The Earth-Moon L2 northern halo family, from the bifurcation with the planar Lyapunov
// family (T = 14.8 d) through the near-rectilinear range (perilune radius down to 1800 km),
// by pseudo-arclength continuation from a third-order Richardson guess. Period vs Jacobi
// constant and the two stability indices nu = (lambda + 1/lambda)/2, with the linearly stable
// members (both |nu| <= 1) marked, and the B&S stable halo (omega1 = 1.2511) starred.
let em = cr3bp("earth-moon");
let fam = em.family("halo", #{ l: 2, branch: "north" });
print(fam);
let p = fam.periods_days;
let stable = fam.stable;
let band = [];
for i in 0..p.len() {
    if stable[i] && p[i] > 8.0 { band.push(p[i]); }
}
let lo = band.reduce(|a, x| if a == () || x < a { x } else { a });
let hi = band.reduce(|a, x| if a == () || x > a { x } else { a });
print("stable band (T > 8 d): " + lo + " to " + hi + " d");
let bs = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
let nrho = em.halo(#{ l: 2, branch: "south", period: days(6.1) });
print("southern NRHO 6.1 d: " + nrho + ", perilune " + nrho.perilune + " km");
print("wrote " + plot_family(fam, "earth_moon_l2_halo_family.svg", #{ mark: bs }));
print("wrote " + plot_orbit(nrho, "earth_moon_l2_nrho_6p1d.svg", #{ title: "southern L2 NRHO, T = 6.1 d" }));

check("members (about 200)", fam.len, 210, 60);
check("B&S stable halo inside the stable band (1 = yes)", if bs.period_days > lo && bs.period_days < hi { 1 } else { 0 }, 1, 0);
check("stable band lower end [d]", lo, 9.43, 0.01);
check("stable band upper end [d]", hi, 10.30, 0.01);
check("period at the Lyapunov bifurcation [d]", p[0], 14.83, 0.01);
check("NRHO 6.1 d closes [LU]", nrho.closure, 0.0, 1e-10);
