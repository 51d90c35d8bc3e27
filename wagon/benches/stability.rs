//! The linear stability scan against time integration, on the same
//! machine in the same run: `wagon stability`'s default 71 speeds
//! (5..40:0.5 m/s, in parallel on every core) against one 15 s hunting run
//! at 23 m/s (the main job). The target: the whole scan in less time than
//! the one run.
//!
//! Run: `cargo bench -p wagon --bench stability`

use runtime::laws::FrictionLinearisation;
use studies::flange::standard_onset;
use studies::hunting::{run_hunting, HuntingCase};
use studies::linear::stability_scan;
use studies::vehicle::{self, HuntingVehicle};

fn main() {
    studies::vehicle::install(vehicles::REGISTRY);
    divan::main();
}

fn build() -> Result<Box<dyn HuntingVehicle>, String> {
    vehicle::vehicle(vehicle::DEFAULT_MODEL)?.build()
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn scan_71_speeds() {
    let speeds: Vec<f64> = (0..=70).map(|k| 5.0 + 0.5 * k as f64).collect();
    let scan = stability_scan(
        &build,
        &speeds,
        FrictionLinearisation::Stuck,
        &|_| {},
        &|| true,
    )
    .unwrap();
    divan::black_box(scan.locus.first_crossing());
}

#[divan::bench(sample_count = 1, sample_size = 1)]
fn hunting_run_15_s() {
    let mut wagon = build().unwrap();
    let case = HuntingCase {
        speed: 23.0,
        disturbance: 5e-3,
        duration: 15.0,
    };
    let r = run_hunting(wagon.as_mut(), &case, standard_onset().unwrap(), |_| {}).unwrap();
    divan::black_box(r.summary.analysis);
}
