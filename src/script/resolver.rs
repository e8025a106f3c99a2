//! `import`: modules of the embedded `stdlib/` and plain relative files in the script's folder.
//! A file is resolved by its canonical path, which must lie inside the script's folder (the
//! current directory for snippets and the REPL): absolute paths, `..` and symbolic links
//! leading out are refused, so a script cannot read outside its folder. A module that
//! imports itself, directly or through others, is refused with the cycle.

use super::engine::read_source;
use super::errors::SourceMap;
use super::session::Session;
use rhai::{Engine, EvalAltResult, Module, ModuleResolver, Position, Scope, Shared};
use std::cell::RefCell;
use std::path::{Component, Path, PathBuf};
use std::rc::Rc;

/// The stdlib, embedded in the binary so an installed `relmo` works from any directory.
pub const STDLIB: &[(&str, &str)] = &[
    ("prelude", include_str!("../../stdlib/prelude.rhai")),
    ("units", include_str!("../../stdlib/units.rhai")),
];

/// Names a script can `import` from the stdlib.
pub fn stdlib_names() -> impl Iterator<Item = &'static str> {
    STDLIB.iter().map(|(name, _)| *name).filter(|n| *n != "prelude")
}

/// Where the running script is: its folder (imports resolve there) and its own file (so
/// that importing it is a cycle).
#[derive(Debug, Clone, Default)]
pub struct ScriptPlace {
    /// Folder of the script (`None`: the current directory).
    pub dir: Option<PathBuf>,
    /// The script file as given, if a file is running.
    pub file: Option<PathBuf>,
}

impl ScriptPlace {
    /// The place of script `file` (`None`: a snippet in the current directory).
    pub fn of(file: Option<&Path>) -> Self {
        ScriptPlace {
            dir: file.and_then(Path::parent).map(Path::to_path_buf),
            file: file.map(Path::to_path_buf),
        }
    }

    /// The canonical folder imports (and data files) must stay in.
    fn root(&self) -> std::io::Result<PathBuf> {
        match &self.dir {
            Some(d) if !d.as_os_str().is_empty() => d.canonicalize(),
            _ => Path::new(".").canonicalize(),
        }
    }
}

/// Whether `path` is a plain relative name: no absolute path, drive, `..`, `.` or control
/// characters (the rule for imports and data files alike).
fn plain_relative(path: &str) -> bool {
    let rel = Path::new(path);
    !(path.is_empty()
        || rel.is_absolute()
        || path.starts_with('/')
        || path.starts_with('\\')
        || path.contains(':')
        || path.chars().any(char::is_control)
        || rel.components().any(|c| !matches!(c, Component::Normal(_))))
}

/// A data file a script reads (`jpl_orbits("halo.json")`), by the rules of `import`: a plain
/// relative name resolved in the script's folder (the current directory for snippets), whose
/// canonical path must stay inside it (no `..`, no absolute path, no symbolic link leading
/// out). Returns the canonical path, or why the name is refused.
pub fn data_file(place: &ScriptPlace, name: &str) -> Result<PathBuf, String> {
    if !plain_relative(name) {
        return Err(format!(
            "\"{}\" refused: give a file next to the script by a plain relative name (no \
             absolute paths, no `..`)",
            name.escape_debug()
        ));
    }
    let file = place.dir.clone().unwrap_or_default().join(name);
    let cannot = |e: std::io::Error| format!("cannot read {} ({e})", file.display());
    let root = place.root().map_err(cannot)?;
    let key = file.canonicalize().map_err(cannot)?;
    if !key.starts_with(&root) {
        return Err(format!(
            "\"{name}\" refused: {} leads outside the script's folder (to {}); symbolic links \
             out of it are not followed",
            file.display(),
            key.display()
        ));
    }
    Ok(key)
}

/// A module found: its key (canonical path), the name shown in messages, its text.
struct Located {
    key: PathBuf,
    shown: String,
    text: String,
}

/// Resolves `import "name"`.
pub struct Resolver {
    place: Rc<RefCell<ScriptPlace>>,
    /// Where module sources are recorded for error messages.
    sources: Rc<RefCell<SourceMap>>,
    /// The session, which keeps the loaded modules.
    session: Rc<Session>,
    /// The modules being loaded, outermost first (key, shown name).
    loading: RefCell<Vec<(PathBuf, String)>>,
}

