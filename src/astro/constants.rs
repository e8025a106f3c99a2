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

/// A circular restricted three-body system with its nondimensionalisation.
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
}

/// Earth-Moon, as in both papers (REPRO.md): mu = 0.012150585609624, LU = 384400 km,
/// TU = 375190.25 s (1 TU = 4.34248 d). These reproduce the printed halo periods.
pub const EARTH_MOON: Cr3bpSystem =
    Cr3bpSystem { name: "earth-moon", mu: 0.012_150_585_609_624, lu: 384_400.0, tu: 375_190.25 };

/// Earth-Moon with the JPL periodic-orbit catalogue's units (LU = 389703 km, TU = 382981 s).
/// Offered for comparison with the catalogue; it does **not** reproduce the papers' periods.
pub const EARTH_MOON_JPL: Cr3bpSystem =
    Cr3bpSystem { name: "earth-moon-jpl", mu: 0.012_150_585_609_624, lu: 389_703.0, tu: 382_981.0 };

/// Sun-(Earth+Moon): mu from DE430 GMs (GM_sun 132712440041.9394, GM_earth+moon
/// 403503.2355 km^3/s^2), LU = 1 au (IAU 2012), TU = sidereal year / 2 pi.
pub const SUN_EARTH: Cr3bpSystem = Cr3bpSystem {
    name: "sun-earth",
    mu: 3.040_423_403_803_033e-6,
    lu: 149_597_870.7,
    tu: 5_022_635.53,
};

/// Jupiter-Europa: mu from JUP365 GMs (GM_jupiter 126686531.9, GM_europa 3202.739 km^3/s^2),
/// LU = Europa's semi-major axis 671100 km, TU = Europa's orbital period 3.551181 d / 2 pi.
pub const JUPITER_EUROPA: Cr3bpSystem =
    Cr3bpSystem { name: "jupiter-europa", mu: 2.528_017_766_5e-5, lu: 671_100.0, tu: 48_832.24 };

/// Every named system a script can ask for.
pub const CR3BP_SYSTEMS: &[Cr3bpSystem] = &[EARTH_MOON, EARTH_MOON_JPL, SUN_EARTH, JUPITER_EUROPA];

/// Look a CR3BP system up by name.
pub fn cr3bp_system(name: &str) -> Option<Cr3bpSystem> {
    CR3BP_SYSTEMS.iter().copied().find(|s| s.name.eq_ignore_ascii_case(name))
}

/// Seconds per day.
pub const DAY: f64 = 86_400.0;
