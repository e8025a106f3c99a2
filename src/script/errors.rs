//! Turning rhai and domain errors into messages a user can act on:
//! `file:line:col: message`, the source line, and a caret under the column.

use crate::astro;
use rhai::{EvalAltResult, ParseError, Position};
use std::collections::HashMap;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The result type of every registered function.
pub type RhaiResult<T> = Result<T, Box<EvalAltResult>>;

/// A runtime error raised by a binding; rhai fills in the call position.
pub fn runtime_error(message: impl Into<String>) -> Box<EvalAltResult> {
    Box::new(EvalAltResult::ErrorRuntime(message.into().into(), Position::NONE))
}

/// Map a domain error into a script error.
pub fn domain(err: astro::Error) -> Box<EvalAltResult> {
    runtime_error(err.to_string())
}

/// Extension to turn domain results into script results with `?`.
pub trait IntoScript<T> {
    /// Map the error into a positioned script error.
    fn script(self) -> RhaiResult<T>;
}

impl<T> IntoScript<T> for astro::Result<T> {
    fn script(self) -> RhaiResult<T> {
        self.map_err(domain)
    }
}

/// Run a binding body, turning a panic into an "internal error" script error, so a bug in
/// a binding never takes down the REPL; rhai attaches the call position.
pub fn guard<T>(name: &str, body: impl FnOnce() -> RhaiResult<T>) -> RhaiResult<T> {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(result) => result,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(runtime_error(format!(
                "internal error in `{name}`: {what} (this is a relmo bug; please report it)"
            )))
        }
    }
}

/// A script failure ready to print: where, what, and the offending line.
#[derive(Debug, Clone, PartialEq)]
pub struct ScriptError {
    /// File (or `<eval>`, `<repl>`) the position refers to.
    pub file: String,
    /// 1-based line, if known.
    pub line: Option<usize>,
    /// 1-based column, if known.
    pub column: Option<usize>,
    /// The message.
    pub message: String,
    /// The source line at `line`, if available.
    pub source_line: Option<String>,
}

impl ScriptError {
    /// An error with no position (I/O, usage).
    pub fn plain(file: &str, message: impl Into<String>) -> Self {
        ScriptError {
            file: file.to_string(),
            line: None,
            column: None,
            message: message.into(),
            source_line: None,
        }
    }

    fn at(file: &str, pos: Position, message: String, sources: &SourceMap) -> Self {
        let line = pos.line();
        let source_line = line.and_then(|l| sources.line(file, l));
        ScriptError { file: file.to_string(), line, column: pos.position(), message, source_line }
    }

    /// From a parse error in `file`.
    pub fn from_parse(file: &str, err: &ParseError, sources: &SourceMap) -> Self {
        Self::at(file, err.position(), err.err_type().to_string(), sources)
    }

    /// From a runtime error of a script run as `file`. Errors inside script functions and
    /// modules are unwrapped to the innermost position (and that module's file).
    pub fn from_eval(file: &str, err: &EvalAltResult, sources: &SourceMap) -> Self {
        let mut file = file.to_string();
        let mut err = err;
        let mut trail = Vec::new();
        loop {
            match err {
                EvalAltResult::ErrorInFunctionCall(name, src, inner, _) => {
                    if !src.is_empty() {
                        file = src.clone();
                    }
                    trail.push(format!("in call to `{name}`"));
                    err = inner;
                }
                EvalAltResult::ErrorInModule(name, inner, _) => {
                    if !name.is_empty() {
                        file = sources.module_file(name).unwrap_or_else(|| name.clone());
                    }
                    trail.push(format!("in module `{name}`"));
                    err = inner;
                }
                _ => break,
            }
        }
        let mut message = describe(err);
        if !trail.is_empty() {
            trail.reverse();
            message = format!("{message} ({})", trail.join(", "));
        }
        Self::at(&file, err.position(), message, sources)
    }
}

/// The message of an innermost error, in the words a user needs.
fn describe(err: &EvalAltResult) -> String {
    match err {
        EvalAltResult::ErrorRuntime(value, _) => {
            value.clone().into_string().unwrap_or_else(|_| value.to_string())
        }
        EvalAltResult::ErrorTooManyOperations(_) => {
            "operation limit reached: the script ran too many operations (a runaway loop?); \
             raise it with --max-ops N"
                .to_string()
        }
        EvalAltResult::ErrorTerminated(_, _) => "interrupted".to_string(),
        EvalAltResult::ErrorFunctionNotFound(sig, _) => {
            format!("function not found: {sig} (see `relmo doc` or `:help` for signatures)")
        }
        other => {
            // rhai appends " (line x, position y)" to its messages; the position is shown
            // separately, so keep the first line without it.
            let text = other.to_string();
            let first = text.lines().next().unwrap_or_default();
            match first.rfind(" (line ") {
                Some(i) if first.ends_with(')') => first[..i].to_string(),
                _ => first.to_string(),
            }
        }
    }
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "{}:{}:{}: {}", self.file, l, c, self.message)?,
            (Some(l), None) => write!(f, "{}:{}: {}", self.file, l, self.message)?,
            _ => write!(f, "{}: {}", self.file, self.message)?,
        }
        if let (Some(l), Some(src)) = (self.line, &self.source_line) {
            let gutter = format!("{l}");
            write!(f, "\n {gutter} | {src}")?;
            if let Some(c) = self.column {
                // Keep tabs so the caret lines up under the same characters.
                let pad: String = src
                    .chars()
                    .take(c.saturating_sub(1))
                    .map(|ch| if ch == '\t' { '\t' } else { ' ' })
                    .collect();
                write!(f, "\n {} | {}^", " ".repeat(gutter.len()), pad)?;
            }
        }
        Ok(())
    }
}

/// Source texts by file name, so errors can quote the offending line.
#[derive(Debug, Default, Clone)]
pub struct SourceMap {
    files: HashMap<String, String>,
    modules: HashMap<String, String>,
}

impl SourceMap {
    /// Remember the text of `file`.
    pub fn insert(&mut self, file: &str, text: &str) {
        self.files.insert(file.to_string(), text.to_string());
    }

    /// Remember that module `name` was loaded from `file`.
    pub fn insert_module(&mut self, name: &str, file: &str, text: &str) {
        self.modules.insert(name.to_string(), file.to_string());
        self.insert(file, text);
    }

    fn module_file(&self, name: &str) -> Option<String> {
        self.modules.get(name).cloned()
    }

    fn line(&self, file: &str, line: usize) -> Option<String> {
        self.files.get(file)?.lines().nth(line.checked_sub(1)?).map(str::to_string)
    }
}

#[cfg(test)]
mod tests {
    use crate::script::{Relmo, Settings};
    use rhai::Scope;

    #[test]
    fn a_panicking_binding_is_a_positioned_internal_error() {
        let mut relmo = Relmo::new(Settings::default());
        reg!(&mut relmo.engine, "explode", ["float"], "Test only.", || {
            let v: Vec<f64> = Vec::new();
            Ok(v[3])
        });
        let err =
            relmo.eval("<t>", &mut Scope::new(), "let a = 1;\nlet b = explode();").unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(9)));
        assert!(err.message.starts_with("internal error in `explode`"), "{}", err.message);
        // The engine survives and keeps working.
        assert!(relmo.eval("<t>", &mut Scope::new(), "1 + 1").is_ok());
    }
}
