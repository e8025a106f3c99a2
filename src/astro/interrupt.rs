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
//! Batch work that runs on all cores ([`par_map`]) hands each worker the budget of the thread
//! that started it: the same flag and deadline, the operations still left, and the workers'
//! operations are charged back when the batch ends.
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
    /// Live heap memory passed the limit, or an allocation about to be made would.
    MemoryLimit {
        /// Bytes live (plus the bytes asked for, before an allocation).
        bytes: usize,
        /// The limit, bytes.
        max: usize,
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
            Stop::MemoryLimit { bytes, max } => {
                let gib = |b: &usize| *b as f64 / f64::from(1u32 << 30);
                write!(
                    f,
                    "memory limit reached ({:.2} GiB needed, limit {:.2} GiB)",
                    gib(bytes),
                    gib(max)
                )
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
    /// Limit on the process's live heap memory.
    pub memory: Option<MemoryLimit>,
}

/// A bound on live heap memory: how to read it (the binary's counting allocator, see
/// `crate::memory`) and the most it may be.
#[derive(Debug, Clone, Copy)]
pub struct MemoryLimit {
    /// Bytes allocated now.
    pub live_bytes: fn() -> usize,
    /// The limit, bytes.
    pub max_bytes: usize,
}

impl MemoryLimit {
    /// The limit for work starting now: work that starts above the limit (a REPL session
    /// that keeps the data of an evaluation stopped by it) may still add a sixteenth of it,
    /// so that the session can go on and free what it holds.
    fn starting_now(self) -> Self {
        let start = (self.live_bytes)().saturating_add(self.max_bytes / 16);
        MemoryLimit { max_bytes: self.max_bytes.max(start), ..self }
    }

    fn verdict(&self, more: usize) -> Result<(), Stop> {
        let bytes = (self.live_bytes)().saturating_add(more);
        if bytes > self.max_bytes {
            Err(Stop::MemoryLimit { bytes, max: self.max_bytes })
        } else {
            Ok(())
        }
    }
}

struct Active {
    flag: Flag,
    deadline: Option<(Instant, Duration)>,
    max_operations: Option<u64>,
    memory: Option<MemoryLimit>,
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
        if let Some(memory) = &self.memory {
            memory.verdict(0)?;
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
        memory: budget.memory.map(MemoryLimit::starting_now),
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

/// Whether `bytes` more may be allocated under the installed memory limit: asked before a
/// large allocation, so that it is refused instead of made.
pub fn reserve(bytes: usize) -> Result<(), Stop> {
    ACTIVE.with(|a| match a.borrow().as_ref().and_then(|active| active.memory) {
        Some(memory) => memory.verdict(bytes),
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

/// Run `f` on every item on rayon's pool (all cores unless the pool was built smaller), the
/// results in the items' order. Each item runs as it would alone, so the results are the
/// serial ones bit for bit; the calling thread's budget stops the workers too: its flag and
/// deadline as they are, its operation limit on what is left of it (per worker; the total is
/// charged here afterwards, so the limit holds for the batch as for a serial loop), its memory
/// limit as it is (the live bytes are the process's).
pub fn par_map<T, R, F>(items: &[T], f: F) -> Result<Vec<R>, Stop>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
{
    use rayon::prelude::*;
    let shared = ACTIVE.with(|a| {
        a.borrow().as_ref().map(|active| Budget {
            flag: active.flag.clone(),
            timeout: None,
            max_operations: active
                .max_operations
                .map(|m| m.saturating_sub(active.script_ops.saturating_add(active.native_ops))),
            memory: None,
        })
    });
    // The deadline and the memory limit as the caller has them (not restarted per worker).
    let (deadline, memory) = ACTIVE.with(|a| {
        a.borrow().as_ref().map_or((None, None), |active| (active.deadline, active.memory))
    });
    let results: Vec<(R, u64)> = items
        .par_iter()
        .map(|item| match &shared {
            None => (f(item), 0),
            Some(budget) => {
                let _on = install(budget);
                ACTIVE.with(|a| {
                    if let Some(active) = a.borrow_mut().as_mut() {
                        active.deadline = deadline;
                        active.memory = memory;
                    }
                });
                let r = f(item);
                let ops =
                    ACTIVE.with(|a| a.borrow().as_ref().map_or(0, |active| active.native_ops));
                (r, ops)
            }
        })
        .collect();
    let ops = results.iter().fold(0u64, |sum, (_, n)| sum.saturating_add(*n));
    charge(ops)?;
    Ok(results.into_iter().map(|(r, _)| r).collect())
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
    fn memory_is_refused_before_and_after_it_is_allocated() {
        fn live() -> usize {
            1000
        }
        let memory = Some(MemoryLimit { live_bytes: live, max_bytes: 1500 });
        let budget = Budget { memory, ..Budget::default() };
        assert_eq!(reserve(1 << 40), Ok(()), "no budget, no limit");
        let _on = install(&budget);
        assert_eq!(reserve(500), Ok(()));
        assert_eq!(reserve(501), Err(Stop::MemoryLimit { bytes: 1501, max: 1500 }));
        assert_eq!(reserve(usize::MAX), Err(Stop::MemoryLimit { bytes: usize::MAX, max: 1500 }));
        assert_eq!(check(), Ok(()));
        // Work that starts above its limit (REPL data kept from a stopped evaluation) may add
        // a sixteenth of the limit, so that the session can go on.
        let tight =
            Budget { memory: Some(MemoryLimit { live_bytes: live, max_bytes: 800 }), ..budget };
        let _on = install(&tight);
        assert_eq!(check(), Ok(()));
        assert_eq!(reserve(50), Ok(()));
        assert_eq!(reserve(51), Err(Stop::MemoryLimit { bytes: 1051, max: 1050 }));
    }

    #[test]
    fn par_map_keeps_the_order_and_the_budget() {
        let squares = par_map(&(0..100).collect::<Vec<u64>>(), |&i| i * i).unwrap();
        assert_eq!(squares, (0..100).map(|i| i * i).collect::<Vec<u64>>());
        // The workers' operations count against the caller's limit.
        let budget = Budget { max_operations: Some(50), ..Budget::default() };
        let _on = install(&budget);
        let items: Vec<u64> = (0..10).collect();
        // Each worker stays under the 50 left, the batch (60) does not.
        assert_eq!(par_map(&items, |_| charge(6)), Err(Stop::OperationLimit { max: 50 }));
        // A raised flag stops every worker.
        budget.flag.raise();
        let stopped = par_map(&items, |_| check()).unwrap_err();
        assert_eq!(stopped, Stop::Interrupted);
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
