//! The shipped scenarios (the repository's `scenarios/*.toml`), built into the library so
//! that `formation list`, `formation run NAME` and the wheel find them wherever they run.

include!(concat!(env!("OUT_DIR"), "/shipped.rs"));

/// The names of the shipped scenarios (file names without `.toml`), sorted.
pub fn names() -> Vec<&'static str> {
    SHIPPED.iter().map(|(file, _)| file.trim_end_matches(".toml")).collect()
}

/// The TOML text of the shipped scenario `name`: `p0_collision_free_formation`, with or
/// without `.toml`, or as `scenarios/<file>` (the path a log of it records).
pub fn text(name: &str) -> Option<&'static str> {
    let name = name.strip_prefix("scenarios/").unwrap_or(name);
    let file = if name.ends_with(".toml") { name.to_string() } else { format!("{name}.toml") };
    SHIPPED.iter().find(|(f, _)| *f == file).map(|(_, text)| *text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_of_the_scenarios_folder_is_shipped_with_its_text() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
        let mut files: Vec<String> = std::fs::read_dir(dir)
            .expect("the scenarios folder")
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .filter(|f| f.ends_with(".toml"))
            .collect();
        files.sort();
        assert_eq!(names(), files.iter().map(|f| f.trim_end_matches(".toml")).collect::<Vec<_>>());
        for f in &files {
            let on_disk = std::fs::read_to_string(format!("{dir}/{f}")).expect("read");
            assert_eq!(text(f), Some(on_disk.as_str()), "{f}");
            assert_eq!(text(&format!("scenarios/{f}")), Some(on_disk.as_str()));
            assert_eq!(text(f.trim_end_matches(".toml")), Some(on_disk.as_str()));
        }
        assert_eq!(text("no_such_scenario"), None);
    }
}
