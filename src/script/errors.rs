//! Errors across the script edge. A binding raises a typed [`Failure`] (the function and the
//! [`Cause`]: a core, shooting, plot or output error, or a usage message) inside rhai's
//! `ErrorRuntime`; [`guard`] names the function and catches panics; [`ScriptError`] prints
//! `file:line:col: message`, the source line and a caret under the column, and keeps the
//! typed failure for Rust callers.

use crate::astro;
use crate::astro::control::shooting::ShootingFailure;
use crate::astro::interrupt::Stop;
use crate::output::OutputError;
use crate::plot::PlotError;
use rhai::{Dynamic, EvalAltResult, ParseError, Position};
use std::cell::Cell;
use std::collections::HashMap;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::rc::Rc;

/// The result type of every registered function.
pub type RhaiResult<T> = Result<T, Box<EvalAltResult>>;

/// Why a binding failed, typed so that Rust callers of [`Relmo`](super::Relmo) can match on
/// it ([`ScriptError::failure`]).
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Cause {
    /// An error of the domain core.
    Core(astro::Error),
    /// Single shooting failed; the Newton iterates are kept.
    Shooting(ShootingFailure),
    /// A figure could not be drawn or written.
    Plot(Rc<PlotError>),
    /// An output file could not be named or written.
    Output(Rc<OutputError>),
    /// A bad argument or option, in words.
    Usage(String),
    /// A panic inside a binding: a relmo bug.
    Internal(String),
}

impl From<astro::Error> for Cause {
    fn from(e: astro::Error) -> Self {
        Cause::Core(e)
    }
}

impl From<ShootingFailure> for Cause {
    fn from(e: ShootingFailure) -> Self {
        Cause::Shooting(e)
    }
}

impl From<PlotError> for Cause {
    fn from(e: PlotError) -> Self {
        Cause::Plot(Rc::new(e))
    }
}

impl From<OutputError> for Cause {
    fn from(e: OutputError) -> Self {
        Cause::Output(Rc::new(e))
    }
}

/// The error value a binding raises: the script function and the cause. It travels inside
/// rhai's `ErrorRuntime`, so a script's `catch (e)` receives it (its text is the message) and
/// a Rust caller gets it back typed from [`ScriptError::failure`].
#[derive(Debug, Clone)]
pub struct Failure {
    /// The script function that failed; [`guard`] fills it in (empty for operators).
    pub function: &'static str,
    /// What went wrong.
    pub cause: Cause,
}

impl Failure {
    /// The core error, if the core failed.
    pub fn core(&self) -> Option<&astro::Error> {
        match &self.cause {
            Cause::Core(e) => Some(e),
            Cause::Shooting(s) => Some(&s.error),
            _ => None,
        }
    }
}

/// Whether `message` already starts with the function's name (`"lqr: ..."`,
/// `"cross needs ..."`, ``"`cost_primal` exists ..."``), so the name is not repeated.
fn names(message: &str, function: &str) -> bool {
    message
        .trim_start_matches('`')
        .strip_prefix(function)
        .is_some_and(|rest| !rest.starts_with(|c: char| c.is_alphanumeric() || c == '_'))
}

impl fmt::Display for Failure {
    /// The binding's own words (usage, plot and output errors) are prefixed with the function
    /// name; the core's errors are shown as the core words them, since their text already says
    /// what failed ("singular geometric element set: ...") and the position shows the call.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match &self.cause {
            Cause::Core(astro::Error::Stopped(stop)) => return write!(f, "{}", stopped(stop)),
            Cause::Core(e) => return write!(f, "{e}"),
            Cause::Shooting(e) => return write!(f, "{e}"),
            Cause::Internal(what) => {
                return write!(
                    f,
                    "internal error in `{}`: {what} (this is a relmo bug; please report it)",
                    self.function
                )
            }
            Cause::Plot(e) => e.to_string(),
            Cause::Output(e) => e.to_string(),
            Cause::Usage(m) => m.clone(),
        };
        if self.function.is_empty() || names(&text, self.function) {
            write!(f, "{text}")
        } else {
            write!(f, "{}: {text}", self.function)
        }
    }
}

