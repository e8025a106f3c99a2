//! B&S Section III.C in scripts: `modes.lqr(c0, c_ref, #{...})`, LQR in c-space (Eq. 52-55),
//! and the `LqrResult` type. The numerics are [`crate::astro::control::lqr`].

use super::convert::{finite, floats, vector, Matrix, Vector};
use super::errors::{runtime_error, IntoScript, RhaiResult};
use super::finite::finite_components;
use super::modes::{six, Modes};
use super::options::{Options, POINTS};
use super::session::Session;
use crate::astro::control::lqr::{lqr, LqrSolution, LqrWeights};
use crate::astro::{Mat3, Mat6, Vec3, Vec6};
use rhai::{Array, Dynamic, Engine, Map};
use std::fmt;
use std::rc::Rc;

/// The script type `LqrResult`: the solution, the modes and the reference it tracks.
#[derive(Clone)]
pub struct LqrResult {
    sol: Rc<LqrSolution>,
    modes: Modes,
    c_ref: Vec6,
}

impl LqrResult {
    /// x(t) = Psi(t) (c_ref + dc(t)) on the samples, or the reference Psi(t) c_ref alone.
    /// (The core's `LqrSolution` keeps neither c_ref nor the modes, so the map is here.)
    fn states(&self, with_control: bool) -> RhaiResult<Array> {
        let s = &self.sol;
        s.times
            .iter()
            .zip(&s.dc)
            .map(|(&t, dc)| {
                let c = if with_control { self.c_ref + dc } else { self.c_ref };
                Ok(vec_of(&(self.modes.inner.psi(t).script()? * c)))
            })
            .collect()
    }
}

impl fmt::Display for LqrResult {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.sol;
        if let Some(h) = s.hold {
            write!(f, "LqrResult (sampled-data, hold {h:.6e}): ")?;
        }
        write!(
            f,
            "{}cost {:.6e} = {:.6e} terminal + {:.6e} state + {:.6e} control \
             (Riccati prediction {:.6e}); |dc| {:.3e} -> {:.3e}; int |u| dt = {:.6e}",
            if s.hold.is_some() { "" } else { "LqrResult: " },
            s.total_cost(),
            s.terminal_cost,
            s.state_cost,
            s.control_cost,
            s.predicted_cost,
            s.dc.first().map_or(0.0, |d| d.norm()),
            s.dc.last().map_or(0.0, |d| d.norm()),
            s.delta_v
        )
    }
}

fn vec_of<const N: usize>(x: &nalgebra::SVector<f64, N>) -> Dynamic {
    Dynamic::from(Vector::from(x))
}

/// Whether `value` is a number (then it must be finite).
fn scalar(value: &Dynamic, what: &str) -> RhaiResult<Option<f64>> {
    if value.is_float() || value.is_int() {
        return finite(value, what).map(Some);
    }
    Ok(None)
}

fn mat6_weight(value: &Dynamic, what: &str) -> RhaiResult<Mat6> {
    if let Some(x) = scalar(value, what)? {
        return Ok(Mat6::identity() * x);
    }
    if let Some(m) = value.clone().try_cast::<Matrix>() {
        if m.0.shape() == (6, 6) {
            finite_components(m.0.as_slice(), what)?;
            return Ok(Mat6::from_fn(|i, j| m.0[(i, j)]));
        }
        return Err(runtime_error(format!("{what} must be 6x6")));
    }
    let d = six(value, what)?;
    Ok(Mat6::from_diagonal(&d))
}

fn mat3_weight(value: &Dynamic, what: &str) -> RhaiResult<Mat3> {
    if let Some(x) = scalar(value, what)? {
        return Ok(Mat3::identity() * x);
    }
    if let Some(m) = value.clone().try_cast::<Matrix>() {
        if m.0.shape() == (3, 3) {
            finite_components(m.0.as_slice(), what)?;
            return Ok(Mat3::from_fn(|i, j| m.0[(i, j)]));
        }
        return Err(runtime_error(format!("{what} must be 3x3")));
    }
    let d = vector(value, what)?;
    if d.len() != 3 {
        return Err(runtime_error(format!("{what}: a diagonal needs 3 numbers")));
    }
    finite_components(d.as_slice(), what)?;
    Ok(Mat3::from_diagonal(&Vec3::new(d[0], d[1], d[2])))
}

const LQR_DOC: &str = "\
B&S Eq. 52-55: LQR in c-space tracking the natural reference c_ref from c0 over [from, to].
Options: `from`, `to` (required), `q`, `s` (number = multiple of I, 6 numbers = diagonal, or a \
6x6 Mat; default q 0, s 0),
`r` (number, 3 numbers or 3x3 Mat; required), `samples` (default 401).
`hold` (a time): solve the sampled-data LQR, the control held constant over intervals of that \
length (exact; its cost is at least the continuous optimum and tends to it as hold -> 0).
Units (J = 1/2 dc(tf)' S dc(tf) + 1/2 int dc' Q dc + u' R u dt is a number; dc in km, u in \
km/s^2, t in s; LU, TU in the CR3BP): s in 1/km^2, q in 1/(km^2 s), r in s^3/km^2. Only their \
ratios matter, and any positive weights within 1e-12..1e12 of each other solve: a large s / r \
(hard terminal constraint) by the inverse Riccati sweep; a closed loop too fast for any sweep \
(sqrt(lambda_max(B_c R^-1 B_c' Q)) (to - from) > 1e5, e.g. q = r = 1 in these units) as the \
sampled-data LQR with a hold of ~1/1000 orbit, said on stderr and in `note` and `hold`.";

