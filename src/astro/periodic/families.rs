//! Families of symmetric periodic orbits: L1/L2 halo (north and south, through the NRHO
//! range), planar Lyapunov and DRO, built by pseudo-arclength continuation from a third-order
//! Richardson guess (halo), the libration-point linearisation (Lyapunov) or a small retrograde
//! circular orbit about P2 (DRO). A [`Family`] holds its members with period, Jacobi constant,
//! stability indices, center frequencies, perilune radius and amplitude, and picks a member by
//! any of these ([`Selector`]) with interpolation and re-correction.

use super::continuation::{pseudo_arclength, ContinuationOptions};
use super::corrector::{correct, Constraint, Correction, CorrectorOptions, Unknowns};
use super::guesses::{gamma, linear_lyapunov, richardson_halo};
use super::{extremum, EpochRule, OrbitKind, PeriodicOrbit};
use crate::astro::constants::{DAY, MOON};
use crate::astro::dynamics::cr3bp::Cr3bpModel;
use crate::astro::monodromy::spectrum;
use crate::astro::{Error, Result, Vec6};
use nalgebra::Complex;

/// Northern (z > 0 at apolune) or southern halo branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// z > 0 at the apolune crossing.
    North,
    /// The mirror image z -> -z.
    South,
}

/// One member of a family.
#[derive(Debug, Clone)]
pub struct FamilyMember {
    /// The corrector's unknowns (x0, z0, ydot0, T/2) at the continuation's crossing.
    pub u: Unknowns,
    /// Epoch state by the family's [`EpochRule`].
    pub state0: Vec6,
    /// Period, TU.
    pub period: f64,
    /// Jacobi constant.
    pub jacobi: f64,
    /// Stability indices nu = (lambda + 1/lambda) / 2 (see [`spectrum::stability_indices`]).
    pub stability: [Complex<f64>; 2],
    /// Center frequencies arg(lambda) / T of the center pairs ([`spectrum::center_frequencies`]),
    /// decreasing (rad/TU).
    pub frequencies: Vec<f64>,
    /// Smallest distance to P2 (LU).
    pub perilune_radius: f64,
    /// Amplitude (LU): max |z| for halos, max |y| for planar orbits.
    pub amplitude: f64,
}

impl FamilyMember {
    /// Whether every non-trivial multiplier is on the unit circle (|nu| <= 1, real).
    pub fn is_stable(&self) -> bool {
        self.stability.iter().all(|n| n.im.abs() < 1e-12 && n.re.abs() <= 1.0)
    }
}

/// What a member is picked by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Selector {
    /// Period, TU.
    Period(f64),
    /// Jacobi constant.
    Jacobi(f64),
    /// Amplitude, LU (see [`FamilyMember::amplitude`]).
    Amplitude(f64),
    /// The `index`-th (0-based, decreasing order) center frequency, rad/TU.
    Frequency {
        /// Target frequency.
        value: f64,
        /// Which center frequency.
        index: usize,
    },
}

impl Selector {
    fn name(&self) -> &'static str {
        match self {
            Selector::Period(_) => "period",
            Selector::Jacobi(_) => "Jacobi constant",
            Selector::Amplitude(_) => "amplitude",
            Selector::Frequency { .. } => "center frequency",
        }
    }
    fn target(&self) -> f64 {
        match *self {
            Selector::Period(v) | Selector::Jacobi(v) | Selector::Amplitude(v) => v,
            Selector::Frequency { value, .. } => value,
        }
    }
    fn value(&self, m: &FamilyMember) -> Option<f64> {
        match *self {
            Selector::Period(_) => Some(m.period),
            Selector::Jacobi(_) => Some(m.jacobi),
            Selector::Amplitude(_) => Some(m.amplitude),
            Selector::Frequency { index, .. } => m.frequencies.get(index).copied(),
        }
    }
}

/// Family settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyOptions {
    /// Continuation settings (members per sweep, steps, corrector).
    pub continuation: ContinuationOptions,
    /// The family stops where the perilune radius falls below this (km); default 1800 km
    /// (the lunar surface, 1737.4 km, plus a margin).
    pub min_perilune_km: f64,
}