/// The words for work stopped from outside, with what to change.
pub fn stopped(stop: &Stop) -> String {
    match stop {
        Stop::Interrupted => "interrupted".to_string(),
        Stop::TimeLimit { .. } => format!("{stop}: raise it with --timeout SECONDS"),
        Stop::OperationLimit { .. } => format!(
            "{stop}: the script and the native work it started ran too many operations (a \
             runaway loop?); raise it with --max-ops N"
        ),
        Stop::MemoryLimit { .. } => {
            format!("{stop}: the script holds too much data; raise it with --max-memory GIB")
        }
    }
}

/// Raise `cause` as a script error; rhai fills in the call position, [`guard`] the function.
pub fn raise(cause: Cause) -> Box<EvalAltResult> {
    let failure = Failure { function: "", cause };
    Box::new(EvalAltResult::ErrorRuntime(Dynamic::from(failure), Position::NONE))
}

/// A bad argument or option, in words (the function name is added by [`guard`]).
pub fn runtime_error(message: impl Into<String>) -> Box<EvalAltResult> {
    raise(Cause::Usage(message.into()))
}

/// Extension to turn typed results (core, shooting, plot, output errors) into script results
/// with `?`, keeping the typed error.
pub trait IntoScript<T> {
    /// Map the error into a script error.
    fn script(self) -> RhaiResult<T>;
}

impl<T, E: Into<Cause>> IntoScript<T> for Result<T, E> {
    fn script(self) -> RhaiResult<T> {
        self.map_err(|e| raise(e.into()))
    }
}

thread_local! {
    /// How many guarded bodies are running on this thread (the panic hook stays quiet then:
    /// the panic becomes a positioned script error).
    static GUARDED: Cell<usize> = const { Cell::new(0) };
}

/// Whether a guarded binding body is running on this thread: a panic there is caught and
/// reported as an internal script error.
pub fn inside_guard() -> bool {
    GUARDED.with(Cell::get) > 0
}

struct Entered;

impl Entered {
    fn new() -> Self {
        GUARDED.with(|g| g.set(g.get() + 1));
        Entered
    }
}

impl Drop for Entered {
    fn drop(&mut self) {
        GUARDED.with(|g| g.set(g.get().saturating_sub(1)));
    }
}

fn run_guarded<T>(
    name: &'static str,
    name_errors: bool,
    body: impl FnOnce() -> RhaiResult<T>,
) -> RhaiResult<T> {
    let outcome = {
        let _entered = Entered::new();
        catch_unwind(AssertUnwindSafe(body))
    };
    match outcome {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(mut err)) => {
            if name_errors {
                if let EvalAltResult::ErrorRuntime(value, _) = err.as_mut() {
                    if let Some(mut f) = value.write_lock::<Failure>() {
                        if f.function.is_empty() {
                            f.function = name;
                        }
                    }
                }
            }
            Err(err)
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            Err(Box::new(EvalAltResult::ErrorRuntime(
                Dynamic::from(Failure { function: name, cause: Cause::Internal(what) }),
                Position::NONE,
            )))
        }
    }
}

/// Run a binding body, naming the function in its errors and turning a panic into an
/// "internal error" script error, so a bug in a binding never takes down the REPL; rhai
/// attaches the call position.
pub fn guard<T>(name: &'static str, body: impl FnOnce() -> RhaiResult<T>) -> RhaiResult<T> {
    run_guarded(name, true, body)
}

/// [`guard`] for operators and indexers: their messages name the operands themselves
/// ("Vec + Vec: lengths differ"), so only a panic is named (by `op`).
pub fn guard_operator<T>(op: &'static str, body: impl FnOnce() -> RhaiResult<T>) -> RhaiResult<T> {
    run_guarded(op, false, body)
}

/// A place past the last line or column rhai counts (65535).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beyond {
    /// Somewhere after line 65535.
    Line,
    /// Somewhere after column 65535 of the line.
    Column,
}

impl fmt::Display for Beyond {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Beyond::Line => write!(f, "beyond line {RHAI_MAX}"),
            Beyond::Column => write!(f, "beyond column {RHAI_MAX}"),
        }
    }
}

