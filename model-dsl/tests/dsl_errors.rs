//! The model language's errors as the compiler shows them through `model!`:
//! each error case of issue 3 must fail to compile with its message
//! underlining the cause (`tests/ui/dsl_*.rs`, expected output in `.stderr`).

#[test]
fn model_errors_are_spanned_compile_errors() {
    // trybuild checks the cases with `cargo check` in a project of its own,
    // in the dev profile: without debug info its build of syn and codegen
    // takes about 60 % of the compiler's time (docs/performance.md, Build).
    std::env::set_var("CARGO_PROFILE_DEV_DEBUG", "false");
    trybuild::TestCases::new().compile_fail("tests/ui/dsl_*.rs");
}
