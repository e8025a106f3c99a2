//! Stopping long native work: one budget per thread, polled by every long loop of the core.
//!
//! Whoever starts a piece of work (the script engine, for one evaluation) installs a
//! [`Budget`] on its thread: a [`Flag`] another thread may raise (a Ctrl-C handler), an
//! optional time limit and an optional operation limit. The loops of the core (integrator
//! steps, Newton iterations, continuation, scans, solver rounds) call [`check`] (one
//! operation) or [`charge`] (several); it returns the [`Stop`] reason once the work must end,
//! and the loop returns it as [`Error::Stopped`](super::Error::Stopped). The script engine
//! reports its own operations through [`script_progress`], so the operation limit counts
//! script operations and native steps together.
//!
//! Without an installed budget (a plain Rust caller) nothing is ever stopped. A poll is a
//! thread-local read, an atomic load and a clock read: tens of nanoseconds, cheap next to an
//! integrator step.

use std::cell::RefCell;
use std::fmt;
use std::marker::PhantomData;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Why work was stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The flag was raised (Ctrl-C).
    Interrupted,
    /// The time limit passed.
    TimeLimit {
        /// The limit, seconds.
        seconds: f64,
    },
    /// Script operations and native steps together passed the limit.
    OperationLimit {
        /// The limit.
        max: u64,
    },
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Interrupted => write!(f, "interrupted"),
            Stop::TimeLimit { seconds } => write!(f, "time limit reached ({seconds} s)"),
            Stop::OperationLimit { max } => {
                write!(f, "operation limit reached ({max} operations)")
            }
        }
    }
}

/// A flag that any thread may raise to stop the work of the thread it is installed on.
#[derive(Debug, Clone, Default)]
pub struct Flag(Arc<AtomicBool>);

impl Flag {
    /// A lowered flag.
    pub fn new() -> Self {
        Flag::default()
    }

    /// Ask the work to stop (safe from a signal handler's thread).
    pub fn raise(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Lower the flag (before new work starts).
    pub fn lower(&self) {
        self.0.store(false, Ordering::SeqCst);
    }

    /// Whether the flag is raised.
    pub fn is_raised(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// The limits of one piece of work.
#[derive(Debug, Clone, Default)]
pub struct Budget {
    /// Raised to stop the work.
    pub flag: Flag,
    /// Wall-clock limit, counted from [`install`].
    pub timeout: Option<Duration>,
    /// Limit on script operations plus native steps.
    pub max_operations: Option<u64>,
}

struct Active {
    flag: Flag,
    deadline: Option<(Instant, Duration)>,
    max_operations: Option<u64>,
    script_ops: u64,
    native_ops: u64,
}

impl Active {
    fn verdict(&self, read_clock: bool) -> Result<(), Stop> {
        if self.flag.is_raised() {
            return Err(Stop::Interrupted);
        }
        if let Some(max) = self.max_operations {
            if self.script_ops.saturating_add(self.native_ops) > max {
                return Err(Stop::OperationLimit { max });
            }
        }
        if let (true, Some((at, limit))) = (read_clock, self.deadline) {
            if Instant::now() >= at {
                return Err(Stop::TimeLimit { seconds: limit.as_secs_f64() });
            }
        }
        Ok(())
    }
}

thread_local! {
    static ACTIVE: RefCell<Option<Active>> = const { RefCell::new(None) };
}

/// The budget installed by [`install`]; dropping it puts back the one before (if any).
#[must_use = "the budget is removed when this guard is dropped"]
pub struct Installed {
    previous: Option<Active>,
    // The budget belongs to the thread that installed it.
    _thread: PhantomData<*const ()>,
}

impl Drop for Installed {
    fn drop(&mut self) {
        let previous = self.previous.take();
        ACTIVE.with(|a| *a.borrow_mut() = previous);
    }
}

/// Install `budget` on this thread until the returned guard is dropped; its clock starts now
/// and its operation count at zero.
pub fn install(budget: &Budget) -> Installed {
    let active = Active {
        flag: budget.flag.clone(),
        deadline: budget.timeout.map(|t| (Instant::now() + t, t)),
        max_operations: budget.max_operations,
        script_ops: 0,
        native_ops: 0,
    };
    let previous = ACTIVE.with(|a| a.borrow_mut().replace(active));
    Installed { previous, _thread: PhantomData }
}

/// Count `steps` native operations and say whether the work must stop.
pub fn charge(steps: u64) -> Result<(), Stop> {
    ACTIVE.with(|a| match a.borrow_mut().as_mut() {
        Some(active) => {
            active.native_ops = active.native_ops.saturating_add(steps);
            active.verdict(true)
        }
        None => Ok(()),
    })
}

/// One native operation: whether the work must stop (see [`charge`]).
pub fn check() -> Result<(), Stop> {
    charge(1)
}

/// The script engine's progress: `ops` script operations so far in this evaluation. Called
/// for every operation, it reads the clock only every 1024.
pub fn script_progress(ops: u64) -> Result<(), Stop> {
    ACTIVE.with(|a| match a.borrow_mut().as_mut() {
        Some(active) => {
            active.script_ops = ops;
            active.verdict(ops % 1024 == 0)
        }
        None => Ok(()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_stops_without_a_budget() {
        assert_eq!(check(), Ok(()));
        assert_eq!(charge(u64::MAX), Ok(()));
    }

    #[test]
    fn the_flag_the_clock_and_the_count_stop_work() {
        let budget = Budget { max_operations: Some(10), ..Budget::default() };
        {
            let _on = install(&budget);
            assert_eq!(script_progress(5), Ok(()));
            assert_eq!(charge(5), Ok(()));
            assert_eq!(check(), Err(Stop::OperationLimit { max: 10 }));
            budget.flag.raise();
            assert_eq!(check(), Err(Stop::Interrupted));
        }
        // The guard removed the budget.
        assert_eq!(check(), Ok(()));

        let timed = Budget { timeout: Some(Duration::from_millis(20)), ..Budget::default() };
        // The clock starts at install: read the start before it.
        let start = Instant::now();
        let _on = install(&timed);
        while check().is_ok() {
            assert!(start.elapsed() < Duration::from_secs(5));
        }
        assert!(start.elapsed() >= Duration::from_millis(20));
        assert_eq!(check(), Err(Stop::TimeLimit { seconds: 0.02 }));
    }

    #[test]
    fn another_thread_raises_the_flag() {
        let budget = Budget::default();
        let _on = install(&budget);
        let flag = budget.flag.clone();
        let t = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(10));
            flag.raise();
        });
        let start = Instant::now();
        while check().is_ok() {
            assert!(start.elapsed() < Duration::from_secs(5));
        }
        t.join().unwrap();
        assert_eq!(check(), Err(Stop::Interrupted));
    }
}
