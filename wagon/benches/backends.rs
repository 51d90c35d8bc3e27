//! The main job (the empty wagon, 23 m/s, 5 mm, 15 s) on the three
//! backends in one run, one sample each: the generated code built into the
//! program, the JIT and the interpreter. `build` is the simulator's set-up
//! (for the JIT and the interpreter, compiling the wagon's source at run
//! time); `run` the integration alone. `wagon figures` measures the same
//! runs from the command line for docs/performance.md.
//!
//! Run: `cargo bench -p wagon --bench backends`

use studies::flange::standard_onset;
use studies::hunting::{run_hunting, HuntingCase};
use studies::vehicle::{self, Backend, HuntingVehicle};

fn main() {
    studies::vehicle::install(vehicles::REGISTRY);
    divan::main();
}

const BACKENDS: [Backend; 3] = [Backend::Compiled, Backend::Jit, Backend::Interpreter];

fn build(backend: Backend) -> Box<dyn HuntingVehicle> {
    vehicle::vehicle_on(vehicle::DEFAULT_MODEL, Some(backend))
        .and_then(|entry| entry.build())
        .expect("the default wagon builds on every backend")
}

#[divan::bench(args = BACKENDS, sample_count = 1, sample_size = 1)]
fn build_simulator(backend: Backend) -> Box<dyn HuntingVehicle> {
    build(backend)
}

#[divan::bench(args = BACKENDS, sample_count = 1, sample_size = 1)]
fn main_job_run(bencher: divan::Bencher, backend: Backend) {
    let case = HuntingCase {
        speed: 23.0,
        disturbance: 5e-3,
        duration: 15.0,
    };
    let onset = standard_onset().unwrap();
    bencher
        .with_inputs(|| build(backend))
        .bench_local_values(|mut wagon| {
            let r = run_hunting(wagon.as_mut(), &case, onset, |_| {}).unwrap();
            divan::black_box(r.summary.analysis)
        });
}
