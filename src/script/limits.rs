//! The one set of limits of a script run: how large anything a script asks for may be, checked
//! before allocating, so that no input can exhaust memory or run unbounded. The numbers live
//! here and only here; `relmo doc limits` and the README list them.
//!
//! Time is bounded separately: the operation budget (`--max-ops`, [`DEFAULT_MAX_OPERATIONS`])
//! counts script operations and native steps together, `--timeout` bounds the wall-clock time,
//! and Ctrl-C in the REPL stops both (see [`crate::astro::interrupt`]).

use super::errors::{runtime_error, RhaiResult};
use std::ops::RangeInclusive;

/// Components of one `Vec` or `Mat` (80 MB of f64): `zeros(n)`, `identity(n)` (n*n), products.
pub const MAX_COMPONENTS: usize = 10_000_000;

/// Every sample count (`points`, `samples`): at least the two ends, at most a million samples
/// (a few tens of MB of states).
pub const POINTS: RangeInclusive<usize> = 2..=1_000_000;

/// Candidate burn times of an impulsive plan (`points` or a `times` array).
pub const MAX_CANDIDATES: usize = 1_000_000;

/// Pairs `two_burn_scan` evaluates: n (n - 1) / 2 for n candidate times (about 1414 times).
pub const MAX_SCAN_PAIRS: usize = 1_000_000;

/// Segments of an osculating history (`reinit_every`: each starts new reference modes).
pub const MAX_SEGMENTS: usize = 100_000;

/// Elements of one script array, nested arrays included (rhai's array limit).
pub const MAX_ARRAY_ITEMS: usize = 10_000_000;

/// Entries of one object map, nested maps included (rhai's map limit).
pub const MAX_MAP_ITEMS: usize = 1_000_000;

/// Bytes of one string (rhai's string limit, also for literals).
pub const MAX_STRING_BYTES: usize = 16 * 1024 * 1024;

/// Bytes of a script file, a module, or one REPL input.
pub const MAX_SCRIPT_BYTES: usize = 16 * 1024 * 1024;

/// Nested function calls (script recursion).
pub const MAX_CALL_DEPTH: usize = 64;

/// Nesting depth of expressions: at the top level, inside functions.
pub const MAX_EXPR_DEPTH: (usize, usize) = (128, 64);

/// Modules one run may import.
pub const MAX_MODULES: usize = 256;

/// Default operation budget of one evaluation: script operations plus native steps
/// (integrator steps, Newton iterations, scan pairs, solver rounds).
pub const DEFAULT_MAX_OPERATIONS: u64 = 500_000_000;

/// Refuse `n` above `max`: `what` names the argument, `unit` what is counted.
pub fn at_most(what: &str, n: usize, max: usize, unit: &str) -> RhaiResult<usize> {
    if n <= max {
        Ok(n)
    } else {
        Err(runtime_error(format!(
            "{what} = {n} is more than the limit of {max} {unit} (`relmo doc limits`)"
        )))
    }
}

/// The components of a `rows` x `cols` matrix, refused (without overflowing) above
/// [`MAX_COMPONENTS`].
pub fn components(what: &str, rows: usize, cols: usize) -> RhaiResult<usize> {
    match rows.checked_mul(cols) {
        Some(n) if n <= MAX_COMPONENTS => Ok(n),
        _ => Err(runtime_error(format!(
            "{what}: a {rows}x{cols} matrix is more than the limit of {MAX_COMPONENTS} \
             components (`relmo doc limits`)"
        ))),
    }
}

/// The pairs of `n` candidate times `two_burn_scan` evaluates, refused above
/// [`MAX_SCAN_PAIRS`].
pub fn scan_pairs(n: usize) -> RhaiResult<usize> {
    let pairs = n.saturating_mul(n.saturating_sub(1)) / 2;
    if pairs <= MAX_SCAN_PAIRS {
        Ok(pairs)
    } else {
        Err(runtime_error(format!(
            "{n} candidate times make {pairs} pairs, more than the limit of {MAX_SCAN_PAIRS} \
             (at most about {} times; `relmo doc limits`)",
            ((2.0 * MAX_SCAN_PAIRS as f64).sqrt() + 0.5).floor()
        )))
    }
}

/// The limits as text, for `relmo doc limits` and the README.
pub fn describe() -> String {
    let (lo, hi) = (POINTS.start(), POINTS.end());
    [
        format!("Vec/Mat components: {MAX_COMPONENTS} (identity(n): n*n)"),
        format!("sample counts (points, samples): {lo}..={hi}"),
        format!("candidate burn times of a plan: {MAX_CANDIDATES}"),
        format!("two_burn_scan pairs: {MAX_SCAN_PAIRS}"),
        format!("osculating segments (reinit_every): {MAX_SEGMENTS}"),
        format!("array elements (nested included): {MAX_ARRAY_ITEMS}"),
        format!("object map entries (nested included): {MAX_MAP_ITEMS}"),
        format!("string bytes: {MAX_STRING_BYTES}"),
        format!("script, module or REPL input bytes: {MAX_SCRIPT_BYTES}"),
        format!("call depth: {MAX_CALL_DEPTH}"),
        format!("expression depth: {} (in functions {})", MAX_EXPR_DEPTH.0, MAX_EXPR_DEPTH.1),
        format!("imported modules: {MAX_MODULES}"),
        format!(
            "operations (--max-ops; script operations plus native steps): \
             {DEFAULT_MAX_OPERATIONS}"
        ),
        "time (--timeout SECONDS): none unless given; Ctrl-C stops a REPL evaluation".to_string(),
    ]
    .join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_refused_without_overflow() {
        assert_eq!(components("identity", 3162, 3162).unwrap(), 3162 * 3162);
        assert!(components("identity", 4_294_967_296, 4_294_967_296).is_err());
        assert!(components("identity", usize::MAX, 2).is_err());
        assert_eq!(scan_pairs(1414).unwrap(), 1414 * 1413 / 2);
        assert!(scan_pairs(1415).is_err());
        assert!(scan_pairs(usize::MAX).is_err());
        assert!(at_most("points", 11, 10, "points").is_err());
    }
}
