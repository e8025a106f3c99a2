//! `relmo`: run, evaluate, check and document relative-motion scripts, or open the REPL.

mod repl;

// Counts live heap bytes, so that the run's memory limit is an error, not a crash.
#[global_allocator]
static ALLOCATOR: relmo::memory::CountingAllocator = relmo::memory::CountingAllocator;

use clap::{Parser, Subcommand};
use relmo::script::checks::table;
use relmo::script::{Relmo, Settings};
use rhai::Scope;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

/// relmo: a scripting engine for spacecraft relative-motion analysis.
///
/// With no command, opens the interactive REPL. Scripts are rhai (`.rhai`) files; plots are
/// written as SVG into the output folder.
#[derive(Parser, Debug)]
#[command(name = "relmo", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Threads for the batch work inside native calls (scans, sweeps, family members); the
    /// results do not depend on it. Default: all cores.
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a script; print its check table; exit 1 on an error or a failed check.
    Run {
        /// The script (.rhai).
        file: PathBuf,
        /// Folder for plots (created on demand).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Also write a self-contained HTML report of the run (source, checks, figures,
        /// printed lines, timings, version) into this folder, as SCRIPT-NAME.html.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        #[command(flatten)]
        budget: BudgetArgs,
    },
    /// Evaluate one snippet and print its value.
    Eval {
        /// The code, e.g. 'deg(180)'.
        code: String,
        /// Folder for plots (created on demand).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        #[command(flatten)]
        budget: BudgetArgs,
    },
    /// Parse a script only and report syntax errors.
    Check {
        /// The script (.rhai).
        file: PathBuf,
    },
    /// Search the docs: functions by name and doc text, and the topics (frames, units).
    Doc {
        /// A topic (`frames`, `units`) or a word to search for in names and doc text
        /// (case-insensitive); none lists every function and topic.
        word: Option<String>,
    },
    /// Open the interactive REPL (the default with no command).
    Repl {
        /// Folder for plots (created on demand).
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Limits of each evaluation.
        #[command(flatten)]
        budget: BudgetArgs,
    },
}

/// The time and operation budget of a run.
#[derive(clap::Args, Debug, Default)]
struct BudgetArgs {
    /// Operation limit: script operations plus native steps (integrator steps, iterations,
    /// scan pairs); stops runaway loops. A positive whole number (default 500000000).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    max_ops: Option<u64>,
    /// Wall-clock limit of the whole run, in seconds (a positive number; default: none).
    #[arg(long, value_name = "SECONDS", value_parser = seconds)]
    timeout: Option<Duration>,
    /// Memory limit of the run: live data of the script and its native work, in GiB (a
    /// positive number; default 4).
    #[arg(long, value_name = "GIB", value_parser = gibibytes)]
    max_memory: Option<usize>,
}

/// A positive, finite number of seconds.
fn seconds(text: &str) -> Result<Duration, String> {
    let s: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if !(s > 0.0 && s <= 1e9) {
        return Err(format!("{s} must be a positive number of seconds (at most 1e9)"));
    }
    Ok(Duration::from_secs_f64(s))
}

/// A positive number of GiB, as bytes.
fn gibibytes(text: &str) -> Result<usize, String> {
    let g: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number of GiB"))?;
    if !(g > 0.0 && g <= 1e6) {
        return Err(format!("{g} must be a positive number of GiB (at most 1e6)"));
    }
    Ok((g * f64::from(1u32 << 30)) as usize)
}

fn settings(out: PathBuf, budget: BudgetArgs) -> Settings {
    let mut s = Settings { out_dir: out, timeout: budget.timeout, ..Settings::default() };
    if let Some(n) = budget.max_ops {
        s.max_operations = n;
    }
    if let Some(bytes) = budget.max_memory {
        s.max_memory = bytes;
    }
    s
}

/// The one line printed for a panic outside the bindings.
fn panic_line(payload: &dyn std::any::Any, at: Option<&std::panic::Location>) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    let at = at.map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
    format!(
        "error: internal error: {what}{at} (this is a relmo bug; please report it; \
         RELMO_DEBUG=1 shows a backtrace)"
    )
}

