//! CR3BP periodic orbits and families: `em.halo(#{...})`, `em.dro(#{...})`,
//! `em.lyapunov(#{...})`, `em.vertical(#{...})`, `em.family(kind, #{...})`,
//! `em.correct(state, period_tu, #{ hold })`, `orbit.correct(#{ hold })`; selection that
//! refuses ambiguous requests (`f.member`, `f.matches`); the script types `Orbit` and
//! `Family`; Floquet modes (`orbit.modes()`).
//!
//! Families are built once per system and kept for the session (a few hundred members in
//! well under a second); a progress bar shows on a terminal when a build takes over 1 s.

use super::convert::{Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::{finite_state, time};
use super::modes::Modes;
use super::options::{count, Options, POINTS};
use super::session::Session;
use crate::astro::constants::DAY;
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::modes::floquet::{FloquetModes, FloquetOptions};
use crate::astro::modes::Normalized;
use crate::astro::periodic::corrector::CorrectorOptions;
use crate::astro::periodic::families::{self, Branch, FamilyEnd, FamilyOptions, Pick, Selector};
use crate::astro::periodic::{FamilyKind, Hold, PeriodicOrbit, Sampling};
use crate::astro::{Vec3, Vec6};
use rhai::{Array, Dynamic, Engine, Map, INT};
use std::hash::{Hash, Hasher};
use std::io::IsTerminal;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// The script type `Orbit`: a corrected periodic orbit, and the catalogue row it was
/// corrected from when read by `jpl_orbits` (`orbit.published`).
#[derive(Debug, Clone)]
pub struct Orbit(pub Rc<PeriodicOrbit>, pub Option<Rc<crate::import::jpl::Row>>);

/// The script type `Family`.
#[derive(Debug, Clone)]
pub struct Family(pub Rc<families::Family>);

/// What `family(kind, #{...})` and the member functions ask for: which family, and the
/// family options that change its members.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyRequest {
    /// Which family.
    pub kind: FamilyKind,
    /// Libration point (1..3; 0 for DROs).
    pub l: usize,
    /// Halo branch (North for the other families).
    pub branch: Branch,
    /// Continuation settings: the member limit and the surface margin.
    pub options: FamilyOptions,
}

/// Build (or fetch from the session's cache) a family, with a progress bar on a terminal when
/// the build takes more than a second.
pub fn family(
    session: &Session,
    model: &Cr3bpModel,
    req: &FamilyRequest,
) -> RhaiResult<Rc<families::Family>> {
    let south = req.branch == Branch::South;
    // The session's key has room for (mu, lu, tu) bits, the orbit kind, l and the branch; the
    // rest of what changes a family (the primaries' radii, the planar/vertical distinction,
    // the member limit and the surface margin) is hashed into the third slot with tu.
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (model.tu().to_bits(), model.system.radii.map(f64::to_bits), req.kind).hash(&mut h);
    let o = &req.options;
    (o.continuation.max_members, o.surface_margin.to_bits()).hash(&mut h);
    let key = (
        model.mu().to_bits(),
        model.lu().to_bits(),
        h.finish(),
        req.kind.orbit_kind(),
        req.l,
        south,
    );
    session.family(key, || {
        if south {
            let north = family(session, model, &FamilyRequest { branch: Branch::North, ..*req })?;
            return Ok(Rc::new(north.mirrored()));
        }
        build_family(model, req)
    })
}

/// The progress line of a family build: on a terminal only (stderr), after the first second,
/// labelled with the family and the member being computed, and cleared when the build ends
/// (also on an error or an interrupt: the guard clears it when dropped).
struct FamilyProgress {
    bar: indicatif::ProgressBar,
    tty: bool,
    shown: bool,
    start: Instant,
    label: String,
    /// The halo family first walks the planar Lyapunov family to its bifurcation; its member
    /// count restarts when the halo branch begins.
    seeking_start: bool,
    last: usize,
}

impl FamilyProgress {
    fn new(req: &FamilyRequest) -> Self {
        let label = match req.kind {
            FamilyKind::Dro => "dro family".to_string(),
            FamilyKind::Halo => format!("halo L{} {} family", req.l, req.branch.name()),
            kind => format!("{} L{} family", kind.name(), req.l),
        };
        FamilyProgress {
            bar: indicatif::ProgressBar::hidden(),
            tty: std::io::stderr().is_terminal(),
            shown: false,
            start: Instant::now(),
            label,
            seeking_start: req.kind == FamilyKind::Halo,
            last: 0,
        }
    }

    /// Member `n` of a family of at most `limit` members is being computed.
    fn update(&mut self, n: usize, limit: usize) {
        if self.seeking_start && n < self.last {
            self.seeking_start = false;
        }
        self.last = n;
        if !self.tty {
            return;
        }
        if !self.shown && self.start.elapsed() > Duration::from_secs(1) {
            let style = indicatif::ProgressStyle::with_template("{spinner} {msg} [{elapsed}]")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner());
            self.bar.set_style(style);
            self.bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.bar.enable_steady_tick(Duration::from_millis(200));
            self.shown = true;
        }
        if self.shown {
            let what = if self.seeking_start {
                format!("finding its start on the planar Lyapunov family, member {n}")
            } else {
                format!("member {n} (at most {limit})")
            };
            self.bar.set_message(format!("{}: {what}", self.label));
        }
    }
}

