//! The interactive REPL (rustyline): history, multi-line input, completion, hints, and
//! `:commands`. When stdin is not a terminal it reads plain lines, so a pipe can drive it.

use relmo::script::limits::MAX_SCRIPT_BYTES;
use relmo::script::resolver::stdlib_names;
use relmo::script::Relmo;
use rhai::{Engine, Scope, AST};
use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::{Hinter, HistoryHinter};
use rustyline::validate::{ValidationContext, ValidationResult, Validator};
use rustyline::{Config, Context, Editor, Helper};
use std::cell::RefCell;
use std::io::{BufRead, IsTerminal, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::rc::Rc;

const COMMANDS: &[&str] = &[":help", ":vars", ":load", ":clear", ":quit"];

const HELP: &str = "\
relmo REPL: type rhai expressions; values are printed.
  :help [name]   signature and doc of a function (all functions without a name)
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

struct ReplHelper {
    parser: Engine,
    words: Vec<String>,
    vars: Rc<RefCell<Vec<String>>>,
    hinter: HistoryHinter,
}

impl Helper for ReplHelper {}
impl Highlighter for ReplHelper {}

impl Hinter for ReplHelper {
    type Hint = String;
    fn hint(&self, line: &str, pos: usize, ctx: &Context<'_>) -> Option<String> {
        self.hinter.hint(line, pos, ctx)
    }
}

impl Validator for ReplHelper {
    fn validate(&self, ctx: &mut ValidationContext) -> rustyline::Result<ValidationResult> {
        let input = ctx.input();
        if input.trim_start().starts_with(':') || !is_incomplete(&self.parser, input) {
            Ok(ValidationResult::Valid(None))
        } else {
            Ok(ValidationResult::Incomplete)
        }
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
        let pool: Vec<String> = if in_import {
            stdlib_names().map(String::from).collect()
        } else if word.starts_with(':') {
            COMMANDS.iter().map(|s| s.to_string()).collect()
        } else {
            self.vars.borrow().iter().cloned().chain(self.words.iter().cloned()).collect()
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

/// One REPL session: a scope and the functions defined so far.
struct Session {
    relmo: Relmo,
    scope: Scope<'static>,
    functions: AST,
}

enum Step {
    Continue,
    Quit,
}

impl Session {
    fn var_names(&self) -> Vec<String> {
        self.scope.iter_raw().map(|(n, _, _)| n.to_string()).collect()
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
        let merged = self.functions.merge(&ast);
        match self.relmo.eval_ast(label, &mut self.scope, &merged) {
            Ok(v) => {
                let text = self.relmo.show(&v);
                if !text.is_empty() {
                    println!("{text}");
                }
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
                if arg.is_empty() {
                    println!("{HELP}\n\nFunctions:\n{}", self.relmo.doc(None));
                } else {
                    let fns: Vec<_> =
                        self.relmo.functions().into_iter().filter(|f| f.name == arg).collect();
                    if fns.is_empty() {
                        let near = self.relmo.doc(Some(arg));
                        if near.is_empty() {
                            println!("no function named `{arg}`");
                        } else {
                            println!("no function named `{arg}`; similar:\n{near}");
                        }
                    }
                    for f in fns {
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
    let mut session = Session { relmo, scope: Scope::new(), functions: AST::empty() };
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
        if buffer.len() + line.len() > MAX_SCRIPT_BYTES {
            eprintln!(
                "error: <repl>: unfinished input longer than the limit of {MAX_SCRIPT_BYTES} \
                 bytes; dropped"
            );
            buffer.clear();
            continue;
        }
        buffer.push_str(&line);
        buffer.push('\n');
        if !buffer.trim_start().starts_with(':') && is_incomplete(&parser, &buffer) {
            continue;
        }
        let input = std::mem::take(&mut buffer);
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
    let config =
        Config::builder().max_history_size(10_000).map(|b| b.auto_add_history(false).build());
    let Ok(config) = config else { return piped(session) };
    let Ok(mut editor) =
        Editor::<ReplHelper, rustyline::history::DefaultHistory>::with_config(config)
    else {
        return piped(session);
    };
    let vars = Rc::new(RefCell::new(Vec::new()));
    editor.set_helper(Some(ReplHelper {
        parser: Engine::new_raw(),
        words,
        vars: vars.clone(),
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
    let mut bad_inputs = 0;
    loop {
        match editor.readline("relmo> ") {
            Ok(line) => {
                bad_inputs = 0;
                let _ = editor.add_history_entry(line.as_str());
                if let Step::Quit = session.handle(&line) {
                    break;
                }
                *vars.borrow_mut() = session.var_names();
            }
            Err(ReadlineError::Interrupted) => continue,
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