/// A script failure ready to print: where, what, and the offending line.
#[derive(Debug, Clone)]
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
    /// When the place is past what rhai counts (line or column 65535) and could not be found
    /// in the source.
    pub beyond: Option<Beyond>,
    /// The typed error a binding raised, if a binding failed (not for syntax errors, rhai's
    /// own errors or a script's `throw`).
    pub failure: Option<Box<Failure>>,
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
            beyond: None,
            failure: None,
        }
    }

    fn at(file: &str, pos: Position, message: String, sources: &SourceMap) -> Self {
        let message = readable_numbers(&message);
        let (mut line, mut column) = (pos.line(), pos.position());
        let mut beyond = None;
        // rhai counts lines and columns in 16 bits and stops at the largest: the real place
        // is at or after it. Look for the name the message is about there; else say so.
        let text = sources.files.get(file).map(String::as_str).unwrap_or_default();
        let token = subject(&message);
        if line == Some(RHAI_MAX) {
            match token.and_then(|t| find_after_line(text, t, column)) {
                Some(l) => line = Some(l),
                None => (line, column, beyond) = (None, None, Some(Beyond::Line)),
            }
        }
        if column == Some(RHAI_MAX) {
            let src = line.and_then(|l| sources.line(file, l)).unwrap_or_default();
            match token.and_then(|t| find_after_column(&src, t)) {
                Some(c) => column = Some(c),
                None => (column, beyond) = (None, Some(Beyond::Column)),
            }
        }
        let source_line = line.and_then(|l| sources.line(file, l));
        ScriptError {
            file: file.to_string(),
            line,
            column,
            message,
            source_line,
            beyond,
            failure: None,
        }
    }

    /// The core error behind this failure, if the domain core raised it.
    pub fn core_error(&self) -> Option<&astro::Error> {
        self.failure.as_deref().and_then(Failure::core)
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
                    if name.starts_with("anon$") {
                        trail.push("in a closure".to_string());
                    } else {
                        trail.push(format!("in call to `{name}`"));
                    }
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
        let mut out = Self::at(&file, err.position(), message, sources);
        if let EvalAltResult::ErrorRuntime(value, _) = err {
            out.failure = value.clone().try_cast::<Failure>().map(Box::new);
        }
        out
    }
}

/// The message of an innermost error, in the words a user needs.
fn describe(err: &EvalAltResult) -> String {
    match err {
        EvalAltResult::ErrorRuntime(value, _) => match value.clone().try_cast::<Failure>() {
            Some(failure) => failure.to_string(),
            None => value.clone().into_string().unwrap_or_else(|_| value.to_string()),
        },
        EvalAltResult::ErrorTooManyOperations(_) => {
            "operation limit reached: the script ran too many operations (a runaway loop?); \
             raise it with --max-ops N"
                .to_string()
        }
        EvalAltResult::ErrorTerminated(token, _) => token
            .clone()
            .try_cast::<Stop>()
            .map_or_else(|| "interrupted".to_string(), |s| stopped(&s)),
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
        let beyond = self.beyond.map(|b| format!("{b}: ")).unwrap_or_default();
        match (self.line, self.column) {
            (Some(l), Some(c)) => write!(f, "{}:{}:{}: {}", self.file, l, c, self.message)?,
            (Some(l), None) => write!(f, "{}:{}: {beyond}{}", self.file, l, self.message)?,
            _ => write!(f, "{}: {beyond}{}", self.file, self.message)?,
        }
        if let (Some(l), Some(src), Some(c)) = (self.line, &self.source_line, self.column) {
            let gutter = format!("{l}");
            let (shown, at) = excerpt(src, c);
            write!(f, "\n {gutter} | {shown}")?;
            // Keep tabs so the caret lines up under the same characters.
            let pad: String =
                shown.chars().take(at).map(|ch| if ch == '\t' { '\t' } else { ' ' }).collect();
            write!(f, "\n {} | {}^", " ".repeat(gutter.len()), pad)?;
        }
        Ok(())
    }
}

/// `message` with every number of more than 17 digits (`1e300` printed in full by `{}`,
/// `1e-300` as 300 zeros) written short (`1e300`); text inside double quotes (names the
/// user gave) is left alone.
fn readable_numbers(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    let mut out = String::with_capacity(message.len());
    let (mut i, mut quoted) = (0, false);
    while i < chars.len() {
        let c = chars[i];
        let starts_number = c.is_ascii_digit() && (i == 0 || !chars[i - 1].is_alphanumeric());
        if quoted || !starts_number {
            quoted ^= c == '"';
            out.push(c);
            i += 1;
            continue;
        }
        let end = (i..chars.len())
            .find(|&j| !(chars[j].is_ascii_digit() || chars[j] == '.'))
            .unwrap_or(chars.len());
        let token: String = chars[i..end].iter().collect();
        let digits = token.chars().filter(char::is_ascii_digit).count();
        let exponent = chars.get(end).is_some_and(|c| *c == 'e' || *c == 'E');
        match token.parse::<f64>() {
            Ok(x) if digits > 17 && !exponent => out.push_str(&super::checks::fmt_num(x)),
            _ => out.push_str(&token),
        }
        i = end;
    }
    out
}

