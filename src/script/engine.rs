//! The one engine builder: every type and function is registered here, with the sandbox
//! limits, the stdlib resolver and the prelude.

use super::checks::{self, CheckRow};
use super::convert::{finite, number};
use super::errors::{runtime_error, Failure, ScriptError, SourceMap};
use super::limits;
use super::resolver::{Resolver, ScriptPlace, STDLIB};
use super::session::Session;
use crate::astro::interrupt::{self, Budget, Flag, MemoryLimit};
use rhai::packages::{Package, StandardPackage};
use rhai::{Dynamic, Engine, Module, Scope, AST};
use std::cell::{OnceCell, RefCell};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::Duration;

/// How an engine is built.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Operation limit of one evaluation: script operations plus native steps (a runaway
    /// `loop {}` or an endless scan stops here). At least 1.
    pub max_operations: u64,
    /// Wall-clock limit of one evaluation (none: unlimited).
    pub timeout: Option<Duration>,
    /// Limit on live heap memory, bytes (enforced where the binary installs
    /// [`crate::memory::CountingAllocator`]).
    pub max_memory: usize,
    /// Folder that plots are written into (created on demand).
    pub out_dir: PathBuf,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_operations: limits::DEFAULT_MAX_OPERATIONS,
            timeout: None,
            max_memory: limits::DEFAULT_MAX_MEMORY,
            out_dir: PathBuf::from("out"),
        }
    }
}

/// The relmo scripting engine: a configured rhai `Engine` plus its session state.
pub struct Relmo {
    /// The rhai engine (all types and functions registered).
    pub engine: Engine,
    /// State shared with the bindings.
    pub session: Rc<Session>,
    /// Raised from a Ctrl-C handler to stop the running evaluation, native work included.
    pub interrupt: Flag,
    budget: Budget,
    place: Rc<RefCell<ScriptPlace>>,
    sources: Rc<RefCell<SourceMap>>,
    show_ast: AST,
    /// Why the embedded prelude did not load (a build defect): every evaluation reports it.
    prelude_error: Option<ScriptError>,
    /// `None`: this engine records signatures and docs; else the one that does, once built
    /// (with these settings).
    documented: Option<(OnceCell<Box<Relmo>>, Settings)>,
}

/// rhai's `Engine::new()`, with its standard package's functions looked up when first called
/// instead of all registered up front (rhai's `new_lazy`: the same functions, a third of the
/// start-up less).
fn base_engine() -> Engine {
    let mut engine = Engine::new_raw();
    engine.set_max_strings_interned(256);
    engine.on_print(|s| println!("{s}"));
    engine.on_debug(|s, source, pos| match (source, pos) {
        (Some(source), rhai::Position::NONE) => println!("{source} | {s}"),
        (Some(source), pos) => println!("{source} @ {pos:?} | {s}"),
        (None, rhai::Position::NONE) => println!("{s}"),
        (None, pos) => println!("{pos:?} | {s}"),
    });
    engine.register_global_module(StandardPackage::new_lazy().as_shared_module());
    engine
}

/// File name under which the prelude's errors are reported.
const PRELUDE_FILE: &str = "stdlib/prelude.rhai";

/// Compile and evaluate the prelude `text` into a module, or say where it is wrong.
fn load_prelude(
    engine: &Engine,
    text: &str,
    sources: &RefCell<SourceMap>,
) -> Result<Module, ScriptError> {
    sources.borrow_mut().insert(PRELUDE_FILE, text);
    let ast = engine
        .compile(text)
        .map_err(|e| ScriptError::from_parse(PRELUDE_FILE, &e, &sources.borrow()))?;
    Module::eval_ast_as_new(Scope::new(), &ast, engine)
        .map_err(|e| ScriptError::from_eval(PRELUDE_FILE, &e, &sources.borrow()))
}

impl Relmo {
    /// Build the engine with all relmo types, functions, limits, resolver and prelude. The
    /// functions' signatures and docs are recorded only when [`Relmo::functions`] first needs
    /// them (in an engine of their own), which halves the start-up.
    pub fn new(settings: Settings) -> Self {
        Self::build(settings, false)
    }

