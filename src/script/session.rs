//! The state the bindings of one engine share: the output folder and its one file writer, the
//! recorded checks, and every cache (families, geometric element sets, imported modules), so
//! that [`Session::clear`] (the REPL's `:clear`) resets all of it.

use super::checks::CheckRow;
use super::errors::{IntoScript, RhaiResult};
use crate::astro::elements::geometric::GeometricElements;
use crate::astro::periodic::families::Family;
use crate::astro::periodic::OrbitKind;
use crate::plot::Render;
use crate::report::Transcript;
use rhai::{Module, Shared};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Families kept at once (a few hundred members each, about 100 kB).
const FAMILY_CAPACITY: usize = 32;

/// Geometric element sets kept at once (each holds one period of dense output).
const GEOMETRIC_CAPACITY: usize = 64;

/// A family of one system: (mu, LU, TU) bits, kind, libration point, southern branch.
pub type FamilyKey = (u64, u64, u64, OrbitKind, usize, bool);

/// A geometric element set of one orbit and mode: mu, period, mode choice and state bits.
pub type GeometricKey = [u64; 9];

/// A map of at most `capacity` entries that forgets the oldest first; lookups are linear,
/// which is cheap at these sizes.
#[derive(Debug)]
pub struct Cache<K, V> {
    capacity: usize,
    entries: VecDeque<(K, V)>,
}

impl<K: PartialEq, V: Clone> Cache<K, V> {
    /// An empty cache holding at most `capacity` entries.
    pub fn new(capacity: usize) -> Self {
        Cache { capacity: capacity.max(1), entries: VecDeque::new() }
    }

    /// The value of `key`, if kept.
    pub fn get(&self, key: &K) -> Option<V> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone())
    }

    /// Keep `value` under `key`, forgetting the oldest entry when full.
    pub fn insert(&mut self, key: K, value: V) {
        self.entries.retain(|(k, _)| *k != key);
        if self.entries.len() == self.capacity {
            self.entries.pop_front();
        }
        self.entries.push_back((key, value));
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the cache is empty.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Forget everything.
    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

/// How much a session holds (for `:clear` and tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Held {
    /// Recorded checks.
    pub checks: usize,
    /// Cached families.
    pub families: usize,
    /// Cached geometric element sets.
    pub geometric: usize,
    /// Cached imported modules.
    pub modules: usize,
}

/// State shared by the bindings of one engine.
#[derive(Debug)]
pub struct Session {
    out_dir: PathBuf,
    checks: RefCell<Vec<CheckRow>>,
    families: RefCell<Cache<FamilyKey, Rc<Family>>>,
    geometric: RefCell<Cache<GeometricKey, Rc<GeometricElements>>>,
    modules: RefCell<Cache<String, Shared<Module>>>,
    /// What the run printed and wrote, kept while a report is asked for.
    transcript: RefCell<Option<Transcript>>,
}

impl Session {
    /// A session writing into `out_dir`.
    pub fn new(out_dir: PathBuf) -> Self {
        Session {
            out_dir,
            checks: RefCell::new(Vec::new()),
            families: RefCell::new(Cache::new(FAMILY_CAPACITY)),
            geometric: RefCell::new(Cache::new(GEOMETRIC_CAPACITY)),
            // rhai's own limit on modules per engine bounds this one too.
            modules: RefCell::new(Cache::new(256)),
            transcript: RefCell::new(None),
        }
    }

    /// The output folder.
    pub fn out_dir(&self) -> &Path {
        &self.out_dir
    }

    /// Write `bytes` as file `name` (extension `ext` added when missing) inside the output
    /// folder, atomically; returns the path written. The one way bindings write files.
    pub fn write_output(&self, name: &str, ext: &str, bytes: &[u8]) -> RhaiResult<String> {
        let path = crate::output::write(&self.out_dir, name, ext, bytes).script()?;
        let path = path.display().to_string();
        if let Some(t) = self.transcript.borrow_mut().as_mut() {
            let svg = (ext == "svg").then(|| String::from_utf8_lossy(bytes));
            t.file(&path, svg.as_deref());
        }
        Ok(path)
    }

