//! The binding layer itself: typed errors across the edge, function names in messages, the
//! session's caches and output files, the options vocabulary.

use relmo::astro;
use relmo::script::errors::Cause;
use relmo::script::session::Held;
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

#[test]
fn clear_forgets_the_checks_every_cache_and_the_modules() {
    let relmo = engine();
    let code = "import \"units\" as u;
        let em = cr3bp(\"earth-moon\");
        let orbit = em.family(\"dro\", #{}).at(10);
        orbit.geometric();
        check(\"one\", 1, 1, 0);";
    relmo.eval("<t>", &mut Scope::new(), code).unwrap();
    let held = relmo.session.held();
    assert_eq!(held, Held { checks: 1, families: 1, geometric: 1, modules: 1 });
    // A second request is served from the cache, not rebuilt.
    relmo
        .eval("<t>", &mut Scope::new(), "cr3bp(\"earth-moon\").family(\"dro\", #{})")
        .unwrap();
    assert_eq!(relmo.session.held().families, 1);
    relmo.clear();
    assert_eq!(relmo.session.held(), Held { checks: 0, families: 0, geometric: 0, modules: 0 });
}

#[test]
fn the_repl_clear_command_resets_the_session() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .args(["repl", "--out"])
        .arg(std::env::temp_dir().join("relmo-script-layer-repl"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let input = "check(\"a\", 1, 1, 0);\nchecks_table()\n:clear\nchecks_table()\n";
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let (before, after) = stdout.split_once("cleared").expect("the REPL says cleared");
    assert!(before.contains("checks: 1 of 1 within tolerance"), "{stdout}");
    assert!(after.contains("checks: 0 of 0 within tolerance"), "{stdout}");
}
