//! Bytes through the log reader of `formation report` (`RunLog::from_bytes`, what
//! `RunLog::read` runs on a file's contents): a log or an error, never a panic.
#![no_main]

use std::path::Path;

use formation_sim::record::RunLog;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(log) = RunLog::from_bytes(data, Path::new("fuzz.mcap")) {
        // what the report reads of every log first
        let _ = log.agent_count();
        let _ = log.ends_early_at();
    }
});
