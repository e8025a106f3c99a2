//! The binding layer itself: typed errors across the edge, function names in messages, the
//! session's caches and output files, the options vocabulary.

use relmo::astro;
use relmo::script::errors::Cause;
use relmo::script::{Relmo, ScriptError, Settings};
use rhai::Scope;

fn engine() -> Relmo {
    Relmo::new(Settings {
        out_dir: std::env::temp_dir().join("relmo-script-layer"),
        ..Settings::default()
    })
}

fn error(code: &str) -> ScriptError {
    match engine().eval("<t>", &mut Scope::new(), code) {
        Ok(v) => panic!("{code} gave {v:?}"),
        Err(e) => e,
    }
}

#[test]
fn a_core_error_reaches_rust_callers_typed() {
    let e = error("kepler(#{ a: 8600, e: 1.5, i: 0 })");
    match e.core_error() {
        Some(astro::Error::InvalidInput { name, .. }) => assert_eq!(*name, "eccentricity"),
        other => panic!("expected the core's InvalidInput, got {other:?} ({e})"),
    }
    let f = e.failure.as_ref().expect("a binding failure");
    assert_eq!(f.function, "kepler");
    // The core's words are kept as they are (scripts print them).
    assert!(e.message.starts_with("invalid eccentricity"), "{e}");
}

#[test]
fn binding_messages_name_the_function_once() {
    let e = error("let m = kepler(#{ a: 8600, e: 0.2, i: 0.4, f: 1 }).modes();\nm.trajectory([1, 0, 0, 0, 0, 0], #{ points: 1.5 })");
    assert_eq!(e.line, Some(2));
    assert!(e.message.starts_with("trajectory: "), "{e}");
    assert!(!e.message.starts_with("trajectory: trajectory"), "{e}");
    assert!(matches!(e.failure.map(|f| f.cause), Some(Cause::Usage(_))));
    // Operators keep their own subject.
    let e = error("vec([1, 2]) + vec([1, 2, 3])");
    assert!(e.message.starts_with("Vec + Vec: lengths differ"), "{e}");
}

#[test]
fn a_caught_error_is_a_value_with_the_message() {
    let out = engine()
        .eval(
            "<t>",
            &mut Scope::new(),
            "let m = \"\"; try { kepler(#{ a: -1, e: 0, i: 0 }); } catch (e) { m = e.function + \": \" + e; } m",
        )
        .unwrap();
    let text = out.into_string().unwrap();
    assert!(text.starts_with("kepler: invalid semi-major axis"), "{text}");
}
