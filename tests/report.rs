//! `relmo run FILE --report DIR`: the HTML page is well-formed XML (checked with an XML
//! parser, always), holds what the run did, and renders in a real headless browser (skipped
//! with a note when none is installed).

use crate::common::scratch;
use quick_xml::events::Event;
use quick_xml::Reader;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCRIPT: &str = r#"// A report test: markup in strings must be escaped <b>&amp;</b>.
print("x < y & \"z\" > 'w'");
print("control \u0001 character");
let n = sqrt(398600.4418 / 7000.0 ** 3);
check("Table 9 n (made up, passes)", n, 0.001078, 1e-6);
check("a failing check <tag>", 1.0, 2.0, 0.1);
invariant("1 + 1", 1.0 + 1.0, 2.0, 0.0);
plot(#{ file: "fig.svg", title: "a <title> & more", series: [#{ x: [0.0, 1.0, 2.0], y: [0.0, 1.0, 4.0], label: "y = x^2" }] });
print("done");
"#;

/// Run `script` with a report; the exit status and the report's path.
fn run_with_report(dir: &Path, script: &str) -> (Output, PathBuf) {
    let file = dir.join("report_case.rhai");
    std::fs::write(&file, script).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_relmo"))
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--report")
        .arg(dir.join("rep"))
        .output()
        .unwrap();
    (out, dir.join("rep").join("report_case.html"))
}

/// The element tree of an XML text, flattened: every element with its attributes and the text
/// directly inside it. Panics (the test fails) where the text is not well-formed.
#[derive(Debug)]
struct Element {
    name: String,
    attrs: HashMap<String, String>,
    text: String,
    /// Index of the parent element.
    parent: Option<usize>,
}

fn parse(xml: &str) -> Vec<Element> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().check_end_names = true;
    let mut out: Vec<Element> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let open = |out: &mut Vec<Element>, e: &quick_xml::events::BytesStart, stack: &[usize]| {
        let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
        let attrs = e
            .attributes()
            .map(|a| {
                let a = a.expect("well-formed attribute");
                let key = String::from_utf8(a.key.as_ref().to_vec()).unwrap();
                let value = String::from_utf8(a.value.to_vec()).unwrap();
                (key, value)
            })
            .collect();
        out.push(Element { name, attrs, text: String::new(), parent: stack.last().copied() });
        out.len() - 1
    };
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => {
                let k = open(&mut out, &e, &stack);
                stack.push(k);
            }
            Ok(Event::Empty(e)) => {
                open(&mut out, &e, &stack);
            }
            Ok(Event::End(_)) => {
                stack.pop().expect("an end tag closes an open element");
            }
            Ok(Event::Text(t)) => {
                let raw = String::from_utf8(t.to_vec()).unwrap();
                texts_push(&mut out, &stack, &raw);
            }
            Ok(Event::GeneralRef(r)) => {
                let raw = format!("&{};", String::from_utf8(r.to_vec()).unwrap());
                texts_push(&mut out, &stack, &raw);
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("not well-formed at byte {}: {e}", reader.error_position()),
        }
    }
    assert!(stack.is_empty(), "elements left open: {stack:?}");
    out
}

fn texts_push(out: &mut [Element], stack: &[usize], raw: &str) {
    if let Some(&k) = stack.last() {
        out[k].text.push_str(raw);
    }
}

fn by_id(els: &[Element], id: &str) -> usize {
    els.iter()
        .position(|e| e.attrs.get("id").map(String::as_str) == Some(id))
        .unwrap_or_else(|| panic!("no element with id {id}"))
}

fn inside(els: &[Element], mut k: usize, ancestor: usize) -> bool {
    while let Some(p) = els[k].parent {
        if p == ancestor {
            return true;
        }
        k = p;
    }
    false
}

