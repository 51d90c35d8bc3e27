//! `wagon figures --build-cost`: the build's cost as a new user meets it,
//! from cold `target/` folders, for docs/performance.md's Build table.
//! Each commit is cloned from this repository into its own folder under
//! `--out` and its crates fetched first (`cargo fetch`), so that no timing
//! holds a download. The two commits build one after the other on the same
//! machine, so their ratio compares like with like on a machine whose
//! speed drifts; so do their `.ci/run`s, last, each from a fresh clone.

use super::CliError;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The compiled model edited for the rebuild, and the edit: a damping of
/// the constant-contact side bearings.
pub const EDITED_FILE: &str = "vehicles/constant-contact/src/lib.rs";
pub const EDIT_FROM: &str = "cc: 15 kN s/m";
pub const EDIT_TO: &str = "cc: 16 kN s/m";

/// A cargo command's wall time and the crates it compiled.
struct Built {
    seconds: f64,
    compiled: Vec<String>,
}

/// Runs `cargo args` in `dir`, failing with cargo's own message.
fn cargo(dir: &Path, args: &[&str]) -> Result<Built, CliError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    timed(
        dir,
        Command::new(cargo).args(args),
        &format!("cargo {}", args.join(" ")),
    )
}

/// Runs `command` (written `line`) in `dir`: its wall time and the crates
/// cargo compiled in it, or its output's tail if it fails.
fn timed(dir: &Path, command: &mut Command, line: &str) -> Result<Built, CliError> {
    eprintln!("figures: {} $ {line}", dir.display());
    let started = Instant::now();
    let output = command
        .current_dir(dir)
        // The clone's own target folder, whatever the caller's is.
        .env_remove("CARGO_TARGET_DIR")
        .output()
        .map_err(|e| CliError::Failed(format!("{line}: {e}")))?;
    let seconds = started.elapsed().as_secs_f64();
    let log = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        let stdout = String::from_utf8_lossy(&output.stdout);
        let tail: Vec<&str> = log.lines().chain(stdout.lines()).rev().take(20).collect();
        return Err(CliError::Failed(format!(
            "{line} in {} failed:\n{}",
            dir.display(),
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        )));
    }
    let compiled = log
        .lines()
        .filter_map(|l| l.trim().strip_prefix("Compiling "))
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect();
    Ok(Built { seconds, compiled })
}

/// `git args` in `dir`: its output, trimmed, or git's message.
pub(super) fn git(dir: &Path, args: &[&str]) -> Result<String, CliError> {
    let output = Command::new("git")
        .args(args)
        .current_dir(dir)
        .output()
        .map_err(|e| CliError::Failed(format!("git {}: {e}", args.join(" "))))?;
    if !output.status.success() {
        return Err(CliError::BadInput(format!(
            "git {} in {}: {}",
            args.join(" "),
            dir.display(),
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    Ok(String::from_utf8_lossy(&output.stdout).trim().to_string())
}

/// A fresh clone of `root` at `commit` in `dir`, its crates fetched.
fn clone_at(root: &Path, commit: &str, dir: &Path) -> Result<(), CliError> {
    if dir.exists() {
        std::fs::remove_dir_all(dir)
            .map_err(|e| CliError::Failed(format!("{}: {e}", dir.display())))?;
    }
    let target = dir.to_string_lossy();
    git(root, &["clone", "-q", "--no-checkout", ".", &target])?;
    git(dir, &["checkout", "-q", commit])?;
    cargo(dir, &["fetch"])?;
    Ok(())
}

/// Measures the build of `old` and of this repository's HEAD, and returns
/// the figures as the summary the Build table is written from.
pub fn measure(root: &Path, out: &Path, old: &str) -> Result<Value, CliError> {
    let old = git(
        root,
        &["rev-parse", "--short=10", &format!("{old}^{{commit}}")],
    )
    .map_err(|_| {
        CliError::BadInput(format!(
            "--old {old}: not a commit of the repository at {}; give a commit or a tag \
             (`git log --oneline`)",
            root.display()
        ))
    })?;
    let new = git(root, &["rev-parse", "--short=10", "HEAD"])?;
    if !git(root, &["status", "--porcelain", "--untracked-files=no"])?.is_empty() {
        eprintln!("figures: the working tree has changes; the build measures the commit {new}");
    }
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::BadInput(format!("--out: cannot create {}: {e}", out.display())))?;
    let out = out
        .canonicalize()
        .map_err(|e| CliError::Failed(format!("{}: {e}", out.display())))?;
    let (old_dir, new_dir): (PathBuf, PathBuf) = (out.join("old"), out.join("new"));
    clone_at(root, &old, &old_dir)?;
    clone_at(root, &new, &new_dir)?;
    let program = ["build", "--release", "-p", "wagon"];
    let old_first = cargo(&old_dir, &program)?;
    let new_first = cargo(&new_dir, &program)?;

    let edited = new_dir.join(EDITED_FILE);
    let text = std::fs::read_to_string(&edited)
        .map_err(|e| CliError::Failed(format!("{}: {e}", edited.display())))?;
    if !text.contains(EDIT_FROM) {
        return Err(CliError::Failed(format!(
            "{EDITED_FILE} has no `{EDIT_FROM}` to edit; change build_cost.rs's edit"
        )));
    }
    std::fs::write(&edited, text.replacen(EDIT_FROM, EDIT_TO, 1))
        .map_err(|e| CliError::Failed(format!("{}: {e}", edited.display())))?;
    let rebuild = cargo(&new_dir, &program)?;

    // README's test command and then its main command, from a cold
    // `target/` as a newcomer runs them: the main command may build only
    // the binary (one feature set for every crate).
    let tests_dir = out.join("tests-first");
    clone_at(root, &new, &tests_dir)?;
    let tests = cargo(
        &tests_dir,
        &["test", "--workspace", "--release", "--no-run"],
    )?;
    let main_after_tests = cargo(&tests_dir, &program)?;
    let one_test = cargo(
        &tests_dir,
        &[
            "test",
            "--release",
            "-p",
            "models",
            "--test",
            "rig_snapshot",
            "--no-run",
        ],
    )?;
    // CI's whole run, README's test command included, each from a fresh
    // clone as CI has it.
    let ci = |commit: &str, name: &str| -> Result<Built, CliError> {
        let dir = out.join(name);
        clone_at(root, commit, &dir)?;
        let built = timed(&dir, Command::new("bash").arg(".ci/run"), "bash .ci/run")?;
        std::fs::remove_dir_all(&dir)
            .map_err(|e| CliError::Failed(format!("{}: {e}", dir.display())))?;
        Ok(built)
    };
    let ci_old = ci(&old, "ci-old")?;
    let ci_new = ci(&new, "ci-new")?;
    let figures = |b: &Built| json!({ "seconds": b.seconds, "compiled": b.compiled });
    Ok(json!({
        "old": old,
        "new": new,
        "first_build_old": figures(&old_first),
        "first_build_new": figures(&new_first),
        "rebuild_after_edit": figures(&rebuild),
        "first_test_build": figures(&tests),
        "main_after_tests": figures(&main_after_tests),
        "one_test_package": figures(&one_test),
        "ci_old": figures(&ci_old),
        "ci_new": figures(&ci_new),
    }))
}
