//! The rhai binding: one engine builder ([`engine`]), one file per exposed type, the stdlib
//! resolver. Every domain error reaches the user as a positioned script error.
//!
//! | file | what it binds |
//! |---|---|
//! | [`engine`] | the builder, sandbox limits, running files and snippets, `relmo doc` |
//! | [`errors`] | `file:line:col` messages with the source line and a caret; panic guard |
//! | [`args`] | numbers (integers accepted), vectors or arrays, option maps |
//! | [`vecmat`] | `Vec` and `Mat` |
//! | [`units`] | `deg`, `rad2deg`, `days`, `hours`, `mps`, `to_mps` |
//! | [`checks`] | `check(label, value, expected, tol)` and the closing table |
//! | [`resolver`] | `import`: embedded stdlib modules and files next to the script |

/// Register a documented function: name, parameter info (`"x: float"`, ..., return type
/// last), a one-line doc comment, and a closure returning `RhaiResult`. The body runs
/// inside [`errors::guard`], so a panic becomes a positioned internal error.
macro_rules! reg {
    ($engine:expr, $name:literal, [$($param:literal),* $(,)?], $doc:literal,
     |$($a:ident : $t:ty),*| $body:expr) => {{
        rhai::FuncRegistration::new($name)
            .with_params_info([$($param),*])
            .with_comments([concat!("/// ", $doc)])
            .register_into_engine($engine, move |$($a: $t),*| {
                $crate::script::errors::guard($name, || $body)
            });
    }};
    ($engine:expr, $name:literal, [$($param:literal),* $(,)?], $doc:literal, || $body:expr) => {{
        rhai::FuncRegistration::new($name)
            .with_params_info([$($param),*])
            .with_comments([concat!("/// ", $doc)])
            .register_into_engine($engine, move || $crate::script::errors::guard($name, || $body));
    }};
}

pub mod args;
pub mod checks;
pub mod engine;
pub mod errors;
pub mod plot;
pub mod resolver;
pub mod units;
pub mod vecmat;

pub use engine::{Relmo, Settings};
pub use errors::ScriptError;