impl Default for FamilyOptions {
    fn default() -> Self {
        FamilyOptions {
            continuation: ContinuationOptions {
                max_members: 400,
                ds: 2e-3,
                ds_max: 1.2e-2,
                ..ContinuationOptions::default()
            },
            min_perilune_km: MOON.radius + 62.6,
        }
    }
}

/// A family of symmetric periodic orbits, members in continuation order.
#[derive(Debug, Clone)]
pub struct Family {
    /// The system.
    pub model: Cr3bpModel,
    /// Kind of orbits.
    pub kind: OrbitKind,
    /// Libration point (1 or 2; 0 for DROs).
    pub l: usize,
    /// Halo branch (North for planar families).
    pub branch: Branch,
    /// The members.
    pub members: Vec<FamilyMember>,
    /// Corrector settings used (also for selections).
    pub corrector: CorrectorOptions,
}

fn member_of(model: &Cr3bpModel, kind: OrbitKind, c: &Correction) -> Result<FamilyMember> {
    let m = c.monodromy_by_symmetry()?;
    let period = c.period();
    let p2 = model.dynamics.primary2();
    let rp = -extremum(&c.half, |x| -(x.fixed_rows::<3>(0) - p2).norm())?;
    let amplitude = if c.planar {
        extremum(&c.half, |x| x[1].abs())?
    } else {
        extremum(&c.half, |x| x[2].abs())?
    };
    let (a, b) = (c.state0(), c.half_state());
    let dist = |x: &Vec6| (x.fixed_rows::<3>(0) - p2).norm();
    let state0 = match epoch_rule(kind) {
        EpochRule::FarFromP2 if dist(&b) > dist(&a) => b,
        EpochRule::NearSideOfP2 if a[0] > p2.x && b[0] < p2.x => b,
        _ => a,
    };
    Ok(FamilyMember {
        u: c.u,
        state0,
        period,
        jacobi: model.dynamics.jacobi(&a),
        stability: spectrum::stability_indices(&m),
        frequencies: spectrum::center_frequencies(&m, period)?,
        perilune_radius: rp,
        amplitude,
    })
}

/// The epoch rule of a kind of orbit (REPRO.md).
pub fn epoch_rule(kind: OrbitKind) -> EpochRule {
    match kind {
        OrbitKind::Halo | OrbitKind::Lyapunov => EpochRule::FarFromP2,
        OrbitKind::Dro => EpochRule::NearSideOfP2,
        OrbitKind::Custom => EpochRule::AsGiven,
    }
}