    fn build(settings: Settings, docs: bool) -> Self {
        let mut engine = base_engine();
        // No array, map or string size limits: rhai would re-measure a value after every change
        // (quadratic loops of `push`); the memory limit bounds them instead (see `limits`).
        engine
            .set_max_call_levels(limits::MAX_CALL_DEPTH)
            .set_max_expr_depths(limits::MAX_EXPR_DEPTH.0, limits::MAX_EXPR_DEPTH.1)
            .set_max_modules(limits::MAX_MODULES);
        limits::register_sized_builtins(&mut engine);
        // The operation budget is kept by `interrupt` (it counts native steps as well), which
        // this callback feeds and asks at every script operation.
        engine.on_progress(|ops| interrupt::script_progress(ops).err().map(Dynamic::from));

        let interrupt = Flag::new();
        let budget = Budget {
            flag: interrupt.clone(),
            timeout: settings.timeout,
            max_operations: Some(settings.max_operations.max(1)),
            memory: Some(MemoryLimit {
                live_bytes: crate::memory::live_bytes,
                max_bytes: settings.max_memory,
            }),
        };
        let session = Rc::new(Session::new(settings.out_dir.clone()));
        // `print` goes through the session, which keeps the lines for a report.
        let printer = session.clone();
        engine.on_print(move |line| printer.print(line));
        let place = Rc::new(RefCell::new(ScriptPlace::default()));
        let sources = Rc::new(RefCell::new(SourceMap::default()));
        engine.set_module_resolver(Resolver::new(place.clone(), sources.clone(), session.clone()));
        super::with_docs(docs, || {
            register_all(&mut engine, &session, &place);
            register_limits(&mut engine, settings.max_memory);
        });

        // The prelude's functions are global: available without `import` everywhere.
        let prelude_src = STDLIB.iter().find(|(n, _)| *n == "prelude").map_or("", |(_, t)| t);
        let prelude_error = match load_prelude(&engine, prelude_src, &sources) {
            Ok(module) => {
                engine.register_global_module(module.into());
                None
            }
            Err(e) => Some(e),
        };
        let show_ast = engine.compile("fn __relmo_show(x) { x.to_string() }").unwrap_or_default();
        Relmo {
            engine,
            session,
            interrupt,
            budget,
            place,
            sources,
            show_ast,
            prelude_error,
            documented: (!docs).then(|| (OnceCell::new(), settings.clone())),
        }
    }

    /// An engine whose functions carry their signatures and docs: this one if it was built
    /// so, else one built for that the first time it is asked for.
    fn documented_engine(&self) -> &Engine {
        match &self.documented {
            None => &self.engine,
            Some((cell, settings)) => {
                &cell.get_or_init(|| Box::new(Relmo::build(settings.clone(), true))).engine
            }
        }
    }

    /// Parse `text` as file `label`, or say where the syntax is wrong.
    pub fn compile(&self, label: &str, text: &str) -> Result<AST, ScriptError> {
        if let Some(e) = &self.prelude_error {
            return Err(e.clone());
        }
        // A byte-order mark is not part of the script (editors on Windows write one).
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        self.sources.borrow_mut().insert(label, text);
        let mut ast = self
            .engine
            .compile(text)
            .map_err(|e| ScriptError::from_parse(label, &e, &self.sources.borrow()))?;
        ast.set_source(label);
        Ok(ast)
    }

    /// Read a script file (a missing file is a plain error); see [`read_source`].
    pub fn read(path: &Path) -> Result<String, ScriptError> {
        read_source(path).map_err(|e| {
            ScriptError::plain(&path.display().to_string(), format!("cannot read script: {e}"))
        })
    }

    /// Run a script file; its imports resolve next to it.
    pub fn run_file(&self, path: &Path) -> Result<Dynamic, ScriptError> {
        let label = path.display().to_string();
        let text = Self::read(path)?;
        self.set_script_file(Some(path));
        let ast = self.compile(&label, &text)?;
        let mut scope = Scope::new();
        self.eval_ast(&label, &mut scope, &ast)
    }

    /// Evaluate an AST in `scope`, mapping errors to positioned messages.
    pub fn eval_ast(
        &self,
        label: &str,
        scope: &mut Scope,
        ast: &AST,
    ) -> Result<Dynamic, ScriptError> {
        if let Some(e) = &self.prelude_error {
            return Err(e.clone());
        }
        self.interrupt.lower();
        let _budget = interrupt::install(&self.budget);
        self.engine
            .eval_ast_with_scope::<Dynamic>(scope, ast)
            .map_err(|e| ScriptError::from_eval(label, &e, &self.sources.borrow()))
    }

    /// Evaluate a snippet (`relmo eval`, a REPL line) in `scope`; imports resolve in the
    /// current directory.
    pub fn eval(&self, label: &str, scope: &mut Scope, code: &str) -> Result<Dynamic, ScriptError> {
        self.set_script_file(None);
        let ast = self.compile(label, code)?;
        self.eval_ast(label, scope, &ast)
    }