/// Register `lqr` and the `LqrResult` type.
pub fn register(engine: &mut Engine, _session: &Rc<Session>) {
    engine.register_type_with_name::<LqrResult>("LqrResult");
    reg!(
        engine,
        "lqr",
        [
            "modes: Modes",
            "c0: ModalConstants|Vec",
            "c_ref: ModalConstants|Vec",
            "options: Map",
            "LqrResult"
        ],
        LQR_DOC,
        |m: &mut Modes, c0: Dynamic, c1: Dynamic, map: Map| {
            let o = Options::new(&map, &["from", "to", "q", "r", "s", "samples", "hold"])?;
            let q = o.get("q").map_or(Ok(Mat6::zeros()), |v| mat6_weight(v, "q"))?;
            let s = o.get("s").map_or(Ok(Mat6::zeros()), |v| mat6_weight(v, "s"))?;
            let r = mat3_weight(o.require("r", "(control weight)")?, "r")?;
            let samples = o.count("samples", 401, POINTS)?;
            let (c0, c1) = (six(&c0, "c0")?, six(&c1, "c_ref")?);
            let from = m.time(o.require("from", "")?, "option `from`")?;
            let to = m.time(o.require("to", "")?, "option `to`")?;
            let hold = o.get("hold").map(|v| m.time(v, "option `hold`")).transpose()?;
            let weights = LqrWeights { q, r, s };
            let sol =
                lqr(m.inner.as_ref(), &c0, &c1, from, to, &weights, samples, hold).script()?;
            if let Some(note) = &sol.note {
                eprintln!("warning: lqr: {note}");
            }
            Ok(LqrResult { sol: Rc::new(sol), modes: m.clone(), c_ref: c1 })
        }
    );
    register_result(engine);
}

/// The getters and methods of `LqrResult`.
fn register_result(engine: &mut Engine) {
    macro_rules! lqr_getter {
        ($prop:literal, $ret:literal, $doc:literal, |$l:ident| $body:expr) => {
            getter!(engine, "LqrResult", $prop, $ret, $doc, |$l: &mut LqrResult| $body);
        };
    }
    lqr_getter!("times", "array", "Sample times.", |l| Ok(floats(l.sol.times.iter().copied())));
    lqr_getter!(
        "dc",
        "array",
        "dc(t) = c(t) - c_ref on the samples: array of ModalConstants.",
        |l| Ok(l.sol.dc.iter().map(|d| Dynamic::from(l.modes.wrap(*d))).collect::<Array>())
    );
    lqr_getter!("u", "array", "Control acceleration on the samples: array of Vec.", |l| {
        Ok(l.sol.u.iter().map(vec_of).collect::<Array>())
    });
    lqr_getter!("terminal_cost", "float", "1/2 dc(tf)^T S dc(tf).", |l| Ok(l.sol.terminal_cost));
    lqr_getter!("state_cost", "float", "1/2 int dc^T Q dc dt.", |l| Ok(l.sol.state_cost));
    lqr_getter!("control_cost", "float", "1/2 int u^T R u dt.", |l| Ok(l.sol.control_cost));
    lqr_getter!("total_cost", "float", "The simulated cost (Eq. 53).", |l| Ok(l.sol.total_cost()));
    lqr_getter!("predicted_cost", "float", "1/2 dc0^T K(t0) dc0 from the Riccati solution.", |l| {
        Ok(l.sol.predicted_cost)
    });
    lqr_getter!("delta_v", "float", "int |u| dt.", |l| Ok(l.sol.delta_v));
    lqr_getter!("k0", "Mat", "The Riccati solution K(t0).", |l| Ok(Matrix::from(&l.sol.k0)));
    lqr_getter!(
        "method",
        "string",
        "\"continuous\" (Eq. 54-55) or \"sampled-data\" (control held over `hold`).",
        |l| Ok(if l.sol.hold.is_some() { "sampled-data" } else { "continuous" }.to_string())
    );
    lqr_getter!(
        "hold",
        "float",
        "The hold interval of a sampled-data solution (the modes' time unit); 0 if continuous.",
        |l| Ok(l.sol.hold.unwrap_or(0.0))
    );
    lqr_getter!(
        "note",
        "string",
        "Why the sampled-data LQR was solved unasked (empty otherwise).",
        |l| Ok(l.sol.note.clone().unwrap_or_default())
    );
    reg!(
        engine,
        "gain",
        ["lqr: LqrResult", "t: float", "Mat"],
        "K(t) of the backward Riccati solution (Eq. 55); of a sampled-data solution, the cost-to-go P_k of the hold that contains t.",
        |l: &mut LqrResult, t: Dynamic| Ok(Matrix::from(
            &l.sol.gain_at(l.modes.time(&t, "t")?).script()?
        ))
    );
    reg!(
        engine,
        "states",
        ["lqr: LqrResult", "array"],
        "The controlled x(t) = Psi(t) (c_ref + dc(t)) on the samples.",
        |l: &mut LqrResult| l.states(true)
    );
    reg!(
        engine,
        "reference",
        ["lqr: LqrResult", "array"],
        "The natural reference x_r(t) = Psi(t) c_ref on the samples.",
        |l: &mut LqrResult| l.states(false)
    );
    reg!(
        engine,
        to_string,
        ["lqr: LqrResult", "string"],
        "Cost breakdown.",
        |l: &mut LqrResult| { Ok(l.to_string()) }
    );
}
