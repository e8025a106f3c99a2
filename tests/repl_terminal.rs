//! The REPL on a real terminal: a pseudo-terminal made by util-linux `script`, so that relmo
//! sees a terminal on stdin (rustyline's editor, completion, prompts, Ctrl-C as SIGINT).
//! Skipped with a note where `script` is not installed.

use crate::common::{scratch, Scratch};
use std::io::{Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A relmo REPL on a pseudo-terminal.
struct Terminal {
    child: Child,
    input: ChildStdin,
    output: Arc<Mutex<Vec<u8>>>,
    /// Where the unread part of the output begins (in the ANSI-stripped text).
    mark: usize,
    _dir: Scratch,
}

/// The text of terminal output without escape sequences and carriage returns.
fn plain(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\u{1b}' => {
                // CSI: ESC [ params final-byte; other escapes: ESC and one character.
                if chars.peek() == Some(&'[') {
                    chars.next();
                    for c in chars.by_ref() {
                        if ('@'..='~').contains(&c) {
                            break;
                        }
                    }
                } else {
                    chars.next();
                }
            }
            '\r' | '\u{7}' => {}
            c => out.push(c),
        }
    }
    out
}

impl Terminal {
    /// Start `relmo repl` on a terminal, or `None` (with a note) when `script` is missing.
    fn start(name: &str) -> Option<Terminal> {
        let found = Command::new("script").arg("--version").output();
        if !found.is_ok_and(|o| o.status.success()) {
            eprintln!("note: util-linux `script` is not installed; REPL terminal test skipped");
            return None;
        }
        let dir = scratch(name);
        let cmd = format!("'{}' repl --out '{}'", env!("CARGO_BIN_EXE_relmo"), dir.display());
        let mut child = Command::new("script")
            .args(["-qfec", &cmd, "/dev/null"])
            .env("TERM", "xterm")
            .env("COLUMNS", "100")
            .env("LINES", "40")
            // A fresh history: hints from another session's lines would mix into the output.
            .env("XDG_DATA_HOME", dir.join("data"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("script runs");
        let input = child.stdin.take().unwrap();
        let mut stdout = child.stdout.take().unwrap();
        let output = Arc::new(Mutex::new(Vec::new()));
        let sink = output.clone();
        std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n) = stdout.read(&mut buf) {
                if n == 0 {
                    break;
                }
                sink.lock().unwrap().extend_from_slice(&buf[..n]);
            }
        });
        let mut t = Terminal { child, input, output, mark: 0, _dir: dir };
        t.expect("REPL", 30.0);
        t.prompt("relmo> ", 30.0);
        Some(t)
    }

    fn text(&self) -> String {
        plain(&self.output.lock().unwrap())
    }

    fn send(&mut self, keys: &str) {
        self.input.write_all(keys.as_bytes()).unwrap();
        self.input.flush().unwrap();
    }

    /// Wait until `pattern` appears after the mark; return the text from the mark to the end
    /// of the pattern, and move the mark there.
    fn expect(&mut self, pattern: &str, seconds: f64) -> String {
        let end = Instant::now() + Duration::from_secs_f64(seconds);
        loop {
            let text = self.text();
            let from = self.mark.min(text.len());
            if let Some(at) = text[from..].find(pattern) {
                let stop = from + at + pattern.len();
                self.mark = stop;
                return text[from..stop].to_string();
            }
            assert!(
                Instant::now() < end,
                "`{pattern}` did not appear within {seconds} s; output after the mark:\n{}",
                &text[from..]
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Like [`Terminal::expect`], but false instead of a failure when `pattern` does not
    /// appear within `seconds`.
    fn wait_for(&mut self, pattern: &str, seconds: f64) -> bool {
        let end = Instant::now() + Duration::from_secs_f64(seconds);
        while Instant::now() < end {
            let text = self.text();
            let from = self.mark.min(text.len());
            if let Some(at) = text[from..].find(pattern) {
                self.mark = from + at + pattern.len();
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    /// Wait for a fresh prompt `p` after the mark (the output has moved to a new line and
    /// ends with the prompt, and stays so for a moment: the editor is waiting for keys, and
    /// only then may keys be sent, since it drops what was typed ahead when it takes the
    /// terminal). Returns the text from the mark, and moves the mark to the end.
    fn prompt(&mut self, p: &str, seconds: f64) -> String {
        let end = Instant::now() + Duration::from_secs_f64(seconds);
        let mut seen: Option<(usize, Instant)> = None;
        loop {
            let text = self.text();
            let from = self.mark.min(text.len());
            let ready = text[from..].contains('\n') && text.ends_with(p);
            match (ready, seen) {
                (true, Some((len, since))) if len == text.len() => {
                    if since.elapsed() > Duration::from_millis(150) {
                        self.mark = text.len();
                        return text[from..].to_string();
                    }
                }
                (true, _) => seen = Some((text.len(), Instant::now())),
                (false, _) => seen = None,
            }
            assert!(
                Instant::now() < end,
                "no fresh `{p}` prompt within {seconds} s; output after the mark:\n{}",
                &text[from..]
            );
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Send a line and wait for the next prompt; returns what was shown in between.
    fn line(&mut self, line: &str) -> String {
        self.send(line);
        self.send("\r");
        self.prompt("relmo> ", 20.0)
    }

    fn quit(mut self) {
        self.send(":quit\r");
        let end = Instant::now() + Duration::from_secs(10);
        while Instant::now() < end {
            if self.child.try_wait().unwrap().is_some() {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        panic!("the REPL did not leave on :quit");
    }
}

#[test]
fn tab_after_a_variable_lists_the_members_of_its_type_only() {
    let Some(mut t) = Terminal::start("pty-complete") else { return };
    t.line("let c = kepler(#{ a: 7000.0, e: 0.01, i: 0.5, f: 0.3 });");
    // Two Tabs: the first completes the common prefix (none), the second lists all.
    t.send("c.\t\t");
    let listed = t.expect("relmo> c.", 10.0);
    for member in ["mean_motion", "state_at", "period", "raan", "stm"] {
        assert!(listed.contains(member), "Kepler member `{member}` listed:\n{listed}");
    }
    // Members of other types (ManeuverPlan.active_times, ElementSet.alpha) and plain
    // functions are not offered.
    for other in ["active_times", "alpha", "cr3bp", "linspace"] {
        assert!(!listed.contains(other), "`{other}` is not a Kepler member:\n{listed}");
    }
    // One candidate: completed in place. The value is the mean motion sqrt(mu / a^3).
    t.send("mean_mo\t");
    t.expect("mean_motion", 10.0);
    let shown = t.line("");
    let value: f64 = shown
        .lines()
        .filter_map(|l| l.trim().parse().ok())
        .next()
        .unwrap_or_else(|| panic!("a number after c.mean_motion:\n{shown}"));
    let n = (398600.4418f64 / 7000f64.powi(3)).sqrt();
    assert!((value - n).abs() < 1e-6 * n, "n = {value}, expected {n}");
    // A map variable offers its keys.
    t.line("let m = #{ alpha_key: 1, beta_key: 2 };");
    t.send("m.\t\t");
    let listed = t.expect("relmo> m.", 10.0);
    assert!(listed.contains("alpha_key") && listed.contains("beta_key"), "{listed}");
    assert!(!listed.contains("mean_motion"), "{listed}");
    t.send("\u{3}");
    t.prompt("relmo> ", 10.0);
    t.quit();
}

#[test]
fn open_input_continues_with_a_prompt_and_ctrl_d_drops_it() {
    let Some(mut t) = Terminal::start("pty-continue") else { return };
    t.send("let x = [1.5,\r");
    t.prompt("...> ", 10.0);
    t.line("2.5];");
    let out = t.line("x[0] + x[1]");
    assert!(out.contains("\n4.0\n"), "{out}");
    // Ctrl-D on a continuation line drops the open input and stays in the REPL.
    t.send("let y = [\r");
    t.prompt("...> ", 10.0);
    t.send("\u{4}");
    let out = t.prompt("relmo> ", 10.0);
    assert!(out.contains("(open input dropped)"), "{out}");
    let out = t.line("y");
    assert!(out.contains("Variable not found: y"), "{out}");
    t.quit();
}

#[test]
fn an_import_stays_in_force_for_later_lines() {
    let Some(mut t) = Terminal::start("pty-import") else { return };
    t.line("import \"units\" as u;");
    let out = t.line("u::to_minutes(150.0)");
    assert!(out.contains("\n2.5\n"), "{out}");
    // Still in force two lines later.
    t.line("let k = u::km(3.0);");
    let out = t.line("u::to_m(k)");
    assert!(out.contains("\n3000.0\n"), "{out}");
    let out = t.line(":clear");
    assert!(out.contains("cleared"), "{out}");
    let out = t.line("u::km(1.0)");
    assert!(out.contains("error: ") && !out.contains("\n1.0\n"), "after :clear it is gone: {out}");
    t.quit();
}

#[test]
fn ctrl_c_stops_a_long_family_build_and_returns_to_the_prompt() {
    let Some(mut t) = Terminal::start("pty-interrupt") else { return };
    // Many Sun-Earth vertical Lyapunov families (about 8 s each, a distinct member limit each,
    // so none comes from the cache; the progress line needs one build longer than a second,
    // and the Earth-Moon family now takes 0.8 s): the work is native continuation nearly all
    // the time.
    // The line is longer than the terminal is wide: wait until the editor has shown all of it
    // (it redraws a wrapped line) before pressing Enter, so that the key is not lost.
    t.send(
        "let se = cr3bp(\"sun-earth\"); for k in 0..200 { se.family(\"vertical\", \
         #{ l: 1, max_members: 5000 - k }); }",
    );
    t.expect("5000 - k }); }", 20.0);
    std::thread::sleep(Duration::from_millis(300));
    // The progress line appears after a second, labelled with the family and member. The
    // editor has been seen to drop this Enter (twice in ~50 runs, on a loaded machine: no
    // output at all followed); an Enter it did take only queues an empty line, so press it
    // again until the work shows.
    let mut shown = false;
    for _ in 0..4 {
        t.send("\r");
        if t.wait_for("vertical L1 family: member ", 15.0) {
            shown = true;
            break;
        }
    }
    assert!(shown, "no progress line after four Enters; output:\n{}", t.text());
    std::thread::sleep(Duration::from_millis(300));
    let sent = Instant::now();
    t.send("\u{3}");
    t.expect("interrupted", 10.0);
    let latency = sent.elapsed();
    eprintln!("Ctrl-C to `interrupted`: {:.0} ms", latency.as_secs_f64() * 1e3);
    // About 100 ms is the aim; the bound leaves room for a loaded machine.
    assert!(latency < Duration::from_secs(2), "interrupted after {latency:?}");
    t.prompt("relmo> ", 10.0);
    // The session still works.
    let out = t.line("1 + 2");
    assert!(out.contains("\n3\n"), "{out}");
    t.quit();
}
