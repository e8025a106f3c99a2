//! The documentation a user can search: the registered functions' doc comments and the topics
//! (`frames`, `units`) that no single function owns. `relmo doc WORD` and the REPL's
//! `:help WORD` both read from here, so the two always agree.

use super::engine::FunctionDoc;
use rhai::Engine;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A documentation topic: a name and its text (built from the functions, so that its lists of
/// functions follow the registrations).
pub struct Topic {
    /// The name (`relmo doc frames`).
    pub name: &'static str,
    /// One line: what the topic covers.
    pub summary: &'static str,
    text: fn(&[FunctionDoc]) -> String,
}

impl Topic {
    /// The full text.
    pub fn text(&self, functions: &[FunctionDoc]) -> String {
        (self.text)(functions)
    }
}

/// Every topic.
pub const TOPICS: &[Topic] = &[
    Topic {
        name: "frames",
        summary: "every reference frame: Kepler LVLH, the CR3BP rotating frame, the E&B LVLH",
        text: frames,
    },
    Topic {
        name: "units",
        summary: "every unit, its conversions and the functions that use it",
        text: units,
    },
];

/// The topic named `word` (case-insensitive).
pub fn topic(word: &str) -> Option<&'static Topic> {
    TOPICS.iter().find(|t| t.name.eq_ignore_ascii_case(word.trim()))
}

const FRAMES: &str = "\
Frames used by relmo (the conventions of src/astro/frames).

