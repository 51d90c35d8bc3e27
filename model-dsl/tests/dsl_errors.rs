//! The model language's errors as the compiler shows them through `model!`:
//! each error case of issue 3 must fail to compile with its message
//! underlining the cause (`tests/ui/dsl_*.rs`, expected output in `.stderr`).

use std::path::{Path, PathBuf};

/// trybuild checks the cases in a project of its own under
/// `target/tests/trybuild`, in the dev profile it copies from the
/// workspace, where the macro and its crates are optimised for expanding
/// whole wagons. Ten small cases need none of it: a cargo configuration
/// beside that project builds them unoptimised and without debug info,
/// 8 s of build instead of 60 (docs/performance.md, Build).
fn unoptimised_trybuild_project() {
    let exe = std::env::current_exe().expect("the test binary's path");
    let target = exe
        .ancestors()
        .find(|dir| dir.join("CACHEDIR.TAG").is_file())
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target"));
    let dir = target.join("tests/trybuild/.cargo");
    std::fs::create_dir_all(&dir).expect("trybuild's folder can be written");
    std::fs::write(
        dir.join("config.toml"),
        "# Written by model-dsl/tests/dsl_errors.rs.\n\
         [profile.dev]\ndebug = false\n\
         [profile.dev.package.\"*\"]\nopt-level = 0\n\
         [profile.dev.build-override]\nopt-level = 0\n",
    )
    .expect("trybuild's cargo configuration can be written");
}

#[test]
fn model_errors_are_spanned_compile_errors() {
    unoptimised_trybuild_project();
    trybuild::TestCases::new().compile_fail("tests/ui/dsl_*.rs");
}
