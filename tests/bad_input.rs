//! The bad-input campaign's reproducers, one test per class: each gives a clear error with exit
//! code 1 (2 for command-line usage) and nothing is written outside `--out`.

use crate::common::{scratch, Scratch};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn relmo_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_relmo"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("relmo runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, body).unwrap();
    p
}

/// `relmo eval CODE` in `dir`: (exit code, stderr).
fn eval_in(dir: &Path, args: &[&str], code: &str) -> (Option<i32>, String) {
    let mut all = vec!["eval"];
    all.extend_from_slice(args);
    all.push(code);
    let out = relmo_in(dir, &all);
    (out.status.code(), stderr(&out))
}

/// Assert `code` fails with exit code 1 and an error containing every one of `words`.
#[track_caller]
fn refused(dir: &Path, code: &str, words: &[&str]) -> String {
    let (rc, err) = eval_in(dir, &[], code);
    assert_eq!(rc, Some(1), "{code}: {err}");
    for w in words {
        assert!(err.contains(w), "{code}: expected {w:?} in\n{err}");
    }
    assert!(!err.contains("relmo bug"), "{code}: {err}");
    err
}

/// The piped REPL fed `input` in `dir`: (stdout, stderr).
fn repl_in(dir: &Path, input: &[u8]) -> (String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    (stdout(&out), stderr(&out))
}

/// Every file under `dir`, relative.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.symlink_metadata().unwrap().is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

const KEPLER: &str = "let ch = kepler(#{ a: 8600.0, e: 0.2, i: deg(25), argp: deg(270.001), \
    f: deg(90) }); let m = ch.modes(); let x0 = ch.deputy(#{ de: 0.0002, di: deg(0.02), \
    df: deg(0.003) }); let c0 = m.constants(x0); let ct = [0.0, 0.0, 0.0, 0.0, 3.61, 0.0];";

// ---------------------------------------------------------------------------------------------
// 1. Sizes: refused before allocating, naming the argument and the limit

#[test]
fn sizes_past_the_limits_are_refused_before_allocating() {
    let dir = scratch("sizes");
    for (code, words) in [
        ("identity(4294967296)", &["identity", "0..=3162", "limit of Vec/Mat components"][..]),
        ("identity(4294967297)", &["identity", "0..=3162"]),
        ("identity(46341)", &["identity", "0..=3162"]),
        ("identity(-1)", &["identity", "0..=3162"]),
        ("zeros(2000000000)", &["zeros", "10000000"]),
        ("zeros(9223372036854775807)", &["zeros", "10000000"]),
        ("identity(3000) * identity(3000).transpose(); zeros(3).len()", &[]),
    ] {
        if words.is_empty() {
            let (rc, err) = eval_in(&dir, &[], code);
            assert_eq!(rc, Some(0), "{code}: {err}");
        } else {
            refused(&dir, code, words);
        }
    }
    let sized = [
        ("m.two_burn_scan(c0, ct, #{ from: 1590.6, to: 12724.7, points: 10000 })", "pairs"),
        (
            "m.plan_impulsive(c0, ct, #{ from: 0.0, to: 5000.0, points: 9223372036854775807 })",
            "points",
        ),
        ("m.lqr(c0, ct, #{ from: 0.0, to: 2.0*ch.period, r: 1.0, samples: 100000000 })", "samples"),
        ("ch.osculating(x0, #{ reinit_every: 1e-9 })", "reinit_every segments"),
        (
            "let p = m.plan_impulsive(c0, ct, #{ from: 1590.6, to: 12724.7, points: 20 }); \
          p.apply(ch, #{ points: 100000000 })",
            "points",
        ),
        ("m.trajectory(c0, #{ points: 100000000 })", "points"),
        (
            "cr3bp(\"earth-moon\").trajectory([1.1, 0, 0, 0, 0, 0], 1.0, 9223372036854775807)",
            "points",
        ),
    ];
    for (call, word) in sized {
        let start = Instant::now();
        refused(&dir, &format!("{KEPLER} {call}"), &[word]);
        assert!(start.elapsed() < Duration::from_secs(10), "{call}: {:?}", start.elapsed());
    }
    assert!(files(&dir).is_empty());
}