    /// The script file being run (`None`: a snippet): its imports resolve in its folder, and
    /// importing it again is a cycle. The REPL's `:load` sets it and clears it after.
    pub fn set_script_file(&self, file: Option<&Path>) {
        *self.place.borrow_mut() = ScriptPlace::of(file);
    }

    /// Remember a source text for error messages.
    pub fn add_source(&self, label: &str, text: &str) {
        self.sources.borrow_mut().insert(label, text);
    }

    /// A value as the user should see it: its `to_string`.
    pub fn show(&self, value: &Dynamic) -> String {
        if value.is_unit() {
            return String::new();
        }
        self.engine
            .call_fn::<String>(&mut Scope::new(), &self.show_ast, "__relmo_show", (value.clone(),))
            .unwrap_or_else(|_| value.to_string())
    }

    /// The checks recorded so far.
    pub fn checks(&self) -> Vec<CheckRow> {
        self.session.checks()
    }

    /// Forget the checks, every cache and the loaded modules (the REPL's `:clear`; the
    /// caller clears its own scope and functions).
    pub fn clear(&self) {
        self.session.clear();
    }

    /// Every registered function (not rhai's standard packages) as (name, signature, doc).
    pub fn functions(&self) -> Vec<FunctionDoc> {
        let json = self.documented_engine().gen_fn_metadata_to_json(false).unwrap_or_default();
        let value: serde_json::Value = serde_json::from_str(&json).unwrap_or_default();
        let mut out: Vec<FunctionDoc> = value["functions"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|f| {
                let raw = f["name"].as_str()?;
                // Property getters are listed as `Type.prop -> type`; operators and indexers
                // are documented with their types, not listed.
                let (name, signature) = if let Some(prop) = raw.strip_prefix("get$") {
                    let owner = f["params"][0]["type"].as_str().unwrap_or("?");
                    let ret = f["returnType"].as_str().unwrap_or("?");
                    (prop.to_string(), format!("{owner}.{prop} -> {ret}"))
                } else {
                    (raw.to_string(), f["signature"].as_str()?.to_string())
                };
                if !is_identifier(&name) || name.starts_with("__") {
                    return None;
                }
                let doc = f["docComments"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter_map(|c| c.as_str())
                    .flat_map(|c| c.lines())
                    .map(|l| {
                        l.trim_start_matches("///")
                            .trim_start_matches("/**")
                            .trim_end_matches("*/")
                            .trim()
                    })
                    .collect::<Vec<_>>()
                    .join("\n");
                Some(FunctionDoc { name, signature, doc })
            })
            .collect();
        out.sort_by(|a, b| a.name.cmp(&b.name).then(a.signature.cmp(&b.signature)));
        out.dedup_by(|a, b| a.signature == b.signature);
        out
    }

    /// `relmo doc [FILTER]`: every function whose name contains `filter`, with its doc.
    pub fn doc(&self, filter: Option<&str>) -> String {
        let mut out = String::new();
        for f in self.functions() {
            if filter.is_some_and(|p| !f.name.contains(p)) {
                continue;
            }
            super::docs::entry(&mut out, &f);
        }
        out
    }
}

/// One documented function.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionDoc {
    /// Name.
    pub name: String,
    /// Signature with parameter names and types.
    pub signature: String,
    /// Doc comment text.
    pub doc: String,
}

/// The text of a script or module file: at most [`limits::MAX_SCRIPT_BYTES`] (so that
/// `/dev/zero` is refused, not read until memory runs out), UTF-8, a leading byte-order mark
/// dropped.
pub fn read_source(path: &Path) -> std::io::Result<String> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limits::MAX_SCRIPT_BYTES as u64 + 1).read_to_end(&mut bytes)?;
    if bytes.len() > limits::MAX_SCRIPT_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than the limit of {} bytes", limits::MAX_SCRIPT_BYTES),
        ));
    }
    let mut text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not valid UTF-8 text (line {line}, byte {at})"),
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// Register every relmo type and function. Each exposed type has its own file; add new
/// ones here.
fn register_all(engine: &mut Engine, session: &Rc<Session>, place: &Rc<RefCell<ScriptPlace>>) {
    register_errors(engine);
    super::callbacks::register(engine);
    super::vecmat::register(engine, session);
    super::units::register(engine, session);
    super::cr3bp::register(engine, session);
    super::kepler::register(engine, session);
    super::modes::register(engine, session);
    super::periodic::register(engine, session);
    super::elements::register(engine, session);
    super::transfer::register(engine, session);
    super::plot::register(engine, session);
    super::figures::register(engine, session);
    super::plan::register(engine, session);
    super::lqr::register(engine, session);
    super::perturb::register(engine, session);
    super::export::register(engine, session, place);
    register_checks(engine, session);
}

