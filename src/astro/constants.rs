//! Physical constants: central bodies and CR3BP systems, each with its source.

/// A central body for two-body and J2 dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Lower-case name used by scripts ("earth").
    pub name: &'static str,
    /// Gravitational parameter, km^3/s^2.
    pub mu: f64,
    /// Equatorial radius, km.
    pub radius: f64,
    /// Unnormalised second zonal harmonic J2 (dimensionless).
    pub j2: f64,
}

impl Body {
    /// A body known only by its gravitational parameter (no radius, no J2): the central body
    /// of a chief given by mu alone.
    pub const fn point_mass(mu: f64) -> Body {
        Body { name: "point mass", mu, radius: 0.0, j2: 0.0 }
    }
}

/// Earth. mu: JGM-3 / EGM96 value 398600.4418 km^3/s^2; R: WGS-84 equatorial radius;
/// J2: EGM96 C20 unnormalised (Vallado, Fundamentals of Astrodynamics, 4th ed., Table D-1).
/// These are the values of the Burnett & Schaub examples (REPRO.md, Common settings).
pub const EARTH: Body =
    Body { name: "earth", mu: 398_600.441_8, radius: 6378.137, j2: 1.082_626_68e-3 };

/// The Moon. mu: DE430 GM (4902.800066 km^3/s^2); R: IAU mean radius 1737.4 km;
/// J2: GRAIL GL0660B unnormalised C20 (2.0330e-4).
pub const MOON: Body = Body { name: "moon", mu: 4_902.800_066, radius: 1737.4, j2: 2.033e-4 };

/// Every body a script can name.
pub const BODIES: &[Body] = &[EARTH, MOON];

/// Look a body up by its lower-case name.
pub fn body(name: &str) -> Option<Body> {
    BODIES.iter().copied().find(|b| b.name.eq_ignore_ascii_case(name))
}

/// Radii of the primaries, km, for collision checks: the largest semi-axis of each body (its
/// equatorial radius), so that an orbit that stays outside it clears the body. Source, unless
/// noted: IAU Working Group on Cartographic Coordinates and Rotational Elements, report 2015
/// (Archinal et al., Celest. Mech. Dyn. Astr. 130:22, 2018), Tables 4 and 5.
pub mod radius {
    /// The Sun: IAU 2015 Resolution B3 nominal solar radius.
    pub const SUN: f64 = 695_700.0;
    /// Earth: WGS-84 equatorial radius (the IAU report's 6378.1366 km to 1 m).
    pub const EARTH: f64 = 6378.137;
    /// The Moon: IAU mean radius (the report gives no triaxial figure for the Moon).
    pub const MOON: f64 = 1737.4;
    /// Mars: equatorial radius.
    pub const MARS: f64 = 3396.19;
    /// Phobos: the sub-Mars semi-axis of its triaxial figure (13.0 x 11.4 x 9.1 km).
    pub const PHOBOS: f64 = 13.0;
    /// Jupiter: equatorial radius at 1 bar.
    pub const JUPITER: f64 = 71_492.0;
    /// Europa: the sub-Jupiter semi-axis (1562.6 x 1560.3 x 1559.5 km).
    pub const EUROPA: f64 = 1562.6;
    /// Saturn: equatorial radius at 1 bar.
    pub const SATURN: f64 = 60_268.0;
    /// Enceladus: the sub-Saturn semi-axis (256.6 x 251.4 x 248.3 km).
    pub const ENCELADUS: f64 = 256.6;
    /// Titan: the sub-Saturn semi-axis (2575.15 x 2574.78 x 2574.47 km).
    pub const TITAN: f64 = 2575.15;
}

/// A circular restricted three-body system with its nondimensionalisation and the size of its
/// primaries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cr3bpSystem {
    /// Name used by scripts ("earth-moon").
    pub name: &'static str,
    /// Mass ratio m2 / (m1 + m2).
    pub mu: f64,
    /// Length unit (distance between the primaries), km.
    pub lu: f64,
    /// Time unit (1 / mean motion of the primaries), s.
    pub tu: f64,
    /// Names of P1 (the larger) and P2 ("earth", "moon"); "P1", "P2" for a custom system.
    pub primaries: [&'static str; 2],
    /// Radii of P1 and P2, km, for collision checks ([`radius`]); 0 where unknown (a custom
    /// system without radii: no check).
    pub radii: [f64; 2],
}

impl Cr3bpSystem {
    /// Radius of primary `k` (1 or 2) in LU; 0 where unknown.
    pub fn radius_lu(&self, k: usize) -> f64 {
        self.radii[k.clamp(1, 2) - 1] / self.lu
    }
}

/// Earth-Moon, as in both papers (REPRO.md): mu = 0.012150585609624, LU = 384400 km,
/// TU = 375190.25 s (1 TU = 4.34248 d). These reproduce the printed halo periods.
pub const EARTH_MOON: Cr3bpSystem = Cr3bpSystem {
    name: "earth-moon",
    mu: 0.012_150_585_609_624,
    lu: 384_400.0,
    tu: 375_190.25,
    primaries: ["earth", "moon"],
    radii: [radius::EARTH, radius::MOON],
};