fn stdlib_list() -> String {
    stdlib_names().collect::<Vec<_>>().join(", ")
}

impl Resolver {
    /// A resolver sharing the engine's script place, source map and session.
    pub fn new(
        place: Rc<RefCell<ScriptPlace>>,
        sources: Rc<RefCell<SourceMap>>,
        session: Rc<Session>,
    ) -> Self {
        Resolver { place, sources, session, loading: RefCell::new(Vec::new()) }
    }

    fn locate(&self, path: &str) -> Result<Located, String> {
        let name = path.strip_suffix(".rhai").unwrap_or(path);
        if let Some((_, text)) = STDLIB.iter().find(|(n, _)| *n == name) {
            let shown = format!("stdlib/{name}.rhai");
            return Ok(Located { key: PathBuf::from(&shown), shown, text: text.to_string() });
        }
        let rel = Path::new(path);
        if !plain_relative(path) {
            return Err(format!(
                "import \"{}\" refused: import a stdlib module ({}) or a file next to the \
                 script by a plain relative name (no absolute paths, no `..`)",
                path.escape_debug(),
                stdlib_list()
            ));
        }
        let place = self.place.borrow().clone();
        let mut file = place.dir.clone().unwrap_or_default().join(rel);
        if file.extension().is_none() {
            file.set_extension("rhai");
        }
        let cannot = |e: std::io::Error| {
            format!(
                "import \"{path}\": cannot read {} ({e}); stdlib modules are: {}",
                file.display(),
                stdlib_list()
            )
        };
        let root = place.root().map_err(cannot)?;
        let key = file.canonicalize().map_err(cannot)?;
        if !key.starts_with(&root) {
            return Err(format!(
                "import \"{path}\" refused: {} leads outside the script's folder (to {}); \
                 symbolic links out of it are not followed",
                file.display(),
                key.display()
            ));
        }
        let shown = file.display().to_string();
        let running = place.file.as_ref().and_then(|f| f.canonicalize().ok());
        let in_progress = self.loading.borrow().iter().position(|(k, _)| *k == key);
        if in_progress.is_some() || running.as_ref() == Some(&key) {
            let mut chain: Vec<String> =
                place.file.iter().map(|f| f.display().to_string()).collect();
            chain.extend(self.loading.borrow().iter().map(|(_, s)| s.clone()));
            chain.push(shown);
            return Err(format!("import \"{path}\" refused: import cycle {}", chain.join(" -> ")));
        }
        let text = read_source(&key).map_err(cannot)?;
        Ok(Located { key, shown, text })
    }

    fn load(
        &self,
        engine: &Engine,
        path: &str,
        found: Located,
        pos: Position,
    ) -> Result<Shared<Module>, Box<EvalAltResult>> {
        self.sources.borrow_mut().insert_module(path, &found.shown, &found.text);
        let mut ast = engine.compile(&found.text).map_err(|e| {
            Box::new(EvalAltResult::ErrorInModule(path.to_string(), Box::new(e.into()), pos))
        })?;
        ast.set_source(found.shown.as_str());
        let module = Module::eval_ast_as_new(Scope::new(), &ast, engine)
            .map_err(|e| Box::new(EvalAltResult::ErrorInModule(path.to_string(), e, pos)))?;
        Ok(module.into())
    }
}

impl ModuleResolver for Resolver {
    fn resolve(
        &self,
        engine: &Engine,
        _source: Option<&str>,
        path: &str,
        pos: Position,
    ) -> Result<Shared<Module>, Box<EvalAltResult>> {
        let found = self
            .locate(path)
            .map_err(|msg| Box::new(EvalAltResult::ErrorRuntime(msg.into(), pos)))?;
        let key = found.key.display().to_string();
        if let Some(m) = self.session.module(&key) {
            return Ok(m);
        }
        self.loading.borrow_mut().push((found.key.clone(), found.shown.clone()));
        let loaded = self.load(engine, path, found, pos);
        self.loading.borrow_mut().pop();
        let module = loaded?;
        self.session.keep_module(&key, module.clone());
        Ok(module)
    }
}
