//! Parallelism across runs: a pool of worker threads (rayon), each making one sequential run
//! at a time. A single run never spreads over threads ([`crate::simulate`]).
//!
//! [`map_in_order`] runs a batch whose items are taken in input order, as a queue: a caller
//! that stops the batch part-way (Ctrl-C) keeps the results of the first items and knows that
//! those not started are the last. [`MonteCarlo`](crate::monte_carlo::MonteCarlo) runs its study
//! on a [`pool`] too.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::simulate::Interrupt;
use crate::{Error, Result};

/// A pool of `threads` worker threads (`None`: one per core, rayon's default).
///
/// # Errors
/// [`Error::InvalidParameter`] naming `threads` for zero threads, or when the operating system
/// refuses the threads.
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let invalid = |reason| Error::InvalidParameter {
        name: "threads",
        value: threads.map_or(f64::NAN, |n| n as f64),
        reason,
    };
    if threads == Some(0) {
        return Err(invalid("at least one thread"));
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    builder
        .build()
        .map_err(|_| invalid("the thread pool could not be created"))
}

/// What became of one item of [`map_in_order`]: its result, or the panic it raised.
pub type Outcome<T> = std::thread::Result<T>;

/// `run(i)` for every `i` in `0..n`, on a [`pool`] of `threads` workers (`None`: one per
/// core; never more than `n`), each taking the next index in input order; the outcomes in
/// input order.
///
/// Once `interrupt` says to stop (it is asked before each item starts), no further item
/// starts: those are `None`. An item in progress is the caller's to stop (the same interrupt
/// in its run's options, say). An item that panics is `Some(Err(panic))`; the others run on.
///
/// # Errors
/// Those of [`pool`].
///
/// # Example
/// ```
/// use auv_core::parallel::map_in_order;
/// let squares = map_in_order(5, Some(2), None, |i| i * i)?;
/// let squares: Vec<usize> = squares.into_iter().map(|r| r.unwrap().unwrap()).collect();
/// assert_eq!(squares, [0, 1, 4, 9, 16]);
/// # Ok::<(), auv_core::Error>(())
/// ```
pub fn map_in_order<T: Send>(
    n: usize,
    threads: Option<usize>,
    interrupt: Option<&Interrupt>,
    run: impl Fn(usize) -> T + Sync,
) -> Result<Vec<Option<Outcome<T>>>> {
    let cores = || std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let pool = pool(Some(threads.unwrap_or_else(cores).min(n.max(1))))?;
    let workers = pool.current_num_threads().min(n);
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Outcome<T>>>> = Mutex::new((0..n).map(|_| None).collect());
    pool.scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|_| {
                loop {
                    if interrupt.is_some_and(Interrupt::requested) {
                        return;
                    }
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= n {
                        return;
                    }
                    let outcome = catch_unwind(AssertUnwindSafe(|| run(i)));
                    if let Ok(mut slots) = results.lock() {
                        slots[i] = Some(outcome);
                    }
                }
            });
        }
    });
    Ok(results.into_inner().unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;

    #[test]
    fn every_item_runs_once_in_input_order_whatever_the_threads() {
        for threads in [None, Some(1), Some(2), Some(3), Some(64)] {
            let calls = AtomicUsize::new(0);
            let out = map_in_order(100, threads, None, |i| {
                calls.fetch_add(1, Ordering::Relaxed);
                2 * i
            })
            .unwrap();
            assert_eq!(calls.load(Ordering::Relaxed), 100);
            for (i, r) in out.into_iter().enumerate() {
                assert_eq!(r.unwrap().unwrap(), 2 * i);
            }
        }
        assert!(map_in_order(0, None, None, |i| i).unwrap().is_empty());
    }

    #[test]
    fn zero_threads_is_an_invalid_parameter() {
        let e = map_in_order(3, Some(0), None, |i| i).unwrap_err();
        assert!(
            matches!(
                e,
                Error::InvalidParameter {
                    name: "threads",
                    ..
                }
            ),
            "{e}"
        );
    }

    /// Items are taken in order: with one thread and a stop requested by item 3, items 0–3
    /// ran and the rest did not.
    #[test]
    fn an_interrupt_keeps_the_first_items_and_starts_no_other() {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let interrupt = Interrupt::new(move || flag.load(Ordering::Relaxed));
        let out = map_in_order(10, Some(1), Some(&interrupt), |i| {
            if i == 3 {
                stop.store(true, Ordering::Relaxed);
            }
            i
        })
        .unwrap();
        assert!(out[4..].iter().all(Option::is_none));
        let ran: Vec<usize> = out.into_iter().flatten().map(|r| r.unwrap()).collect();
        assert_eq!(ran, [0, 1, 2, 3]);
    }

    /// A panicking item is its own outcome; the others are computed.
    #[test]
    fn a_panicking_item_does_not_lose_the_others() {
        let out = map_in_order(6, Some(2), None, |i| {
            assert!(i != 2, "item 2 fails");
            i
        })
        .unwrap();
        for (i, r) in out.into_iter().enumerate() {
            let r = r.expect("every item ran");
            if i == 2 {
                assert!(r.is_err());
            } else {
                assert_eq!(r.unwrap(), i);
            }
        }
    }
}