impl Drop for FamilyProgress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

fn build_family(model: &Cr3bpModel, req: &FamilyRequest) -> RhaiResult<Rc<families::Family>> {
    let opts = req.options;
    let mut bar = FamilyProgress::new(req);
    let mut progress = |n: usize, total: usize| bar.update(n, total);
    let (m, l) = (*model, req.l);
    let f = match req.kind {
        FamilyKind::Halo => families::Family::halo(m, l, Branch::North, &opts, &mut progress),
        FamilyKind::PlanarLyapunov => families::Family::lyapunov(m, l, &opts, &mut progress),
        FamilyKind::VerticalLyapunov => families::Family::vertical(m, l, &opts, &mut progress),
        FamilyKind::Dro => families::Family::dro(m, &opts, &mut progress),
    }
    .script()?;
    Ok(Rc::new(f))
}

fn parse_kind(kind: &str) -> RhaiResult<FamilyKind> {
    match kind.to_ascii_lowercase().as_str() {
        "halo" | "nrho" => Ok(FamilyKind::Halo),
        "lyapunov" | "planar" => Ok(FamilyKind::PlanarLyapunov),
        "vertical" => Ok(FamilyKind::VerticalLyapunov),
        "dro" => Ok(FamilyKind::Dro),
        other => Err(runtime_error(format!(
            "unknown family kind \"{other}\" (known: halo, lyapunov, vertical, dro)"
        ))),
    }
}

/// The family options of a map (every key is optional).
const FAMILY_KEYS: [&str; 4] = ["l", "branch", "max_members", "surface_margin"];

/// Read the family options of `o` for `kind`, refusing those that do not apply to it.
fn family_request(o: &Options, kind: FamilyKind) -> RhaiResult<FamilyRequest> {
    let refuse = |key: &str, why: &str| -> RhaiResult<()> {
        match o.get(key) {
            Some(v) => Err(runtime_error(format!(
                "option `{key}` = {v} does not apply to {} families: {why}",
                kind.name()
            ))),
            None => Ok(()),
        }
    };
    let l = if kind == FamilyKind::Dro {
        refuse("l", "DROs circle P2, not a libration point")?;
        0
    } else {
        let l = o.number_or("l", 2.0)?;
        if l != 1.0 && l != 2.0 && l != 3.0 {
            return Err(runtime_error(format!(
                "option `l` = {l}: families are built about the collinear points L1, L2 or L3"
            )));
        }
        l as usize
    };
    let branch = if kind == FamilyKind::Halo {
        match o.string_or("branch", "north")?.to_ascii_lowercase().as_str() {
            "north" | "northern" => Branch::North,
            "south" | "southern" => Branch::South,
            b => return Err(runtime_error(format!("option `branch` = \"{b}\": north or south"))),
        }
    } else {
        refuse("branch", "only halo families have a northern and a southern branch")?;
        Branch::North
    };
    let mut options = FamilyOptions::default();
    if let Some(n) = o.count_opt("max_members", 2..=100_000)? {
        options.continuation.max_members = n;
    }
    if let Some(m) = o.number_opt("surface_margin")? {
        // Negative margins continue a family into a body (the members then carry warnings).
        if !(m > -1.0 && m <= 10.0) {
            return Err(runtime_error(format!(
                "option `surface_margin` = {m} must be in (-1, 10] (a fraction of the radius)"
            )));
        }
        options.surface_margin = m;
    }
    Ok(FamilyRequest { kind, l, branch, options })
}

/// The selection keys: each names a quantity (with its index key) to pick a member by.
const QUANTITY_KEYS: [&str; 15] = [
    "period",
    "period_tu",
    "jacobi",
    "amplitude",
    "amplitude_lu",
    "x_extent",
    "y_extent",
    "z_extent",
    "x0",
    "z0",
    "perilune",
    "stability",
    "stability_index",
    "frequency",
    "frequency_index",
];

/// The keys that choose among several matches.
const PICK_KEYS: [&str; 3] = ["near", "near_tu", "index"];

const SELECT_DOC: &str = "Selection keys (one of): period (s, e.g. days(9.5)), period_tu, \
jacobi, amplitude (km: max |z| of halo and vertical orbits, max |y| of planar ones), \
amplitude_lu, x_extent / y_extent / z_extent (km, max - min along the axis), x0, z0 (LU, \
epoch state), perilune (km, closest approach to P2), stability (a stability index in the family's continuity order, as in Family.stability, with \
stability_index 1 or 2), frequency (rad/TU, with frequency_index 1..). A value met by \
several members is refused with the list of matches unless near (a period in s, or a map \
with one selection key, e.g. near: #{ jacobi: 3.05 }) or index (0-based, in continuation \
order) picks one.";

