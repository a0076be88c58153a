//! Ctrl-C (SIGINT) and SIGTERM: stop a run cleanly at the next
//! communication step.
//!
//! [`install`] registers handlers (signal-hook) that only store `true` in
//! an [`AtomicBool`] ([`requested`] reads it); the run's step stage
//! (`run::run_with`) polls it after every base step, writes a checkpoint, closes the CSV files and writes
//! `summary.json` with `status = "interrupted"`. The CLI then exits with
//! [`EXIT_CODE`] (130 = 128 + SIGINT, the shell convention). A second
//! signal while the first is being handled ends the process at once
//! (exit code 130), for a run stuck in a long step.
//!
//! Test hook: the environment variable `HAIL_TEST_STOP_AT_TICK=N` acts as
//! a signal arriving during base step `N` (see [`stop_at_tick`]).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, LazyLock, OnceLock};

use signal_hook::consts::{SIGINT, SIGTERM};

/// Exit code of an interrupted run (128 + SIGINT).
pub const EXIT_CODE: u8 = 130;

/// Set by the first SIGINT/SIGTERM (shared with signal-hook's handlers).
static REQUESTED: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(false)));
/// The outcome of the one installation (kept: `install` is idempotent).
static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();

/// Install the SIGINT and SIGTERM handlers (idempotent), through
/// signal-hook: the first signal sets the flag [`requested`] reads; a
/// signal arriving when the flag is already set ends the process with
/// [`EXIT_CODE`] at once (signal-hook's conditional shutdown, which
/// registers before the flag so it sees the first signal's flag unset).
pub fn install() -> std::io::Result<()> {
    INSTALLED
        .get_or_init(|| {
            for sig in [SIGINT, SIGTERM] {
                signal_hook::flag::register_conditional_shutdown(
                    sig,
                    EXIT_CODE as i32,
                    Arc::clone(&REQUESTED),
                )
                .and_then(|_| signal_hook::flag::register(sig, Arc::clone(&REQUESTED)))
                .map_err(|e| e.to_string())?;
            }
            Ok(())
        })
        .clone()
        .map_err(std::io::Error::other)
}

/// Has a stop been requested?
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// Request a stop (as the signal handler does).
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Forget a request (the library's tests; the CLI never resets it).
pub fn reset() {
    REQUESTED.store(false, Ordering::SeqCst);
}

/// `HAIL_TEST_STOP_AT_TICK=N`: behave as if interrupted once `N` base
/// steps are done (a hidden hook for the tests).
pub fn stop_at_tick() -> Option<u64> {
    std::env::var("HAIL_TEST_STOP_AT_TICK")
        .ok()
        .and_then(|s| s.trim().parse().ok())
}

/// `HAIL_TEST_ABORT_AT_TICK=N`: end the process without any cleanup once
/// `N` base steps are done, as a crash or `kill -9` would (tests only).
pub fn abort_at_tick() -> Option<u64> {
    std::env::var("HAIL_TEST_ABORT_AT_TICK")
        .ok()
        .and_then(|s| s.trim().parse().ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The handlers are installed (once, however often asked) and a
    /// SIGTERM sets the flag instead of ending the process.
    #[test]
    fn a_signal_requests_a_stop() {
        install().unwrap();
        install().unwrap();
        reset();
        assert!(!requested());
        signal_hook::low_level::raise(SIGTERM).unwrap();
        assert!(requested(), "the handler set the flag");
        reset();
    }
}
