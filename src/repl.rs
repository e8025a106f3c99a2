//! The interactive REPL (rustyline): history, multi-line input, completion, hints, and
//! `:commands`. When stdin is not a terminal it reads plain lines, so a pipe can drive it.

use relmo::script::docs::{self, Found};
use relmo::script::limits::MAX_SCRIPT_BYTES;
use relmo::script::resolver::stdlib_names;
use relmo::script::Relmo;
use rhai::{Engine, Scope, AST};
use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::{Hinter, HistoryHinter};
use rustyline::validate::Validator;
use rustyline::{CompletionType, Config, Context, Editor, Helper};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::{BufRead, IsTerminal, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::rc::Rc;

const COMMANDS: &[&str] = &[":help", ":vars", ":load", ":clear", ":quit"];

const HELP: &str = "\
relmo REPL: type rhai expressions; values are printed. An open brace, bracket or call
continues on the next line (prompt `...>`); Ctrl-D or Ctrl-C there drops the open input.
`import \"units\" as u;` stays in force for the lines after it. Tab completes names; after
`x.` only the members of x's type.
  :help [word]   a function's signature and doc, a topic (frames, units), or a search of
                 names and doc text (everything without a word)
  :vars          variables of this session
  :load FILE     run a script into this session (its variables and functions stay)
  :clear         forget all variables, functions, checks and cached results
  :quit          leave (also Ctrl-D)
Ctrl-C cancels the running evaluation or the current input.";

/// True when `text` fails to parse only because it ends too early (an open brace, bracket
/// or call): then the REPL waits for more lines. An error before the end is a real error.
pub fn is_incomplete(parser: &Engine, text: &str) -> bool {
    match parser.compile(text) {
        Ok(_) => false,
        Err(e) => {
            let pos = e.position();
            let Some(line) = pos.line() else { return true };
            let lines: Vec<&str> = text.trim_end().lines().collect();
            let last = lines.len().max(1);
            let last_len = lines.last().map_or(0, |l| l.chars().count());
            line > last || (line == last && pos.position().unwrap_or(usize::MAX) > last_len)
        }
    }
}

/// What completion knows of a variable in scope.
#[derive(Debug, Clone, PartialEq)]
struct Var {
    name: String,
    /// The type name scripts see (`Kepler`, `map`, `f64`).
    type_name: String,
    /// The keys of an object map.
    keys: Vec<String>,
}

struct ReplHelper {
    words: Vec<String>,
    vars: Rc<RefCell<Vec<Var>>>,
    /// Members (getters and methods) of each type, by type name.
    members: BTreeMap<String, Vec<String>>,
    hinter: HistoryHinter,
}

impl Helper for ReplHelper {}
impl Highlighter for ReplHelper {}
// Open input is gathered by the read loop (which shows the `...>` prompt), not by rustyline.
impl Validator for ReplHelper {}

impl Hinter for ReplHelper {
    type Hint = String;
    fn hint(&self, line: &str, pos: usize, ctx: &Context<'_>) -> Option<String> {
        self.hinter.hint(line, pos, ctx)
    }
}

/// Other names of a type in rhai's metadata (a float is `f64` as a value, `float` in
/// signatures).
fn type_aliases(type_name: &str) -> &'static [&'static str] {
    match type_name {
        "f64" | "float" => &["f64", "float"],
        "i64" | "int" => &["i64", "int"],
        "string" | "ImmutableString" => &["string", "ImmutableString"],
        "array" | "Array" => &["array", "Array"],
        "map" | "Map" => &["map", "Map"],
        _ => &[],
    }
}

impl ReplHelper {
    /// The completions after `ident.` when `ident` is a variable in scope: the members of its
    /// type (and the keys of a map). `None` when `ident` is not a variable.
    fn members_of(&self, ident: &str) -> Option<Vec<String>> {
        let vars = self.vars.borrow();
        let var = vars.iter().find(|v| v.name == ident)?;
        let mut names = var.keys.clone();
        let aliases = type_aliases(&var.type_name);
        let types = if aliases.is_empty() { &[var.type_name.as_str()][..] } else { aliases };
        for t in types {
            names.extend(self.members.get(*t).into_iter().flatten().cloned());
        }
        Some(names)
    }
}

