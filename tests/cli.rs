//! The `relmo` command line: exit codes, output, positioned errors, sandbox, REPL by pipe.

use crate::common::scratch;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn relmo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relmo")).args(args).output().expect("relmo runs")
}

fn text(out: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn write(dir: &std::path::Path, name: &str, body: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p.display().to_string()
}

fn repl(input: &str) -> (String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    text(&out)
}

#[test]
fn eval_prints_the_value() {
    let out = relmo(&["eval", "deg(180)"]);
    assert!(out.status.success());
    assert_eq!(text(&out).0.trim(), "3.141592653589793");
}

#[test]
fn integers_are_accepted_where_floats_are_meant() {
    let out = relmo(&[
        "eval",
        "[deg(90), days(1), hours(2), mps(2700), to_mps(0.0027), rad2deg(deg(25))]",
    ]);
    assert_eq!(text(&out).0.trim(), "[1.5707963267948966, 86400.0, 7200.0, 2.7, 2.7, 25.0]");
}

#[test]
fn a_typo_reports_line_column_and_caret() {
    let dir = scratch("typo");
    let f = write(&dir, "typo.rhai", "let a = 1;\nlet b = 2;\nlet c = a + bb;\n");
    let out = relmo(&["run", &f]);
    assert_eq!(out.status.code(), Some(1));
    let (_, err) = text(&out);
    assert!(err.contains(&format!("{f}:3:13: Variable not found: bb")), "{err}");
    assert!(err.contains(" 3 | let c = a + bb;"), "{err}");
    assert!(err.contains("   |             ^"), "{err}");
}

#[test]
fn errors_inside_script_functions_report_the_innermost_position() {
    let dir = scratch("inner");
    let f = write(&dir, "inner.rhai", "fn f(x) {\n    x + undefined_thing\n}\nf(1);\n");
    let (_, err) = text(&relmo(&["run", &f]));
    assert!(err.contains(&format!("{f}:2:9: Variable not found: undefined_thing")), "{err}");
    assert!(err.contains("in call to `f`"), "{err}");
}

#[test]
fn a_syntax_error_is_found_by_check() {
    let dir = scratch("syntax");
    let bad = write(&dir, "bad.rhai", "let x = 1;\nlet y = (2;\n");
    let good = write(&dir, "good.rhai", "let x = 1;\n");
    let out = relmo(&["check", &bad]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out).1.contains(&format!("{bad}:2:")));
    assert!(relmo(&["check", &good]).status.success());
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(relmo(&["run"]).status.code(), Some(2));
    assert_eq!(relmo(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(relmo(&["run", "/nonexistent/script.rhai"]).status.code(), Some(2));
}

#[test]
fn a_failed_check_exits_1_and_shows_the_table() {
    let dir = scratch("check");
    let f = write(
        &dir,
        "c.rhai",
        "check(\"good\", 4.31, 4.3, 0.05);\ncheck(\"bad\", 7.0, 2.7, 0.05);\n",
    );
    let out = relmo(&["run", &f]);
    assert_eq!(out.status.code(), Some(1));
    let (stdout, _) = text(&out);
    assert!(stdout.contains("label | paper | relmo | |diff|"), "{stdout}");
    assert!(stdout.contains("bad   | 2.7   | 7     | 4.300e0  | 0.05 | FAILED"), "{stdout}");
    assert!(stdout.contains("checks: 1 of 2 within tolerance, 1 FAILED"), "{stdout}");
    let ok = write(&dir, "ok.rhai", "check(\"good\", 4.31, 4.3, 0.05);\n");
    assert!(relmo(&["run", &ok]).status.success());
}

#[test]
fn a_runaway_loop_hits_the_operation_limit() {
    let out = relmo(&["eval", "--max-ops", "100000", "let i = 0; loop { i += 1; }"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out).1.contains("operation limit reached"), "{}", text(&out).1);
}

#[test]
fn imports_stay_inside_the_allowed_folders() {
    let dir = scratch("imports");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    write(&dir, "helper.rhai", "fn twice(x) { 2 * x }\n");
    let main = write(&dir.join("sub"), "main.rhai", "import \"../helper\" as h;\nh::twice(2)\n");
    let out = relmo(&["run", &main]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out).1.contains("refused"), "{}", text(&out).1);

    let abs = format!("import \"{}\" as h; h::twice(2)", dir.join("helper.rhai").display());
    let out = relmo(&["eval", &abs]);
    assert!(text(&out).1.contains("refused"), "{}", text(&out).1);

    let ok = write(&dir, "ok.rhai", "import \"helper\" as h;\nimport \"units\" as u;\ncheck(\"twice\", h::twice(2), 4, 0);\ncheck(\"m\", u::m(1500), 1.5, 1e-12);\n");
    let out = relmo(&["run", &ok]);
    assert!(out.status.success(), "{:?}", text(&out));
}

#[test]
fn the_repl_keeps_state_survives_errors_and_reads_multiline_input() {
    let (out, err) = repl(
        "let x = 40;\nundefined_fn(1)\nfn add(a,\n b) {\n  a + b\n}\nadd(x, 2)\nlet y = 1 let z = 2\nx + 1\n:quit\nx\n",
    );
    assert!(err.contains("function not found: undefined_fn"), "{err}");
    assert!(err.contains("Expecting ';'"), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines, ["42", "41"], "{out}");
}

#[test]
fn the_repl_commands_work() {
    let (out, _) = repl("let a = vec([1, 2]);\n:vars\n:help deg\n:clear\n:vars\n");
    assert!(out.contains("let a: Vec = [1, 2]"), "{out}");
    assert!(out.contains("deg(degrees: float) -> float"), "{out}");
    assert!(out.contains("Degrees to radians"), "{out}");
    assert!(out.contains("cleared"), "{out}");
}

#[test]
fn doc_lists_functions_with_signatures() {
    let out = relmo(&["doc"]);
    let (stdout, _) = text(&out);
    assert!(stdout.contains("deg(degrees: float) -> float\n    Degrees to radians"), "{stdout}");
    assert!(
        stdout.contains("check(label: string, value: float, expected: float, tol: float) -> bool")
    );
    let filtered = text(&relmo(&["doc", "norm"])).0;
    assert!(filtered.contains("norm(v: Vec) -> float") && !filtered.contains("deg("));
}
