//! Modal constants as osculating states (B&S Sec. II.B, III.A, IV.B; Eq. 27-34, 47-51, 64-66).
//!
//! A set of fundamental solutions Psi(t) solves the reference plant A*(t) (B&S Eq. 28b, 34a):
//! here the Keplerian modes about an unperturbed chief, [`KeplerChief`]. When the true
//! motion is not that linear model (J2, nonlinearity, control), x(t) = Psi(t) c(t) still
//! holds with c varying (Eq. 27b), and the osculating condition (Eq. 28) gives
//!
//! ```text
//! Eq. 29  c' = Psi^-1 (f(x, u, t) - A* x)                          (any true dynamics f)
//! Eq. 30  c' = Psi^-1 (A(t) - A*(t)) Psi c + Psi^-1 B_x u          (linear about the true chief)
//! Eq. 33  eps Omega(t) = Psi^-1 (A - A*) Psi
//! Eq. 50  c(t) ~ (I + int_t0^t eps Omega) c(t0)                    (first order, Eq. 47-49)
//! Eq. 51  x(t) ~ Psi(t) (I + int_t0^t eps Omega) Psi(t0)^-1 x0
//! ```
//!
//! A(t) is the LVLH plant about the *true* chief ([`plant_at`] with the true gravity, e.g.
//! J2 of Eq. 64-66; the frame rates include J2's omega_r), integrated alongside the chief:
//! chief (6) + c (6) = 12 states ([`VopState`]). x is the LVLH state of the deputy relative to
//! the true chief, so x = Psi c relates the true relative state to the reference modes.
//!
//! Readings of the print:
//! - the sentence before Eq. 30 says "Eq. (30) reduces to linear dynamics"; it is Eq. 29 that
//!   reduces to Eq. 30 when x stays in the linear regime (f = A x);
//! - Eq. 28b's `[A(omega*, t)]` and Eq. 29's `[A(alpha*, t)]` are OCR renderings of the same
//!   reference plant A*(t) (the plant the modes were computed for);
//! - Eq. 51 writes int_0^t: the lower limit is the modes' epoch t0 (0 in the paper);
//! - Eq. 66 (the J2 jerk) is lost in the OCR text: it is (grad a) v, see
//!   [`crate::astro::dynamics::j2`]; the printed Eq. 65 is the J2 part of the gradient only.
//!
//! Beyond the paper: [`Model::Stm`] maps the linear STM about the true chief to c (it must
//! agree with Eq. 30 to integration accuracy), [`Model::Truth`] maps the nonlinear truth
//! (chief and deputy propagated) to c, and [`history::history`] re-initialises the modes at
//! chosen times from the osculating true chief (B&S Sec. IV.B: "the fundamental solutions can
//! always be re-initialized as needed"), mapping c across by x = Psi_old c_old = Psi_new c_new.
//!
//! | file | what it holds |
//! |---|---|
//! | `mod.rs` | [`Model`], [`Osculating`] (Eq. 29-33, 49-50), the solutions |
//! | [`history`] | [`history::HistorySpec`], [`history::ConstantsHistory`] and its statistics, the re-initialisation driver |

pub mod history;

use crate::astro::dynamics::relative::{plant_at, propagate_lvlh_stm, LvlhTruth};
use crate::astro::dynamics::twobody::gravity_derivative;
use crate::astro::dynamics::{Dynamics, GravityModel};
use crate::astro::error::require_finite;
use crate::astro::frames::lvlh::Lvlh;
use crate::astro::integrate::{
    pack_stm, solve, unpack_state, unpack_stm, Options, Solution, StmState, StmTrajectory,
};
use crate::astro::kepler::chief::KeplerChief;
use crate::astro::linalg::split;
use crate::astro::modes::{psi_solve, FundamentalSolutions};
use crate::astro::{Error, Mat6, Result, Vec3, Vec6};
use nalgebra::SVector;

/// Chief inertial state (6) then the modal constants c (6): the state of Eq. 29 / 30.
pub type VopState = SVector<f64, 12>;
/// A control acceleration u(t, x) in LVLH components (km/s^2), x the relative state.
pub type Control<'a> = &'a dyn Fn(f64, &Vec6) -> Vec3;

