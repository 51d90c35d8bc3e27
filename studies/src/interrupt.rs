//! Ctrl-C (SIGINT) on a long run (`wagon hunting`, `sweep`, `critical-speed`,
//! `compare`, `stability`, `bogie-test`, `rig-study`): the first asks the run
//! to stop after its current step and keep what it has computed; a second
//! ends the program at once. The short commands keep the default (end at
//! once; they write their results only at the end, so nothing half-written
//! is left).

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// The exit status of an interrupted run (128 + SIGINT, as shells report it).
pub const EXIT_STATUS: u8 = 130;

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    if REQUESTED.swap(true, Ordering::SeqCst) {
        // SAFETY: _exit is async-signal-safe.
        unsafe { libc::_exit(i32::from(EXIT_STATUS)) }
    }
}

/// Makes Ctrl-C a request to stop ([`requested`]) instead of an end.
pub fn install() {
    #[cfg(unix)]
    // SAFETY: the handler only touches an atomic and calls _exit, both
    // async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, on_sigint as *const () as libc::sighandler_t);
    }
}

/// Whether Ctrl-C has asked the run to stop.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
