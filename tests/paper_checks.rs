//! The paper check tables hold paper numbers only: in every script under `scripts/`, each
//! `check(label, value, expected, tol)` call has a literal number as `expected`, and a comment
//! on the same line or in the comment block just above it quotes that number and says where
//! the paper prints it (table, figure, caption, text, section, example). Self-consistency checks
//! use `invariant(...)` and are not constrained here (a script for a figure with no printed
//! number has no paper check at all).

use std::path::{Path, PathBuf};

fn scripts(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            scripts(&p, out);
        } else if p.extension().is_some_and(|x| x == "rhai") {
            out.push(p);
        }
    }
}

/// One `check(...)` call: its arguments (source text) and the line it starts on (0-based).
#[derive(Debug)]
struct Call {
    args: Vec<String>,
    line: usize,
}

/// Every call of the function `name` in `src` (not `.name(`, not `xname(`; comments and
/// strings skipped), with its top-level arguments.
fn calls(src: &str, name: &str) -> Vec<Call> {
    let bytes: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut line = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == '\n' {
            line += 1;
            i += 1;
            continue;
        }
        if c == '/' && bytes.get(i + 1) == Some(&'/') {
            while i < bytes.len() && bytes[i] != '\n' {
                i += 1;
            }
            continue;
        }
        if c == '"' || c == '`' {
            i = skip_string(&bytes, i, &mut line);
            continue;
        }
        let starts_word =
            i == 0 || !(bytes[i - 1].is_alphanumeric() || "_.".contains(bytes[i - 1]));
        let word: String = bytes[i..].iter().take(name.len()).collect();
        if starts_word && word == name && bytes.get(i + name.len()) == Some(&'(') {
            let start_line = line;
            let (args, end) = arguments(&bytes, i + name.len(), &mut line);
            out.push(Call { args, line: start_line });
            i = end;
            continue;
        }
        i += 1;
    }
    out
}

