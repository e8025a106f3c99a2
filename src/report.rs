//! The HTML report of one run (`relmo run FILE --report DIR`): one self-contained page with
//! the script's source, its check tables, every figure inlined as SVG, every printed line,
//! timings, and the relmo version and git revision. No external assets (no scripts, fonts or
//! style sheets from elsewhere), so it reads offline in any browser.
//!
//! The page is well-formed XHTML as well as HTML5 (every element closed, only the five XML
//! entities, no characters XML forbids), so an XML parser can check it and any browser shows
//! it. [`Transcript`] is what the script layer records while the run goes on.

use crate::script::checks::{fmt_num, CheckKind, CheckRow};
use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The relmo version (Cargo's).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The git revision relmo was built from (set by build.rs), "unknown" outside a git checkout.
pub fn revision() -> &'static str {
    option_env!("RELMO_GIT_REV").filter(|r| !r.is_empty()).unwrap_or("unknown")
}

/// At most this much printed text and figure data is kept for a report; past it the rest is
/// counted, not kept (a runaway print loop must not exhaust memory).
pub const MAX_TRANSCRIPT_BYTES: usize = 64 << 20;

/// One thing that happened during a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A line printed on standard output (`print`, a check's line).
    Print {
        /// Time since the run began.
        at: Duration,
        /// The text.
        text: String,
    },
    /// A warning printed on standard error.
    Warning {
        /// Time since the run began.
        at: Duration,
        /// The text.
        text: String,
    },
    /// A file written into the output folder.
    File {
        /// Time since the run began.
        at: Duration,
        /// The path written.
        path: String,
        /// Its SVG text, for a figure.
        svg: Option<String>,
    },
}

/// What a run printed and wrote, in order, with times.
#[derive(Debug, Clone)]
pub struct Transcript {
    start: Instant,
    /// The events kept.
    pub events: Vec<Event>,
    bytes: usize,
    /// Events not kept because the transcript was full.
    pub dropped: usize,
}

impl Default for Transcript {
    fn default() -> Self {
        Transcript { start: Instant::now(), events: Vec::new(), bytes: 0, dropped: 0 }
    }
}

impl Transcript {
    /// An empty transcript whose clock starts now.
    pub fn new() -> Self {
        Self::default()
    }

    fn push(&mut self, size: usize, make: impl FnOnce(Duration) -> Event) {
        if self.bytes + size > MAX_TRANSCRIPT_BYTES {
            self.dropped += 1;
            return;
        }
        self.bytes += size;
        let at = self.start.elapsed();
        self.events.push(make(at));
    }

    /// Record a printed line.
    pub fn print(&mut self, text: &str) {
        self.push(text.len(), |at| Event::Print { at, text: text.to_string() });
    }

    /// Record a warning.
    pub fn warning(&mut self, text: &str) {
        self.push(text.len(), |at| Event::Warning { at, text: text.to_string() });
    }

    /// Record a written file (with its SVG text for a figure).
    pub fn file(&mut self, path: &str, svg: Option<&str>) {
        let size = path.len() + svg.map_or(0, str::len);
        self.push(size, |at| Event::File {
            at,
            path: path.to_string(),
            svg: svg.map(str::to_string),
        });
    }
}

/// Everything a report shows about one run.
#[derive(Debug, Clone)]
pub struct RunReport<'a> {
    /// The script file.
    pub script: &'a Path,
    /// Its text.
    pub source: &'a str,
    /// The checks recorded.
    pub checks: &'a [CheckRow],
    /// What it printed and wrote.
    pub transcript: &'a Transcript,
    /// The error that ended the run, if any.
    pub error: Option<String>,
    /// When the run began.
    pub started: SystemTime,
    /// How long it took.
    pub elapsed: Duration,
}

/// `text` escaped for XHTML text and attribute values; characters that XML 1.0 forbids
/// (control characters other than tab, newline and carriage return) are shown as `\u{..}`.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if forbidden_in_xml(c) => {
                let _ = write!(out, "\\u{{{:x}}}", c as u32);
            }
            c => out.push(c),
        }
    }
    out
}

fn forbidden_in_xml(c: char) -> bool {
    let u = c as u32;
    (u < 0x20 && !matches!(c, '\t' | '\n' | '\r'))
        || (0x7f..=0x9f).contains(&u)
        || u == 0xfffe
        || u == 0xffff
}

/// An SVG document as an element to inline: without an XML declaration or doctype, and with
/// characters XML forbids dropped. `None` when it is not an `<svg>` element.
fn inline_svg(svg: &str) -> Option<String> {
    let mut rest = svg.trim_start_matches('\u{feff}').trim_start();
    while rest.starts_with("<?") || rest.starts_with("<!") {
        let end = rest.find('>')?;
        rest = rest[end + 1..].trim_start();
    }
    if !rest.starts_with("<svg") {
        return None;
    }
    Some(rest.chars().filter(|c| !forbidden_in_xml(*c)).collect())
}