/// Which model produced a history of constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// B&S Eq. 30: linear dynamics about the true chief, c' = Psi^-1 (A - A*) Psi c.
    Linear,
    /// B&S Eq. 29 with the nonlinear relative dynamics f of the true gravity model.
    Nonlinear,
    /// B&S Eq. 47-51: c(t) = (I + int eps Omega) c(t0).
    FirstOrder,
    /// The linear LVLH STM about the true chief mapped to c: Psi^-1 Phi(t, t0) x0.
    Stm,
    /// Chief and deputy propagated in the true gravity model, mapped: c = Psi^-1 x.
    Truth,
}

impl Model {
    /// Every model, in the order of [`Model::name`]s scripts accept.
    pub const ALL: [Model; 5] =
        [Model::Linear, Model::Nonlinear, Model::FirstOrder, Model::Stm, Model::Truth];

    /// Script name ("linear", "nonlinear", "first_order", "stm", "truth").
    pub fn name(self) -> &'static str {
        match self {
            Model::Linear => "linear",
            Model::Nonlinear => "nonlinear",
            Model::FirstOrder => "first_order",
            Model::Stm => "stm",
            Model::Truth => "truth",
        }
    }

    /// What the model is, with its equation.
    pub fn describe(self) -> &'static str {
        match self {
            Model::Linear => "Eq. 30 (linear about the true chief)",
            Model::Nonlinear => "Eq. 29 (nonlinear relative dynamics)",
            Model::FirstOrder => "Eq. 50 (first-order expansion)",
            Model::Stm => "linear STM about the true chief, mapped to c",
            Model::Truth => "nonlinear truth (chief and deputy propagated), mapped to c",
        }
    }

    /// The model of a script name.
    pub fn parse(name: &str) -> Option<Model> {
        Model::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Integrate `rhs` (which may fail) with [`solve`]; a failure of the right-hand side that made
/// the solve fail is reported instead of the integrator's "non-finite" message.
fn solve_fallible<const N: usize>(
    rhs: impl Fn(f64, &SVector<f64, N>) -> Result<SVector<f64, N>>,
    t0: f64,
    y0: SVector<f64, N>,
    t1: f64,
    opts: &Options,
) -> Result<Solution<SVector<f64, N>>> {
    let mut failure: Option<Error> = None;
    let out = solve(
        |t, y: &SVector<f64, N>, dy: &mut SVector<f64, N>| match rhs(t, y) {
            Ok(d) => *dy = d,
            Err(e) => {
                failure.get_or_insert(e);
                dy.fill(f64::NAN);
            }
        },
        t0,
        y0,
        t1,
        opts,
    );
    match (out, failure) {
        (Err(_), Some(e)) => Err(e),
        (out, _) => out,
    }
}

/// One setting of the variation of parameters: reference modes (epoch t0) with the Keplerian
/// reference chief they solve, the true gravity model, and the true chief at t0.
pub struct Osculating<'a, F: FundamentalSolutions + ?Sized, G: GravityModel + ?Sized> {
    /// Psi(t), solving A*(t) of `reference`.
    pub modes: &'a F,
    /// The chief of A*(t) (same epoch as the modes).
    pub reference: KeplerChief,
    /// The true gravity (J2Gravity for B&S Sec. IV.B; TwoBody for J2 off).
    pub gravity: &'a G,
    /// The true chief's inertial state at t0.
    pub chief0: Vec6,
}

impl<'a, F: FundamentalSolutions + ?Sized, G: GravityModel + ?Sized> Osculating<'a, F, G> {
    /// A setting; the modes' epoch must be the reference's.
    pub fn new(
        modes: &'a F,
        reference: KeplerChief,
        gravity: &'a G,
        chief0: &Vec6,
    ) -> Result<Self> {
        for k in 0..6 {
            require_finite("chief state", chief0[k])?;
        }
        if (modes.epoch() - reference.t0).abs() > 1e-9 * reference.period() {
            return Err(Error::invalid(
                "reference chief",
                format!(
                    "the modes' epoch {} differs from the reference chief's epoch {}",
                    modes.epoch(),
                    reference.t0
                ),
            ));
        }
        Lvlh::from_chief(gravity, chief0)?;
        Ok(Osculating { modes, reference, gravity, chief0: *chief0 })
    }

    /// The epoch t0.
    pub fn t0(&self) -> f64 {
        self.reference.t0
    }