/// The identifier that ends `text` (empty if none, or a number).
fn trailing_identifier(text: &str) -> &str {
    let start = text
        .char_indices()
        .rev()
        .find(|(_, c)| !(c.is_alphanumeric() || *c == '_'))
        .map_or(0, |(i, c)| i + c.len_utf8());
    let ident = &text[start..];
    if ident.starts_with(|c: char| c.is_ascii_digit()) {
        ""
    } else {
        ident
    }
}

impl Completer for ReplHelper {
    type Candidate = Pair;
    fn complete(
        &self,
        line: &str,
        pos: usize,
        _: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let head = &line[..pos];
        let start = head
            .char_indices()
            .rev()
            .find(|(_, c)| !(c.is_alphanumeric() || *c == '_' || *c == ':'))
            .map_or(0, |(i, c)| i + c.len_utf8());
        let word = &head[start..];
        let in_import =
            head[..start].trim_end().ends_with("import \"") || head[..start].ends_with('"');
        let member_of = head[..start].strip_suffix('.').map(trailing_identifier);
        let pool: Vec<String> = if in_import {
            stdlib_names().map(String::from).collect()
        } else if word.starts_with(':') {
            COMMANDS.iter().map(|s| s.to_string()).collect()
        } else if let Some(members) = member_of.and_then(|v| self.members_of(v)) {
            members
        } else {
            self.vars
                .borrow()
                .iter()
                .map(|v| v.name.clone())
                .chain(self.words.iter().cloned())
                .collect()
        };
        let mut out: Vec<Pair> = pool
            .into_iter()
            .filter(|w| w.starts_with(word))
            .map(|w| Pair { display: w.clone(), replacement: w })
            .collect();
        out.sort_by(|a, b| a.display.cmp(&b.display));
        out.dedup_by(|a, b| a.display == b.display);
        Ok((start, out))
    }
}

/// One REPL session: a scope, the functions defined so far and the imports in force.
struct Session {
    relmo: Relmo,
    scope: Scope<'static>,
    functions: AST,
    /// The top-level `import` statements of earlier lines, run again before each line (a
    /// module imported by one evaluation is gone after it), at most one per alias.
    imports: Vec<String>,
    imports_ast: AST,
}

/// Imports kept at once (rhai's module limit bounds them anyway).
const MAX_IMPORTS: usize = 64;

/// The top-level `import ...;` statements of `code`, as written (strings and comments are
/// skipped, so an `import` inside them or inside a block is not one).
fn import_statements(code: &str) -> Vec<String> {
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut depth, mut start) = (0, 0i32, None::<usize>);
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'"' | b'`' | b'\'' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                let mut level = 0;
                while i < bytes.len() {
                    if bytes[i..].starts_with(b"/*") {
                        level += 1;
                        i += 1;
                    } else if bytes[i..].starts_with(b"*/") {
                        level -= 1;
                        i += 1;
                        if level == 0 {
                            break;
                        }
                    }
                    i += 1;
                }
            }
            b'{' | b'(' | b'[' => depth += 1,
            b'}' | b')' | b']' => depth -= 1,
            b';' if depth == 0 => {
                if let Some(s) = start.take() {
                    out.push(code[s..=i].to_string());
                }
            }
            _ if depth == 0
                && start.is_none()
                && bytes[i..].starts_with(b"import")
                && (i == 0 || !ident(bytes[i - 1]))
                && !bytes.get(i + 6).is_some_and(|b| ident(*b)) =>
            {
                start = Some(i);
            }
            _ => {}
        }
        i += 1;
    }
    if let Some(s) = start {
        out.push(format!("{};", code[s..].trim_end()));
    }
    out
}

/// The alias of an import statement (`import "units" as u;` is `u`), or its text.
fn import_alias(statement: &str) -> String {
    let body = statement.trim_end().trim_end_matches(';').trim_end();
    match body.rsplit_once(" as ") {
        Some((_, alias)) if !alias.contains('"') => alias.trim().to_string(),
        _ => body.to_string(),
    }
}

enum Step {
    Continue,
    Quit,
}

