//! Keeping a rayon pool's workers awake through a run of steps.
//!
//! A step of a long bar is one fork-join on the caller's rayon pool. Between two
//! steps the calling thread spends about a microsecond on the step's serial
//! part, and that is enough for rayon's idle workers to go to sleep; waking
//! them for the next step takes tens of microseconds on a virtual machine, a
//! sixth of a step at N = 1e5 (`docs/performance.md`). While a run of steps
//! goes on, [`with_workers_awake`] keeps the other workers busy looking for the
//! steps' jobs instead. It changes which thread runs a job, never what a job
//! computes: the results stay bit-identical.

use std::sync::atomic::{AtomicBool, Ordering};

/// Runs `f` on the calling thread while every other worker of the current rayon
/// pool (if any) runs the pool's pending jobs as soon as they appear, instead
/// of sleeping. The workers are released when `f` returns or panics. Meant for
/// the duration of many parallel steps: the other cores are busy all the while.
pub fn with_workers_awake<R>(f: impl FnOnce() -> R) -> R {
    let threads = rayon::current_num_threads();
    if threads < 2 || rayon::current_thread_index().is_none() {
        return f();
    }
    let done = AtomicBool::new(false);
    let caller = rayon::current_thread_index();
    rayon::in_place_scope(|s| {
        for _ in 1..threads {
            s.spawn(|_| {
                // The caller itself may pick a spinner up while it waits in a
                // join: it must not spin, or it would never finish `f`.
                if rayon::current_thread_index() == caller {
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
        // Outside any pool, or with one thread, it only runs the closure.
        assert_eq!(with_workers_awake(|| 7), 7);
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
