//! The rhai binding: one engine builder ([`engine`]), one file per exposed type, the stdlib
//! resolver. Every binding is registered the same way (`reg!`, `getter!`, `op!`): its
//! errors name the function, a panic becomes a positioned internal error, and the typed core
//! error travels with the script error ([`errors`]).
//!
//! | file | what it binds |
//! |---|---|
//! | [`engine`] | the builder, sandbox limits, running files and snippets, `relmo doc` |
//! | [`session`] | state the bindings share: output files, checks, caches (`:clear`) |
//! | [`errors`] | typed failures, the panic guard, `file:line:col` messages with a caret |
//! | [`convert`] | `Vec`/`Mat` values; readers of numbers, vectors, states, indices |
//! | [`limits`] | the one limit set: sizes, counts, script bytes, operation budget |
//! | [`options`] | option maps: numbers, counts, pixels, sizes, one meaning each |
//! | [`finite`] | no silent NaN: every result checked, finite inputs, times near the epoch |
//! | [`vecmat`] | the functions and operators of `Vec` and `Mat` |
//! | [`units`] | `deg`, `rad2deg`, `days`, `hours`, `mps`, `to_mps`; `fmt` for labels |
//! | [`cr3bp`] | `cr3bp(name)`: CR3BP systems, libration points, propagation, Jacobi |
//! | [`kepler`] | `kepler(#{...})`: Keplerian / J2 chiefs, exact deputies, LVLH STM |
//! | [`modes`] | `Modes` (any fundamental solutions) and `ModalConstants` |
//! | [`plan`] | `plan_impulsive`, `two_burn`, `two_burn_scan`: `ManeuverPlan` |
//! | [`lqr`] | `modes.lqr(...)`: `LqrResult` (B&S Eq. 52-55) |
//! | [`periodic`] | `em.halo/dro/lyapunov/family/correct`: `Orbit`, `Family`, `orbit.modes()` |
//! | [`perturb`] | `chief.osculating(x0, #{...})`: `ConstantsHistory` (B&S Eq. 29-51), CSV |
//! | [`elements`] | E&B geometric elements: `Geometric`, `ElementSet`, `g.natural` |
//! | [`transfer`] | E&B single shooting: `g.shoot` -> `Transfer` |
//! | [`plot`] | `plot(#{...})`: general SVG figures through [`crate::plot`] |
//! | [`figures`] | `plot_orbit`, `plot_family`, `plot_constants`, `plot_modes` |
//! | [`export`] | `epoch`, `Epoch`; `Ephemeris` (`chief.ephemeris`, `orbit.ephemeris`); `write_oem`, `write_csv`, `write_json`; `jpl_orbits` |
//! | [`callbacks`] | `sort`, `sort_by`, `dedup` with a comparator that raise its errors |
//! | [`docs`] | `relmo doc` and `:help`: search of names and doc text, the topics (frames, units) |
//! | [`checks`] | `check` (paper) and `invariant` (self-consistency) rows and their closing tables |
//! | [`resolver`] | `import`: embedded stdlib modules and files next to the script |
//!
//! **Script types.** A value a script holds is a Rust type with the name scripts see:
//! `Orbit`, `Family`, `Geometric`, `ElementSet`, `Transfer`, `ManeuverPlan`, `LqrResult`,
//! `ConstantsHistory`, `Modes`, `ModalConstants`, `Epoch`, `Ephemeris`. It is a newtype around an `Rc` of the core
//! value when that is all it needs (`Orbit`, `Family`, `ConstantsHistory`), or a struct of the
//! core value and what the binding adds (units, the modes a plan was made with). A core type of
//! the same name is written with its module (`families::Family`, `shooting::Transfer`). Core
//! values that need nothing more are registered as they are (`Cr3bp` is `Cr3bpModel`).
//! `Vec` and `Mat` are `Vector` and `Matrix`, since std has the short names.

/// Register a documented function: name, parameter info (`"x: float"`, ..., return type
/// last), a doc text (a literal or a `const`; one line per doc line), optionally the session
/// (an `&Rc<Session>` the closure keeps a clone of, under the same name), and a closure
/// returning `RhaiResult`. The body runs inside [`errors::guard`], so its errors name the
/// function and a panic becomes a positioned internal error; its value passes
/// [`finite::result`], so a NaN or infinity in it is an error naming the function.
///
/// `reg!(engine, to_string, ["x: T", "string"], doc, |x: &mut T| body)` registers `to_string`
/// and `to_debug` with the same body.
macro_rules! reg {
    ($engine:expr, to_string, [$($param:literal),* $(,)?], $doc:expr,
     |$a:ident : $t:ty| $body:expr) => {{
        reg!($engine, "to_string", [$($param),*], $doc, |$a: $t| $body);
        reg!($engine, "to_debug", [$($param),*], $doc, |$a: $t| $body);
    }};
    ($engine:expr, $name:literal, [$($param:literal),* $(,)?], $doc:expr,
     |$($a:ident : $t:ty),*| $body:expr) => {{
        $crate::script::documented(rhai::FuncRegistration::new($name), || {
            ([$($param),*], $doc)
        })
        .register_into_engine($engine, move |$($a: $t),*| {
            $crate::script::errors::guard($name, || $crate::script::finite::result(|| $body))
        });
    }};
    ($engine:expr, $name:literal, [$($param:literal),* $(,)?], $doc:expr, || $body:expr) => {{
        $crate::script::documented(rhai::FuncRegistration::new($name), || {
            ([$($param),*], $doc)
        })
        .register_into_engine($engine, move || {
            $crate::script::errors::guard($name, || $crate::script::finite::result(|| $body))
        });
    }};
    ($engine:expr, $name:literal, [$($param:literal),* $(,)?], $doc:expr, $session:ident,
     |$($a:ident : $t:ty),*| $body:expr) => {{
        let $session = ::std::rc::Rc::clone($session);
        reg!($engine, $name, [$($param),*], $doc, |$($a: $t),*| $body);
    }};
    ($engine:expr, $name:literal, [$($param:literal),* $(,)?], $doc:expr, $session:ident,
     || $body:expr) => {{
        let $session = ::std::rc::Rc::clone($session);
        reg!($engine, $name, [$($param),*], $doc, || $body);
    }};
}

