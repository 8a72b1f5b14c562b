//! SIGINT and SIGTERM during a run: the first sets a flag that the run loop reads between
//! control periods, so the run stops at a step boundary and closes its log and writes its
//! summary as a complete run does; a second one ends the process at once.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use signal_hook::consts::{SIGINT, SIGTERM};

/// Exit status of a process ended by signal `n` in the shell's convention (`128 + n`).
const SIGNAL_EXIT_BASE: i32 = 128;

/// The signals that stop a run.
const STOPPING: [i32; 2] = [SIGINT, SIGTERM];

/// The stop request of a run in progress.
pub struct Interrupt {
    /// the signal received first, 0 before any
    signal: Arc<AtomicUsize>,
}

impl Interrupt {
    /// Installs the handlers of SIGINT and SIGTERM.
    pub fn install() -> std::io::Result<Self> {
        let signal = Arc::new(AtomicUsize::new(0));
        let seen = Arc::new(AtomicBool::new(false));
        for s in STOPPING {
            // registered first, so it sees `seen` as the previous signal left it: a second signal exits
            signal_hook::flag::register_conditional_shutdown(s, SIGNAL_EXIT_BASE + s, Arc::clone(&seen))?;
            signal_hook::flag::register(s, Arc::clone(&seen))?;
            // which one: a second signal ends the process before anyone reads it again
            signal_hook::flag::register_usize(s, Arc::clone(&signal), s as usize)?;
        }
        Ok(Self { signal })
    }

    /// The signal that asked the run to stop, if one did.
    pub fn received(&self) -> Option<i32> {
        match self.signal.load(Ordering::Relaxed) {
            0 => None,
            s => i32::try_from(s).ok(),
        }
    }
}

/// The name of signal `s` ("SIGINT").
pub fn name(s: i32) -> &'static str {
    match s {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}

/// The exit status of a run stopped by signal `s`: 130 for SIGINT, 143 for SIGTERM.
pub fn exit_status(s: i32) -> u8 {
    u8::try_from(SIGNAL_EXIT_BASE + s).unwrap_or(u8::MAX)
}
