// Burnett & Schaub Fig. 14 and Table 2 (initial state): the stable northern L2 halo.
//
// Reading (REPRO.md): the printed period 9.504 d is rounded. The member is selected by its
// first center frequency omega1 = arg(lambda)/T = 1.2511 (monodromy multipliers), which holds
// at T = 9.5044 d; at exactly 9.504 d omega1 = 1.2516. Epoch at apolune (the xz-plane
// crossing far from the Moon). Eigenvectors: unit norm, largest-modulus entry real positive,
// the +i omega member of each pair; center pairs ordered by decreasing omega. Table 2 uses
// v1 = -f/|f| (the default is +f/|f|, Table 4's), so its modes are built with v1_sign: -1;
// Table 2's c1 = c2 = 0, so dx0 does not depend on that sign.
let em = cr3bp("earth-moon");
let halo = em.halo(#{ l: 2, branch: "north", frequency: 1.2511 });
print(halo);
let modes = halo.modes(#{ v1_sign: -1 });
print(modes);
let w = modes.frequencies;
let centers = modes.kinds.filter(|k| k == "center").len();

// Table 2: dx0 = V c0 (Eq. 42-43), in units of alpha = 5.2e-6.
let c0 = [0.0, 0.0, 0.2, 0.1, 0.08, 0.0];
let dx0 = modes.state(c0, 0.0);
print("Table 2 dx0 / alpha = " + dx0);

// Exactly 9.504 d, for the record.
let exact = em.halo(#{ l: 2, branch: "north", period: days(9.504) });
let w_exact = exact.modes().frequencies;
print("at exactly 9.504 d: omega = " + w_exact);

let files = [
    plot_orbit(halo, "fig14_stable_halo.svg", #{ title: "Fig. 14: stable northern L2 halo (Earth-Moon), T = 9.504 d" }),
    plot_orbit(halo, "fig14_stable_halo_xz.svg", #{ plane: "xz", title: "Fig. 14: stable L2 halo, xz projection" }),
    plot_orbit(halo, "fig14_stable_halo_xy.svg", #{ plane: "xy", title: "Fig. 14: stable L2 halo, xy projection" }),
];
print("wrote " + files);

// Paper checks, half a unit of the last printed digit.
check("Fig. 14 period [d]", halo.period_days, 9.504, 0.0005);  // Sec. V text: "T = 9.504 days"
check("omega2 [rad/TU]", w[1], 0.7604, 0.00005);               // Sec. V text (Fig. 15): "omega_2 = 0.7604"
check("center modes", centers, 4, 0);                          // Sec. V text: "there are 4 center modes"
check("Table 2 dx0[0] / alpha", dx0[0], -0.01, 0.005);    // Table 2, "Initial state": -0.01
check("Table 2 dx0[1] / alpha", dx0[1], 0.309, 0.0005);   // Table 2, "Initial state": 0.309
check("Table 2 dx0[2] / alpha", dx0[2], -0.005, 0.0005);  // Table 2, "Initial state": -0.005
check("Table 2 dx0[3] / alpha", dx0[3], 0.168, 0.0005);   // Table 2, "Initial state": 0.168
check("Table 2 dx0[4] / alpha", dx0[4], -0.002, 0.0005);  // Table 2, "Initial state": -0.002
check("Table 2 dx0[5] / alpha", dx0[5], 0.362, 0.0005);   // Table 2, "Initial state": 0.362

// Self-consistency: omega1 = 1.2511 is the selection input; 1.2516 at exactly 9.504 d is
// REPRO.md's number, not the paper's.
invariant("omega1 [rad/TU] (the selection input)", w[0], 1.2511, 0.00005);
invariant("omega1 at exactly 9.504 d (REPRO.md)", w_exact[0], 1.2516, 0.00005);
invariant("orbit closes after one period [LU]", halo.closure, 0.0, 1e-10);