/// The quantities of a selection map (`what` names the map in messages).
fn selectors(o: &Options, model: &Cr3bpModel) -> RhaiResult<Vec<Selector>> {
    let km = |v: f64| model.km_to_lu(v);
    let mut found = Vec::new();
    if let Some(p) = o.number_opt("period")? {
        found.push(Selector::Period(model.s_to_tu(p)));
    }
    if let Some(p) = o.number_opt("period_tu")? {
        found.push(Selector::Period(p));
    }
    if let Some(c) = o.number_opt("jacobi")? {
        found.push(Selector::Jacobi(c));
    }
    if let Some(a) = o.number_opt("amplitude")? {
        found.push(Selector::Amplitude(km(a)));
    }
    if let Some(a) = o.number_opt("amplitude_lu")? {
        found.push(Selector::Amplitude(a));
    }
    for (axis, key) in ["x_extent", "y_extent", "z_extent"].iter().enumerate() {
        if let Some(v) = o.number_opt(key)? {
            found.push(Selector::Extent { axis, value: km(v) });
        }
    }
    if let Some(v) = o.number_opt("x0")? {
        found.push(Selector::X0(v));
    }
    if let Some(v) = o.number_opt("z0")? {
        found.push(Selector::Z0(v));
    }
    if let Some(v) = o.number_opt("perilune")? {
        found.push(Selector::PeriluneRadius(km(v)));
    }
    if let Some(v) = o.number_opt("stability")? {
        let k = o.count("stability_index", 1, 1..=2)?;
        found.push(Selector::Stability { index: k - 1, value: v });
    } else if o.has("stability_index") {
        return Err(runtime_error("option `stability_index` needs `stability` (the value)"));
    }
    if let Some(w) = o.number_opt("frequency")? {
        let k = o.count("frequency_index", 1, 1..=2)?;
        found.push(Selector::Frequency { value: w, index: k - 1 });
    } else if o.has("frequency_index") {
        return Err(runtime_error("option `frequency_index` needs `frequency` (the value)"));
    }
    Ok(found)
}

/// Exactly one selector of a map.
fn one_selector(o: &Options, model: &Cr3bpModel) -> RhaiResult<Selector> {
    let found = selectors(o, model)?;
    match found.len() {
        1 => Ok(found[0]),
        0 => Err(runtime_error(
            "pick a member with one of: period (s, e.g. days(9.504)), period_tu, jacobi, \
             amplitude (km), amplitude_lu, x_extent, y_extent, z_extent (km), x0, z0 (LU), \
             perilune (km), stability, frequency (rad/TU)",
        )),
        _ => Err(runtime_error(format!(
            "give only one selection key; got {}",
            found.iter().map(|s| s.name()).collect::<Vec<_>>().join(", ")
        ))),
    }
}

/// How to choose among several matches: `near` (a period in s, or a map with one selection
/// key), `near_tu` (a period in TU) or `index`.
fn pick(o: &Options, model: &Cr3bpModel) -> RhaiResult<Pick> {
    let near = match o.get("near") {
        None => None,
        Some(v) if v.is::<Map>() => {
            let m = v.clone().cast::<Map>();
            let inner = Options::within(&m, "near", &QUANTITY_KEYS)?;
            match selectors(&inner, model)?.as_slice() {
                [s] => Some(*s),
                other => {
                    return Err(runtime_error(format!(
                        "`near` must name exactly one quantity (got {})",
                        other.len()
                    )))
                }
            }
        }
        Some(_) => Some(Selector::Period(model.s_to_tu(o.number("near")?))),
    };
    let near = match (near, o.number_opt("near_tu")?) {
        (Some(_), Some(_)) => return Err(runtime_error("give near or near_tu, not both")),
        (n, None) => n,
        (None, Some(t)) => Some(Selector::Period(t)),
    };
    match (near, o.count_opt("index", 0..=1_000_000)?) {
        (Some(_), Some(_)) => Err(runtime_error("give near or index, not both")),
        (Some(q), None) => Ok(Pick::Near(q)),
        (None, Some(k)) => Ok(Pick::Index(k)),
        (None, None) => Ok(Pick::Unique),
    }
}

fn member(
    session: &Session,
    model: &Cr3bpModel,
    kind: FamilyKind,
    opts: &Map,
) -> RhaiResult<Orbit> {
    let keys: Vec<&str> = [&QUANTITY_KEYS[..], &PICK_KEYS, &FAMILY_KEYS].concat();
    let o = Options::new(opts, &keys)?;
    let req = family_request(&o, kind)?;
    let sel = one_selector(&o, model)?;
    let p = pick(&o, model)?;
    let fam = family(session, model, &req)?;
    select(&fam, &sel, p)
}

fn select(fam: &families::Family, sel: &Selector, p: Pick) -> RhaiResult<Orbit> {
    fam.select_with(sel, p).script().map(orbit)
}

/// The script value of an orbit; its warnings (an orbit inside a primary) go to stderr at
/// once, so that none passes unnoticed, and stay on the orbit (`warnings`).
pub fn orbit(o: PeriodicOrbit) -> Orbit {
    for w in &o.warnings {
        eprintln!("warning: {}: {w}", o.label());
    }
    Orbit(Rc::new(o), None)
}

fn parse_hold(h: &str) -> RhaiResult<Hold> {
    match h.to_ascii_lowercase().as_str() {
        "period" => Ok(Hold::Period),
        "jacobi" => Ok(Hold::Jacobi),
        "x0" => Ok(Hold::X0),
        "z0" => Ok(Hold::Z0),
        other => {
            Err(runtime_error(format!("option `hold` = \"{other}\": period, jacobi, x0 or z0")))
        }
    }
}