/// Skip a "..." or `...` string starting at `i` (with `${...}` interpolation in backticks);
/// returns the index after it.
fn skip_string(s: &[char], mut i: usize, line: &mut usize) -> usize {
    let quote = s[i];
    i += 1;
    while i < s.len() {
        match s[i] {
            '\\' => i += 2,
            '\n' => {
                *line += 1;
                i += 1;
            }
            '$' if quote == '`' && s.get(i + 1) == Some(&'{') => {
                let mut depth = 0;
                while i < s.len() {
                    match s[i] {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                    i += 1;
                }
                i += 1;
            }
            c if c == quote => return i + 1,
            _ => i += 1,
        }
    }
    i
}

/// The top-level arguments of the call whose `(` is at `open`; returns them and the index
/// after the closing `)`.
fn arguments(s: &[char], open: usize, line: &mut usize) -> (Vec<String>, usize) {
    let mut args = Vec::new();
    let mut current = String::new();
    let mut depth = 0;
    let mut i = open;
    while i < s.len() {
        let c = s[i];
        match c {
            '"' | '`' => {
                let end = skip_string(s, i, line);
                current.extend(&s[i..end.min(s.len())]);
                i = end;
                continue;
            }
            '(' | '[' | '{' => {
                depth += 1;
                if depth > 1 {
                    current.push(c);
                }
            }
            ')' | ']' | '}' => {
                depth -= 1;
                if depth == 0 {
                    args.push(current.trim().to_string());
                    return (args, i + 1);
                }
                current.push(c);
            }
            ',' if depth == 1 => args.push(std::mem::take(&mut current).trim().to_string()),
            '\n' => {
                *line += 1;
                current.push(' ');
            }
            _ => current.push(c),
        }
        i += 1;
    }
    (args, i)
}

fn is_number_literal(text: &str) -> bool {
    let t = text.strip_prefix('-').unwrap_or(text);
    !t.is_empty()
        && t.chars().next().is_some_and(|c| c.is_ascii_digit())
        && t.parse::<f64>().is_ok_and(f64::is_finite)
        && t.chars().all(|c| c.is_ascii_digit() || ".eE-+_".contains(c))
}

/// Words that say where a paper (or a published catalogue) prints a number.
const PLACES: [&str; 9] =
    ["Table", "Fig", "caption", "text", "Sec", "Example", "Ex.", "Eq", "published"];

/// The problems with the check calls of one script's source: a non-literal expected value,
/// or no comment quoting the literal and its place in the paper.
fn problems(src: &str) -> Vec<String> {
    let lines: Vec<&str> = src.lines().collect();
    let mut out = Vec::new();
    for call in calls(src, "check") {
        let at = call.line + 1;
        if call.args.len() != 4 {
            out.push(format!("line {at}: check with {} arguments", call.args.len()));
            continue;
        }
        let expected = &call.args[2];
        if !is_number_literal(expected) {
            out.push(format!("line {at}: expected value `{expected}` is not a literal number"));
            continue;
        }
        // The comment on the call's lines or in the comment block right above it.
        let mut comment = String::new();
        let end = (call.line..lines.len())
            .find(|&l| lines[l].contains(");"))
            .unwrap_or(call.line)
            .min(lines.len() - 1);
        for l in &lines[call.line..=end] {
            if let Some((_, c)) = l.split_once("//") {
                comment.push_str(c);
            }
        }
        let mut l = call.line;
        while l > 0 && lines[l - 1].trim_start().starts_with("//") {
            l -= 1;
            comment.push_str(lines[l]);
        }
        let digits = expected.trim_start_matches('-');
        if !comment.contains(digits) {
            out.push(format!("line {at}: no comment quoting the printed value {expected}"));
        } else if !PLACES.iter().any(|p| comment.contains(p)) {
            out.push(format!("line {at}: the comment does not say where {expected} is printed"));
        }
    }
    out
}

#[test]
fn the_checker_finds_what_it_must() {
    let good = r#"
// Table 1, "Modal Constants": c1 = 4.3.
check("Table 1 c1", c[0], 4.3, 0.05);
check(`T ${i}`, x, -0.014, 0.0005); // Table 1: c6 = -0.014
invariant("closes", e, 0.0, 1e-10);
let s = "check(a, b, c[0], d)";
"#;
    assert_eq!(problems(good), Vec::<String>::new());
    let bad = r#"
check("derived", t, total, 1e-3); // Table 2
check("x", t, printed[i], 1e-3);
check("no quote", t, 1.37, 5e-4);
check("no place", t, 2.876, 5e-4); // 2.876
check("three", t, 1.0);
"#;
    let p = problems(bad);
    assert_eq!(p.len(), 5, "{p:?}");
    assert!(p[0].contains("`total` is not a literal"), "{p:?}");
    assert!(p[1].contains("`printed[i]` is not a literal"), "{p:?}");
    assert!(p[2].contains("no comment quoting the printed value 1.37"), "{p:?}");
    assert!(p[3].contains("does not say where 2.876"), "{p:?}");
    assert!(p[4].contains("3 arguments"), "{p:?}");
}

#[test]
fn every_paper_check_expects_a_literal_number_quoted_from_the_paper() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut all = Vec::new();
    scripts(&root.join("scripts"), &mut all);
    all.sort();
    let mut failures = Vec::new();
    let mut paper_rows = 0;
    for script in &all {
        let src = std::fs::read_to_string(script).expect("script readable");
        paper_rows += calls(&src, "check").len();
        let rel = script.strip_prefix(root).unwrap_or(script).display().to_string();
        for p in problems(&src) {
            failures.push(format!("{rel}: {p}"));
        }
    }
    assert!(paper_rows > 50, "only {paper_rows} paper checks found");
    assert!(failures.is_empty(), "paper check rows:\n{}", failures.join("\n"));
}