/// Register a documented property getter `obj.prop` (guarded and checked as [`reg!`]).
macro_rules! getter {
    ($engine:expr, $owner:literal, $prop:literal, $ret:literal, $doc:expr,
     |$s:ident : $t:ty| $body:expr) => {{
        $crate::script::documented(rhai::FuncRegistration::new_getter($prop), || {
            ([concat!("self: ", $owner), $ret], $doc)
        })
        .register_into_engine($engine, move |$s: $t| {
            $crate::script::errors::guard($prop, || $crate::script::finite::result(|| $body))
        });
    }};
}

/// Register an operator (`op!(engine, "+", |a: A, b: B| body)`) or an indexer
/// (`op!(engine, get, |a: A, i: INT| body)`, `op!(engine, set, |a: A, i: INT, x: X| body)`)
/// whose body returns `RhaiResult`, through [`errors::guard_operator`]: a panic becomes an
/// internal error; the messages name their operands themselves ("Vec + Vec: ..."). Results
/// pass [`finite::operator_result`] as those of [`reg!`] (`Vec * 1e308` is an error, not inf).
macro_rules! op {
    ($engine:expr, get, |$a:ident : $t:ty, $i:ident : $it:ty| $body:expr) => {{
        $engine.register_indexer_get(move |$a: $t, $i: $it| {
            $crate::script::errors::guard_operator("[]", || {
                $crate::script::finite::operator_result("[]", || $body)
            })
        });
    }};
    ($engine:expr, set, |$a:ident : $t:ty, $i:ident : $it:ty, $x:ident : $xt:ty| $body:expr) => {{
        $engine.register_indexer_set(move |$a: $t, $i: $it, $x: $xt| {
            $crate::script::errors::guard_operator("[]=", || $body)
        });
    }};
    ($engine:expr, $op:literal, |$($a:ident : $t:ty),*| $body:expr) => {{
        $engine.register_fn($op, move |$($a: $t),*| {
            $crate::script::errors::guard_operator($op, || {
                $crate::script::finite::operator_result($op, || $body)
            })
        });
    }};
}

/// Doc-comment lines for rhai's metadata from a doc text: one `/// ` line per text line.
pub fn doc_comments(doc: &str) -> Vec<String> {
    doc.lines().map(|l| format!("/// {l}")).collect()
}

thread_local! {
    /// Whether the engine being built on this thread records signatures and doc comments.
    static WITH_DOCS: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

/// Run `f` with the recording of signatures and docs on or off (the previous state after).
/// Only `relmo doc` and `:help` read them: the engine of a run is built without (their
/// strings are a third of the registration's time) and the documented one on demand.
pub(crate) fn with_docs<R>(on: bool, f: impl FnOnce() -> R) -> R {
    let before = WITH_DOCS.with(|w| w.replace(on));
    let r = f();
    WITH_DOCS.with(|w| w.set(before));
    r
}

/// A registration with its parameter info and doc comment when docs are recorded
/// ([`with_docs`]); `info` gives both, called only then.
pub fn documented<const N: usize, D: AsRef<str>>(
    reg: rhai::FuncRegistration,
    info: impl FnOnce() -> ([&'static str; N], D),
) -> rhai::FuncRegistration {
    if WITH_DOCS.with(|w| w.get()) {
        let (params, doc) = info();
        reg.with_params_info(params).with_comments(doc_comments(doc.as_ref()))
    } else {
        reg
    }
}

pub mod callbacks;
pub mod checks;
pub mod convert;
pub mod cr3bp;
pub mod docs;
pub mod elements;
pub mod engine;
pub mod errors;
pub mod export;
pub mod figures;
pub mod finite;
pub mod kepler;
pub mod limits;
pub mod lqr;
pub mod modes;
pub mod options;
pub mod periodic;
pub mod perturb;
pub mod plan;
pub mod plot;
pub mod resolver;
pub mod session;
pub mod transfer;
pub mod units;
pub mod vecmat;

pub use engine::{Relmo, Settings};
pub use errors::ScriptError;
