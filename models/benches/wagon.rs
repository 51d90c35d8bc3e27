//! The empty wagon's rhs and Jacobian on the three backends, generated
//! code against the JIT and the interpreter running the same programs
//! (measured in the same run); the run-time compilation of the wagon (its
//! source to programs, and the JIT's programs to machine code); and the Newton matrix's factorisation and solve, condensed against
//! faer's general sparse LU, at a running state: settled at 23 m/s, the
//! leading wheelset pushed 3 mm aside and run for 0.05 s.

use interp::RunTimeModel;
use models::wagon::FreightWagon;
use runtime::solver::{IterationMatrix, Park, Recorder};
use runtime::System;
use std::sync::OnceLock;
use vehicle_empty::Wagon;

fn main() {
    divan::main();
}

/// The running state (computed once).
fn state() -> &'static Vec<f64> {
    static STATE: OnceLock<Vec<f64>> = OnceLock::new();
    STATE.get_or_init(|| {
        let mut wagon = Wagon::at_speed(23.0);
        let (mut y, _) = wagon.settle(0.05, &mut Recorder::none()).expect("settles");
        let i = Wagon::state_index("front.wheelset_front.y").expect("leading wheelset");
        y[i] += 3e-3;
        Park::new(Wagon::solver_options())
            .integrate(&mut wagon, 0.05, 0.1, &mut y, &mut Recorder::none())
            .expect("runs");
        y
    })
}

/// The wagon's programs, compiled from its source (once).
fn programs() -> &'static codegen::mechanics::CompiledModel {
    static PROGRAMS: OnceLock<codegen::mechanics::CompiledModel> = OnceLock::new();
    PROGRAMS.get_or_init(|| codegen::compile_source(Wagon::SOURCE).expect("the wagon compiles"))
}

fn at_speed(mut model: RunTimeModel) -> RunTimeModel {
    model
        .set_param("speed", 23.0)
        .expect("the wagon has a speed");
    model
}

fn interpreted() -> RunTimeModel {
    at_speed(RunTimeModel::interpreted(programs().clone()))
}

fn jit() -> RunTimeModel {
    at_speed(RunTimeModel::jit(programs().clone()).expect("the JIT compiles the wagon"))
}

/// The wagon's source to programs, as a model file is compiled at run time.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn compile_source() -> codegen::mechanics::CompiledModel {
    codegen::compile_source(divan::black_box(Wagon::SOURCE)).expect("the wagon compiles")
}

/// The JIT: the wagon's law-input, rhs, Jacobian and output programs to
/// machine code.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn compile_jit(bencher: divan::Bencher) {
    let programs = programs();
    bencher.bench_local(|| RunTimeModel::jit(programs.clone()).expect("compiles"));
}

#[divan::bench]
fn rhs_jit(bencher: divan::Bencher) {
    let (mut wagon, y) = (jit(), state());
    let mut dy = vec![0.0; y.len()];
    bencher.bench_local(|| wagon.rhs(0.1, divan::black_box(y), &mut dy));
}

#[divan::bench]
fn jacobian_jit(bencher: divan::Bencher) {
    let (mut wagon, y) = (jit(), state());
    let mut values = vec![0.0; wagon.jacobian_pattern().nnz()];
    bencher.bench_local(|| wagon.jacobian(0.1, divan::black_box(y), &mut values));
}

#[divan::bench]
fn rhs_compiled(bencher: divan::Bencher) {
    let (mut wagon, y) = (Wagon::at_speed(23.0), state());
    let mut dy = vec![0.0; y.len()];
    bencher.bench_local(|| wagon.rhs(0.1, divan::black_box(y), &mut dy));
}

#[divan::bench]
fn rhs_interpreted(bencher: divan::Bencher) {
    let (mut wagon, y) = (interpreted(), state());
    let mut dy = vec![0.0; y.len()];
    bencher.bench_local(|| wagon.rhs(0.1, divan::black_box(y), &mut dy));
}

#[divan::bench]
fn jacobian_compiled(bencher: divan::Bencher) {
    let (mut wagon, y) = (Wagon::at_speed(23.0), state());
    let mut values = vec![0.0; wagon.jacobian_pattern().nnz()];
    bencher.bench_local(|| wagon.jacobian(0.1, divan::black_box(y), &mut values));
}

#[divan::bench]
fn jacobian_interpreted(bencher: divan::Bencher) {
    let (mut wagon, y) = (interpreted(), state());
    let mut values = vec![0.0; wagon.jacobian_pattern().nnz()];
    bencher.bench_local(|| wagon.jacobian(0.1, divan::black_box(y), &mut values));
}

/// Factor `I - c J` at the running state with the wagon's mean step (0.14 ms,
/// `c = 0.6 h`) and solve once, as a Newton iteration does.
fn newton_matrix(bencher: divan::Bencher, condense: bool) {
    let (mut wagon, y) = (Wagon::at_speed(23.0), state());
    let mut jac = vec![0.0; wagon.jacobian_pattern().nnz()];
    wagon.jacobian(0.1, y, &mut jac);
    let mut matrix = IterationMatrix::new(wagon.jacobian_pattern(), 0, condense).expect("plans");
    let mut x = vec![0.0; y.len()];
    bencher.bench_local(|| {
        matrix.factor(0.6 * 1.4e-4, &jac).expect("factors");
        x.iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = (i as f64).sin());
        matrix.solve(&mut x);
    });
}

#[divan::bench]
fn newton_matrix_condensed(bencher: divan::Bencher) {
    newton_matrix(bencher, true);
}

#[divan::bench]
fn newton_matrix_sparse_lu(bencher: divan::Bencher) {
    newton_matrix(bencher, false);
}