/// Correct `x0` with `period` (TU) as the guess, holding what the map says (default: the
/// period) at its value in the map or the guess's.
fn correct_with(model: &Cr3bpModel, x0: &Vec6, period: f64, opts: &Map) -> RhaiResult<Orbit> {
    let o = Options::new(opts, &["hold", "period", "period_tu", "jacobi", "x0", "z0"])?;
    let hold = parse_hold(&o.string_or("hold", "period")?)?;
    let given: Vec<(&str, f64)> = [
        ("period", o.number_opt("period")?.map(|s| model.s_to_tu(s))),
        ("period_tu", o.number_opt("period_tu")?),
        ("jacobi", o.number_opt("jacobi")?),
        ("x0", o.number_opt("x0")?),
        ("z0", o.number_opt("z0")?),
    ]
    .into_iter()
    .filter_map(|(k, v)| v.map(|v| (k, v)))
    .collect();
    let held = match hold {
        Hold::Period => "period",
        Hold::Jacobi => "jacobi",
        Hold::X0 => "x0",
        Hold::Z0 => "z0",
    };
    let mut value = None;
    for (k, v) in given {
        if k.trim_end_matches("_tu") != held {
            return Err(runtime_error(format!(
                "option `{k}` does not apply when holding {held}: only the held quantity takes \
                 a value"
            )));
        }
        value = Some(v);
    }
    PeriodicOrbit::correct_to(*model, x0, period, hold, value, &CorrectorOptions::default())
        .script()
        .map(orbit)
}

fn parse_sampling(o: &Options) -> RhaiResult<Sampling> {
    match o.string_or("sampling", "time")?.to_ascii_lowercase().as_str() {
        "time" => Ok(Sampling::UniformTime),
        "arclength" | "arc_length" => Ok(Sampling::ArcLength),
        "steps" => Ok(Sampling::Steps),
        other => {
            Err(runtime_error(format!("option `sampling` = \"{other}\": time, arclength or steps")))
        }
    }
}

fn samples_of(o: &PeriodicOrbit, points: &Dynamic, opts: &Map) -> RhaiResult<Vec<(f64, Vec6)>> {
    let points = count(points, "points", POINTS)?;
    let op = Options::new(opts, &["sampling"])?;
    o.samples(points, parse_sampling(&op)?).script()
}

fn match_map(fam: &families::Family, k: usize, m: &families::Match) -> Dynamic {
    let mut out = Map::new();
    out.insert("index".into(), Dynamic::from(k as INT));
    out.insert("bracket".into(), Dynamic::from(m.bracket as INT));
    out.insert("period".into(), Dynamic::from_float(fam.model.tu_to_s(m.period)));
    out.insert("period_days".into(), Dynamic::from_float(fam.model.tu_to_days(m.period)));
    out.insert("jacobi".into(), Dynamic::from_float(m.jacobi));
    out.insert("amplitude".into(), Dynamic::from_float(fam.model.lu_to_km(m.amplitude)));
    Dynamic::from_map(out)
}

fn describe_orbit(o: &PeriodicOrbit) -> String {
    let s: Vec<String> = o.state0.iter().map(|x| format!("{x:.12}")).collect();
    let mut out = format!(
        "Orbit {}: T = {:.9} TU = {:.6} d, C = {:.9}, x0 = ({}), closure {:.1e}",
        o.label(),
        o.period,
        o.period_days(),
        o.jacobi(),
        s.join(", "),
        o.closure
    );
    for w in &o.warnings {
        out.push_str(&format!("; WARNING: {w}"));
    }
    out
}

fn modes_of(orbit: &Orbit, opts: &Map) -> RhaiResult<Modes> {
    let o = orbit.0.as_ref();
    let op = Options::new(opts, &["v1_sign", "normalized"])?;
    let sign = op.number_or("v1_sign", 1.0)?;
    let fo = FloquetOptions { v1_sign: sign, ..FloquetOptions::default() };
    let fm = FloquetModes::new(o, &fo).script()?;
    let base = format!("Floquet modes of the {} orbit, T = {:.6} d", o.label(), o.period_days());
    let modes = if op.bool_or("normalized", false)? {
        let n = Normalized::new(fm).script()?;
        Modes::new(Rc::new(n), format!("{base}, normalised"), ("LU", "TU"), true)
    } else {
        Modes::new(Rc::new(fm), base, ("LU", "TU"), false)
    };
    Ok(modes.about_orbit(orbit.0.clone()))
}

/// The primaries' period in TU: the time scale of a CR3BP system ([`time`]'s period for
/// times that belong to no orbit).
pub const SYNODIC_PERIOD_TU: f64 = std::f64::consts::TAU;

fn complex_map(re: f64, im: f64) -> Dynamic {
    let mut m = Map::new();
    m.insert("re".into(), Dynamic::from_float(re));
    m.insert("im".into(), Dynamic::from_float(im));
    Dynamic::from_map(m)
}

fn km3(model: &Cr3bpModel, v: &Vec3) -> Array {
    v.iter().map(|x| Dynamic::from_float(model.lu_to_km(*x))).collect()
}

