//! The logs this process is writing: a second run into the same file is refused (it would
//! interleave two MCAP streams), and reading a log before its run closed it says why
//! instead of failing on the unfinished file.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError};

use pyo3::prelude::*;

use crate::errors::{LogError, argument_error};

/// The absolute paths of the logs being written.
static OPEN: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// `path` made absolute (against the working directory) so that two spellings compare equal.
fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// A log being written by a run of this process; released when dropped.
pub struct LogClaim(PathBuf);

impl LogClaim {
    /// Claims `path` for one run; refused (`ArgumentError` on `log`) while another run writes it.
    pub fn new(path: &Path) -> PyResult<Self> {
        let path = absolute(path);
        let mut open = OPEN.lock().unwrap_or_else(PoisonError::into_inner);
        if open.contains(&path) {
            return Err(argument_error(
                "log",
                format!("`log`: {} is being written by another run of this process", path.display()),
                false,
            ));
        }
        open.push(path.clone());
        Ok(Self(path))
    }
}

impl Drop for LogClaim {
    fn drop(&mut self) {
        OPEN.lock().unwrap_or_else(PoisonError::into_inner).retain(|p| *p != self.0);
    }
}

/// `LogError` when `path` is a log that a run of this process has not closed yet.
pub fn refuse_open(path: &Path) -> PyResult<()> {
    let path = absolute(path);
    if OPEN.lock().unwrap_or_else(PoisonError::into_inner).contains(&path) {
        return Err(LogError::new_err(format!(
            "{}: the log of a Simulation still running in this process; it is complete and readable once \
             its `summary()` is called (or the Simulation is deleted)",
            path.display()
        )));
    }
    Ok(())
}