impl Session {
    /// The variables in scope with their type names (and a map's keys), for completion.
    fn vars(&self) -> Vec<Var> {
        self.scope
            .iter_raw()
            .map(|(n, _, v)| Var {
                name: n.to_string(),
                type_name: self.relmo.engine.map_type_name(v.type_name()).to_string(),
                keys: v
                    .read_lock::<rhai::Map>()
                    .map(|m| m.keys().map(|k| k.to_string()).collect())
                    .unwrap_or_default(),
            })
            .collect()
    }

    /// Keep the imports of an input that ran, replacing earlier ones of the same alias.
    fn keep_imports(&mut self, code: &str) {
        let new = import_statements(code);
        if new.is_empty() {
            return;
        }
        for statement in new {
            let alias = import_alias(&statement);
            self.imports.retain(|s| import_alias(s) != alias);
            self.imports.push(statement);
        }
        if self.imports.len() > MAX_IMPORTS {
            self.imports.drain(..self.imports.len() - MAX_IMPORTS);
        }
        match self.relmo.compile("<repl imports>", &self.imports.join("\n")) {
            Ok(ast) => self.imports_ast = ast,
            Err(e) => {
                eprintln!("error: the imports could not be kept: {e}");
                self.imports.clear();
                self.imports_ast = AST::empty();
            }
        }
    }

    /// Evaluate one complete input (code or a `:command`), printing the value or the error.
    fn handle(&mut self, input: &str) -> Step {
        let trimmed = input.trim();
        if trimmed.is_empty() {
            return Step::Continue;
        }
        if let Some(cmd) = trimmed.strip_prefix(':') {
            return self.command(cmd);
        }
        self.run_code("<repl>", input);
        Step::Continue
    }

    fn run_code(&mut self, label: &str, code: &str) {
        let ast = match self.relmo.compile(label, code) {
            Ok(ast) => ast,
            Err(e) => {
                eprintln!("error: {e}");
                return;
            }
        };
        // Functions defined on earlier lines stay callable: merge them in, then keep only
        // the functions of the merged AST for the next line.
        // The imports of earlier lines run first, so that their aliases are in force.
        let merged = self.functions.merge(&ast);
        let mut run = self.imports_ast.merge(&merged);
        run.set_source(label);
        match self.relmo.eval_ast(label, &mut self.scope, &run) {
            Ok(v) => {
                let text = self.relmo.show(&v);
                if !text.is_empty() {
                    println!("{text}");
                }
                self.keep_imports(code);
            }
            Err(e) => eprintln!("error: {e}"),
        }
        self.functions = merged.clone_functions_only();
    }

    fn command(&mut self, cmd: &str) -> Step {
        let (name, arg) = cmd.split_once(char::is_whitespace).unwrap_or((cmd, ""));
        let arg = arg.trim();
        match name {
            "quit" | "q" | "exit" => return Step::Quit,
            "help" | "h" => {
                let functions = self.relmo.functions();
                if arg.is_empty() {
                    println!("{HELP}\n\nFunctions:\n{}", docs::everything(&functions));
                } else {
                    let named: Vec<_> = functions.iter().filter(|f| f.name == arg).collect();
                    if named.is_empty() || docs::topic(arg).is_some() {
                        match docs::search(&functions, arg) {
                            Found::Text(text) => println!("{}", text.trim_end()),
                            Found::Nothing { nearest } => {
                                println!("{}", docs::nothing_message(arg, &nearest))
                            }
                        }
                    }
                    for f in named {
                        println!("{}", f.signature);
                        for line in f.doc.lines() {
                            println!("    {line}");
                        }
                    }
                }
            }
            "vars" => {
                let mut vars: Vec<_> = self.scope.iter_raw().collect();
                vars.sort_by(|a, b| a.0.cmp(b.0));
                for (n, constant, v) in vars {
                    let kind = if constant { "const" } else { "let" };
                    let text = self.relmo.show(v).replace('\n', " ");
                    println!(
                        "{kind} {n}: {} = {text}",
                        self.relmo.engine.map_type_name(v.type_name())
                    );
                }
            }
            "load" => {
                if arg.is_empty() {
                    eprintln!("usage: :load FILE");
                } else {
                    let path = PathBuf::from(arg);
                    match Relmo::read(&path) {
                        Ok(text) => {
                            self.relmo.set_script_file(Some(&path));
                            self.run_code(&path.display().to_string(), &text);
                            self.relmo.set_script_file(None);
                        }
                        Err(e) => eprintln!("error: {e}"),
                    }
                }
            }
            "clear" => {
                self.scope.clear();
                self.functions = AST::empty();
                self.imports.clear();
                self.imports_ast = AST::empty();
                self.relmo.clear();
                println!("cleared");
            }
            other => eprintln!("unknown command :{other} (try :help)"),
        }
        Step::Continue
    }
}