// The systems below use the constants of the JPL Solar System Dynamics Three-Body Periodic
// Orbits catalogue (https://ssd-api.jpl.nasa.gov/periodic_orbits.api, the `system` block of
// each answer: mass_ratio, lunit in km, tunit in s), so that catalogue states are periodic
// orbits of these models. The catalogue's collinear points (L1 of Earth-Moon 0.836915125772357,
// Sun-Mars 0.995251326846092, Mars-Phobos 0.998249821501471, Jupiter-Europa 0.979764104589418,
// Saturn-Enceladus 0.99601827654077, Saturn-Titan 0.957496173324114) are reproduced from these
// mass ratios to 3e-14 (tests/cr3bp_families.rs).

/// Earth-Moon with the JPL catalogue's constants (mass ratio 1.215058560962404e-2,
/// LU = 389703.264829278 km, TU = 382981.289129055 s). Offered for comparison with the
/// catalogue; it does **not** reproduce the papers' periods in days.
pub const EARTH_MOON_JPL: Cr3bpSystem = Cr3bpSystem {
    name: "earth-moon-jpl",
    mu: 1.215_058_560_962_404e-2,
    lu: 389_703.264_829_278,
    tu: 382_981.289_129_055,
    primaries: ["earth", "moon"],
    radii: [radius::EARTH, radius::MOON],
};

/// Sun-(Earth+Moon barycentre) as in the JPL catalogue: mass ratio 3.0542e-6, LU = 1 au
/// (149597870.7 km, IAU 2012), TU = 5022635.34820215 s. The catalogue's mass ratio is 0.45 %
/// above GM_EMB / (GM_sun + GM_EMB) = 3.0404e-6 of DE430; with it the catalogue's halo states
/// close to 2e-10 after one period, with the DE430 value they miss by 2e-2 LU. P2 is the
/// Earth-Moon barycentre, 4671 km from the Earth's centre: the P2 radius check uses the Earth's
/// radius about the barycentre, an approximation.
pub const SUN_EARTH: Cr3bpSystem = Cr3bpSystem {
    name: "sun-earth",
    mu: 3.0542e-6,
    lu: 149_597_870.7,
    tu: 5_022_635.348_202_15,
    primaries: ["sun", "earth"],
    radii: [radius::SUN, radius::EARTH],
};

/// Sun-Mars (JPL catalogue): mass ratio 3.227154996101724e-7, LU = 208321281.703548 km,
/// TU = 8253621.92588451 s.
pub const SUN_MARS: Cr3bpSystem = Cr3bpSystem {
    name: "sun-mars",
    mu: 3.227_154_996_101_724e-7,
    lu: 208_321_281.703_548,
    tu: 8_253_621.925_884_51,
    primaries: ["sun", "mars"],
    radii: [radius::SUN, radius::MARS],
};

/// Mars-Phobos (JPL catalogue): mass ratio 1.611081404409632e-8, LU = 9468.25503898377 km,
/// TU = 4451.83899462989 s.
pub const MARS_PHOBOS: Cr3bpSystem = Cr3bpSystem {
    name: "mars-phobos",
    mu: 1.611_081_404_409_632e-8,
    lu: 9_468.255_038_983_77,
    tu: 4_451.838_994_629_89,
    primaries: ["mars", "phobos"],
    radii: [radius::MARS, radius::PHOBOS],
};

/// Jupiter-Europa (JPL catalogue): mass ratio 2.52801752854e-5, LU = 668518.69872684 km,
/// TU = 48562.3417930319 s.
pub const JUPITER_EUROPA: Cr3bpSystem = Cr3bpSystem {
    name: "jupiter-europa",
    mu: 2.528_017_528_54e-5,
    lu: 668_518.698_726_84,
    tu: 48_562.341_793_031_9,
    primaries: ["jupiter", "europa"],
    radii: [radius::JUPITER, radius::EUROPA],
};

/// Saturn-Enceladus (JPL catalogue): mass ratio 1.901109735892602e-7,
/// LU = 238529.333386019 km, TU = 18913.2798604104 s.
pub const SATURN_ENCELADUS: Cr3bpSystem = Cr3bpSystem {
    name: "saturn-enceladus",
    mu: 1.901_109_735_892_602e-7,
    lu: 238_529.333_386_019,
    tu: 18_913.279_860_410_4,
    primaries: ["saturn", "enceladus"],
    radii: [radius::SATURN, radius::ENCELADUS],
};

/// Saturn-Titan (JPL catalogue): mass ratio 2.36639315833148e-4, LU = 1195677.15191758 km,
/// TU = 212238.272684231 s.
pub const SATURN_TITAN: Cr3bpSystem = Cr3bpSystem {
    name: "saturn-titan",
    mu: 2.366_393_158_331_48e-4,
    lu: 1_195_677.151_917_58,
    tu: 212_238.272_684_231,
    primaries: ["saturn", "titan"],
    radii: [radius::SATURN, radius::TITAN],
};

/// Every named system a script can ask for.
pub const CR3BP_SYSTEMS: &[Cr3bpSystem] = &[
    EARTH_MOON,
    EARTH_MOON_JPL,
    SUN_EARTH,
    SUN_MARS,
    MARS_PHOBOS,
    JUPITER_EUROPA,
    SATURN_ENCELADUS,
    SATURN_TITAN,
];

/// Look a CR3BP system up by name.
pub fn cr3bp_system(name: &str) -> Option<Cr3bpSystem> {
    CR3BP_SYSTEMS.iter().copied().find(|s| s.name.eq_ignore_ascii_case(name))
}

/// Seconds per day.
pub const DAY: f64 = 86_400.0;
