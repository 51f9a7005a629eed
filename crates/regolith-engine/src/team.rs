//! A team of threads for the short parallel loops of a step (about ten a step, each tens of
//! microseconds long). Rayon puts an idle worker to sleep within microseconds, and waking it
//! in this VM costs about 25 us per loop (measured), as much as the work of a loop at 10,000
//! grains. A team's workers stay awake (spinning, then yielding) for a while between loops,
//! so a loop starts in well under a microsecond. Each thread first takes the tasks of its own
//! contiguous share, front to back (the same share every step, so its grains stay in its
//! cache), then takes what is left of the others' shares from the back, so no thread idles
//! while another holds a long queue.
//!
//! Each thread that leads (the one stepping a world) gets its own team, sized by rayon's
//! current thread count (`--threads`), made on first use. Work done inside a task runs inline.
//! Tasks are independent and write their own outputs, so results never depend on which
//! thread ran what.

use std::any::Any;
use std::cell::{Cell, RefCell, UnsafeCell};
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// A worker spins this long after a loop before yielding its core, then yields until
/// `PARK_AFTER`, then sleeps until the next loop.
const SPIN_FOR: Duration = Duration::from_micros(50);
const PARK_AFTER: Duration = Duration::from_micros(500);

/// Bits of a packed share: job number, first and end task.
const TASK_BITS: u32 = 20;
const MAX_TASKS: usize = (1 << TASK_BITS) - 1;
const TASK_MASK: u64 = (1 << TASK_BITS) - 1;
const JOB_MASK: u64 = (1 << (64 - 2 * TASK_BITS)) - 1;

fn pack(job: u64, lo: usize, hi: usize) -> u64 {
    (job << (2 * TASK_BITS)) | ((lo as u64) << TASK_BITS) | hi as u64
}

fn unpack(s: u64) -> (u64, usize, usize) {
    (
        s >> (2 * TASK_BITS),
        ((s >> TASK_BITS) & TASK_MASK) as usize,
        (s & TASK_MASK) as usize,
    )
}

/// One thread's share of the current loop, on its own cache line: its owner claims from the
/// front, others from the back.
#[repr(align(128))]
struct Share(AtomicU64);

/// The current loop's body, with its lifetime erased (see `Shared::task`).
type TaskRef = *const (dyn Fn(usize) + Sync);

struct Shared {
    /// Number of the current job (a loop); workers wait for it to change.
    job: AtomicU64,
    /// Each thread's share of the current loop's tasks, packed with the job number so that a
    /// claim (compare-and-swap) succeeds only on the loop it was read from.
    shares: Vec<Share>,
    /// Tasks of the current loop finished.
    done: AtomicUsize,
    /// The current loop's body. Written by the leader only while no loop runs; read by a
    /// worker only after it claimed a task of the loop, which the leader waits for.
    task: UnsafeCell<Option<TaskRef>>,
    /// The first panic of a task, re-raised on the leader.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
    sleepers: AtomicUsize,
    sleep: Mutex<()>,
    wake: Condvar,
    stop: AtomicBool,
}

// SAFETY: `task` is written only by the leader while no task of a loop can be claimed, and
// read only by threads that hold a claimed task of the current loop (see `claim_and_run`);
// everything else is atomics and locks.
unsafe impl Sync for Shared {}
unsafe impl Send for Shared {}

impl Shared {
    /// Claims and runs tasks of job `job` until none is left: the own share (`me`) from the
    /// front, then the others' from the back. They are counted done once, at the end: one
    /// write to the shared counter per thread and loop, not one per task.
    fn claim_and_run(&self, job: u64, me: usize) {
        let t = self.shares.len();
        let mut ran = 0;
        for offset in 0..t {
            let share = &self.shares[(me + offset) % t].0;
            loop {
                let s = share.load(Ordering::Acquire);
                let (j, lo, hi) = unpack(s);
                if j != job || lo >= hi {
                    break;
                }
                let (claimed, task) = if offset == 0 {
                    (pack(j, lo + 1, hi), lo)
                } else {
                    (pack(j, lo, hi - 1), hi - 1)
                };
                if share
                    .compare_exchange_weak(s, claimed, Ordering::AcqRel, Ordering::Relaxed)
                    .is_ok()
                {
                    self.run_claimed(task);
                    ran += 1;
                }
            }
        }
        if ran > 0 {
            self.done.fetch_add(ran, Ordering::AcqRel);
        }
    }

    /// Runs a claimed task (it is counted done by the caller).
    fn run_claimed(&self, k: usize) {
        // SAFETY: task `k` of the current loop is claimed and not yet counted in `done`, so
        // the leader is waiting and neither frees nor rewrites the body.
        let task = unsafe { (*self.task.get()).expect("a loop body is set") };
        let result = IN_TASK.with(|t| {
            let was = t.replace(true);
            // SAFETY: as above, the body outlives every claimed task.
            let r = catch_unwind(AssertUnwindSafe(|| unsafe { (*task)(k) }));
            t.set(was);
            r
        });
        if let Err(p) = result {
            self.panic
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .get_or_insert(p);
        }
    }

