//! Ctrl-C (SIGINT), SIGTERM and SIGHUP: a flag that the commands read, so that they end
//! cleanly (a finalized recording, the results so far) and exit with 130.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use auv_core::simulate::Interrupt;

use crate::exit::ExitStatus;

/// Installs the handler: the first signal sets the returned flag; a second one exits at once,
/// saying that `unfinished` is left unfinished.
pub fn stop_flag(unfinished: &'static str) -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let installed = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            eprintln!("auv: interrupted twice; exiting without {unfinished}");
            std::process::exit(ExitStatus::Interrupted as i32);
        }
    });
    if let Err(e) = installed {
        eprintln!("auv: warning: Ctrl-C will not stop cleanly ({unfinished}): {e}");
    }
    stop
}

/// The core's [`Interrupt`] reading `flag`.
pub fn interrupt(flag: &Arc<AtomicBool>) -> Interrupt {
    let flag = Arc::clone(flag);
    Interrupt::new(move || flag.load(Ordering::Relaxed))
}