    /// Print `line` on standard output (a script's `print`, a check's line), keeping it for
    /// the report when one is asked for.
    pub fn print(&self, line: &str) {
        println!("{line}");
        if let Some(t) = self.transcript.borrow_mut().as_mut() {
            t.print(line);
        }
    }

    /// Keep what is printed and written from now on, for a report ([`Session::transcript`]).
    pub fn start_transcript(&self) {
        *self.transcript.borrow_mut() = Some(Transcript::new());
    }

    /// What was printed and written since [`Session::start_transcript`] (empty without it).
    pub fn transcript(&self) -> Transcript {
        self.transcript.borrow().clone().unwrap_or_default()
    }

    /// Render `figure` and write it as SVG file `name` (see [`Session::write_output`]).
    pub fn write_svg(&self, name: &str, figure: &impl Render) -> RhaiResult<String> {
        let svg = figure.render_svg().script()?;
        self.write_output(name, "svg", svg.as_bytes())
    }

    /// Record a check.
    pub fn record_check(&self, row: CheckRow) {
        self.checks.borrow_mut().push(row);
    }

    /// The checks recorded so far.
    pub fn checks(&self) -> Vec<CheckRow> {
        self.checks.borrow().clone()
    }

    /// The family under `key`, built by `build` if it is not kept yet.
    pub fn family(
        &self,
        key: FamilyKey,
        build: impl FnOnce() -> RhaiResult<Rc<Family>>,
    ) -> RhaiResult<Rc<Family>> {
        if let Some(f) = self.families.borrow().get(&key) {
            return Ok(f);
        }
        let f = build()?;
        self.families.borrow_mut().insert(key, f.clone());
        Ok(f)
    }

    /// The geometric element set under `key`, built by `build` if it is not kept yet.
    pub fn geometric(
        &self,
        key: GeometricKey,
        build: impl FnOnce() -> RhaiResult<Rc<GeometricElements>>,
    ) -> RhaiResult<Rc<GeometricElements>> {
        if let Some(g) = self.geometric.borrow().get(&key) {
            return Ok(g);
        }
        let g = build()?;
        self.geometric.borrow_mut().insert(key, g.clone());
        Ok(g)
    }

    /// The imported module loaded from `file`, if kept.
    pub fn module(&self, file: &str) -> Option<Shared<Module>> {
        self.modules.borrow().get(&file.to_string())
    }

    /// Keep the module loaded from `file`.
    pub fn keep_module(&self, file: &str, module: Shared<Module>) {
        self.modules.borrow_mut().insert(file.to_string(), module);
    }

    /// How much the session holds.
    pub fn held(&self) -> Held {
        Held {
            checks: self.checks.borrow().len(),
            families: self.families.borrow().len(),
            geometric: self.geometric.borrow().len(),
            modules: self.modules.borrow().len(),
        }
    }

    /// Forget the checks and every cache (the REPL's `:clear`).
    pub fn clear(&self) {
        self.checks.borrow_mut().clear();
        self.families.borrow_mut().clear();
        self.geometric.borrow_mut().clear();
        self.modules.borrow_mut().clear();
    }
}

#[cfg(test)]
mod tests {
    use super::Cache;

    #[test]
    fn the_cache_forgets_the_oldest_entry_when_full() {
        let mut c = Cache::new(2);
        c.insert(1, "a");
        c.insert(2, "b");
        c.insert(1, "a2");
        c.insert(3, "c");
        assert_eq!((c.get(&1), c.get(&2), c.get(&3), c.len()), (Some("a2"), None, Some("c"), 2));
        c.clear();
        assert!(c.is_empty());
    }
}