const HALO_DOC: &str = "Halo orbit (L1/L2/L3, north/south, through the NRHO range): #{ l: 2, \
branch: \"north\", period: days(9.504) }; also max_members and surface_margin (the family's \
options, see family).";
const FAMILY_DOC: &str = "A family by continuation in the system's own scale: \
family(\"halo\", #{ l: 2, branch: \"north\" }), family(\"lyapunov\", #{ l: 1 }), \
family(\"vertical\", #{ l: 1 }), family(\"dro\", #{}). Options: l (1, 2 or 3; not for DROs), \
branch (halos only), max_members (400), surface_margin (0.036: the family ends where an orbit \
comes closer to a primary than (1 + margin) times its radius). Options that do not apply to \
the kind are refused. The family says how it starts and why it ends (`start`, `end`).";

/// Register `Orbit`, `Family` and the periodic-orbit functions of `Cr3bp`.
pub fn register(engine: &mut Engine, session: &Rc<Session>) {
    engine.register_type_with_name::<Orbit>("Orbit");
    engine.register_type_with_name::<Family>("Family");
    let halo_doc = format!("{HALO_DOC}\n{SELECT_DOC}");
    let select_doc = |what: &str| format!("{what}\n{SELECT_DOC}");

    reg!(
        engine,
        "halo",
        ["system: Cr3bp", "options: map", "Orbit"],
        &halo_doc,
        session,
        |s: &mut Cr3bpModel, opts: Map| { member(&session, s, FamilyKind::Halo, &opts) }
    );
    let dro_doc = select_doc(
        "Distant retrograde orbit about P2: #{ period: days(4.8) }. Epoch on the x-axis between \
         L1 and P2, ydot > 0.",
    );
    reg!(
        engine,
        "dro",
        ["system: Cr3bp", "options: map", "Orbit"],
        &dro_doc,
        session,
        |s: &mut Cr3bpModel, opts: Map| { member(&session, s, FamilyKind::Dro, &opts) }
    );
    let lyap_doc =
        select_doc("Planar Lyapunov orbit: #{ l: 1, period: days(12.0) } (l: 1, 2 or 3).");
    reg!(
        engine,
        "lyapunov",
        ["system: Cr3bp", "options: map", "Orbit"],
        &lyap_doc,
        session,
        |s: &mut Cr3bpModel, opts: Map| { member(&session, s, FamilyKind::PlanarLyapunov, &opts) }
    );
    let vert_doc = select_doc(
        "Vertical Lyapunov (figure-eight) orbit: #{ l: 1, z_extent: 20000.0 } (l: 1, 2 or 3). \
         Epoch at the z > 0 crossing of the xz-plane.",
    );
    reg!(
        engine,
        "vertical",
        ["system: Cr3bp", "options: map", "Orbit"],
        &vert_doc,
        session,
        |s: &mut Cr3bpModel, opts: Map| {
            member(&session, s, FamilyKind::VerticalLyapunov, &opts)
        }
    );
    reg!(
        engine,
        "family",
        ["system: Cr3bp", "kind: string", "options: map", "Family"],
        FAMILY_DOC,
        session,
        |s: &mut Cr3bpModel, kind: &str, opts: Map| {
            let k = parse_kind(kind)?;
            let o = Options::new(&opts, &FAMILY_KEYS)?;
            let req = family_request(&o, k)?;
            Ok(Family(family(&session, s, &req)?))
        }
    );
    reg!(
        engine,
        "family",
        ["system: Cr3bp", "kind: string", "Family"],
        "family(kind, #{}) with the default options.",
        session,
        |s: &mut Cr3bpModel, kind: &str| {
            let req = family_request(&Options::new(&Map::new(), &[])?, parse_kind(kind)?)?;
            Ok(Family(family(&session, s, &req)?))
        }
    );
    reg!(
        engine,
        "correct",
        ["system: Cr3bp", "state: Vec", "period_tu: float", "Orbit"],
        "Correct a guess on the xz-plane (y = xdot = zdot = 0) with its period in TU held \
        fixed; the guess's crossing stays the epoch. A spatial guess that collapses onto the \
        plane is refused (hold z0 instead).",
        |s: &mut Cr3bpModel, x: Dynamic, t: Dynamic| {
            let x0 = finite_state(&x, "state")?;
            let t = time(&t, "period_tu", 0.0, SYNODIC_PERIOD_TU, "TU")?;
            correct_with(s, &x0, t, &Map::new())
        }
    );
    reg!(
        engine,
        "correct",
        ["system: Cr3bp", "state: Vec", "period_tu: float", "options: map", "Orbit"],
        "Correct a guess on the xz-plane holding #{ hold: \"period\" | \"jacobi\" | \"x0\" | \
        \"z0\" } fixed, at the guess's value or at the value given under the held key (period \
        in s or period_tu, jacobi, x0 and z0 in LU): #{ hold: \"z0\", z0: 0.05 }.",
        |s: &mut Cr3bpModel, x: Dynamic, t: Dynamic, opts: Map| {
            let x0 = finite_state(&x, "state")?;
            let t = time(&t, "period_tu", 0.0, SYNODIC_PERIOD_TU, "TU")?;
            correct_with(s, &x0, t, &opts)
        }
    );
    reg!(
        engine,
        "correct",
        ["orbit: Orbit", "options: map", "Orbit"],
        "Re-correct an orbit from its epoch state and period holding #{ hold: \"period\" | \
        \"jacobi\" | \"x0\" | \"z0\" } at a new value given under the held key (period in s or \
        period_tu, jacobi, x0 and z0 in LU): o.correct(#{ hold: \"jacobi\", jacobi: 3.05 }).",
        |o: &mut Orbit, opts: Map| { correct_with(&o.0.model, &o.0.state0, o.0.period, &opts) }
    );

    getter!(engine, "Orbit", "period", "float", "Period, TU.", |o: &mut Orbit| { Ok(o.0.period) });
    getter!(engine, "Orbit", "period_days", "float", "Period, days.", |o: &mut Orbit| {
        Ok(o.0.period_days())
    });
    getter!(engine, "Orbit", "period_s", "float", "Period, s.", |o: &mut Orbit| {
        Ok(o.0.model.tu_to_s(o.0.period))
    });
    getter!(
        engine,
        "Orbit",
        "state0",
        "Vec",
        "State at the epoch (rotating frame, LU, LU/TU).",
        |o: &mut Orbit| { Ok(Vector::from(&o.0.state0)) }
    );
    getter!(engine, "Orbit", "jacobi", "float", "Jacobi constant.", |o: &mut Orbit| {
        Ok(o.0.jacobi())
    });
    getter!(
        engine,
        "Orbit",
        "closure",
        "float",
        "Max-norm of x(T) - x(0) after one period (LU, LU/TU).",
        |o: &mut Orbit| { Ok(o.0.closure) }
    );
    getter!(
        engine,
        "Orbit",
        "kind",
        "string",
        "halo, lyapunov, dro or custom.",
        |o: &mut Orbit| { Ok(o.0.kind.name().to_string()) }
    );
    getter!(
        engine,
        "Orbit",
        "label",
        "string",
        "What was found: \"halo L2 north\", \"lyapunov L1\", \"vertical L1\", \"dro\", \
        \"custom (south)\", \"custom (planar)\".",
        |o: &mut Orbit| { Ok(o.0.label()) }
    );
    getter!(
        engine,
        "Orbit",
        "branch",
        "string",
        "\"north\" or \"south\" (the sign of z at the epoch) for a spatial orbit, \"planar\" \
        for a planar one, \"none\" for a vertical Lyapunov orbit (its crossings mirror each \
        other).",
        |o: &mut Orbit| {
            Ok(match (o.0.branch, o.0.planar) {
                (Some(b), _) => b.name(),
                (None, true) => "planar",
                (None, false) => "none",
            }
            .to_string())
        }
    );
    getter!(
        engine,
        "Orbit",
        "system",
        "Cr3bp",
        "The system the orbit belongs to.",
        |o: &mut Orbit| { Ok(o.0.model) }
    );
    getter!(
        engine,
        "Orbit",
        "stability",
        "array",
        "The two stability indices nu = (lambda + 1/lambda)/2 (|nu| <= 1: center pair).",
        |o: &mut Orbit| {
            Ok(o.0.stability_indices().iter().map(|n| Dynamic::from_float(n.re)).collect::<Array>())
        }
    );
    getter!(
        engine,
        "Orbit",
        "eigenvalues",
        "array",
        "Monodromy eigenvalues (Floquet multipliers) as #{ re, im }.",
        |o: &mut Orbit| {
            Ok(o.0
                .multipliers()
                .script()?
                .iter()
                .map(|z| complex_map(z.re, z.im))
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Orbit",
        "perilune",
        "float",
        "Smallest distance to P2 over one period, km (for any P2: Moon, Earth, Europa...).",
        |o: &mut Orbit| { Ok(o.0.model.lu_to_km(o.0.perilune_radius().script()?)) }
    );
    getter!(
        engine,
        "Orbit",
        "apolune",
        "float",
        "Largest distance to P2 over one period, km.",
        |o: &mut Orbit| { Ok(o.0.model.lu_to_km(o.0.apolune_radius())) }
    );
    getter!(
        engine,
        "Orbit",
        "closest_approach",
        "array",
        "Smallest distance to [P1, P2] over one period, km.",
        |o: &mut Orbit| {
            let m = &o.0.model;
            Ok(o.0
                .extents
                .closest
                .iter()
                .map(|d| Dynamic::from_float(m.lu_to_km(*d)))
                .collect::<Array>())
        }
    );
    getter!(
        engine,
        "Orbit",
        "extents",
        "array",
        "Extent of the orbit along [x, y, z] (max - min over one period), km.",
        |o: &mut Orbit| { Ok(km3(&o.0.model, &o.0.extent())) }
    );
    getter!(
        engine,
        "Orbit",
        "amplitude",
        "float",
        "Amplitude, km: max |z| of a spatial orbit, max |y| of a planar one (as the family's \
        `amplitudes`).",
        |o: &mut Orbit| {
            let e = &o.0.extents;
            let a = if o.0.planar {
                e.max.y.abs().max(e.min.y.abs())
            } else {
                e.max.z.abs().max(e.min.z.abs())
            };
            Ok(o.0.model.lu_to_km(a))
        }
    );
    getter!(
        engine,
        "Orbit",
        "warnings",
        "array",
        "What to know about the orbit (e.g. it passes inside a primary); also printed to \
        stderr when the orbit is made.",
        |o: &mut Orbit| {
            Ok(o.0.warnings.iter().map(|w| Dynamic::from(w.to_string())).collect::<Array>())
        }
    );
    reg!(
        engine,
        "monodromy",
        ["orbit: Orbit", "Mat"],
        "Monodromy matrix Phi(T, 0).",
        |o: &mut Orbit| { Ok(Matrix::from(&o.0.monodromy)) }
    );
    reg!(
        engine,
        "modes",
        ["orbit: Orbit", "Modes"],
        "Floquet modes (B&S Eq. 35-46): trivial, drift, center..., stable, unstable; v1 = \
        +f(x0)/|f(x0)|.",
        |o: &mut Orbit| { modes_of(o, &Map::new()) }
    );
    reg!(
        engine,
        "modes",
        ["orbit: Orbit", "options: map", "Modes"],
        "Floquet modes with options: #{ v1_sign: -1 } (B&S Table 2's sign of v1), #{ \
        normalized: true } (Eq. 26).",
        |o: &mut Orbit, opts: Map| { modes_of(o, &opts) }
    );
    reg!(
        engine,
        "trajectory",
        ["orbit: Orbit", "points: int", "array"],
        "States at `points` evenly spaced times over one period from the epoch.",
        |o: &mut Orbit, points: Dynamic| {
            let states = samples_of(&o.0, &points, &Map::new())?;
            Ok(states.iter().map(|(_, x)| Dynamic::from(Vector::from(x))).collect::<Array>())
        }
    );
    reg!(
        engine,
        "trajectory",
        ["orbit: Orbit", "points: int", "options: map", "array"],
        "States over one period from the epoch, placed by #{ sampling: \"time\" (even in time) \
        | \"arclength\" (even in arc length: dense at perilune) | \"steps\" (the integrator's \
        steps; `points` is ignored) }. See `samples` for the times.",
        |o: &mut Orbit, points: Dynamic, opts: Map| {
            let states = samples_of(&o.0, &points, &opts)?;
            Ok(states.iter().map(|(_, x)| Dynamic::from(Vector::from(x))).collect::<Array>())
        }
    );
    reg!(
        engine,
        "samples",
        ["orbit: Orbit", "points: int", "options: map", "map"],
        "Samples of one period as #{ t: [TU], states: [Vec] }, placed by #{ sampling: \"time\" \
        | \"arclength\" | \"steps\" } (as `trajectory`).",
        |o: &mut Orbit, points: Dynamic, opts: Map| {
            let states = samples_of(&o.0, &points, &opts)?;
            let mut m = Map::new();
            m.insert(
                "t".into(),
                Dynamic::from(
                    states.iter().map(|(t, _)| Dynamic::from_float(*t)).collect::<Array>(),
                ),
            );
            m.insert(
                "states".into(),
                Dynamic::from(
                    states.iter().map(|(_, x)| Dynamic::from(Vector::from(x))).collect::<Array>(),
                ),
            );
            Ok(m)
        }
    );
    reg!(engine, to_string, ["orbit: Orbit", "string"], "Readable summary.", |o: &mut Orbit| {
        Ok(describe_orbit(&o.0))
    });

    getter!(engine, "Family", "len", "int", "Number of members.", |f: &mut Family| {
        Ok(f.0.members.len() as INT)
    });
    getter!(
        engine,
        "Family",
        "kind",
        "string",
        "halo, lyapunov, vertical or dro.",
        |f: &mut Family| { Ok(f.0.family.name().to_string()) }
    );
    getter!(
        engine,
        "Family",
        "label",
        "string",
        "\"L2 north\", \"L1\", \"L1 vertical\", \"\" (DRO).",
        |f: &mut Family| { Ok(f.0.label()) }
    );
    getter!(engine, "Family", "system", "Cr3bp", "The system of the family.", |f: &mut Family| {
        Ok(f.0.model)
    });
    getter!(engine, "Family", "start", "string", "How the family starts (a bifurcation, a libration point's linearisation, a retrograde seed).", |f: &mut Family| {
        Ok(f.0.start.to_string())
    });
    getter!(engine, "Family", "end", "string", "Why the family ends (a primary's surface, the return to the plane, a size limit, a turning point, a failed correction, the member limit).", |f: &mut Family| {
        Ok(f.0.end.to_string())
    });
    getter!(engine, "Family", "complete", "bool", "Whether the family ends at a natural end (a primary's surface, the return to the plane, the DRO size limit) rather than stopping early (a turning point, a failed correction, the member limit).", |f: &mut Family| {
        Ok(matches!(f.0.end, FamilyEnd::Surface { .. } | FamilyEnd::ReturnedToPlane | FamilyEnd::SizeLimit(_)))
    });
    macro_rules! column {
        ($name:literal, $doc:literal, |$m:ident, $fam:ident| $e:expr) => {
            getter!(engine, "Family", $name, "array", $doc, |f: &mut Family| {
                let $fam = &f.0;
                Ok($fam.members.iter().map(|$m| Dynamic::from($e)).collect::<Array>())
            });
        };
    }
    column!("periods", "Member periods, TU.", |m, _f| m.period);
    column!("periods_days", "Member periods, days.", |m, f| m.period * f.model.tu() / DAY);
    column!("jacobis", "Member Jacobi constants.", |m, _f| m.jacobi);
    column!("perilunes", "Member perilune radii (closest approach to P2), km.", |m, f| m
        .perilune_radius
        * f.model.lu());
    column!(
        "amplitudes",
        "Member amplitudes (max |z| of halos, max |y| of planar orbits), km.",
        |m, f| m.amplitude * f.model.lu()
    );
    column!("extents", "Member extents [x, y, z] (max - min), km.", |m, f| km3(
        &f.model,
        &m.extents.size()
    ));
    column!("stable", "Whether each member is linearly stable (both |nu| <= 1).", |m, _f| m
        .is_stable());
    column!("stability", "The two stability indices [nu1, nu2] of each member, ordered by continuity along the family (index k follows one multiplier pair).", |m, _f| {
        m.stability.iter().map(|n| Dynamic::from_float(n.re)).collect::<Array>()
    });
    column!("frequencies", "Center frequencies (rad/TU, decreasing) of each member.", |m, _f| {
        m.frequencies.iter().map(|w| Dynamic::from_float(*w)).collect::<Array>()
    });
    column!("states", "Epoch state of each member.", |m, _f| Vector::from(&m.state0));
    let member_doc = select_doc("Pick a member of the family: f.member(#{ period: days(10.0) }).");
    reg!(
        engine,
        "member",
        ["family: Family", "options: map", "Orbit"],
        &member_doc,
        |f: &mut Family, opts: Map| {
            let keys: Vec<&str> = [&QUANTITY_KEYS[..], &PICK_KEYS].concat();
            let o = Options::new(&opts, &keys)?;
            let sel = one_selector(&o, &f.0.model)?;
            select(&f.0, &sel, pick(&o, &f.0.model)?)
        }
    );
    let matches_doc = select_doc(
        "Every place along the family where one selection key's value is met, in continuation \
         order: an array of #{ index, bracket, period (s), period_days, jacobi, amplitude (km) \
         }; `index` is the value `index:` takes to pick it.",
    );
    reg!(
        engine,
        "matches",
        ["family: Family", "options: map", "array"],
        &matches_doc,
        |f: &mut Family, opts: Map| {
            let o = Options::new(&opts, &QUANTITY_KEYS)?;
            let sel = one_selector(&o, &f.0.model)?;
            Ok(f.0
                .matches(&sel)
                .iter()
                .enumerate()
                .map(|(k, m)| match_map(&f.0, k, m))
                .collect::<Array>())
        }
    );
    reg!(
        engine,
        "at",
        ["family: Family", "i: int", "Orbit"],
        "Member i (0-based) as an orbit (monodromy from a full period).",
        |f: &mut Family, i: INT| {
            let n = f.0.members.len();
            if i < 0 || i as usize >= n {
                return Err(runtime_error(format!("family member {i} out of range 0..{n}")));
            }
            f.0.orbit(i as usize).script().map(orbit)
        }
    );
    reg!(
        engine,
        "orbits",
        ["family: Family", "indices: array", "array"],
        "The members of `indices` (0-based) as orbits, each as `family.at(i)`, computed on all \
         cores.",
        |f: &mut Family, indices: Array| {
            let n = f.0.members.len();
            let mut at = Vec::with_capacity(indices.len());
            for v in &indices {
                match v.as_int() {
                    Ok(i) if i >= 0 && (i as usize) < n => at.push(i as usize),
                    _ => {
                        return Err(runtime_error(format!(
                            "family member {v} is not an index in 0..{n}"
                        )))
                    }
                }
            }
            let orbits = f.0.orbits(&at).script()?;
            Ok(orbits.into_iter().map(|o| Dynamic::from(orbit(o))).collect::<Array>())
        }
    );
    reg!(engine, to_string, ["family: Family", "string"], "Readable summary.", |f: &mut Family| {
        Ok(describe_family(&f.0))
    });

    getter!(
        engine,
        "Modes",
        "eigenvalues",
        "array",
        "Eigenvalues behind the modes (Floquet multipliers) as #{ re, im }.",
        |m: &mut Modes| {
            Ok(m.inner
                .eigenvalues()
                .into_iter()
                .map(|(re, im)| complex_map(re, im))
                .collect::<Array>())
        }
    );
}

fn describe_family(f: &families::Family) -> String {
    let tu = f.model.tu() / DAY;
    let (a, b) = f
        .members
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), m| (a.min(m.period), b.max(m.period)));
    let stable = f.members.iter().filter(|m| m.is_stable()).count();
    format!(
        "Family {} ({}): {} members, periods {:.4} to {:.4} d, {} stable; starts: {}; ends: {}",
        format!("{} {}", f.kind.name(), f.label()).trim_end(),
        f.model.system.name,
        f.members.len(),
        a * tu,
        b * tu,
        stable,
        f.start,
        f.end
    )
}