fn main() -> ExitCode {
    // A panic inside a binding is caught and reported as a positioned internal error: the
    // hook stays quiet then. Anywhere else (a bug in the REPL or here) it prints one line
    // naming the error instead of the default hook's backtrace noise, unless RELMO_DEBUG asks
    // for that.
    if std::env::var_os("RELMO_DEBUG").is_none() {
        std::panic::set_hook(Box::new(|info| {
            if !relmo::script::errors::inside_guard() {
                // Not `eprintln!`: with stderr gone that panics again, and a panic inside
                // the hook aborts.
                use std::io::Write;
                let line = panic_line(info.payload(), info.location());
                let _ = writeln!(std::io::stderr(), "{line}");
            }
        }));
    }
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        // Only fails when the pool already exists, which it cannot here.
        let _ = rayon::ThreadPoolBuilder::new().num_threads(n.into()).build_global();
    }
    match cli.command {
        None => repl::run(Relmo::new(Settings::default())),
        Some(Command::Repl { out, budget }) => repl::run(Relmo::new(settings(out, budget))),
        Some(Command::Run { file, out, report, budget }) => {
            let relmo = Relmo::new(settings(out, budget));
            let source = match Relmo::read(&file) {
                Ok(text) => text,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            if report.is_some() {
                relmo.session.start_transcript();
            }
            let (started, clock) = (std::time::SystemTime::now(), std::time::Instant::now());
            let result = relmo.run_file(&file);
            let elapsed = clock.elapsed();
            let checks = relmo.checks();
            if !checks.is_empty() {
                println!("\n{}", table(&checks));
            }
            if let Some(dir) = report {
                let transcript = relmo.session.transcript();
                let page = relmo::report::html(&relmo::report::RunReport {
                    script: &file,
                    source: &source,
                    checks: &checks,
                    transcript: &transcript,
                    error: result.as_ref().err().map(|e| e.to_string()),
                    started,
                    elapsed,
                });
                let name = report_name(&file);
                match relmo::output::write(&dir, &name, "html", page.as_bytes()) {
                    Ok(path) => eprintln!("report: {}", path.display()),
                    Err(e) => {
                        eprintln!("error: report: {e}");
                        return ExitCode::from(1);
                    }
                }
            }
            // The process ends here: freeing the engine's thousands of functions is wasted.
            std::mem::forget(relmo);
            match result {
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
                Ok(_) if checks.iter().any(|c| !c.ok()) => {
                    eprintln!(
                        "error: {} check(s) failed",
                        checks.iter().filter(|c| !c.ok()).count()
                    );
                    ExitCode::from(1)
                }
                Ok(_) => ExitCode::SUCCESS,
            }
        }
        Some(Command::Eval { code, out, budget }) => {
            let relmo = Relmo::new(settings(out, budget));
            let result = relmo.eval("<eval>", &mut Scope::new(), &code);
            let relmo = std::mem::ManuallyDrop::new(relmo); // as for `run`
            match result {
                Ok(v) => {
                    let text = relmo.show(&v);
                    if !text.is_empty() {
                        println!("{text}");
                    }
                    if relmo.checks().iter().any(|c| !c.ok()) {
                        return ExitCode::from(1);
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Some(Command::Check { file }) => {
            let relmo = Relmo::new(Settings::default());
            let text = match Relmo::read(&file) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            match relmo.compile(&file.display().to_string(), &text) {
                Ok(_) => {
                    println!("{}: syntax ok", file.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Some(Command::Doc { word }) => {
            use relmo::script::docs::{self, Found};
            let relmo = Relmo::new(Settings::default());
            let functions = relmo.functions();
            let found = match word.as_deref() {
                None => Found::Text(docs::everything(&functions)),
                Some(w) => docs::search(&functions, w),
            };
            match found {
                Found::Text(text) => {
                    print!("{text}");
                    if !text.ends_with('\n') {
                        println!();
                    }
                    ExitCode::SUCCESS
                }
                Found::Nothing { nearest } => {
                    let word = word.unwrap_or_default();
                    eprintln!("error: {}", docs::nothing_message(&word, &nearest));
                    ExitCode::from(1)
                }
            }
        }
    }
}

/// The report's file name: the script's name without its extension, if that is a plain name.
fn report_name(script: &std::path::Path) -> String {
    script
        .file_stem()
        .and_then(|s| s.to_str())
        .filter(|s| !s.is_empty() && s.chars().all(|c| c.is_alphanumeric() || "-_.".contains(c)))
        .unwrap_or("report")
        .to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_panic_outside_the_bindings_is_one_line_naming_it() {
        let line = super::panic_line(&"index out of bounds", None);
        assert!(line.starts_with("error: internal error: index out of bounds ("), "{line}");
        assert!(!line.contains('\n'));
        let owned = super::panic_line(&String::from("boom"), None);
        assert!(owned.contains("internal error: boom"), "{owned}");
    }
}