fn history_path() -> Option<PathBuf> {
    let data = std::env::var_os("XDG_DATA_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")))?;
    let dir = data.join("relmo");
    std::fs::create_dir_all(&dir).ok()?;
    Some(dir.join("history.txt"))
}

/// Run the REPL until `:quit` or end of input.
pub fn run(relmo: Relmo) -> ExitCode {
    let flag = relmo.interrupt.clone();
    // Ctrl-C while a script runs stops it at its next operation, or native work at its next
    // poll; at the prompt rustyline handles the key itself.
    let _ = ctrlc::set_handler(move || flag.raise());
    let words: Vec<String> = relmo
        .functions()
        .into_iter()
        .map(|f| f.name)
        .chain(stdlib_names().map(String::from))
        .chain(
            [
                "let", "const", "fn", "for", "while", "loop", "if", "else", "return", "import",
                "print",
            ]
            .map(String::from),
        )
        .collect();
    let mut session = Session {
        relmo,
        scope: Scope::new(),
        functions: AST::empty(),
        imports: Vec::new(),
        imports_ast: AST::empty(),
    };
    if std::io::stdin().is_terminal() {
        interactive(&mut session, words)
    } else {
        piped(&mut session)
    }
}

/// One line of piped input: its text, or why it is skipped.
enum Line {
    Text(String),
    End,
    Skipped(String),
}

/// Read one line (at most [`MAX_SCRIPT_BYTES`]) from `input`. A line that is not UTF-8 or too
/// long is skipped with the reason, so the rest of the input is still evaluated.
fn read_line(input: &mut impl BufRead, number: usize) -> Line {
    let mut bytes = Vec::new();
    let limit = MAX_SCRIPT_BYTES as u64 + 1;
    match input.by_ref().take(limit).read_until(b'\n', &mut bytes) {
        Ok(0) => return Line::End,
        Ok(_) => {}
        Err(e) => return Line::Skipped(format!("<repl>: input line {number}: {e}")),
    }
    if bytes.len() > MAX_SCRIPT_BYTES {
        // Drop the rest of the line without holding it.
        let mut rest = Vec::new();
        while input.by_ref().take(1 << 16).read_until(b'\n', &mut rest).is_ok_and(|n| n > 0) {
            if rest.ends_with(b"\n") {
                break;
            }
            rest.clear();
        }
        return Line::Skipped(format!(
            "<repl>: input line {number} is longer than the limit of {MAX_SCRIPT_BYTES} bytes; \
             skipped"
        ));
    }
    while bytes.last().is_some_and(|b| *b == b'\n' || *b == b'\r') {
        bytes.pop();
    }
    match String::from_utf8(bytes) {
        Ok(text) => Line::Text(text),
        Err(e) => Line::Skipped(format!(
            "<repl>: input line {number} is not valid UTF-8 (byte {:#04x} at offset {}); skipped",
            e.as_bytes()[e.utf8_error().valid_up_to()],
            e.utf8_error().valid_up_to()
        )),
    }
}

/// Add `line` to the open input: the whole input once it is complete (or a `:` command),
/// None while it is still open or after it passed the size limit (dropped, with a message).
fn gather(parser: &Engine, buffer: &mut String, line: &str) -> Option<String> {
    if buffer.len() + line.len() > MAX_SCRIPT_BYTES {
        eprintln!(
            "error: <repl>: unfinished input longer than the limit of {MAX_SCRIPT_BYTES} bytes; \
             dropped"
        );
        buffer.clear();
        return None;
    }
    buffer.push_str(line);
    buffer.push('\n');
    if !buffer.trim_start().starts_with(':') && is_incomplete(parser, buffer) {
        return None;
    }
    Some(std::mem::take(buffer))
}

