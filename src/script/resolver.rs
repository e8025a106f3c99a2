//! `import`: modules of the embedded `stdlib/` and plain relative files next to the script.
//! Absolute paths and `..` are refused, so a script cannot read outside its folder.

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

/// Resolves `import "name"`.
pub struct Resolver {
    /// Folder of the running script (`None`: the current directory).
    pub script_dir: Rc<RefCell<Option<PathBuf>>>,
    /// Where module sources are recorded for error messages.
    pub sources: Rc<RefCell<SourceMap>>,
    /// The session, which keeps the loaded modules.
    session: Rc<Session>,
}

impl Resolver {
    /// A resolver sharing the engine's script folder, source map and session.
    pub fn new(
        script_dir: Rc<RefCell<Option<PathBuf>>>,
        sources: Rc<RefCell<SourceMap>>,
        session: Rc<Session>,
    ) -> Self {
        Resolver { script_dir, sources, session }
    }

    fn locate(&self, path: &str) -> Result<(String, String), String> {
        let name = path.strip_suffix(".rhai").unwrap_or(path);
        if let Some((_, text)) = STDLIB.iter().find(|(n, _)| *n == name) {
            return Ok((format!("stdlib/{name}.rhai"), text.to_string()));
        }
        let rel = Path::new(path);
        let refused = rel.is_absolute()
            || path.starts_with('/')
            || path.starts_with('\\')
            || path.contains(':')
            || rel.components().any(|c| !matches!(c, Component::Normal(_)));
        if refused || path.is_empty() {
            return Err(format!(
                "import \"{path}\" refused: import a stdlib module ({}) or a file next to the \
                 script by a plain relative name (no absolute paths, no `..`)",
                stdlib_names().collect::<Vec<_>>().join(", ")
            ));
        }
        let mut file = self.script_dir.borrow().clone().unwrap_or_default().join(rel);
        if file.extension().is_none() {
            file.set_extension("rhai");
        }
        match std::fs::read_to_string(&file) {
            Ok(text) => Ok((file.display().to_string(), text)),
            Err(e) => Err(format!(
                "import \"{path}\": cannot read {} ({e}); stdlib modules are: {}",
                file.display(),
                stdlib_names().collect::<Vec<_>>().join(", ")
            )),
        }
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
        let (file, text) = self
            .locate(path)
            .map_err(|msg| Box::new(EvalAltResult::ErrorRuntime(msg.into(), pos)))?;
        if let Some(m) = self.session.module(&file) {
            return Ok(m);
        }
        self.sources.borrow_mut().insert_module(path, &file, &text);
        let mut ast = engine.compile(&text).map_err(|e| {
            Box::new(EvalAltResult::ErrorInModule(path.to_string(), Box::new(e.into()), pos))
        })?;
        ast.set_source(file.as_str());
        let module = Module::eval_ast_as_new(Scope::new(), &ast, engine)
            .map_err(|e| Box::new(EvalAltResult::ErrorInModule(path.to_string(), e, pos)))?;
        let module: Shared<Module> = module.into();
        self.session.keep_module(&file, module.clone());
        Ok(module)
    }
}