    /// Modal constants of x at the epoch: Psi(t0)^-1 x.
    pub fn constants0(&self, x: &Vec6) -> Result<Vec6> {
        self.modes.constants(x, self.t0())
    }

    /// A(t) - A*(t): the true plant about the true chief minus the reference plant.
    pub fn plant_difference(&self, t: f64, chief: &Vec6) -> Result<Mat6> {
        Ok(plant_at(self.gravity, chief) - self.reference.plant(t)?)
    }

    /// B&S Eq. 33: eps Omega(t) = Psi^-1 (A - A*) Psi.
    pub fn omega(&self, t: f64, chief: &Vec6) -> Result<Mat6> {
        let psi = self.modes.psi(t)?;
        let d = self.plant_difference(t, chief)? * psi;
        psi_solve(&psi, &d, t)
    }

    /// B&S Eq. 30: c' = Psi^-1 ((A - A*) Psi c + B_x u), B_x = [0; I] (u in LVLH, km/s^2).
    pub fn rate_linear(&self, t: f64, chief: &Vec6, c: &Vec6, u: &Vec3) -> Result<Vec6> {
        let psi = self.modes.psi(t)?;
        let mut y = self.plant_difference(t, chief)? * (psi * c);
        y[3] += u.x;
        y[4] += u.y;
        y[5] += u.z;
        psi_solve(&psi, &y, t)
    }

    /// B&S Eq. 29: c' = Psi^-1 (f(x, u, t) - A* x), x = Psi c, with f the nonlinear LVLH
    /// relative dynamics of the true gravity about the true chief:
    /// rho'' = C (a(r_d) - a(r_c)) - 2 w x rho' - w' x rho - w x (w x rho) + u.
    pub fn rate_nonlinear(&self, t: f64, chief: &Vec6, c: &Vec6, u: &Vec3) -> Result<Vec6> {
        let psi = self.modes.psi(t)?;
        let x = psi * c;
        let f = self.relative_rate(chief, &x, u);
        let y = f - self.reference.plant(t)? * x;
        psi_solve(&psi, &y, t)
    }

    /// f(x, u): the nonlinear LVLH relative dynamics of the true gravity (Eq. 27a).
    pub fn relative_rate(&self, chief: &Vec6, x: &Vec6, u: &Vec3) -> Vec6 {
        let (rc, vc) = split(chief);
        let ac = self.gravity.acceleration(&rc);
        let frame = Lvlh::new_unchecked(&rc, &vc, &ac, &self.gravity.jerk(&rc, &vc));
        let (rho, rho_p) = split(x);
        let rd = rc + frame.dcm.transpose() * rho;
        let da = frame.dcm * (self.gravity.acceleration(&rd) - ac);
        let (w, wd) = (frame.omega, frame.omega_dot);
        let acc = da - w.cross(&rho_p) * 2.0 - wd.cross(&rho) - w.cross(&w.cross(&rho)) + u;
        Vec6::new(rho_p.x, rho_p.y, rho_p.z, acc.x, acc.y, acc.z)
    }

    fn vop(
        &self,
        nonlinear: bool,
        c0: &Vec6,
        t1: f64,
        opts: &Options,
        control: Option<Control>,
    ) -> Result<VopSolution> {
        let mut y0 = VopState::zeros();
        y0.fixed_rows_mut::<6>(0).copy_from(&self.chief0);
        y0.fixed_rows_mut::<6>(6).copy_from(c0);
        let rhs = |t: f64, y: &VopState| -> Result<VopState> {
            let chief: Vec6 = y.fixed_rows::<6>(0).into_owned();
            let c: Vec6 = y.fixed_rows::<6>(6).into_owned();
            let u = match control {
                Some(u) => u(t, &(self.modes.psi(t)? * c)),
                None => Vec3::zeros(),
            };
            let dc = if nonlinear {
                self.rate_nonlinear(t, &chief, &c, &u)?
            } else {
                self.rate_linear(t, &chief, &c, &u)?
            };
            let dchief = gravity_derivative(self.gravity, &chief);
            let mut dy = VopState::zeros();
            dy.fixed_rows_mut::<6>(0).copy_from(&dchief);
            dy.fixed_rows_mut::<6>(6).copy_from(&dc);
            Ok(dy)
        };
        Ok(VopSolution { solution: solve_fallible(rhs, self.t0(), y0, t1, opts)? })
    }