fn piped(session: &mut Session) -> ExitCode {
    let parser = Engine::new_raw();
    let mut buffer = String::new();
    let mut input = std::io::stdin().lock();
    for number in 1.. {
        let line = match read_line(&mut input, number) {
            Line::Text(line) => line,
            Line::End => break,
            Line::Skipped(why) => {
                eprintln!("error: {why}");
                continue;
            }
        };
        let Some(input) = gather(&parser, &mut buffer, &line) else {
            continue;
        };
        let step = session.handle(&input);
        let _ = std::io::stdout().flush();
        if let Step::Quit = step {
            return ExitCode::SUCCESS;
        }
    }
    if !buffer.trim().is_empty() {
        session.handle(&buffer);
    }
    ExitCode::SUCCESS
}

fn interactive(session: &mut Session, words: Vec<String>) -> ExitCode {
    let config = Config::builder()
        .max_history_size(10_000)
        .map(|b| b.auto_add_history(false).completion_type(CompletionType::List).build());
    let Ok(config) = config else { return piped(session) };
    let Ok(mut editor) =
        Editor::<ReplHelper, rustyline::history::DefaultHistory>::with_config(config)
    else {
        return piped(session);
    };
    let vars = Rc::new(RefCell::new(Vec::new()));
    editor.set_helper(Some(ReplHelper {
        words,
        vars: vars.clone(),
        members: docs::members(&session.relmo.engine),
        hinter: HistoryHinter::new(),
    }));
    let history = history_path();
    if let Some(h) = &history {
        let _ = editor.load_history(h);
    }
    println!(
        "relmo {} — relative-motion REPL. :help for help, :quit to leave.",
        env!("CARGO_PKG_VERSION")
    );
    let parser = Engine::new_raw();
    let mut buffer = String::new();
    let mut bad_inputs = 0;
    loop {
        let prompt = if buffer.is_empty() { "relmo> " } else { "...> " };
        match editor.readline(prompt) {
            Ok(line) => {
                bad_inputs = 0;
                let Some(input) = gather(&parser, &mut buffer, &line) else {
                    continue;
                };
                let _ = editor.add_history_entry(input.trim_end());
                if let Step::Quit = session.handle(&input) {
                    break;
                }
                *vars.borrow_mut() = session.vars();
            }
            // Ctrl-C drops the line (and any open input); Ctrl-D in open input drops that,
            // at the prompt it leaves.
            Err(ReadlineError::Interrupted) => buffer.clear(),
            Err(ReadlineError::Eof) if !buffer.is_empty() => {
                buffer.clear();
                println!("(open input dropped)");
            }
            Err(ReadlineError::Eof) => break,
            // Bytes that are not UTF-8 (a paste from elsewhere): drop them, keep the session.
            Err(ReadlineError::Io(e)) if e.kind() == std::io::ErrorKind::InvalidData => {
                eprintln!("error: the input was not valid UTF-8; it was dropped");
                bad_inputs += 1;
                if bad_inputs > 100 {
                    eprintln!("error: the terminal keeps sending invalid input; leaving");
                    break;
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                break;
            }
        }
    }
    if let Some(h) = &history {
        let _ = editor.save_history(h);
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::{import_alias, import_statements, trailing_identifier};

    #[test]
    fn top_level_imports_are_found_and_others_are_not() {
        let code = "import \"units\" as u; let s = \"import x\"; // import y;\n\
                    fn f() { import \"a\" as a; 1 }\n/* import \"b\" as b; */ import \"c\" as c";
        assert_eq!(import_statements(code), ["import \"units\" as u;", "import \"c\" as c;"]);
        assert_eq!(import_alias("import \"units\" as u;"), "u");
        assert_eq!(import_alias("import \"units\";"), "import \"units\"");
        assert!(import_statements("let important = 1;").is_empty());
    }

    #[test]
    fn the_identifier_before_a_dot_is_found() {
        assert_eq!(trailing_identifier("let p = c"), "c");
        assert_eq!(trailing_identifier("f(orbit_2"), "orbit_2");
        assert_eq!(trailing_identifier("1"), "");
    }
}