/// The largest line or column rhai counts (16 bits); a place at it may lie further on.
const RHAI_MAX: usize = u16::MAX as usize;

/// Characters of a quoted source line shown on either side of the column.
const EXCERPT_HALF: usize = 60;

/// The part of `line` to quote around 1-based column `column` (at most about 120 characters,
/// with `...` where it is cut) and the caret's 0-based character offset in it.
fn excerpt(line: &str, column: usize) -> (String, usize) {
    let chars: Vec<char> = line.chars().collect();
    let at = column.saturating_sub(1).min(chars.len());
    if chars.len() <= 2 * EXCERPT_HALF {
        return (line.to_string(), at);
    }
    let start = at.saturating_sub(EXCERPT_HALF);
    let end = (at + EXCERPT_HALF).min(chars.len());
    let mut shown = String::new();
    if start > 0 {
        shown.push_str("...");
    }
    shown.extend(&chars[start..end]);
    if end < chars.len() {
        shown.push_str("...");
    }
    (shown, at - start + if start > 0 { 3 } else { 0 })
}

/// The name a message is about (`Variable not found: x`, `function not found: f (i64)`,
/// `Unexpected '*'`).
fn subject(message: &str) -> Option<&str> {
    if let Some(rest) = message.strip_prefix("Unexpected '") {
        return rest.split_once('\'').map(|(token, _)| token).filter(|t| !t.is_empty());
    }
    let rest = &message[message.find("not found: ")? + "not found: ".len()..];
    let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
    (end > 0).then(|| &rest[..end])
}

/// The one line at or after line 65535 where `token` starts at `column` (as rhai counted
/// it), if exactly one does.
fn find_after_line(text: &str, token: &str, column: Option<usize>) -> Option<usize> {
    let column = column?;
    let mut hits = text.lines().enumerate().skip(RHAI_MAX - 1).filter(|(_, l)| {
        if column == RHAI_MAX {
            find_after_column(l, token).is_some()
        } else {
            starts_at(l, column - 1, token)
        }
    });
    let (i, _) = hits.next()?;
    hits.next().is_none().then_some(i + 1)
}

/// The one 1-based column at or after 65535 of `line` where `token` starts, if exactly one.
fn find_after_column(line: &str, token: &str) -> Option<usize> {
    let chars: Vec<char> = line.chars().collect();
    let word = |i: usize| chars.get(i).is_some_and(|c| c.is_alphanumeric() || *c == '_');
    let mut hits = (RHAI_MAX - 1..chars.len()).filter(|&i| {
        chars[i..].iter().take(token.chars().count()).copied().eq(token.chars())
            && !word(i + token.chars().count())
            && (i == 0 || !word(i - 1))
    });
    let i = hits.next()?;
    hits.next().is_none().then_some(i + 1)
}

/// Whether `token` starts at 0-based character `at` of `line` as a whole word.
fn starts_at(line: &str, at: usize, token: &str) -> bool {
    let mut rest = line.chars().skip(at);
    token.chars().all(|t| rest.next() == Some(t))
        && !rest.next().is_some_and(|c| c.is_alphanumeric() || c == '_')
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
    fn long_numbers_in_messages_are_written_short() {
        let huge = format!("Psi(t = {}) has condition number inf", 1e300);
        assert_eq!(super::readable_numbers(&huge), "Psi(t = 1e300) has condition number inf");
        let tiny = format!("mu = {} and -{}", 1e-300, 2.5e-30);
        assert_eq!(super::readable_numbers(&tiny), "mu = 1e-300 and -2.5e-30");
        let kept =
            "t = 3.25, n = 1000000, file \"123456789012345678901.svg\", x1e5 12345678901234567";
        assert_eq!(super::readable_numbers(kept), kept);
    }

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
