//! Scenario bytes through the path of `formation check`: UTF-8, TOML into a `Scenario`,
//! then every check. Any input gives a scenario or an error, never a panic.
#![no_main]

use formation_sim::Scenario;
use libfuzzer_sys::fuzz_target;

/// The file name errors carry.
const NAME: &str = "fuzz.toml";

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(s) = Scenario::parse(text, NAME) {
        let _ = s.validated(text, NAME);
    }
});
