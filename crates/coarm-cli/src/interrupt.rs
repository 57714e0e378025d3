//! Ctrl-C as a flag that long runs look at (`log`, `--watch`), caught once per process.

use crate::InputError;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit code of a run stopped by Ctrl-C (128 + SIGINT).
pub const EXIT_CODE: u8 = 130;

static REQUESTED: AtomicBool = AtomicBool::new(false);
static CAUGHT: OnceLock<Result<(), String>> = OnceLock::new();

/// From now on Ctrl-C sets the returned flag instead of ending the process.
pub fn catch() -> Result<&'static AtomicBool, InputError> {
    CAUGHT
        .get_or_init(|| {
            ctrlc::set_handler(|| REQUESTED.store(true, Ordering::Relaxed))
                .map_err(|e| e.to_string())
        })
        .clone()
        .map(|()| &REQUESTED)
        .map_err(|e| InputError(format!("cannot handle Ctrl-C: {e}")))
}

/// Whether Ctrl-C was pressed since [`catch`].
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
