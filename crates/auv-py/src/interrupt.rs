//! Ctrl-C while the GIL is released: Python's signal handler only sets a flag, which the
//! run's [`Interrupt`] reads (through `check_signals`, on the main thread) and which stops the
//! run; the `KeyboardInterrupt` it raises is kept, to be raised with what the run computed.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use auv_core::simulate::Interrupt;
use pyo3::prelude::*;

/// Ctrl-C during a run whose GIL is released, seen by the thread that runs it (the main
/// thread, which sees Python's signals).
#[derive(Default)]
pub(crate) struct KeyboardInterrupt {
    raised: Arc<Mutex<Option<PyErr>>>,
}

impl KeyboardInterrupt {
    /// The run's interrupt: yes once Python has a pending signal whose handler raised.
    pub(crate) fn interrupt(&self) -> Interrupt {
        let raised = Arc::clone(&self.raised);
        Interrupt::new(move || {
            Python::attach(|py| match py.check_signals() {
                Ok(()) => false,
                Err(e) => {
                    if let Ok(mut slot) = raised.lock() {
                        slot.get_or_insert(e);
                    }
                    true
                }
            })
        })
    }

    /// The exception the signal handler raised, if any.
    pub(crate) fn take(&self) -> Option<PyErr> {
        self.raised.lock().ok().and_then(|mut e| e.take())
    }
}

/// Runs `work(interrupt)` on a worker thread with the GIL released, while this thread, the one
/// that sees Python's signals, watches for Ctrl-C (every 20 ms, and when the worker ends). On
/// Ctrl-C `interrupt` says yes, so that `work` can stop; the `KeyboardInterrupt` is returned
/// with `work`'s result (`None` if the worker panicked).
pub(crate) fn with_ctrl_c<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Interrupt) -> T + Send,
) -> (Option<T>, Option<PyErr>) {
    let keyboard = KeyboardInterrupt::default();
    let stop = Arc::new(AtomicBool::new(false));
    let result = py.detach(|| {
        let interrupt = {
            let stop = Arc::clone(&stop);
            Interrupt::new(move || stop.load(Ordering::Relaxed))
        };
        let working = AtomicBool::new(true);
        let this = std::thread::current();
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| {
                // Marked done however the worker ends, and this thread woken.
                let _done = Done(&working, &this);
                work(&interrupt)
            });
            let watch = keyboard.interrupt();
            while working.load(Ordering::Acquire) {
                std::thread::park_timeout(std::time::Duration::from_millis(20));
                if working.load(Ordering::Acquire) && watch.requested() {
                    stop.store(true, Ordering::Relaxed);
                }
            }
            worker.join().ok()
        })
    });
    (result, keyboard.take())
}

/// Marks the worker of [`with_ctrl_c`] done when it ends (even by a panic) and wakes the
/// thread that waits for it.
struct Done<'a>(&'a AtomicBool, &'a std::thread::Thread);

impl Drop for Done<'_> {
    fn drop(&mut self) {
        self.0.store(false, Ordering::Release);
        self.1.unpark();
    }
}