impl Family {
    /// The halo family about L`l` (1 or 2): a third-order Richardson guess at Az = 0.01 gamma,
    /// corrected with z0 fixed, then pseudo-arclength continuation back to the bifurcation
    /// with the planar Lyapunov family (z0 -> 0) and forward through the NRHO range until the
    /// perilune radius falls below `min_perilune_km`. The southern branch is the mirror image.
    pub fn halo(
        model: Cr3bpModel,
        l: usize,
        branch: Branch,
        opts: &FamilyOptions,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        check_l(l)?;
        let cr = model.dynamics;
        let g = gamma(&cr, l)?;
        let az = 0.03 * g;
        let (x0, period) = richardson_halo(&cr, l, az, true)?;
        let u0 = Unknowns::new(x0[0], x0[2], x0[4], 0.5 * period);
        let co = &opts.continuation.corrector;
        let start = correct(&cr, u0, false, &Constraint::Z0(x0[2]), co)?;
        let rp_min = opts.min_perilune_km / model.lu();
        let p2 = cr.primary2();
        let total = opts.continuation.max_members;
        let mut back_opts = opts.continuation;
        back_opts.max_members = total / 4;
        let (back, _) = pseudo_arclength(
            &cr,
            &start,
            &Unknowns::new(0.0, -1.0, 0.0, 0.0),
            &back_opts,
            |c| c.u[1] > 0.0,
            |n| progress(n, total),
        )?;
        let nb = back.len();
        let (fwd, stop) = pseudo_arclength(
            &cr,
            &start,
            &Unknowns::new(0.0, 1.0, 0.0, 0.0),
            &opts.continuation,
            |c| {
                let st = c.state0();
                let hx = c.half_state();
                let d =
                    (st.fixed_rows::<3>(0) - p2).norm().min((hx.fixed_rows::<3>(0) - p2).norm());
                d > rp_min && c.u[1] > 0.0
            },
            |n| progress(nb + n, total),
        )?;
        let _ = stop;
        let mut corr: Vec<&Correction> = back.iter().rev().collect();
        corr.push(&start);
        corr.extend(fwd.iter());
        let mut members = Vec::with_capacity(corr.len());
        for c in corr {
            let m = member_of(&model, OrbitKind::Halo, c)?;
            if m.perilune_radius < rp_min {
                break;
            }
            members.push(m);
        }
        // Richardson's class I (z > 0 at tau1 = 0) has its apolune crossing at z < 0 for most
        // of the family: name the branch by the sign of z at the epoch of most members.
        let north = members.iter().filter(|m| m.state0[2] > 0.0).count() * 2 > members.len();
        let fam = Family {
            model,
            kind: OrbitKind::Halo,
            l,
            branch: if north { Branch::North } else { Branch::South },
            members,
            corrector: *co,
        };
        Ok(if fam.branch == branch { fam } else { fam.mirrored() })
    }

    /// The planar Lyapunov family about L`l` from the linearisation (Ax = 0.005 gamma),
    /// continued until the perilune radius falls below `min_perilune_km` or the members run out.
    pub fn lyapunov(
        model: Cr3bpModel,
        l: usize,
        opts: &FamilyOptions,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        check_l(l)?;
        let cr = model.dynamics;
        let g = gamma(&cr, l)?;
        let (x0, period) = linear_lyapunov(&cr, l, 0.005 * g)?;
        let u0 = Unknowns::new(x0[0], 0.0, x0[4], 0.5 * period);
        let co = &opts.continuation.corrector;
        let start = correct(&cr, u0, true, &Constraint::X0(x0[0]), co)?;
        let sgn = if l == 1 { 1.0 } else { -1.0 };
        // The amplitude grows as x0 moves away from the libration point (towards P2).
        let dir = Unknowns::new(sgn, 0.0, 0.0, 0.0);
        let rp_min = opts.min_perilune_km / model.lu();
        let p2 = cr.primary2();
        let total = opts.continuation.max_members;
        let (fwd, _) = pseudo_arclength(
            &cr,
            &start,
            &dir,
            &opts.continuation,
            |c| {
                (c.state0().fixed_rows::<3>(0) - p2).norm() > rp_min
                    && (c.half_state().fixed_rows::<3>(0) - p2).norm() > rp_min
            },
            |n| progress(n, total),
        )?;
        let mut members = vec![member_of(&model, OrbitKind::Lyapunov, &start)?];
        for c in &fwd {
            let m = member_of(&model, OrbitKind::Lyapunov, c)?;
            if m.perilune_radius < rp_min {
                break;
            }
            members.push(m);
        }
        Ok(Family {
            model,
            kind: OrbitKind::Lyapunov,
            l,
            branch: Branch::North,
            members,
            corrector: *co,
        })
    }

