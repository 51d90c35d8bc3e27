//! What the program's tests share: running the `wagon` binary and checking
//! how it ended. (Each test file uses a part of it.)
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the `wagon` binary with `args`.
pub fn wagon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wagon"))
        .args(args)
        .output()
        .expect("the wagon binary runs")
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

pub fn assert_ok(out: &Output) {
    assert!(out.status.success(), "{}", stderr(out));
}

/// Exit code 2 (bad input) with a message containing `expected`, no panic.
pub fn assert_refused(out: &Output, expected: &str) {
    let e = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains(expected), "'{expected}' not in: {e}");
    assert!(!e.contains("panicked"), "{e}");
}

/// The JSON file at `path` (a run's `summary.json`), parsed.
pub fn read_json(path: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_slice(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A sweep folder's case files (finished and failed, not the temporary
/// files of a writer) by name, with their contents.
pub fn sweep_case_files(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    let Ok(entries) = std::fs::read_dir(dir.join("cases")) else {
        return Default::default();
    };
    entries
        .flatten()
        .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
        .map(|e| {
            let text = std::fs::read(e.path()).unwrap();
            (e.file_name().to_string_lossy().into_owned(), text)
        })
        .collect()
}