    fn worker(&self, me: usize) {
        IN_TASK.with(|t| t.set(true));
        // Jobs are numbered from 1: a job published before this thread started is not missed.
        let mut seen = 0;
        loop {
            let job = self.wait_for_job(seen);
            if self.stop.load(Ordering::Acquire) {
                return;
            }
            seen = job;
            self.claim_and_run(job, me);
        }
    }

    /// Waits for a job other than `seen`: spins, then yields, then sleeps.
    fn wait_for_job(&self, seen: u64) -> u64 {
        let start = Instant::now();
        let mut round = 0u32;
        loop {
            let job = self.job.load(Ordering::Acquire);
            if job != seen {
                return job;
            }
            round = round.wrapping_add(1);
            if !round.is_multiple_of(64) {
                std::hint::spin_loop();
                continue;
            }
            let waited = start.elapsed();
            if waited < SPIN_FOR {
                std::hint::spin_loop();
            } else if waited < PARK_AFTER {
                std::thread::yield_now();
            } else {
                let mut guard = self.sleep.lock().unwrap_or_else(|e| e.into_inner());
                self.sleepers.fetch_add(1, Ordering::SeqCst);
                while self.job.load(Ordering::SeqCst) == seen {
                    guard = self.wake.wait(guard).unwrap_or_else(|e| e.into_inner());
                }
                self.sleepers.fetch_sub(1, Ordering::SeqCst);
                return self.job.load(Ordering::Acquire);
            }
        }
    }

    /// Publishes job `job` with `n` tasks, cut into contiguous shares; wakes sleeping workers.
    fn publish(&self, job: u64, n: usize) {
        let t = self.shares.len();
        for (k, share) in self.shares.iter().enumerate() {
            share
                .0
                .store(pack(job, k * n / t, (k + 1) * n / t), Ordering::Relaxed);
        }
        self.job.store(job, Ordering::SeqCst);
        if self.sleepers.load(Ordering::SeqCst) > 0 {
            let _guard = self.sleep.lock().unwrap_or_else(|e| e.into_inner());
            self.wake.notify_all();
        }
    }
}

/// A leader's team: `threads - 1` workers plus the leader itself.
struct Team {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
    job: Cell<u64>,
}

impl Team {
    fn new(threads: usize) -> Team {
        let shared = Arc::new(Shared {
            job: AtomicU64::new(0),
            shares: (0..threads).map(|_| Share(AtomicU64::new(0))).collect(),
            done: AtomicUsize::new(0),
            task: UnsafeCell::new(None),
            panic: Mutex::new(None),
            sleepers: AtomicUsize::new(0),
            sleep: Mutex::new(()),
            wake: Condvar::new(),
            stop: AtomicBool::new(false),
        });
        let workers = (1..threads)
            .filter_map(|k| {
                let s = Arc::clone(&shared);
                std::thread::Builder::new()
                    .name(format!("regolith-team-{k}"))
                    .spawn(move || s.worker(k))
                    .ok()
            })
            .collect();
        Team {
            shared,
            workers,
            job: Cell::new(0),
        }
    }

    /// The next job number (they wrap; a claim compares them only for equality).
    fn next_job(&self) -> u64 {
        let job = (self.job.get() + 1) & JOB_MASK;
        self.job.set(job);
        job
    }

    fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Runs `task(k)` for every k in `0..n` (n <= MAX_TASKS) with the workers.
    fn run(&self, n: usize, task: &(dyn Fn(usize) + Sync)) {
        let sh = &*self.shared;
        let job = self.next_job();
        // SAFETY: the lifetime is erased only for the duration of this call: the pointer is
        // cleared below, after every claimed task finished (`done == n`), and no task can
        // be claimed after that.
        let erased: TaskRef = unsafe { std::mem::transmute::<&(dyn Fn(usize) + Sync), _>(task) };
        // SAFETY: no loop runs now, so no worker reads `task` (see `Shared::task`).
        unsafe { *sh.task.get() = Some(erased) };
        sh.done.store(0, Ordering::Relaxed);
        sh.publish(job, n);
        sh.claim_and_run(job, 0);
        let start = Instant::now();
        let mut round = 0u32;
        while sh.done.load(Ordering::Acquire) < n {
            round = round.wrapping_add(1);
            if round.is_multiple_of(64) && start.elapsed() > SPIN_FOR {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
        // SAFETY: every task is claimed and finished; no thread reads `task` any more.
        unsafe { *sh.task.get() = None };
        let panic = sh.panic.lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(p) = panic {
            resume_unwind(p);
        }
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        let sh = &*self.shared;
        sh.stop.store(true, Ordering::Release);
        sh.publish(self.next_job(), 0);
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

thread_local! {
    /// True on a team worker, and on a leader while it runs a task: loops started there run
    /// inline.
    static IN_TASK: Cell<bool> = const { Cell::new(false) };
    static TEAM: RefCell<Option<Team>> = const { RefCell::new(None) };
}

/// Runs `task(k)` for every k in `0..n` on the calling thread's team, or inline when the team
/// has one thread, `n` is 1 or this is already a task. Returns when every task is done; a
/// panic in a task is re-raised here.
pub(crate) fn run(n: usize, task: impl Fn(usize) + Sync) {
    let threads = if n <= 1 { 1 } else { threads() };
    if threads <= 1 {
        (0..n).for_each(task);
        return;
    }
    TEAM.with(|cell| {
        let mut team = cell.borrow_mut();
        if team.as_ref().map(Team::threads) != Some(threads) {
            *team = None;
            *team = Some(Team::new(threads));
        }
        let team = team.as_ref().expect("made above");
        let mut first = 0;
        while first < n {
            let count = (n - first).min(MAX_TASKS);
            team.run(count, &|k| task(first + k));
            first += count;
        }
    });
}

/// `f` applied to every item, each by one task; the results in item order.
pub(crate) fn map_items<T: Send, R: Send>(items: Vec<T>, f: impl Fn(T) -> R + Sync) -> Vec<R> {
    if items.len() <= 1 || threads() <= 1 {
        return items.into_iter().map(f).collect();
    }
    let slots: Vec<Mutex<Option<T>>> = items.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let results: Vec<Mutex<Option<R>>> = (0..slots.len()).map(|_| Mutex::new(None)).collect();
    run(slots.len(), |k| {
        let item = slots[k]
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .expect("each task takes its item once");
        *results[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(f(item));
    });
    results
        .into_iter()
        .map(|r| {
            r.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("every task ran")
        })
        .collect()
}

/// `f(k)` for every k in `0..n`, in order.
pub(crate) fn map<R: Send>(n: usize, f: impl Fn(usize) -> R + Sync) -> Vec<R> {
    map_items((0..n).collect(), f)
}

/// Threads a loop started here would use.
pub(crate) fn threads() -> usize {
    if IN_TASK.with(|t| t.get()) {
        1
    } else {
        rayon::current_num_threads().max(1)
    }
}

/// A task size that cuts `len` items into equal tasks of about `target` items, their count a
/// multiple of the team's threads, so that every thread's share holds the same work and none
/// waits at the end of a loop for another's extra task (15 tasks on 2 threads, split 7 and 8,
/// leave one thread idle for a task).
pub(crate) fn balanced_size(len: usize, target: usize) -> usize {
    let t = threads();
    let count = len.div_ceil(target.max(1)).div_ceil(t).max(1) * t;
    len.div_ceil(count).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(f)
    }

    #[test]
    fn balanced_tasks_give_every_thread_the_same_count() {
        for threads in [1, 2, 3, 4] {
            in_pool(threads, || {
                for len in (4096..60_000).step_by(997) {
                    let size = balanced_size(len, 512);
                    let tasks = len.div_ceil(size);
                    assert_eq!(tasks % threads, 0, "{len} items, {threads} threads");
                    assert!(size <= 512, "{len} items: tasks of {size}");
                    // Equal but for the last, which is short by less than one per task.
                    assert!(len - (tasks - 1) * size + tasks > size, "{len} items");
                }
            });
        }
    }

    #[test]
    fn every_task_runs_once_for_any_thread_count() {
        for threads in [1, 2, 3, 8] {
            in_pool(threads, || {
                for n in [0, 1, 2, 7, 1000] {
                    let hits: Vec<AtomicUsize> = (0..n).map(|_| AtomicUsize::new(0)).collect();
                    // Many loops in a row: workers must follow the job numbers.
                    for _ in 0..50 {
                        run(n, |k| {
                            hits[k].fetch_add(1, Ordering::Relaxed);
                        });
                    }
                    assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 50));
                }
                let squares = map(100, |k| k * k);
                assert_eq!(squares, (0..100).map(|k| k * k).collect::<Vec<_>>());
                let owned = map_items(vec![String::from("a"); 40], |s| s.len());
                assert_eq!(owned, vec![1; 40]);
            });
        }
    }

    #[test]
    fn nested_loops_run_inline_and_workers_wake_after_sleeping() {
        in_pool(2, || {
            let total = AtomicUsize::new(0);
            run(8, |_| {
                run(4, |_| {
                    total.fetch_add(1, Ordering::Relaxed);
                })
            });
            assert_eq!(total.load(Ordering::Relaxed), 32);
            // Long enough for the workers to go to sleep; the next loop must wake them.
            std::thread::sleep(PARK_AFTER * 4);
            let seen: Vec<usize> = map(64, |k| k);
            assert_eq!(seen.len(), 64);
        });
    }

    #[test]
    fn a_panicking_task_is_reported_on_the_leader() {
        in_pool(2, || {
            let r = catch_unwind(AssertUnwindSafe(|| {
                run(16, |k| {
                    if k == 5 {
                        panic!("task five");
                    }
                })
            }));
            assert!(r.is_err());
            // The team still works afterwards.
            assert_eq!(map(10, |k| k).len(), 10);
        });
    }
}