    /// The DRO family from a small retrograde circular orbit about P2 (radius 0.02 LU, ydot
    /// = sqrt(mu / d) + d at the crossing between L1 and P2), continued outward until the
    /// crossing nearer the Earth passes x = 0.3 LU or the members run out.
    pub fn dro(
        model: Cr3bpModel,
        opts: &FamilyOptions,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Family> {
        let cr = model.dynamics;
        let d = 0.02;
        let x0 = 1.0 - cr.mu - d;
        let ydot = (cr.mu / d).sqrt() + d;
        let guess_state = Vec6::new(x0, 0.0, 0.0, 0.0, ydot, 0.0);
        let th = super::corrector::half_period(
            &cr,
            &guess_state,
            10.0,
            &opts.continuation.corrector.integration,
        )?;
        let co = &opts.continuation.corrector;
        let start = correct(&cr, Unknowns::new(x0, 0.0, ydot, th), true, &Constraint::X0(x0), co)?;
        let total = opts.continuation.max_members;
        let (fwd, _) = pseudo_arclength(
            &cr,
            &start,
            &Unknowns::new(-1.0, 0.0, 0.0, 0.0),
            &opts.continuation,
            |c| c.u[0] > 0.3 && c.u[3] < 10.0,
            |n| progress(n, total),
        )?;
        let mut members = vec![member_of(&model, OrbitKind::Dro, &start)?];
        for c in &fwd {
            members.push(member_of(&model, OrbitKind::Dro, c)?);
        }
        Ok(Family {
            model,
            kind: OrbitKind::Dro,
            l: 0,
            branch: Branch::North,
            members,
            corrector: *co,
        })
    }

    /// The mirror image z -> -z (the other halo branch).
    pub fn mirrored(&self) -> Family {
        let mut f = self.clone();
        for m in &mut f.members {
            m.u[1] = -m.u[1];
            m.state0[2] = -m.state0[2];
            m.state0[5] = -m.state0[5];
        }
        f.branch = match self.branch {
            Branch::North => Branch::South,
            Branch::South => Branch::North,
        };
        f
    }

    /// Whether the members are planar.
    pub fn planar(&self) -> bool {
        self.kind != OrbitKind::Halo
    }

    /// (min, max) of the selector's quantity over the members that have it.
    pub fn range(&self, sel: &Selector) -> Option<(f64, f64)> {
        let vals: Vec<f64> = self.members.iter().filter_map(|m| sel.value(m)).collect();
        if vals.is_empty() {
            return None;
        }
        Some(
            vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v))),
        )
    }

    fn describe_range(&self, sel: &Selector) -> String {
        let what = format!("{} {} family", self.kind.name(), self.label());
        match self.range(sel) {
            None => format!("no member of the {what} has a {}", sel.name()),
            Some((a, b)) => match sel {
                Selector::Period(_) => format!(
                    "the {what} spans periods {a:.6} to {b:.6} TU ({:.4} to {:.4} d)",
                    a * self.model.tu() / DAY,
                    b * self.model.tu() / DAY
                ),
                Selector::Amplitude(_) => format!(
                    "the {what} spans amplitudes {a:.6} to {b:.6} LU ({:.1} to {:.1} km)",
                    a * self.model.lu(),
                    b * self.model.lu()
                ),
                _ => format!("the {what} spans {} {a:.6} to {b:.6}", sel.name()),
            },
        }
    }

    /// "L2 north", "L1", "" (DRO).
    pub fn label(&self) -> String {
        match (self.kind, self.l) {
            (OrbitKind::Dro, _) => String::new(),
            (OrbitKind::Halo, l) => {
                format!("L{l} {}", if self.branch == Branch::North { "north" } else { "south" })
            }
            (_, l) => format!("L{l}"),
        }
    }

    /// Brackets (i, i + 1) of consecutive members between which the selector's quantity
    /// crosses its target.
    pub fn brackets(&self, sel: &Selector) -> Vec<usize> {
        let target = sel.target();
        let mut out = Vec::new();
        for i in 0..self.members.len().saturating_sub(1) {
            if let (Some(a), Some(b)) =
                (sel.value(&self.members[i]), sel.value(&self.members[i + 1]))
            {
                if (a - target) * (b - target) <= 0.0 && a != b {
                    out.push(i);
                }
            }
        }
        out
    }

    /// The member picked by `sel`, interpolated between the bracketing members and
    /// re-corrected (period and Jacobi constant: with that constraint; amplitude and
    /// frequency: regula falsi (Illinois) along the chord between the two members, each
    /// point corrected on the hyperplane normal to the chord). Where several brackets exist,
    /// `near` (a period, TU) picks the closest; otherwise the first in continuation order.
    /// A target outside the family says what the family's range is.
    pub fn select(&self, sel: &Selector, near: Option<f64>) -> Result<PeriodicOrbit> {
        let br = self.brackets(sel);
        if br.is_empty() {
            return Err(Error::invalid(
                "family member",
                format!(
                    "{} = {} is outside the family: {}",
                    sel.name(),
                    match sel {
                        Selector::Period(t) =>
                            format!("{t:.6} TU ({:.4} d)", t * self.model.tu() / DAY),
                        Selector::Amplitude(a) =>
                            format!("{a:.6} LU ({:.1} km)", a * self.model.lu()),
                        _ => format!("{}", sel.target()),
                    },
                    self.describe_range(sel)
                ),
            ));
        }
        let i = match near {
            Some(t) => *br
                .iter()
                .min_by(|&&a, &&b| {
                    (self.members[a].period - t)
                        .abs()
                        .total_cmp(&(self.members[b].period - t).abs())
                })
                .unwrap_or(&br[0]),
            None => br[0],
        };
        let (ma, mb) = (&self.members[i], &self.members[i + 1]);
        let cr = self.model.dynamics;
        let planar = self.planar();
        let target = sel.target();
        let (va, vb) = (sel.value(ma).unwrap_or(f64::NAN), sel.value(mb).unwrap_or(f64::NAN));
        let chord = mb.u - ma.u;
        let at = |s: f64| ma.u + chord * s;
        let s_lin = if vb != va { (target - va) / (vb - va) } else { 0.5 };
        let c = match sel {
            Selector::Period(t) => {
                correct(&cr, at(s_lin), planar, &Constraint::Period(*t), &self.corrector)?
            }
            Selector::Jacobi(cj) => {
                correct(&cr, at(s_lin), planar, &Constraint::Jacobi(*cj), &self.corrector)?
            }
            _ => {
                let eval = |s: f64| -> Result<(f64, Correction)> {
                    let c = correct(
                        &cr,
                        at(s),
                        planar,
                        &Constraint::Hyperplane { point: at(s), normal: chord },
                        &self.corrector,
                    )?;
                    let m = member_of(&self.model, self.kind, &c)?;
                    let v = sel.value(&m).ok_or_else(|| {
                        Error::invalid(
                            "family member",
                            format!("lost the {} between members", sel.name()),
                        )
                    })?;
                    Ok((v - target, c))
                };
                let (mut a, mut fa) = (0.0, va - target);
                let (mut b, mut fb) = (1.0, vb - target);
                let mut side = 0;
                let mut best: Option<(f64, Correction)> = None;
                for _ in 0..60 {
                    let s = (a * fb - b * fa) / (fb - fa);
                    let (fs, c) = eval(s)?;
                    let done = fs.abs() < 1e-13 * target.abs().max(1.0) || (b - a).abs() < 1e-14;
                    best = Some((fs, c));
                    if done {
                        break;
                    }
                    if fs * fb > 0.0 {
                        b = s;
                        fb = fs;
                        if side == -1 {
                            fa *= 0.5;
                        }
                        side = -1;
                    } else {
                        a = s;
                        fa = fs;
                        if side == 1 {
                            fb *= 0.5;
                        }
                        side = 1;
                    }
                }
                match best {
                    Some((_, c)) => c,
                    None => {
                        return Err(Error::NoConvergence {
                            what: "family member selection",
                            iterations: 60,
                            residual: f64::NAN,
                        })
                    }
                }
            }
        };
        PeriodicOrbit::from_correction(
            self.model,
            self.kind,
            &c,
            epoch_rule(self.kind),
            &self.corrector.integration,
        )
    }
}

fn check_l(l: usize) -> Result<()> {
    if l == 1 || l == 2 {
        Ok(())
    } else {
        Err(Error::invalid("libration point", format!("L{l}: families are built about L1 or L2")))
    }
}
