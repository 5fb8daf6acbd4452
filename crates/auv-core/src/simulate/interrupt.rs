//! [`Interrupt`]: a caller's request to stop a run.

use std::sync::Arc;

/// A caller's request to stop a run ([`SimulationOptions::interrupt`](super::SimulationOptions)):
/// a function saying whether to stop (a Ctrl-C flag, say).
///
/// ```
/// use auv_core::simulate::Interrupt;
/// use std::sync::Arc;
/// use std::sync::atomic::{AtomicBool, Ordering};
/// let stop = Arc::new(AtomicBool::new(false));
/// let flag = Arc::clone(&stop);
/// let interrupt = Interrupt::new(move || flag.load(Ordering::Relaxed));
/// assert!(!interrupt.requested());
/// stop.store(true, Ordering::Relaxed);
/// assert!(interrupt.requested());
/// ```
#[derive(Clone)]
pub struct Interrupt(Arc<dyn Fn() -> bool + Send + Sync>);

impl Interrupt {
    /// The request that `requested` makes.
    pub fn new(requested: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        Self(Arc::new(requested))
    }

    /// Whether the run is to stop now.
    #[must_use]
    pub fn requested(&self) -> bool {
        (self.0)()
    }
}

impl std::fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Interrupt(..)")
    }
}

/// The same request (one function, shared), as options compare.
impl PartialEq for Interrupt {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}