// ---------------------------------------------------------------------------------------------
// 1. Time: the operation budget, the time limit and Ctrl-C

#[test]
fn the_operation_budget_and_the_time_limit_stop_a_run() {
    let dir = scratch("budget");
    // `--max-ops` is a positive whole number; 0 no longer means "no limit".
    for bad in ["0", "-1", "1.5", "abc"] {
        let (rc, err) = eval_in(&dir, &["--max-ops", bad], "1");
        assert_eq!(rc, Some(2), "--max-ops {bad}: {err}");
    }
    for bad in ["0", "-2", "nan", "inf", "x"] {
        let (rc, err) = eval_in(&dir, &["--timeout", bad], "1");
        assert_eq!(rc, Some(2), "--timeout {bad}: {err}");
    }
    let (rc, err) = eval_in(&dir, &["--max-ops", "1000"], "let i = 0; loop { i += 1; }");
    assert_eq!(rc, Some(1));
    assert!(err.contains("operation limit reached") && err.contains("--max-ops"), "{err}");

    // A loop, and an endless push loop, stop at the time limit.
    for code in ["let i = 0; loop { i += 1; }", "let a = []; loop { a.push(1); }"] {
        let start = Instant::now();
        let (rc, err) = eval_in(&dir, &["--timeout", "0.5"], code);
        let took = start.elapsed();
        assert_eq!(rc, Some(1), "{code}: {err}");
        assert!(err.contains("time limit reached (0.5 s)"), "{code}: {err}");
        assert!(took < Duration::from_secs(3), "{code}: stopped after {took:?}");
    }
    let f = write(&dir, "spin.rhai", "let i = 0;\nloop { i += 1; }\n");
    let out = relmo_in(&dir, &["run", f.to_str().unwrap(), "--timeout", "0.3"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("spin.rhai:2:"), "{}", stderr(&out));
}

// ---------------------------------------------------------------------------------------------
// Memory: live data as a whole, counted by the binary's allocator

#[test]
fn live_memory_is_bounded_as_a_whole() {
    let dir = scratch("memory");
    let limit = ["--max-memory", "0.5"];
    // Each value is within its own size limit; together they pass the memory limit. Before,
    // these aborted the process (8 GB of Vecs, 7 GB of matrices, a 16 TB array).
    for (code, word) in [
        ("let a = []; for i in 0..1000 { a.push(zeros(1000000)); }", "zeros"),
        ("let a = []; for i in 0..100 { a.push(identity(3000)); }", "identity"),
        ("let a = []; for i in 0..1000 { a.push(zeros(1000000) * 2.0); }", "memory limit"),
        ("let a = []; a.pad(1000000000000, 0);", "pad"),
        ("let a = [zeros(1000)]; a.pad(100000000, zeros(100000));", "pad"),
        ("let s = \"x\"; s.pad(100000000000, '.');", "pad"),
        ("let s = \"x\"; s.pad(100000000000, \"ab\");", "pad"),
        ("let b = blob(); b.pad(100000000000, 1);", "pad"),
        ("blob(100000000000)", "blob"),
        ("blob(100000000000, 7)", "blob"),
        ("let s = \"ab\"; for i in 0..60 { s += s; }", "memory limit"),
        ("let m = #{}; for i in 0..100000000 { m[`k${i}`] = i; }", "memory limit"),
    ] {
        let (rc, err) = eval_in(&dir, &limit, code);
        assert_eq!(rc, Some(1), "{code}: {err}");
        for w in [word, "memory limit reached", "limit 0.50 GiB", "--max-memory"] {
            assert!(err.contains(w), "{code}: expected {w:?} in\n{err}");
        }
    }
    // Under the limit the same operations work: the pads pad, the pushes push.
    for (code, want) in [
        ("let a = []; a.pad(1000, 0.5); a.len()", "1000"),
        ("let s = \"x\"; s.pad(4, \"ab\"); s", "xaba"),
        ("let s = \"x\"; s.pad(3, '-'); s", "x--"),
        ("let b = blob(3, 258); b.pad(5, 1); b.to_string()", "[0202020101]"),
        ("let a = []; for i in 0..10 { a.push(zeros(1000000)); } a.len()", "10"),
    ] {
        let out = relmo_in(&dir, &["eval", "--max-memory", "0.5", code]);
        assert!(out.status.success(), "{code}: {}", stderr(&out));
        assert_eq!(stdout(&out).trim(), want, "{code}");
    }
    for bad in ["0", "-1", "nan", "x"] {
        let (rc, err) = eval_in(&dir, &["--max-memory", bad], "1");
        assert_eq!(rc, Some(2), "--max-memory {bad}: {err}");
    }
    // Pushes cost O(1) again (no size limit makes rhai re-measure the array after each): a
    // million pushes finish well inside a time limit they used to pass by minutes.
    let (rc, err) =
        eval_in(&dir, &["--timeout", "60"], "let a = []; for i in 0..1000000 { a.push(i); } 1");
    assert_eq!(rc, Some(0), "{err}");
    assert!(files(&dir).is_empty());
}

#[test]
fn a_repl_session_goes_on_after_the_memory_limit() {
    let dir = scratch("memory-repl");
    let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .current_dir(&*dir)
        .args(["repl", "--max-memory", "0.25"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The session keeps what the stopped line built (over the limit); it can still look at
    // it and free it, then work as before.
    let input = "let a = []; for i in 0..1000 { a.push(zeros(1000000)); }\n\
                 a.len() > 20\na = ();\nlet b = zeros(1000); b.len()\n";
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("memory limit reached"), "{}", stderr(&out));
    let lines: Vec<&str> = std::str::from_utf8(&out.stdout).unwrap().lines().collect();
    assert!(lines.contains(&"true") && lines.contains(&"1000"), "{lines:?}");
}

/// Native work that runs for ~20 s: 20 calls of ~1 s each (1,000 orbits of a J2 chief and
/// deputy in the nonlinear truth, a million samples; the orbits are capped at 1,000), so a
/// signal or limit at any moment lands in native work.
const LONG_NATIVE_CALL: &str =
    "let ch = kepler(#{ a: 7000.0, e: 0.01, i: deg(50), f: 0.3, j2: true });\n\
    for k in 0..20 { ch.osculating(ch.deputy(#{ di: 1e-4 }), #{ orbits: 1000, points: 1000000, model: \"truth\" }); }";

#[test]
fn native_work_stops_at_the_time_limit_and_the_operation_budget() {
    let dir = scratch("native-budget");
    let start = Instant::now();
    let (rc, err) = eval_in(&dir, &["--timeout", "0.3"], LONG_NATIVE_CALL);
    let took = start.elapsed();
    assert_eq!(rc, Some(1), "{err}");
    assert!(err.contains("time limit reached (0.3 s)"), "{err}");
    assert!(took < Duration::from_secs(2), "stopped after {took:?}");
    // Integrator steps count against --max-ops with the script's own operations.
    let (rc, err) = eval_in(&dir, &["--max-ops", "20000"], LONG_NATIVE_CALL);
    assert_eq!(rc, Some(1), "{err}");
    assert!(err.contains("operation limit reached (20000 operations)"), "{err}");
}

#[test]
fn ctrl_c_interrupts_the_repl_evaluation_and_the_session_goes_on() {
    // A script loop, and native work (the integrator polls the same flag).
    let native = LONG_NATIVE_CALL.replace("let ch", "let keep = 41;\nlet ch") + ";\n";
    for input in ["let keep = 41;\nlet i = 0; loop { i += 1; }\n", native.as_str()] {
        let dir = scratch("ctrlc");
        let mut child = Command::new(env!("CARGO_BIN_EXE_relmo"))
            .current_dir(&*dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        stdin.write_all(input.as_bytes()).unwrap();
        stdin.flush().unwrap();
        std::thread::sleep(Duration::from_millis(500));
        let sent = Instant::now();
        let pid = child.id().to_string();
        let status = Command::new("kill").args(["-INT", &pid]).status().unwrap();
        assert!(status.success());
        stdin.write_all(b"keep + 1\n").unwrap();
        drop(stdin);
        let out = child.wait_with_output().unwrap();
        let took = sent.elapsed();
        assert!(stderr(&out).contains("interrupted"), "{input}: {}", stderr(&out));
        assert_eq!(stdout(&out).trim().lines().last(), Some("42"), "{input}");
        assert!(took < Duration::from_secs(2), "{input}: {took:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Files: nothing written outside --out

/// A folder with `o/` as `--out` and `outside/` next to it.
fn out_and_outside(name: &str) -> (Scratch, PathBuf, PathBuf) {
    let dir = scratch(name);
    let (out, outside) = (dir.join("deep/o"), dir.join("outside"));
    std::fs::create_dir_all(&outside).unwrap();
    (dir, out, outside)
}

#[test]
fn output_names_resolve_inside_the_output_folder() {
    let (dir, out, _) = out_and_outside("names");
    let writers = format!(
        "{KEPLER} let p = m.plan_impulsive(c0, ct, #{{ from: 1590.6, to: 12724.7, points: 20 }});
        let h = ch.osculating(x0, #{{ points: 10 }});
        let em = cr3bp(\"earth-moon\");
        let o = em.halo(#{{ l: 2, branch: \"north\", period: days(9.504) }});
        let writers = [
            |f| plot(#{{ file: f, series: [#{{ x: [0, 1], y: [0, 1] }}] }}),
            |f| p.to_csv(f), |f| p.to_json(f), |f| h.write_csv(f),
            |f| plot_modes(m, f), |f| plot_orbit(o, f), |f| plot_constants(h, f),
        ];
        let refused = 0;
        for name in [\".\", \"./.\", \"./\", \"a/.\", \"sub/\", \"a\\nb.svg\", \"a\\tb\", \"a\\x01b\", \"..\", \"/x\"] {{
            for w in writers {{
                try {{ w.call(name); print(\"WROTE \" + name); }}
                catch (e) {{ if e.to_string().contains(\"bad output file\") {{ refused += 1; }} else {{ print(e); }} }}
            }}
        }}
        print(\"refused \" + refused);"
    );
    let f = write(&dir, "writers.rhai", &writers);
    let run = relmo_in(&dir, &["run", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    // Every writer refused every name, and nothing was written anywhere.
    assert!(stdout(&run).ends_with("refused 70\n"), "{}", stdout(&run));
    assert_eq!(files(&dir), ["writers.rhai"], "files written");

    // Good names stay inside, `.` segments and an `--out` ending in `/./` included.
    let sub = format!("{}/./", dir.join("sub").display());
    let plot = "plot(#{ file: \"./x/./y\", series: [#{ x: [0, 1], y: [0, 1] }] })";
    let (rc, err) = eval_in(&dir, &["--out", &sub], plot);
    assert_eq!(rc, Some(0), "{err}");
    assert!(dir.join("sub/x/y.svg").is_file());
    let err = refused(
        &dir,
        "plot(#{ file: \"a:b.svg\", series: [#{ x: [0, 1], y: [0, 1] }] })",
        &["`:`"],
    );
    assert!(!err.contains("absolute"), "{err}");
}

#[cfg(unix)]
#[test]
fn links_inside_the_output_folder_do_not_lead_outside() {
    use std::os::unix::fs::symlink;
    let (dir, out, outside) = out_and_outside("links");
    std::fs::create_dir_all(&out).unwrap();
    let victim = outside.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    // A symlinked sub-folder.
    symlink(&outside, out.join("link")).unwrap();
    let plot = |name: &str| {
        format!("plot(#{{ file: \"{name}\", series: [#{{ x: [0, 1], y: [0, 1] }}] }})")
    };
    let (rc, err) = eval_in(&dir, &["--out", out.to_str().unwrap()], &plot("link/x.svg"));
    assert_eq!(rc, Some(1), "{err}");
    assert!(err.contains("symbolic link"), "{err}");
    let (rc, _) = eval_in(&dir, &["--out", out.to_str().unwrap()], &plot("link/new/x.svg"));
    assert_eq!(rc, Some(1));
    assert_eq!(files(&outside), ["victim.txt"]);

    // Links pre-placed at the temporary names the writer used to use (`.NAME.PID.N.tmp`) for
    // the next process ids.
    let next_pid = std::process::id();
    for pid in next_pid..next_pid + 300 {
        for n in 0..2 {
            symlink(&victim, out.join(format!(".ok.svg.{pid}.{n}.tmp"))).unwrap();
        }
    }
    let (rc, err) = eval_in(&dir, &["--out", out.to_str().unwrap()], &plot("ok.svg"));
    assert_eq!(rc, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    let ok = out.join("ok.svg");
    assert!(ok.symlink_metadata().unwrap().is_file(), "ok.svg is a plain file");
    assert!(std::fs::read_to_string(ok).unwrap().starts_with("<svg"));
    // A link at the target name is replaced, not followed.
    symlink(&victim, out.join("t.svg")).unwrap();
    let (rc, err) = eval_in(&dir, &["--out", out.to_str().unwrap()], &plot("t.svg"));
    assert_eq!(rc, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert!(!out.join("t.svg").symlink_metadata().unwrap().file_type().is_symlink());
}

// ---------------------------------------------------------------------------------------------
// 2. Imports and script files

#[test]
fn import_cycles_are_reported_with_the_cycle() {
    let dir = scratch("cycles");
    write(&dir, "me.rhai", "import \"me\" as me;\n1\n");
    write(&dir, "a.rhai", "import \"b\" as b;\n");
    write(&dir, "b.rhai", "import \"a\" as a;\n");
    write(&dir, "c.rhai", "import \"d\" as d;\nd::f()\n");
    write(&dir, "d.rhai", "import \"units\" as u;\nfn f() { 1 }\n");
    for (file, cycle) in [("me", "me.rhai -> me.rhai"), ("a", "a.rhai -> b.rhai -> a.rhai")] {
        let out = relmo_in(&dir, &["run", &format!("{file}.rhai")]);
        assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
        assert!(stderr(&out).contains(&format!("import cycle {cycle}")), "{}", stderr(&out));
    }
    // A chain that is not a cycle loads.
    assert!(relmo_in(&dir, &["run", "c.rhai"]).status.success());
    // In the REPL the session survives.
    let (out, err) =
        repl_in(&dir, b":load me.rhai\n1 + 1\nimport \"a\" as a;\n2 + 2\n:load c.rhai\n");
    assert_eq!(out.lines().collect::<Vec<_>>(), ["2", "4", "1"], "{err}");
    assert!(err.contains("import cycle me.rhai -> me.rhai"), "{err}");
    assert!(err.contains("import cycle a.rhai -> b.rhai -> a.rhai"), "{err}");
}

#[cfg(unix)]
#[test]
fn imports_through_links_out_of_the_script_folder_are_refused() {
    use std::os::unix::fs::symlink;
    let dir = scratch("import-links");
    let outside = dir.join("outside");
    write(&outside, "evil.rhai", "fn secret() { \"read from outside\" }\n");
    let s = dir.join("s");
    std::fs::create_dir_all(&s).unwrap();
    symlink(outside.join("evil.rhai"), s.join("evil.rhai")).unwrap();
    symlink(&outside, s.join("dir")).unwrap();
    write(&s, "inside.rhai", "fn secret() { \"inside\" }\n");
    symlink(s.join("inside.rhai"), s.join("alias.rhai")).unwrap();
    for name in ["evil", "dir/evil"] {
        let f = write(&s, "main.rhai", &format!("import \"{name}\" as e;\nprint(e::secret());\n"));
        let out = relmo_in(&dir, &["run", f.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1), "{name}");
        assert!(stderr(&out).contains("outside the script's folder"), "{}", stderr(&out));
        assert!(!stdout(&out).contains("outside"));
        let (out, err) = repl_in(&s, format!("import \"{name}\" as e; e::secret()\n").as_bytes());
        assert!(out.is_empty() && err.contains("outside the script's folder"), "{err}");
    }
    // A link that stays inside the folder is fine.
    let f = write(&s, "main.rhai", "import \"alias\" as e;\nprint(e::secret());\n");
    let out = relmo_in(&dir, &["run", f.to_str().unwrap()]);
    assert!(stdout(&out).contains("inside"), "{}", stderr(&out));
}

#[test]
fn script_files_are_bounded_and_may_start_with_a_bom() {
    let dir = scratch("files");
    if Path::new("/dev/zero").exists() {
        let start = Instant::now();
        let out = relmo_in(&dir, &["run", "/dev/zero"]);
        assert_eq!(out.status.code(), Some(2));
        assert!(stderr(&out).contains("larger than the limit of 16777216 bytes"));
        assert!(start.elapsed() < Duration::from_secs(10));
    }
    let bom = write(&dir, "bom.rhai", "\u{feff}print(\"bom ok\");\n");
    let out = relmo_in(&dir, &["run", bom.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out).trim(), "bom ok");
    write(&dir, "m.rhai", "\u{feff}fn f() { 7 }\n");
    let (rc, err) = eval_in(&dir, &[], "import \"m\" as m; if m::f() != 7 { throw \"no\" }");
    assert_eq!(rc, Some(0), "{err}");
}

// ---------------------------------------------------------------------------------------------
// 4. Errors that tell the truth

#[test]
fn positions_past_line_and_column_65535_are_found_in_the_source() {
    let dir = scratch("positions");
    let cases = [
        (
            "lines.rhai",
            "let a = 1;\n".repeat(70_000) + "let z = nope;\n",
            "lines.rhai:70001:9: Variable not found: nope",
        ),
        (
            "syntax.rhai",
            "let a = 1;\n".repeat(70_000) + "let z = 1 +* 2;\n",
            "syntax.rhai:70001:12: Unexpected '*'",
        ),
        // Two candidates: the place cannot be told, and the message says so.
        (
            "twice.rhai",
            "let a = 1;\n".repeat(70_000) + "let z = nope;\nlet y = nope;\n",
            "twice.rhai: beyond line 65535: Variable not found: nope",
        ),
        (
            "wide.rhai",
            format!("let a = [{} nope];\n", "1,".repeat(2_500_000)),
            "wide.rhai:1:5000011: Variable not found: nope",
        ),
    ];
    for (name, text, want) in cases {
        let f = write(&dir, name, &text);
        let out = relmo_in(&dir, &["run", f.file_name().unwrap().to_str().unwrap()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{name}");
        assert!(err.contains(want), "{name}: {}", &err[..err.len().min(500)]);
        // The quoted line is cut to a readable width.
        assert!(err.len() < 600, "{name}: {} bytes of stderr", err.len());
    }
    let err = stderr(&relmo_in(&dir, &["run", "wide.rhai"]));
    let quoted: Vec<&str> = err.lines().skip(1).collect();
    assert!(quoted[0].contains("...") && quoted[0].ends_with("1, nope];"), "{err}");
    let caret = quoted[1].find('^').unwrap();
    assert_eq!(&quoted[0][caret..caret + 4], "nope", "{err}");
}

#[test]
fn the_repl_reports_and_skips_lines_that_are_not_utf8() {
    let dir = scratch("utf8");
    let (out, err) = repl_in(&dir, b"\xff\n1+1\n");
    assert_eq!(out.trim(), "2");
    assert!(err.contains("input line 1 is not valid UTF-8"), "{err}");
    let (out, err) = repl_in(&dir, b"let keep = 1;\n1+1\n\xc3\x28\n2+2\nkeep\n");
    assert_eq!(out.lines().collect::<Vec<_>>(), ["2", "4", "1"]);
    assert!(err.contains("input line 3 is not valid UTF-8 (byte 0xc3 at offset 0)"), "{err}");
}

/// A terminal session (through `script`, which gives the REPL a pseudo-terminal): bytes
/// that are not UTF-8 are reported and the session keeps its variables.
#[cfg(unix)]
#[test]
fn a_terminal_session_survives_input_that_is_not_utf8() {
    let dir = scratch("tty");
    let found = Command::new("script").arg("--version").output();
    if !found.is_ok_and(|o| o.status.success()) {
        eprintln!("`script` (util-linux) not found: terminal test skipped");
        return;
    }
    let mut child = Command::new("script")
        .args(["-qec", env!("CARGO_BIN_EXE_relmo"), "/dev/null"])
        .env("XDG_DATA_HOME", &*dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    for keys in [&b"let keep = 41;\r"[..], b"\xc3\x28\r", b"keep + 1\r", b":quit\r"] {
        std::thread::sleep(Duration::from_millis(400));
        stdin.write_all(keys).unwrap();
        stdin.flush().unwrap();
    }
    std::thread::sleep(Duration::from_millis(400));
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    let screen = stdout(&out);
    assert!(screen.contains("error: the input was not valid UTF-8; it was dropped"), "{screen}");
    assert!(screen.contains("\n42\r"), "{screen}");
}

#[test]
fn errors_in_callbacks_are_raised() {
    let dir = scratch("callbacks");
    let code = "let a = [3, 1, 2]; a.sort(|x, y| { throw \"boom\"; }); print(\"still running\");";
    refused(&dir, code, &["boom", "in a closure"]);
    assert!(!stdout(&relmo_in(&dir, &["eval", code])).contains("still running"));
    refused(&dir, &format!("{KEPLER} let a = [1, 2]; a.sort(|x, y| ch.nope(x))"), &["nope"]);
    let (rc, _) = eval_in(
        &dir,
        &[],
        "let a = [3, 1, 2]; a.sort(|x, y| x - y); if a != [1, 2, 3] { throw \"order\" }",
    );
    assert_eq!(rc, Some(0));
}

#[test]
fn doc_says_when_nothing_matches_and_lists_the_limits() {
    let dir = scratch("doc");
    let out = relmo_in(&dir, &["doc", "zzzznotthere"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("no function matches"));
    let doc = stdout(&relmo_in(&dir, &["doc", "limits"]));
    assert!(doc.contains("Vec/Mat components: 10000000"), "{doc}");
    assert!(doc.contains("two_burn_scan pairs: 1000000"), "{doc}");
}

// ---------------------------------------------------------------------------------------------
// 4. Plots

#[test]
fn plots_refuse_overflowing_spans_and_stay_well_formed() {
    let dir = scratch("plot-input");
    for spec in [
        "series: [#{ x: [9e307, -9e307], y: [0, 1] }]",
        "series: [#{ x: [0, 1], y: [1e308, -1e308] }]",
        "series: [#{ x: [0, 1], y: [0, 1] }], x_range: [-1e308, 1e308]",
        "kind: \"3d\", series: [#{ x: [1e308, -1e308], y: [0, 1], z: [0, 1] }]",
        "series: [#{ x: [1e308, -1e308], y: [1e308, -1e308] }]",
        // Equal aspect stretches y by the figure's 200:1 height to width.
        "series: [#{ x: [0, 1e307], y: [0, 1] }], equal: true, size: [100, 20000]",
    ] {
        let start = Instant::now();
        refused(
            &dir,
            &format!("plot(#{{ file: \"big.svg\", {spec} }})"),
            &["wider than the largest double"],
        );
        assert!(start.elapsed() < Duration::from_secs(10), "{spec}");
    }
    // Control characters in texts: the SVG is still XML.
    let (rc, err) = eval_in(
        &dir,
        &[],
        "plot(#{ file: \"ctrl.svg\", title: \"a\\x01b\\x1fc\", x_label: \"x\\x02\", \
         series: [#{ x: [0, 1], y: [0, 1], label: \"a\\x0bb\" }] })",
    );
    assert_eq!(rc, Some(0), "{err}");
    let svg = std::fs::read_to_string(dir.join("out/ctrl.svg")).unwrap();
    let bad = svg.chars().filter(|c| c.is_control() && !matches!(c, '\t' | '\n' | '\r')).count();
    assert_eq!(bad, 0, "control characters left in the SVG");
    assert!(svg.contains("a\u{fffd}b\u{fffd}c"), "the title keeps its visible characters");
}

#[test]
fn an_output_folder_that_is_a_file_is_named_as_such() {
    let dir = scratch("out-is-a-file");
    std::fs::write(dir.join("regular.txt"), "kept").unwrap();
    write(&dir, "s.rhai", "plot(#{ file: \"ok.svg\", series: [#{ x: [0, 1], y: [0, 1] }] });\n");
    let out = relmo_in(&dir, &["run", "s.rhai", "--out", "regular.txt"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("--out is not a folder"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(dir.join("regular.txt")).unwrap(), "kept");
}
