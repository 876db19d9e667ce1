//! How the workers of a rayon pool wait through a run of parallel steps.
//!
//! A step of a long body is one fork-join on the caller's rayon pool. A
//! rayon worker with nothing to do, or waiting for a job another worker took,
//! goes to sleep after a few dozen rounds of looking for work, and waking it
//! takes tens of microseconds on a virtual machine (`docs/performance.md`).
//! By default they sleep, as rayon has them: a library embedded in Python,
//! under MPI or on a shared node must not burn idle cores. Where the caller
//! asks ([`Waiting::Spin`]), no thread sleeps while a run of steps goes on:
//! - between two steps: [`with_workers_awake`] keeps the other workers busy
//!   looking for the steps' jobs;
//! - at the end of a step: [`run_tasks`] waits for the last task by spinning;
//! - for a run called from outside any pool: [`with_workers_awake`] runs it on
//!   a worker of the global pool, so that its steps are not handed over one by
//!   one.
//!
//! Either way changes which thread runs a job, never what a job computes: the
//! results stay bit-identical.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// How idle workers wait while a run of parallel steps goes on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Waiting {
    /// As rayon has them: they sleep, and are woken for the next job.
    #[default]
    Sleep,
    /// They spin, looking for the next job, and burn their cores meanwhile.
    Spin,
}

/// Runs `f` on a worker of the current rayon pool while every other worker runs
/// the pool's pending jobs as soon as they appear, instead of sleeping. The
/// workers are released when `f` returns or panics. Meant for the duration of
/// many parallel steps: the other cores are busy all the while.
///
/// Called on a worker, `f` runs on the calling thread. Called from outside any
/// pool (a program's main thread), `f` runs on a worker of the global pool and
/// the caller waits: from outside, each step would be a job handed to the pool
/// and waited for, with a worker to wake each time. With a pool of one thread
/// `f` runs on the calling thread alone.
pub fn with_workers_awake<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let threads = rayon::current_num_threads();
    if threads < 2 {
        return f();
    }
    let Some(caller) = rayon::current_thread_index() else {
        return rayon::scope(|_| with_workers_awake(f));
    };
    let done = AtomicBool::new(false);
    rayon::in_place_scope(|s| {
        for _ in 1..threads {
            s.spawn(|_| {
                // The caller itself may pick a spinner up while it waits in a
                // join: it must not spin, or it would never finish `f`.
                if rayon::current_thread_index() == Some(caller) {
                    return;
                }
                while !done.load(Ordering::Acquire) {
                    if rayon::yield_now().is_none() {
                        return;
                    }
                }
            });
        }
        /// Releases the workers however `f` ends.
        struct Release<'a>(&'a AtomicBool);
        impl Drop for Release<'_> {
            fn drop(&mut self) {
                self.0.store(true, Ordering::Release);
            }
        }
        let _release = Release(&done);
        f()
    })
}

/// [`with_workers_awake`] if `awake`, else `f` alone: for a run of steps that
/// are parallel (`Simulation::steps_in_parallel`) or not.
pub fn with_workers_awake_if<R: Send>(awake: bool, f: impl FnOnce() -> R + Send) -> R {
    if awake {
        with_workers_awake(f)
    } else {
        f()
    }
}

/// Runs every task of `tasks` on the current rayon pool (the global pool when
/// called from outside one), the calling worker among the others, and returns
/// when all have run. Where `waiting` spins, the calling worker waits for the
/// last tasks by spinning: a rayon join would let it sleep if another worker's
/// task ended a few tens of microseconds after its own, and the wake-up would
/// then add as much to the step. A panic in a task propagates once every task
/// has ended.
pub(crate) fn run_tasks<F: FnOnce() + Send>(
    waiting: Waiting,
    tasks: impl Iterator<Item = F> + Send,
) {
    if waiting == Waiting::Sleep {
        rayon::scope(|s| {
            for task in tasks {
                s.spawn(move |_| task());
            }
        });
        return;
    }
    /// Counts a task ended however it ends.
    struct Ended<'a>(&'a AtomicUsize);
    impl Drop for Ended<'_> {
        fn drop(&mut self) {
            self.0.fetch_sub(1, Ordering::Release);
        }
    }
    let pending = AtomicUsize::new(0);
    rayon::scope(|s| {
        for task in tasks {
            pending.fetch_add(1, Ordering::Relaxed);
            let pending = &pending;
            s.spawn(move |_| {
                let _ended = Ended(pending);
                task();
            });
        }
        while pending.load(Ordering::Acquire) != 0 {
            if rayon::yield_now() != Some(rayon::Yield::Executed) {
                std::hint::spin_loop();
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    #[test]
    fn runs_the_closure_and_releases_the_workers() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let sum = pool.install(|| {
            with_workers_awake(|| {
                (0..100)
                    .map(|k| (0..10_000u64).into_par_iter().map(|i| i * k).sum::<u64>())
                    .sum::<u64>()
            })
        });
        assert_eq!(sum, (0..100).map(|k| k * 9_999 * 10_000 / 2).sum::<u64>());
        // Outside any pool the closure runs on a worker of the global pool,
        // unless that pool has one thread.
        let worker = with_workers_awake(rayon::current_thread_index);
        assert_eq!(worker.is_some(), rayon::current_num_threads() > 1);
        assert_eq!(with_workers_awake(|| 7), 7);
    }

    #[test]
    fn runs_every_task_once_inside_a_pool_and_outside() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        // Adds to each value one more than the number of its chunk of 7.
        let fill = |slots: &mut [u64], waiting| {
            run_tasks(
                waiting,
                slots
                    .chunks_mut(7)
                    .enumerate()
                    .map(|(k, chunk)| move || chunk.iter_mut().for_each(|x| *x += k as u64 + 1)),
            )
        };
        for (inside, waiting) in [
            (true, Waiting::Spin),
            (false, Waiting::Spin),
            (true, Waiting::Sleep),
            (false, Waiting::Sleep),
        ] {
            let mut slots = vec![0u64; 1000];
            if inside {
                pool.install(|| with_workers_awake(|| fill(&mut slots, waiting)));
            } else {
                fill(&mut slots, waiting);
            }
            let want: Vec<u64> = (0..1000).map(|i| i as u64 / 7 + 1).collect();
            assert_eq!(slots, want, "inside a pool: {inside}, {waiting:?}");
        }
    }

    #[test]
    fn a_panic_in_a_task_propagates_after_the_others_ran() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let ran = AtomicUsize::new(0);
        let caught = pool.install(|| {
            std::panic::catch_unwind(|| {
                run_tasks(
                    Waiting::Spin,
                    (0..20).map(|k| {
                        let ran = &ran;
                        move || {
                            if k == 3 {
                                panic!("task 3");
                            }
                            ran.fetch_add(1, Ordering::Relaxed);
                        }
                    }),
                )
            })
        });
        assert!(caught.is_err());
        assert_eq!(ran.load(Ordering::Relaxed), 19);
    }

    #[test]
    fn a_panic_in_the_closure_releases_the_workers_and_propagates() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let caught =
            pool.install(|| std::panic::catch_unwind(|| with_workers_awake(|| panic!("inside"))));
        assert!(caught.is_err());
    }
}
