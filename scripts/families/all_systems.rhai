// The L1 and L2 halo families and the DRO family of every named CR3BP system, each continued
// in the system's own scale (pseudo-arclength, steps scaled to the distance from P2 to its
// L-point) from where it starts (a halo family at its bifurcation from the planar Lyapunov
// family, where an out-of-plane stability index crosses +1; the DROs from a small retrograde
// orbit about P2, or from the one grazing P2's surface) to where it ends (the surface of a
// primary + 3.6 %, or the DROs' size limit). One family plot per system (the L2 halos).
//
// Sun-Earth is checked against a published state of the JPL Three-Body Periodic Orbits
// catalogue (https://ssd-api.jpl.nasa.gov/periodic_orbits.api?sys=sun-earth&family=halo&libr=2&branch=N,
// orbit 1197: x0 = 1.0110059685997803, z0 = 4.5638537751076817e-3,
// vy0 = -1.1344790710813389e-2, T = 3.0803024932763416 TU, C = 3.0007124352932899, in the
// catalogue's own Sun-(Earth+Moon) constants, which cr3bp("sun-earth") uses).
let systems = ["earth-moon", "sun-earth", "sun-mars", "mars-phobos", "jupiter-europa",
               "saturn-enceladus", "saturn-titan"];
// Distance of the nearer stability index from +1 (the bifurcation's signature).
let at_one = |nu| { let a = (nu[0] - 1.0).abs(); let b = (nu[1] - 1.0).abs(); if a < b { a } else { b } };
let yes = |b| if b { 1 } else { 0 };
for name in systems {
    let s = cr3bp(name);
    print(s);
    let h1 = s.family("halo", #{ l: 1 });
    let h2 = s.family("halo", #{ l: 2 });
    let d = s.family("dro");
    for f in [h1, h2, d] {
        print(`  ${f}`);
        let p = f.periods_days;
        let a = f.amplitudes;
        let n = f.len;
        print(`    first member T = ${p[0]} d, amplitude ${a[0]} km; last T = ${p[n - 1]} d, amplitude ${a[n - 1]} km, closest approach to P2 ${f.perilunes[n - 1]} km`);
    }
    print("  wrote " + plot_family(h2, `${name}_l2_halo_family.svg`, #{}));
    invariant(`${name} L1 halo family reaches its natural end (1 = yes)`, yes.call(h1.complete), 1, 0);
    invariant(`${name} L2 halo family reaches its natural end (1 = yes)`, yes.call(h2.complete), 1, 0);
    invariant(`${name} DRO family reaches its natural end (1 = yes)`, yes.call(d.complete), 1, 0);
    invariant(`${name} L1 halo family starts where a stability index is +1`, at_one.call(h1.stability[0]), 0.0, 1e-6);
    invariant(`${name} L2 halo family starts where a stability index is +1`, at_one.call(h2.stability[0]), 0.0, 1e-6);
}

// Sun-Earth L2 northern halo, JPL catalogue orbit 1197: the family member at the catalogue's
// Jacobi constant (near its period, the Jacobi constant recurring along the family).
let se = cr3bp("sun-earth");
let jpl = #{ x0: 1.0110059685997803, z0: 4.5638537751076817e-3, vy0: -1.1344790710813389e-2,
             period_tu: 3.0803024932763416, jacobi: 3.0007124352932899 };
let fam = se.family("halo", #{ l: 2 });
print(`members at C = ${jpl.jacobi}: ${fam.matches(#{ jacobi: jpl.jacobi })}`);
let o = fam.member(#{ jacobi: jpl.jacobi, near: #{ period_tu: jpl.period_tu } });
print(o);
// The catalogue gives the state at one of the two xz-plane crossings.
let tr = o.trajectory(3);
let half = tr[1];
let start = tr[0];
let pick = if (half[0] - jpl.x0).abs() < (start[0] - jpl.x0).abs() { half } else { start };
print(`crossing compared: ${pick}`);
// published: JPL Three-Body Periodic Orbits catalogue, Sun-Earth L2N halo 1197 (values in `jpl` above)
check("Sun-Earth L2N halo (JPL 1197): period at the catalogue's C [TU]", o.period, 3.0803024932763416, 1e-9);  // published: T = 3.0803024932763416
check("Sun-Earth L2N halo (JPL 1197): x0 [LU]", pick[0], 1.0110059685997803, 1e-9);  // published: x0 = 1.0110059685997803
check("Sun-Earth L2N halo (JPL 1197): z0 [LU]", pick[2], 4.5638537751076817e-3, 1e-9);  // published: z0 = 4.5638537751076817e-3
check("Sun-Earth L2N halo (JPL 1197): vy0 [LU/TU]", pick[4], -1.1344790710813389e-2, 1e-9);  // published: vy0 = -1.1344790710813389e-2
// The catalogue state itself is periodic in this model.
let x = vec([jpl.x0, 0.0, jpl.z0, 0.0, jpl.vy0, 0.0]);
invariant("Sun-Earth L2N halo (JPL 1197): catalogue state closes after T [LU]", norm(se.propagate(x, jpl.period_tu) - x), 0.0, 1e-8);
