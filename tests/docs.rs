//! `relmo doc` and `:help`: search of names and doc text, suggestions when nothing matches,
//! the frames and units topics; `fmt` for labels.

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn relmo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relmo")).args(args).output().expect("relmo runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn doc_searches_the_doc_text_not_only_names() {
    // No function is named LVLH; their docs say it (the trial's `relmo doc LVLH` was empty).
    let out = relmo(&["doc", "LVLH"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("deputy(chief: Kepler, delta: map) -> Vec"), "{text}");
    assert!(text.contains("Exact (nonlinear) LVLH state"), "the matching doc line: {text}");
    assert!(text.contains("Topic `frames` mentions it: relmo doc frames"), "{text}");
    // Case does not matter; name matches come first with their whole doc.
    let text = stdout(&relmo(&["doc", "MEAN_MOTION"]));
    assert!(text.starts_with("Kepler.mean_motion -> float\n    "), "{text}");
}

#[test]
fn no_match_exits_1_and_suggests_the_nearest_names() {
    let out = relmo(&["doc", "frmaes"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).is_empty());
    let err = stderr(&out);
    assert!(err.contains("no function matches `frmaes`"), "{err}");
    let nearest = err.split("nearest names: ").nth(1).expect("suggestions");
    assert_eq!(nearest.split(", ").next(), Some("frames"), "{err}");
    let err = stderr(&relmo(&["doc", "plot_orbt"]));
    assert!(err.contains("nearest names: plot_orbit"), "{err}");
}

#[test]
fn frames_defines_every_frame_as_implemented() {
    let out = relmo(&["doc", "frames"]);
    assert!(out.status.success());
    let text = stdout(&out);
    for line in [
        // Kepler LVLH: axes and the velocity seen in the rotating frame.
        "x = e_r = r / |r|",
        "z = e_n = h / |h|",
        "y = e_t = e_n x e_r",
        "rho' = C (v_d - v) - omega x rho",
        // CR3BP rotating frame.
        "P1 (mass 1 - mu) at (-mu, 0, 0), P2 (mass mu) at (1 - mu, 0, 0).",
        // E&B LVLH about P2.
        "x = o_r     = r_2t / |r_2t|",
        "rho' = C (rho-dot - omega_O/N x rho),  rho-dot = (v_c - v_t) + z x rho",
    ] {
        assert!(text.contains(line), "`{line}` in:\n{text}");
    }
    assert!(text.contains("Functions whose doc names LVLH:"), "{text}");
    let lvlh_list = text.split("Functions whose doc names LVLH:").nth(1).unwrap();
    assert!(lvlh_list.contains("deputy") && lvlh_list.contains("elements"), "{lvlh_list}");
    // The topic name is case-insensitive.
    assert_eq!(stdout(&relmo(&["doc", "FRAMES"])), text);
}

/// The list after `unit` in the units topic (its line and continuation lines).
fn users_of(text: &str, unit: &str) -> Vec<String> {
    let list = text.split("Functions whose signature or doc names each unit:").nth(1).unwrap();
    let mut out = Vec::new();
    let mut inside = false;
    for line in list.lines() {
        let mut words = line.split_whitespace();
        if line.starts_with("  ") && !line.starts_with("   ") {
            inside = words.next() == Some(unit);
        }
        if inside {
            out.extend(words.map(|w| w.trim_end_matches(',').to_string()));
        }
    }
    out
}

#[test]
fn units_lists_every_unit_with_the_functions_that_use_it() {
    let text = stdout(&relmo(&["doc", "units"]));
    for unit in ["km", "km/s", "m/s", "rad", "LU", "TU", "LU/TU"] {
        assert!(!users_of(&text, unit).is_empty(), "unit {unit} has users:\n{text}");
    }
    let speed = users_of(&text, "km/s");
    assert!(
        speed.contains(&"mps".to_string()) && speed.contains(&"to_mps".to_string()),
        "{speed:?}"
    );
    assert!(users_of(&text, "LU").contains(&"lpoint".to_string()));
    assert!(users_of(&text, "days").contains(&"to_days".to_string()));
    // Whole words only: `km` does not list a function that only says km/s.
    assert!(!users_of(&text, "km").contains(&"mps".to_string()));
    assert!(text.contains("LU      CR3BP length unit: the P1-P2 distance in km"), "{text}");
}

#[test]
fn the_repl_help_reads_the_same_topics() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b":help frames\n:help frmaes\n:help deg\n").unwrap();
    let out = child.wait_with_output().unwrap();
    let text = stdout(&out);
    assert_eq!(text.matches("P1 (mass 1 - mu) at (-mu, 0, 0)").count(), 1, "frames once: {text}");
    assert!(text.contains("nearest names: frames"), "{text}");
    assert!(text.contains("deg(degrees: float) -> float\n    Degrees to radians:"), "{text}");
}

#[test]
fn fmt_writes_numbers_for_labels() {
    let out = relmo(&["eval", "[fmt(9.2345, 2), fmt(2, 3), fmt(1.5e-9, 2), fmt(-12.25, 1)]"]);
    assert_eq!(stdout(&out).trim(), "[\"9.23\", \"2.000\", \"1.50e-9\", \"-12.2\"]");
    let out = relmo(&["eval", "fmt(1.0, 18)"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("digits = 18 must be between 0 and 17"), "{}", stderr(&out));
}