/// The `Error` type that a script's `catch (e)` receives from a failed binding.
fn register_errors(engine: &mut Engine) {
    engine.register_type_with_name::<Failure>("Error");
    reg!(engine, to_string, ["error: Error", "string"], "The message.", |e: &mut Failure| {
        Ok(e.to_string())
    });
    getter!(engine, "Error", "message", "string", "The message.", |e: &mut Failure| {
        Ok(e.to_string())
    });
    getter!(
        engine,
        "Error",
        "function",
        "string",
        "The function that failed.",
        |e: &mut Failure| { Ok(e.function.to_string()) }
    );
}

/// `limits()`: the limit set, documented in `relmo doc limits`.
fn register_limits(engine: &mut Engine, max_memory: usize) {
    let doc = format!(
        "The limits of a run, as a map of name to value (checked before anything is \
         allocated):\n{}",
        limits::describe()
    );
    reg!(engine, "limits", ["map"], &doc, || {
        let mut m = rhai::Map::new();
        let int = |n: usize| Dynamic::from_int(n as rhai::INT);
        m.insert("components".into(), int(limits::MAX_COMPONENTS));
        m.insert("points".into(), int(*limits::POINTS.end()));
        m.insert("candidates".into(), int(limits::MAX_CANDIDATES));
        m.insert("scan_pairs".into(), int(limits::MAX_SCAN_PAIRS));
        m.insert("segments".into(), int(limits::MAX_SEGMENTS));
        m.insert("memory_bytes".into(), int(max_memory));
        m.insert("script_bytes".into(), int(limits::MAX_SCRIPT_BYTES));
        Ok(m)
    });
}

fn register_checks(engine: &mut Engine, session: &Rc<Session>) {
    let s = session.clone();
    reg!(
        engine,
        "check",
        ["label: string", "value: float", "expected: float", "tol: float", "bool"],
        "Record a paper check: `expected` is a number printed in the paper (quote where in a \
        comment). Passes when |value - expected| <= tol. `relmo run` prints the table and exits 1 \
        if any fails.",
        |label: &str, value: Dynamic, expected: Dynamic, tol: Dynamic| {
            record(&s, CheckRow::paper, label, value, expected, tol)
        }
    );
    let s = session.clone();
    reg!(
        engine,
        "invariant",
        ["label: string", "value: float", "expected: float", "tol: float", "bool"],
        "Record a self-consistency check (an identity, relmo against itself, a derived value): \
        printed in its own table after the paper checks; a failure fails the run like a paper \
        check.",
        |label: &str, value: Dynamic, expected: Dynamic, tol: Dynamic| {
            record(&s, CheckRow::invariant, label, value, expected, tol)
        }
    );
    let s = session.clone();
    reg!(engine, "checks_table", ["string"], "The tables of the checks recorded so far.", || {
        Ok(checks::table(&s.checks()))
    });
}

/// Validate and record one check row of either kind.
fn record(
    session: &Session,
    make: fn(String, f64, f64, f64) -> CheckRow,
    label: &str,
    value: Dynamic,
    expected: Dynamic,
    tol: Dynamic,
) -> super::errors::RhaiResult<bool> {
    let value = number(&value, "value")?;
    let expected = finite(&expected, "expected")?;
    let tol = finite(&tol, "tol")?;
    if tol < 0.0 {
        return Err(runtime_error(format!("tol = {tol} must be >= 0")));
    }
    let row = make(label.to_string(), value, expected, tol);
    session.print(&row.line());
    let ok = row.ok();
    session.record_check(row);
    Ok(ok)
}

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_prelude_loads() {
        let relmo = Relmo::new(Settings::default());
        assert!(relmo.prelude_error.is_none(), "{:?}", relmo.prelude_error);
        let v = relmo.eval("<t>", &mut Scope::new(), "linspace(0, 1, 3).len()").unwrap();
        assert_eq!(v.as_int().unwrap(), 3);
    }

    #[test]
    fn a_broken_prelude_is_reported_with_its_position() {
        let engine = Engine::new();
        let sources = RefCell::new(SourceMap::default());
        let err = load_prelude(&engine, "fn ok() { 1 }\nfn broken( {", &sources).unwrap_err();
        assert_eq!((err.file.as_str(), err.line), (PRELUDE_FILE, Some(2)), "{err}");
        let err = load_prelude(&engine, "let x = 1;\nx.no_such_fn();", &sources).unwrap_err();
        assert_eq!(err.line, Some(2), "{err}");
    }
}
