//! The one set of limits of a script run: how large anything a script asks for may be, checked
//! before allocating, so that no input can exhaust memory or run unbounded. The numbers live
//! here and only here; `relmo doc limits` and the README list them.
//!
//! Memory is bounded as a whole: every value a script holds and all the work it starts count
//! against [`DEFAULT_MAX_MEMORY`] (`--max-memory`), read from the binary's counting allocator
//! (`crate::memory`) at every operation and before each large allocation. Arrays, maps and
//! strings have no size limits of their own: rhai re-measures a value after every change when
//! one is set, which makes `a.push(x)` cost O(len(a)) and `a = [a]` O(depth), so loops of them
//! were quadratic (1e5 pushes 2.6 s; 30 000 nestings over a minute) — the memory limit bounds
//! them instead.
//!
//! Time is bounded separately: the operation budget (`--max-ops`, [`DEFAULT_MAX_OPERATIONS`])
//! counts script operations and native steps together, `--timeout` bounds the wall-clock time,
//! and Ctrl-C in the REPL stops both (see [`crate::astro::interrupt`]).

use super::errors::{runtime_error, RhaiResult};
use crate::astro::interrupt;
use rhai::{Array, Blob, Dynamic, Engine, ImmutableString, INT};
use std::ops::RangeInclusive;

/// Components of one `Vec` or `Mat` (80 MB of f64; all of them together count against the
/// memory limit): `zeros(n)`, `identity(n)` (n*n), products.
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

/// Live heap memory of a run: the values a script holds plus the work it starts (4 GiB;
/// `--max-memory GIB` sets another).
pub const DEFAULT_MAX_MEMORY: usize = 4 << 30;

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
        Some(n) if n <= MAX_COMPONENTS => {
            reserve(what, n * std::mem::size_of::<f64>())?;
            Ok(n)
        }
        _ => Err(runtime_error(format!(
            "{what}: a {rows}x{cols} matrix is more than the limit of {MAX_COMPONENTS} \
             components (`relmo doc limits`)"
        ))),
    }
}

/// Refuse to allocate `bytes` more when that would pass the run's memory limit.
pub fn reserve(what: &str, bytes: usize) -> RhaiResult<()> {
    interrupt::reserve(bytes).map_err(|stop| {
        runtime_error(format!(
            "{what}: {stop}: the script holds too much data; raise it with --max-memory GIB"
        ))
    })
}

/// Bytes a value holds on the heap, roughly (its slots, strings, vectors and matrices): what
/// copying it `n` times costs.
fn value_bytes(value: &Dynamic) -> usize {
    use super::convert::{Matrix, Vector};
    let slot = std::mem::size_of::<Dynamic>();
    if let Some(a) = value.read_lock::<Array>() {
        a.iter().map(|x| slot + value_bytes(x)).sum()
    } else if let Some(m) = value.read_lock::<rhai::Map>() {
        m.iter().map(|(k, x)| 2 * slot + k.len() + value_bytes(x)).sum()
    } else if let Some(s) = value.read_lock::<ImmutableString>() {
        s.len()
    } else if let Some(v) = value.read_lock::<Vector>() {
        8 * (*v).0.len()
    } else if let Some(m) = value.read_lock::<Matrix>() {
        8 * (*m).0.len()
    } else {
        0
    }
}

/// rhai's own functions that make a large value from a small input (`pad`, `blob`), checked
/// against the memory limit first: with no size limits set, rhai itself allocates whatever
/// they ask. Registered on the engine, they take precedence over the packages' versions.
pub fn register_sized_builtins(engine: &mut Engine) {
    fn more(len: INT, have: usize) -> usize {
        usize::try_from(len).map_or(0, |n| n.saturating_sub(have))
    }
    engine.register_fn("pad", |a: &mut Array, len: INT, item: Dynamic| -> RhaiResult<()> {
        let n = more(len, a.len());
        if n > 0 {
            let each = std::mem::size_of::<Dynamic>() + value_bytes(&item);
            reserve("pad", n.saturating_mul(each))?;
            a.resize(a.len() + n, item);
        }
        Ok(())
    });
    engine.register_fn("pad", |b: &mut Blob, len: INT, value: INT| -> RhaiResult<()> {
        let n = more(len, b.len());
        if n > 0 {
            reserve("pad", n)?;
            b.resize(b.len() + n, (value & 0xff) as u8);
        }
        Ok(())
    });
    engine.register_fn("pad", |s: &mut ImmutableString, len: INT, c: char| -> RhaiResult<()> {
        let n = more(len, s.chars().count());
        if n > 0 {
            reserve("pad", n.saturating_mul(c.len_utf8()))?;
            let mut t = s.to_string();
            t.extend(std::iter::repeat(c).take(n));
            *s = t.into();
        }
        Ok(())
    });
    engine.register_fn("pad", |s: &mut ImmutableString, len: INT, p: &str| -> RhaiResult<()> {
        let have = s.chars().count();
        let n = more(len, have);
        let step = p.chars().count();
        if n > 0 && step > 0 {
            reserve("pad", n.saturating_mul(p.len() / step + 1))?;
            let mut t = s.to_string();
            t.extend(p.chars().cycle().take(n));
            *s = t.into();
        }
        Ok(())
    });
    engine.register_fn("blob", |len: INT| -> RhaiResult<Blob> { filled_blob(len, 0) });
    engine.register_fn("blob", |len: INT, value: INT| -> RhaiResult<Blob> {
        filled_blob(len, (value & 0xff) as u8)
    });
}

/// A blob of `len` bytes of `byte`, filled in chunks that poll the run's budget: writing a
/// few GiB within the memory limit takes seconds, and Ctrl-C or --timeout must stop it.
fn filled_blob(len: INT, byte: u8) -> RhaiResult<Blob> {
    const CHUNK: usize = 1 << 24;
    let n = usize::try_from(len).unwrap_or(0);
    reserve("blob", n)?;
    let mut b = Blob::with_capacity(n);
    while b.len() < n {
        interrupt::check()
            .map_err(|stop| runtime_error(format!("blob: {}", super::errors::stopped(&stop))))?;
        let k = CHUNK.min(n - b.len());
        b.resize(b.len() + k, byte);
    }
    Ok(b)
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
        format!(
            "live memory (--max-memory GIB; arrays, maps, strings, Vec/Mat and native work): \
             {} GiB",
            DEFAULT_MAX_MEMORY >> 30
        ),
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
