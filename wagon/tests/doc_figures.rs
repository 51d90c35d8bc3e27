//! The figures that docs/validation.md documents for the quick cases are
//! what the code computes now (`wagon figures --check --quick`), and a
//! document whose figure is off is caught, naming it.

use crate::common::{stderr, wagon};
use std::fs;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wagon_doc_figures_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

fn docs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs")
}

#[test]
fn the_documented_figures_of_the_quick_cases_are_current() {
    let out = scratch("current");
    let run = wagon(&[
        "figures",
        "--check",
        "--quick",
        "--docs",
        docs().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "docs/validation.md is stale; run `cargo run --release -p wagon -- figures --quick` \
         from the repository's root and review the diff:\n{}",
        stderr(&run)
    );
    let _ = fs::remove_dir_all(&out);
}

#[test]
fn a_figure_that_differs_from_the_run_fails_the_check_and_is_named() {
    let dir = scratch("stale");
    let copy = dir.join("docs");
    fs::create_dir_all(&copy).unwrap();
    let text = fs::read_to_string(docs().join("validation.md")).unwrap();
    let wedge = text
        .lines()
        .find(|l| l.starts_with("| wedge spring set, k_z |"))
        .expect("the generated table has the wedge spring's k_z")
        .to_string();
    let off = wedge.replace(" kN/m | `wagon springs`", "1 kN/m | `wagon springs`");
    assert_ne!(off, wedge);
    fs::write(copy.join("validation.md"), text.replace(&wedge, &off)).unwrap();
    let run = wagon(&[
        "figures",
        "--check",
        "--quick",
        "--docs",
        copy.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    let e = stderr(&run);
    assert_eq!(run.status.code(), Some(1), "{e}");
    assert!(e.contains(&off) && e.contains(&wedge), "{e}");
    // --check writes nothing.
    assert!(fs::read_to_string(copy.join("validation.md"))
        .unwrap()
        .contains(&off));
    let _ = fs::remove_dir_all(&dir);
}
