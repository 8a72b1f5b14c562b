//! One run per output folder: a run holds `DIR/.lock` (its process id) while it writes
//! there, and a second run into the same folder is refused instead of interleaving two
//! MCAP logs in one file. A lock left by a process that no longer exists (a run killed
//! with SIGKILL) is taken over with a warning.

use std::fs::OpenOptions;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{Context, Result, bail};

/// Name of the lock file inside the output folder.
const LOCK_FILE: &str = ".lock";

/// A lock whose file is younger than this but holds no process id yet is being written by
/// the run that just took it.
const FRESH_LOCK: Duration = Duration::from_secs(5);

/// The held lock of an output folder, released (its file removed) when dropped.
pub struct OutLock {
    path: PathBuf,
}

impl OutLock {
    /// Takes the lock of `dir`, which must exist.
    pub fn take(dir: &Path) -> Result<Self> {
        let path = dir.join(LOCK_FILE);
        // a stale lock is removed once, then taken like a free one
        for _ in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut file) => {
                    writeln!(file, "{}", std::process::id())
                        .with_context(|| format!("{}: cannot write the lock", path.display()))?;
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => match holder(&path) {
                    Holder::Live(pid) => bail!(
                        "{}: another run (process {pid}) is writing into this folder; wait for it to end or give another `--out` (a lock of a process that no longer runs is taken over)",
                        dir.display()
                    ),
                    Holder::Dead(pid) => {
                        eprintln!(
                            "warning: {}: taking over the lock of process {pid}, which no longer runs (a run killed before it could clean up)",
                            path.display()
                        );
                        std::fs::remove_file(&path)
                            .with_context(|| format!("{}: cannot remove the stale lock", path.display()))?;
                    }
                },
                Err(e) => {
                    return Err(e).with_context(|| format!("{}: cannot write into the output folder", dir.display()));
                }
            }
        }
        bail!("{}: the lock was taken again while a stale one was removed; retry", path.display())
    }
}

impl Drop for OutLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Who holds a lock file.
enum Holder {
    /// a running process (or one just taking the lock)
    Live(String),
    /// a process that no longer exists
    Dead(String),
}

fn holder(path: &Path) -> Holder {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let Ok(pid) = text.trim().parse::<u32>() else {
        let age = std::fs::metadata(path).and_then(|m| m.modified()).ok().and_then(|t| t.elapsed().ok());
        return match age {
            Some(a) if a > FRESH_LOCK => Holder::Dead(format!("`{}`", text.trim())),
            _ => Holder::Live("being started".to_string()),
        };
    };
    if is_running(pid) { Holder::Live(pid.to_string()) } else { Holder::Dead(pid.to_string()) }
}

/// Whether process `pid` exists; where that cannot be told (no `/proc`), it is taken to run.
fn is_running(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}