#[test]
fn the_report_is_well_formed_and_holds_the_run() {
    let dir = scratch("report");
    let (out, page) = run_with_report(&dir, SCRIPT);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "one check fails: {stderr}");
    assert!(stderr.contains(&format!("report: {}", page.display())), "{stderr}");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\""));
    let els = parse(&html);

    // Check tables: rows with pass/fail classes, the failure marked.
    let paper = by_id(&els, "paper-checks");
    let rows: Vec<&Element> = els
        .iter()
        .enumerate()
        .filter(|(k, e)| e.name == "tr" && inside(&els, *k, paper))
        .map(|x| x.1)
        .collect();
    let classes: Vec<&str> =
        rows.iter().filter_map(|r| r.attrs.get("class").map(String::as_str)).collect();
    assert_eq!(classes, ["pass", "fail"], "header row has no class");
    let cells: Vec<&str> = els
        .iter()
        .enumerate()
        .filter(|(k, e)| e.name == "td" && inside(&els, *k, paper))
        .map(|(_, e)| e.text.as_str())
        .collect();
    assert!(cells.contains(&"a failing check &lt;tag&gt;"), "{cells:?}");
    assert!(cells.contains(&"FAILED") && cells.contains(&"ok"), "{cells:?}");
    let invariants = by_id(&els, "self-consistency-checks");
    assert!(els
        .iter()
        .enumerate()
        .any(|(k, e)| e.name == "td" && e.text == "1 + 1" && inside(&els, k, invariants)));

    // The figure, inlined: an <svg> inside a <figure>, its title escaped by the renderer.
    let figure = by_id(&els, "figure-1");
    let svg = els.iter().position(|e| e.name == "svg").expect("an inlined svg");
    assert!(inside(&els, svg, figure));
    assert!(html.contains("a &lt;title&gt; &amp; more"), "figure title escaped");
    assert!(
        !html.contains("<img") && !html.contains("src=") && !html.contains("href="),
        "no external assets"
    );

    // Every printed line, escaped, in order, with check lines among them.
    let output = by_id(&els, "output");
    let printed: Vec<&str> = els
        .iter()
        .enumerate()
        .filter(|(k, e)| {
            e.attrs.get("class").map(String::as_str) == Some("text") && inside(&els, *k, output)
        })
        .map(|(_, e)| e.text.as_str())
        .collect();
    assert_eq!(printed.len(), 6, "{printed:?}");
    assert_eq!(printed[0], "x &lt; y &amp; &quot;z&quot; &gt; &#39;w&#39;");
    assert_eq!(
        printed[1], "control \\u{1} character",
        "a control character XML forbids is shown, not written"
    );
    assert!(
        printed[2].starts_with("check Table 9 n (made up, passes): relmo 0.00107"),
        "{}",
        printed[2]
    );
    assert_eq!(printed[5], "done");

    // The source with line numbers, every line.
    let source = by_id(&els, "source");
    let numbers: Vec<&str> = els
        .iter()
        .enumerate()
        .filter(|(k, e)| {
            e.attrs.get("class").map(String::as_str) == Some("ln") && inside(&els, *k, source)
        })
        .map(|(_, e)| e.text.as_str())
        .collect();
    let lines = SCRIPT.lines().count();
    assert_eq!(numbers.len(), lines);
    assert_eq!(numbers.last().copied(), Some(lines.to_string().as_str()));
    assert!(html.contains(
        "// A report test: markup in strings must be escaped &lt;b&gt;&amp;amp;&lt;/b&gt;."
    ));

    // Version, revision, status and times.
    assert!(html.contains(&format!("<th>relmo version</th><td>{}</td>", env!("CARGO_PKG_VERSION"))));
    let rev = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let shown = rev.as_deref().unwrap_or("unknown");
    assert!(
        html.contains(&format!("<th>git revision</th><td><code>{shown}</code>")),
        "revision {shown}"
    );
    assert!(html.contains("<span class=\"status fail\">1 check(s) failed</span>"));
    let wall = html.split("<th>wall time</th><td>").nth(1).unwrap();
    let seconds: f64 = wall.split(" s<").next().unwrap().parse().unwrap();
    assert!(seconds > 0.0 && seconds < 60.0, "{seconds}");
}

#[test]
fn a_failed_run_still_writes_its_report_with_the_error() {
    let dir = scratch("report-error");
    let (out, page) = run_with_report(&dir, "print(\"before\");\nlet x = 1;\nx.no_such_member\n");
    assert_eq!(out.status.code(), Some(1));
    let html = std::fs::read_to_string(&page).unwrap();
    let els = parse(&html);
    let error = &els[by_id(&els, "error")];
    assert!(error.text.contains("report_case.rhai:3"), "{}", error.text);
    assert!(html.contains("<span class=\"status fail\">error</span>"));
    assert!(html.contains(">before</td>"));
    assert!(html.contains("id=\"paper-checks-none\""));
}

#[test]
fn a_report_folder_that_is_a_file_is_refused() {
    let dir = scratch("report-bad");
    std::fs::write(dir.join("rep"), "a file").unwrap();
    let (out, _) = run_with_report(&dir, "print(1);");
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("error: report:") && stderr.contains("not a folder"), "{stderr}");
}

/// A Chromium or Chrome on PATH.
fn browser() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome", "google-chrome-stable"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
        .find(|p| p.is_file())
}

#[test]
fn the_report_renders_in_a_headless_browser() {
    let Some(chrome) = browser() else {
        eprintln!("note: no chromium/chromium-browser/google-chrome on PATH; browser test skipped");
        return;
    };
    let dir = scratch("report-browser");
    let (_, page) = run_with_report(&dir, SCRIPT);
    let page = page.canonicalize().unwrap();
    // The flags keep a sandboxed, offline, root-run Chromium quiet and quick.
    let out = Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!("--user-data-dir={}", dir.join("profile").display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("the browser runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "browser failed: {}", String::from_utf8_lossy(&out.stderr));
    // The DOM the browser built: the tables, the failure row, the inlined figure.
    assert!(dom.contains("id=\"paper-checks\""), "{dom}");
    assert!(dom.contains("id=\"self-consistency-checks\""));
    assert!(dom.contains("<tr class=\"fail\">"));
    assert!(dom.contains("<svg"), "the figure is an inline svg element");
    assert!(dom.contains("a failing check &lt;tag&gt;"));
}
