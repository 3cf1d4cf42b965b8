//! SIGINT, SIGTERM and SIGHUP held while a tree is staged and renamed.

use std::sync::atomic::{AtomicI32, Ordering};

/// Notes SIGINT, SIGTERM and SIGHUP instead of dying while alive; re-raises
/// the first one that arrived when dropped (with the old disposition).
pub(super) struct HeldSignals {
    old: Vec<(libc::c_int, libc::sighandler_t)>,
}

static PENDING: AtomicI32 = AtomicI32::new(0);

/// Whether a held signal arrived.
pub(super) fn interrupted() -> bool {
    PENDING.load(Ordering::SeqCst) != 0
}

extern "C" fn note_signal(sig: libc::c_int) {
    PENDING.store(sig, Ordering::SeqCst);
}

impl HeldSignals {
    pub(super) fn hold() -> HeldSignals {
        let mut old = vec![];
        for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            // SAFETY: installs an async-signal-safe handler (one atomic store).
            let prev = unsafe {
                libc::signal(
                    sig,
                    note_signal as extern "C" fn(libc::c_int) as libc::sighandler_t,
                )
            };
            if prev == libc::SIG_IGN {
                // Ignored by whoever started us (nohup, `cmd &` in a script):
                // stay ignored, as the user asked, rather than abort on it.
                // SAFETY: puts back the disposition that was there.
                unsafe { libc::signal(sig, libc::SIG_IGN) };
                continue;
            }
            old.push((sig, prev));
        }
        HeldSignals { old }
    }
}

impl Drop for HeldSignals {
    fn drop(&mut self) {
        for &(sig, prev) in &self.old {
            // SAFETY: restores the handler that was installed before.
            unsafe { libc::signal(sig, prev) };
        }
        let sig = PENDING.swap(0, Ordering::SeqCst);
        if sig != 0 {
            // SAFETY: delivers the held signal with the original disposition.
            unsafe { libc::raise(sig) };
        }
    }
}