1. LVLH frame of a Keplerian or J2 chief (`kepler(...)`; B&S Eq. 12-13)
   Origin: the chief. Axes, from the chief's inertial position r and velocity v, h = r x v:
     x = e_r = r / |r|                 radial, away from the central body
     z = e_n = h / |h|                 orbit normal (along the angular momentum)
     y = e_t = e_n x e_r               along-track (completes the right-handed triad; it is
                                       the velocity direction only on a circular orbit)
   Relative state (rho, rho') of a deputy with inertial state (r_d, v_d), C the rotation with
   rows e_r, e_t, e_n:
     rho  = C (r_d - r)                                   km
     rho' = C (v_d - v) - omega x rho                     km/s
   rho' is the velocity seen in the rotating LVLH frame, not the inertial velocity difference.
   omega = (r a_n / h) e_r + (h / r^2) e_n in LVLH components (a_n: normal part of the chief's
   acceleration; omega_r = 0 for a central force, nonzero with J2). The frame is undefined for
   rectilinear motion (h = 0): refused.
   Chief states (`Kepler.state0`, `state_at`) are inertial, centred on the central body, in the
   frame that the elements i, raan, argp refer to (for J2: the body's equator), km and km/s.
   Times are seconds from the chief's epoch.

2. CR3BP rotating (synodic) frame (`cr3bp(...)`, orbits, families, Floquet modes)
   Origin: the barycentre of P1 and P2. x from P1 toward P2, z along the primaries' orbital
   angular momentum (the frame turns at 1 rad/TU about z), y = z x x.
   P1 (mass 1 - mu) at (-mu, 0, 0), P2 (mass mu) at (1 - mu, 0, 0).
   States (x, y, z, xdot, ydot, zdot) are nondimensional: positions in LU (the P1-P2
   distance), velocities in LU/TU seen in the rotating frame, time in TU (1/n: the primaries'
   period is 2 pi TU). `system.to_km(x)` / `system.from_km(x)` convert a state.
   Floquet modes of an `Orbit` (`orbit.modes()`, `Modes.frame` = \"rotating\") are deviations of
   this rotating-frame state.

3. LVLH frame of a CR3BP target about P2 (Elliott & Bosanac, E&B Eq. 7-13)
   Origin: the target. Axes from the target's position relative to P2 (not the barycentre),
   r_2t = r_t - r_P2, and its inertial velocity relative to P2, r_2t-dot = r_2t' + z x r_2t:
     x = o_r     = r_2t / |r_2t|
     z = o_h     = h_2t / |h_2t|,  h_2t = r_2t x r_2t-dot
     y = o_theta = o_h x o_r
   Relative state q = (rho, rho') of a chaser with rotating-frame state (r_c, v_c), C the
   rotation from rotating to LVLH components (rows o_r, o_theta, o_h):
     rho  = C (r_c - r_t)                                 LU
     rho' = C (rho-dot - omega_O/N x rho),  rho-dot = (v_c - v_t) + z x rho    LU/TU
   rho' is the rate seen in the LVLH frame O. omega_O/N = h_2t / r_2t^2 + r_2t (a . o_h) / |h_2t|
   (E&B Eq. 10 as corrected: the print has h-dot in the first term). The frame is undefined at
   P2 or for rectilinear motion relative to P2: refused.
   Used by the geometric relative elements (`geometric(orbit)`, `Geometric`, E&B) and their
   shooting (`g.shoot`).";

const UNITS: &str = "\
Units in relmo. Inside, everything is km, s, km/s and rad (Keplerian chiefs) or the CR3BP's
nondimensional LU, TU, LU/TU; conversions happen only at a script's edges, explicitly.

  km      length: Kepler elements (a), LVLH positions rho, chief positions, modal constants of
          Keplerian modes, CR3BP radii r1/r2 and the LU itself
  s       time: every time of a Keplerian chief (from its epoch), periods; `days(x)` and
          `hours(x)` give seconds, `to_days(s)` gives days
  km/s    speed: LVLH velocities rho', burns dv of Keplerian plans; `mps(x)` turns m/s into
          km/s, `to_mps(v)` km/s into m/s
  m/s     only at the edges: `mps`, `to_mps`, and tables that say m/s in their header
  rad     angles: i, raan, argp, f of Kepler elements, phases; `deg(x)` gives radians,
          `rad2deg(x)` degrees
  rad/s   angular rates (mean motion n, LVLH omega)
  d       days (86400 s) where a function says so (family plots, `period_days` fields)
  LU      CR3BP length unit: the P1-P2 distance in km (`system.lu`)
  TU      CR3BP time unit: 1/n in s (`system.tu`; the primaries' period is 2 pi TU)
  LU/TU   CR3BP speed unit (`system.vu` in km/s); `system.to_km(x)`, `system.from_km(x)`
          convert a whole state";

/// The unit tokens listed with the functions whose signature or doc names them.
const UNIT_TOKENS: &[&str] =
    &["km", "km/s", "m/s", "rad", "rad/s", "deg", "days", "LU", "TU", "LU/TU"];

/// The words of `text` as unit tokens: runs of letters, digits, `/`, `^`, `_`.
fn tokens(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '/' || c == '^' || c == '_'))
        .map(|t| t.trim_matches('/'))
        .filter(|t| !t.is_empty())
}

/// The names of the functions whose doc or signature satisfies `keep`, wrapped at 96 columns.
fn names_where(functions: &[FunctionDoc], keep: impl Fn(&FunctionDoc) -> bool) -> String {
    // `to_string` and `to_debug` describe a whole value; they say nothing about its use.
    let mut names: Vec<&str> = functions
        .iter()
        .filter(|f| !matches!(f.name.as_str(), "to_string" | "to_debug") && keep(f))
        .map(|f| f.name.as_str())
        .collect();
    names.dedup();
    let mut out = String::new();
    let mut width = 0;
    for n in names {
        if width > 0 && width + n.len() + 2 > 88 {
            out.push_str("\n           ");
            width = 0;
        } else if width > 0 {
            out.push_str(", ");
            width += 2;
        }
        out.push_str(n);
        width += n.len();
    }
    out
}

fn frames(functions: &[FunctionDoc]) -> String {
    let mut out = FRAMES.to_string();
    for (word, what) in [("LVLH", "LVLH"), ("rotating", "the rotating frame")] {
        let list = names_where(functions, |f| {
            f.doc.contains(word) || f.signature.contains(word) || f.name.contains(word)
        });
        let _ = write!(out, "\n\nFunctions whose doc names {what}:\n           {list}");
    }
    out
}

fn units(functions: &[FunctionDoc]) -> String {
    let mut out = UNITS.to_string();
    out.push_str("\n\nFunctions whose signature or doc names each unit:");
    for unit in UNIT_TOKENS {
        let list = names_where(functions, |f| {
            tokens(&f.doc).chain(tokens(&f.signature)).any(|t| t == *unit)
        });
        if !list.is_empty() {
            let _ = write!(out, "\n  {unit:<8} {list}");
        }
    }
    out
}

/// One function's entry: its signature, then its doc indented.
pub fn entry(out: &mut String, f: &FunctionDoc) {
    out.push_str(&f.signature);
    out.push('\n');
    for line in f.doc.lines() {
        out.push_str("    ");
        out.push_str(line);
        out.push('\n');
    }
}

/// Every function with its doc, then the list of topics (`relmo doc` without a word).
pub fn everything(functions: &[FunctionDoc]) -> String {
    let mut out = String::new();
    for f in functions {
        entry(&mut out, f);
    }
    out.push_str("\nTopics (relmo doc TOPIC):\n");
    for t in TOPICS {
        let _ = writeln!(out, "  {:<8} {}", t.name, t.summary);
    }
    out
}

/// What a search found.
#[derive(Debug, Clone, PartialEq)]
pub enum Found {
    /// The text to print.
    Text(String),
    /// Nothing matched; the nearest names.
    Nothing {
        /// Up to five names nearest to the word (edit distance).
        nearest: Vec<String>,
    },
}

/// Search for `word`: a topic by its name prints the topic; otherwise the functions whose name
/// contains `word` (with their docs), then those whose signature or doc text mentions it
/// (signatures only), then the topics that mention it. Case-insensitive.
pub fn search(functions: &[FunctionDoc], word: &str) -> Found {
    if let Some(t) = topic(word) {
        return Found::Text(t.text(functions));
    }
    let needle = word.trim().to_lowercase();
    if needle.is_empty() {
        return Found::Text(everything(functions));
    }
    let mut out = String::new();
    let by_name: Vec<&FunctionDoc> =
        functions.iter().filter(|f| f.name.to_lowercase().contains(&needle)).collect();
    for f in &by_name {
        entry(&mut out, f);
    }
    let in_text: Vec<&FunctionDoc> = functions
        .iter()
        .filter(|f| !f.name.to_lowercase().contains(&needle))
        .filter(|f| {
            f.doc.to_lowercase().contains(&needle) || f.signature.to_lowercase().contains(&needle)
        })
        .collect();
    if !in_text.is_empty() {
        if !out.is_empty() {
            out.push('\n');
        }
        let _ = writeln!(out, "Mentioned in the docs of (relmo doc NAME for the full text):");
        for f in &in_text {
            let line = f.doc.lines().find(|l| l.to_lowercase().contains(&needle));
            match line {
                Some(l) => {
                    let _ = writeln!(out, "  {}\n      ... {}", f.signature, l.trim());
                }
                None => {
                    let _ = writeln!(out, "  {}", f.signature);
                }
            }
        }
    }
    let topics: Vec<&Topic> = TOPICS
        .iter()
        .filter(|t| {
            t.summary.to_lowercase().contains(&needle) || {
                let text = t.text(functions);
                text.to_lowercase().contains(&needle)
            }
        })
        .collect();
    if !topics.is_empty() {
        if !out.is_empty() {
            out.push('\n');
        }
        for t in topics {
            let _ = writeln!(out, "Topic `{}` mentions it: relmo doc {}", t.name, t.name);
        }
    }
    if out.is_empty() {
        Found::Nothing { nearest: nearest(functions, word) }
    } else {
        Found::Text(out)
    }
}

/// The (up to five) function and topic names nearest to `word` by edit distance
/// (case-insensitive), nearest first.
pub fn nearest(functions: &[FunctionDoc], word: &str) -> Vec<String> {
    let word = word.trim().to_lowercase();
    let mut names: Vec<&str> = functions.iter().map(|f| f.name.as_str()).collect();
    names.extend(TOPICS.iter().map(|t| t.name));
    names.sort_unstable();
    names.dedup();
    let mut scored: Vec<(usize, &str)> =
        names.into_iter().map(|n| (strsim::levenshtein(&word, &n.to_lowercase()), n)).collect();
    scored.sort();
    let best = scored.first().map_or(0, |s| s.0);
    // The nearest few, and none much further than the nearest.
    scored
        .into_iter()
        .take_while(|(d, _)| *d <= best + 2)
        .take(5)
        .map(|(_, n)| n.to_string())
        .collect()
}

/// The message of a search that found nothing.
pub fn nothing_message(word: &str, nearest: &[String]) -> String {
    let mut msg =
        format!("no function matches `{word}` (names, doc text and topics were searched)");
    if !nearest.is_empty() {
        let _ = write!(msg, "; nearest names: {}", nearest.join(", "));
    }
    msg
}

/// The members (property getters and methods) of every script type, by the type name scripts
/// see (`Kepler`, `Orbit`, `map`): the names a completion after `x.` offers. A function is a
/// method of the type of its first parameter, as rhai calls it (`x.f(a)` is `f(x, a)`).
pub fn members(engine: &Engine) -> BTreeMap<String, Vec<String>> {
    let json = engine.gen_fn_metadata_to_json(true).unwrap_or_default();
    let value: serde_json::Value = serde_json::from_str(&json).unwrap_or_default();
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for f in value["functions"].as_array().into_iter().flatten() {
        let Some(raw) = f["name"].as_str() else { continue };
        let Some(first) = f["params"][0]["type"].as_str() else { continue };
        let name = raw.strip_prefix("get$").unwrap_or(raw);
        if raw.starts_with("set$")
            || name.starts_with("__")
            || !name.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
            || !name.chars().all(|c| c.is_alphanumeric() || c == '_')
            || matches!(name, "to_debug")
        {
            continue;
        }
        let ty = engine.map_type_name(first.trim_start_matches("&mut ").trim());
        out.entry(ty.to_string()).or_default().push(name.to_string());
    }
    for names in out.values_mut() {
        names.sort();
        names.dedup();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(name: &str, signature: &str, doc: &str) -> FunctionDoc {
        FunctionDoc { name: name.into(), signature: signature.into(), doc: doc.into() }
    }

    #[test]
    fn search_finds_names_then_text_and_suggests_on_nothing() {
        let fns = vec![
            f("deg", "deg(x: float) -> float", "Degrees to radians."),
            f("modes", "modes(c: Kepler) -> Modes", "Fundamental modes in the LVLH frame."),
        ];
        let Found::Text(t) = search(&fns, "lvlh") else { panic!("lvlh is in a doc") };
        assert!(t.contains("modes(c: Kepler)") && t.contains("LVLH frame"), "{t}");
        assert!(t.contains("Topic `frames`"), "{t}");
        assert_eq!(search(&fns, "degg"), Found::Nothing { nearest: vec!["deg".into()] });
        assert!(search(&fns, "FRAMES") == Found::Text(frames(&fns)));
    }

    #[test]
    fn unit_tokens_are_whole_words() {
        let t: Vec<&str> = tokens("a in km, v in km/s (LU/TU).").collect();
        assert!(t.contains(&"km") && t.contains(&"km/s") && t.contains(&"LU/TU"), "{t:?}");
        assert!(!t.contains(&"s"));
    }
}
