//! Sharing one native object between Python threads without a deadlock, and long native
//! loops that still answer Ctrl-C.
//!
//! A thread that waits for a lock while holding the GIL freezes the interpreter when the
//! lock's holder needs the GIL back. So the object is checked out and returned under a
//! short internal lock, and a thread waits for its turn with the GIL released, checking
//! for signals while it waits.

use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often a long native call takes the GIL back to run Python's signal handlers, so
/// that Ctrl-C raises `KeyboardInterrupt` well within a second.
pub const SIGNAL_PERIOD: Duration = Duration::from_millis(50);

/// Checks for signals every [`SIGNAL_PERIOD`] of a native loop run with the GIL released.
pub struct SignalCheck {
    next: Instant,
}

impl Default for SignalCheck {
    /// The first check one period from now.
    fn default() -> Self {
        Self { next: Instant::now() + SIGNAL_PERIOD }
    }
}

impl SignalCheck {
    /// Runs Python's signal handlers when a period has passed: their exception (such as
    /// `KeyboardInterrupt`) is returned for the loop to stop with.
    pub fn poll(&mut self) -> PyResult<()> {
        let now = Instant::now();
        if now < self.next {
            return Ok(());
        }
        self.next = now + SIGNAL_PERIOD;
        Python::attach(|py| py.check_signals())
    }
}

/// Where the shared value is.
enum Slot<T> {
    /// free to check out
    Here(Box<T>),
    /// a thread is using it
    Out,
    /// taken for good (`Checkout::take`)
    Gone,
}

/// A value one thread uses at a time; the others wait their turn with the GIL released.
pub struct Checkout<T> {
    slot: Mutex<Slot<T>>,
    returned: Condvar,
    /// why the value cannot be used once it is taken for good
    gone: fn() -> PyErr,
}

/// A checked-out value, returned to its [`Checkout`] when dropped (also on a panic).
struct Lent<'a, T> {
    owner: &'a Checkout<T>,
    value: Option<Box<T>>,
}

impl<T> Drop for Lent<'_, T> {
    fn drop(&mut self) {
        if let Some(v) = self.value.take() {
            *self.owner.lock() = Slot::Here(v);
            self.owner.returned.notify_one();
        }
    }
}

impl<T> Checkout<T> {
    /// The internal lock, held only to move the value in or out (never across Python code).
    fn lock(&self) -> MutexGuard<'_, Slot<T>> {
        self.slot.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl<T: Send> Checkout<T> {
    /// Shares `value`; `gone` is the error of every use after [`Checkout::take`].
    pub fn new(value: T, gone: fn() -> PyErr) -> Self {
        Self { slot: Mutex::new(Slot::Here(Box::new(value))), returned: Condvar::new(), gone }
    }

    /// The value out of its slot, waiting while another thread has it; call with the GIL
    /// released. Signals are checked while waiting (Ctrl-C ends the wait).
    fn check_out(&self) -> PyResult<Box<T>> {
        let mut slot = self.lock();
        loop {
            match std::mem::replace(&mut *slot, Slot::Out) {
                Slot::Here(v) => return Ok(v),
                Slot::Gone => {
                    *slot = Slot::Gone;
                    return Err((self.gone)());
                }
                Slot::Out => {
                    let (s, wait) =
                        self.returned.wait_timeout(slot, SIGNAL_PERIOD).unwrap_or_else(PoisonError::into_inner);
                    slot = s;
                    if wait.timed_out() {
                        drop(slot);
                        Python::attach(|py| py.check_signals())?;
                        slot = self.lock();
                    }
                }
            }
        }
    }

    /// Runs `f` on the value with the GIL released, after any other thread's use of it.
    pub fn with<R: Send>(&self, py: Python<'_>, f: impl FnOnce(&mut T) -> PyResult<R> + Send) -> PyResult<R> {
        py.detach(|| {
            let mut lent = Lent { owner: self, value: Some(self.check_out()?) };
            match lent.value.as_deref_mut() {
                Some(v) => f(v),
                None => Err((self.gone)()),
            }
        })
    }

    /// Takes the value for good, after any other thread's use of it; later uses raise `gone`.
    pub fn take(&self, py: Python<'_>) -> PyResult<T> {
        py.detach(|| {
            let v = self.check_out()?;
            *self.lock() = Slot::Gone;
            self.returned.notify_all();
            Ok(*v)
        })
    }
}