    /// B&S Eq. 30 integrated alongside the true chief from c(t0) = c0 to t1 (optional
    /// control u(t, x)).
    pub fn linear(
        &self,
        c0: &Vec6,
        t1: f64,
        opts: &Options,
        control: Option<Control>,
    ) -> Result<VopSolution> {
        self.vop(false, c0, t1, opts, control)
    }

    /// B&S Eq. 29 integrated alongside the true chief (nonlinear relative dynamics).
    pub fn nonlinear(
        &self,
        c0: &Vec6,
        t1: f64,
        opts: &Options,
        control: Option<Control>,
    ) -> Result<VopSolution> {
        self.vop(true, c0, t1, opts, control)
    }

    /// B&S Eq. 49-50: int_t0^t eps Omega integrated alongside the true chief (42 states).
    pub fn first_order(&self, t1: f64, opts: &Options) -> Result<FirstOrderSolution> {
        // The packed layout of an STM trajectory: chief (6), then the integral column-major.
        let y0 = pack_stm(&self.chief0, &Mat6::zeros());
        let rhs = |t: f64, y: &StmState| -> Result<StmState> {
            let chief = unpack_state(y);
            Ok(pack_stm(&gravity_derivative(self.gravity, &chief), &self.omega(t, &chief)?))
        };
        Ok(FirstOrderSolution { solution: solve_fallible(rhs, self.t0(), y0, t1, opts)? })
    }

    /// The linear LVLH STM about the true chief (Phi' = A(t) Phi), t0 to t1.
    pub fn stm(&self, t1: f64, opts: &Options) -> Result<StmTrajectory> {
        propagate_lvlh_stm(self.gravity, self.t0(), &self.chief0, t1, opts)
    }
}

impl<F: FundamentalSolutions + ?Sized, G: GravityModel + Dynamics> Osculating<'_, F, G> {
    /// The nonlinear truth: the true chief and the deputy x0 (LVLH at t0) propagated in the
    /// true gravity model from t0 to t1.
    pub fn truth(&self, x0: &Vec6, t1: f64, opts: &Options) -> Result<LvlhTruth<&G>> {
        LvlhTruth::new(self.gravity, self.chief0, self.t0(), t1, *opts)?.with_deputy_lvlh(x0)
    }
}

/// A solution of Eq. 29 or 30: the true chief and c(t), dense in time.
#[derive(Debug, Clone)]
pub struct VopSolution {
    /// The 12-state solution: chief (r, v), then c.
    pub solution: Solution<VopState>,
}

impl VopSolution {
    /// c(t).
    pub fn constants_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.solution.state_at(t)?.fixed_rows::<6>(6).into_owned())
    }
    /// The true chief's inertial state at t.
    pub fn chief_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.solution.state_at(t)?.fixed_rows::<6>(0).into_owned())
    }
}

/// The first-order expansion (Eq. 50-51), dense in time.
#[derive(Debug, Clone)]
pub struct FirstOrderSolution {
    /// The 42-state solution: chief (r, v), then int eps Omega column-major.
    pub solution: Solution<StmState>,
}

impl FirstOrderSolution {
    /// int_t0^t eps Omega (Eq. 50).
    pub fn integral_at(&self, t: f64) -> Result<Mat6> {
        Ok(unpack_stm(&self.solution.state_at(t)?))
    }
    /// Eq. 50: c(t) ~ (I + int eps Omega) c0.
    pub fn constants_at(&self, c0: &Vec6, t: f64) -> Result<Vec6> {
        Ok(c0 + self.integral_at(t)? * c0)
    }
    /// Eq. 51: x(t) ~ Psi(t) (I + int eps Omega) Psi(t0)^-1 x0.
    pub fn state_at<F: FundamentalSolutions + ?Sized>(
        &self,
        modes: &F,
        x0: &Vec6,
        t: f64,
    ) -> Result<Vec6> {
        let c0 = modes.constants(x0, self.solution.t0())?;
        Ok(modes.psi(t)? * self.constants_at(&c0, t)?)
    }
    /// The true chief's inertial state at t.
    pub fn chief_at(&self, t: f64) -> Result<Vec6> {
        Ok(self.solution.state_at(t)?.fixed_rows::<6>(0).into_owned())
    }
}