/// A UTC time as `YYYY-MM-DD HH:MM:SS UTC`.
fn utc(time: SystemTime) -> String {
    let secs = time.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Days since 1970-01-01 to a civil date (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

fn seconds(d: Duration) -> String {
    format!("{:.3} s", d.as_secs_f64())
}

const STYLE: &str = "
body { font-family: sans-serif; margin: 1.5em auto; max-width: 70em; padding: 0 1em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 0.15em 0.5em; text-align: left; vertical-align: top; }
td.num { text-align: right; font-family: monospace; }
tr.pass td.verdict { background: #d8f0d8; color: #135f13; font-weight: bold; }
tr.fail td { background: #fbe0e0; } tr.fail td.verdict { color: #a00000; font-weight: bold; }
p.tally.fail, .status.fail { color: #a00000; font-weight: bold; }
.status.pass { color: #135f13; font-weight: bold; }
pre, code { font-family: monospace; }
pre.error { background: #fbe0e0; padding: 0.5em; white-space: pre-wrap; }
table.source, table.output { border: none; font-family: monospace; font-size: 0.9em; }
table.source td, table.output td { border: none; padding: 0 0.5em; white-space: pre-wrap; }
td.ln, td.at { color: #888; text-align: right; user-select: none; }
tr.warning td.text { color: #8a5300; }
figure { margin: 1em 0; } figure svg { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; }
";

/// The report page.
pub fn html(run: &RunReport) -> String {
    let name = run.script.display().to_string();
    let failed = run.checks.iter().filter(|c| !c.ok()).count();
    let (status, class) = match (&run.error, failed) {
        (Some(_), _) => ("error".to_string(), "fail"),
        (None, 0) => ("ok".to_string(), "pass"),
        (None, n) => (format!("{n} check(s) failed"), "fail"),
    };
    let mut o = String::new();
    o.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n");
    let _ = writeln!(
        o,
        "<head>\n<meta charset=\"utf-8\"/>\n<title>relmo report: {}</title>\n<style>{STYLE}</style>\n</head>",
        escape(&name)
    );
    let _ = writeln!(o, "<body>\n<h1>relmo report: <code>{}</code></h1>", escape(&name));
    let _ = writeln!(o, "<table class=\"meta\" id=\"meta\">");
    let meta = [
        ("status", format!("<span class=\"status {class}\">{}</span>", escape(&status))),
        ("started", escape(&utc(run.started))),
        ("wall time", escape(&seconds(run.elapsed))),
        ("relmo version", escape(VERSION)),
        ("git revision", format!("<code>{}</code>", escape(revision()))),
    ];
    for (k, v) in meta {
        let _ = writeln!(o, "<tr><th>{k}</th><td>{v}</td></tr>");
    }
    o.push_str("</table>\n");
    if let Some(e) = &run.error {
        let _ =
            writeln!(o, "<h2>Error</h2>\n<pre class=\"error\" id=\"error\">{}</pre>", escape(e));
    }
    checks_section(&mut o, run.checks);
    figures_section(&mut o, run.transcript);
    output_section(&mut o, run.transcript);
    source_section(&mut o, run.source);
    o.push_str("</body>\n</html>\n");
    o
}

fn checks_section(o: &mut String, checks: &[CheckRow]) {
    let kinds = [
        (
            CheckKind::Paper,
            "paper-checks",
            "Paper checks",
            "paper",
            "a number printed in the paper",
        ),
        (
            CheckKind::Invariant,
            "self-consistency-checks",
            "Self-consistency checks",
            "expected",
            "identities and relmo against itself; not paper values",
        ),
    ];
    for (kind, id, title, expected, what) in kinds {
        let rows: Vec<&CheckRow> = checks.iter().filter(|c| c.kind == kind).collect();
        let _ = writeln!(o, "<h2>{title}</h2>");
        if rows.is_empty() {
            let _ = writeln!(o, "<p class=\"none\" id=\"{id}-none\">none recorded</p>");
            continue;
        }
        let _ = writeln!(o, "<p>Expected: {what}.</p>\n<table class=\"checks\" id=\"{id}\">");
        let _ = writeln!(
            o,
            "<tr><th>label</th><th>{expected}</th><th>relmo</th><th>|diff|</th><th>tol</th><th>result</th></tr>"
        );
        for r in &rows {
            let (class, verdict) = if r.ok() { ("pass", "ok") } else { ("fail", "FAILED") };
            let _ = writeln!(
                o,
                "<tr class=\"{class}\"><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{:.3e}</td><td class=\"num\">{}</td><td class=\"verdict\">{verdict}</td></tr>",
                escape(&r.label),
                escape(&fmt_num(r.paper)),
                escape(&fmt_num(r.relmo)),
                r.diff(),
                escape(&fmt_num(r.tol)),
            );
        }
        o.push_str("</table>\n");
        let failed = rows.iter().filter(|r| !r.ok()).count();
        let class = if failed > 0 { "tally fail" } else { "tally" };
        let _ = writeln!(
            o,
            "<p class=\"{class}\">{} of {} within tolerance{}</p>",
            rows.len() - failed,
            rows.len(),
            if failed > 0 { format!(", {failed} FAILED") } else { String::new() }
        );
    }
}

fn figures_section(o: &mut String, t: &Transcript) {
    let files: Vec<(&Duration, &String, &Option<String>)> = t
        .events
        .iter()
        .filter_map(|e| match e {
            Event::File { at, path, svg } => Some((at, path, svg)),
            _ => None,
        })
        .collect();
    o.push_str("<h2>Figures</h2>\n");
    let figures: Vec<_> = files.iter().filter(|f| f.2.is_some()).collect();
    if figures.is_empty() {
        o.push_str("<p class=\"none\">no figure written</p>\n");
    }
    for (k, (at, path, svg)) in figures.iter().enumerate() {
        let body = svg.as_deref().and_then(inline_svg);
        let _ = writeln!(o, "<figure id=\"figure-{}\">", k + 1);
        match body {
            Some(svg) => o.push_str(&svg),
            None => o.push_str("<p class=\"none\">(not an SVG document: not inlined)</p>"),
        }
        let _ = writeln!(
            o,
            "\n<figcaption>Figure {}: <code>{}</code> (written at {})</figcaption>\n</figure>",
            k + 1,
            escape(path),
            escape(&seconds(**at))
        );
    }
    let others: Vec<_> = files.iter().filter(|f| f.2.is_none()).collect();
    if !others.is_empty() {
        o.push_str("<h2>Other files written</h2>\n<ul>\n");
        for (at, path, _) in others {
            let _ = writeln!(o, "<li><code>{}</code> (at {})</li>", escape(path), seconds(**at));
        }
        o.push_str("</ul>\n");
    }
}

fn output_section(o: &mut String, t: &Transcript) {
    o.push_str("<h2>Printed output</h2>\n");
    let lines: Vec<(&Duration, &String, bool)> = t
        .events
        .iter()
        .filter_map(|e| match e {
            Event::Print { at, text } => Some((at, text, false)),
            Event::Warning { at, text } => Some((at, text, true)),
            Event::File { .. } => None,
        })
        .collect();
    if lines.is_empty() {
        o.push_str("<p class=\"none\">nothing printed</p>\n");
    } else {
        o.push_str("<table class=\"output\" id=\"output\">\n");
        for (at, text, warning) in lines {
            let class = if warning { " class=\"warning\"" } else { "" };
            let _ = writeln!(
                o,
                "<tr{class}><td class=\"at\">{}</td><td class=\"text\">{}</td></tr>",
                escape(&format!("{:.3}", at.as_secs_f64())),
                escape(text)
            );
        }
        o.push_str("</table>\n<p>Times are seconds from the start of the run.</p>\n");
    }
    if t.dropped > 0 {
        let _ = writeln!(
            o,
            "<p class=\"tally fail\">{} more lines or files were not kept: the report holds at \
             most {} MB of output</p>",
            t.dropped,
            MAX_TRANSCRIPT_BYTES >> 20
        );
    }
}

fn source_section(o: &mut String, source: &str) {
    o.push_str("<h2>Script</h2>\n<table class=\"source\" id=\"source\">\n");
    for (k, line) in source.lines().enumerate() {
        let _ = writeln!(
            o,
            "<tr><td class=\"ln\">{}</td><td class=\"code\">{}</td></tr>",
            k + 1,
            escape(line)
        );
    }
    o.push_str("</table>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_quotes_and_forbidden_characters() {
        assert_eq!(escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
        assert_eq!(escape("x\u{1}y\tz"), "x\\u{1}y\tz");
    }

    #[test]
    fn svg_prolog_is_dropped_and_non_svg_is_refused() {
        let s = inline_svg("<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg a=\"1\"></svg>");
        assert_eq!(s.as_deref(), Some("<svg a=\"1\"></svg>"));
        assert_eq!(inline_svg("<html></html>"), None);
    }

    #[test]
    fn utc_dates_follow_the_calendar() {
        let t = |s: u64| utc(UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(t(0), "1970-01-01 00:00:00 UTC");
        // 2000-03-01 (after a century leap day) and 2024-02-29 12:34:56.
        assert_eq!(t(951_868_800), "2000-03-01 00:00:00 UTC");
        assert_eq!(t(1_709_210_096), "2024-02-29 12:34:56 UTC");
    }
}
