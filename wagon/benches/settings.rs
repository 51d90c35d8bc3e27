//! The solver settings of the wagon and of the rig against the
//! alternatives they were chosen over, on the same machine in the same
//! run, one run each: the wagon on the first 4 s of the main job (23 m/s,
//! 5 mm), the rig on 10 s of its vertical empty case at 58 MN/m. The
//! tables it prints are docs/performance.md's "Why the solver is set as it
//! is" and docs/results.md's rig settings (written by `wagon figures
//! --bench`). Wall time is the run's own, without the settling, which
//! every setting shares.
//!
//! Run: `cargo bench -p wagon --bench settings`

use models::rig::{self, Direction, Load, RigCase};
use models::wagon::StateKind;
use runtime::solver::ParkOptions;
use studies::flange::standard_onset;
use studies::hunting::{run_hunting_with, HuntingCase};
use studies::vehicle::{self, HuntingVehicle};

/// A setting of the wagon's and its alternative, as a change of options.
struct Setting {
    name: &'static str,
    alternative: &'static str,
    change: fn(&mut ParkOptions, &dyn HuntingVehicle),
}

const SETTINGS: &[Setting] = &[
    Setting {
        name: "the wagon's settings (`models/src/wagon.rs`, `solver_options`)",
        alternative: "-",
        change: |_, _| {},
    },
    Setting {
        name: "halve the step and cap it after a Newton failure (`nonsmooth`)",
        alternative: "off",
        change: |o, _| o.nonsmooth = false,
    },
    Setting {
        name: "Newton tolerance 0.1",
        alternative: "0.03",
        change: |o, _| o.newton_tol = 0.03,
    },
    Setting {
        name: "keep a factorisation over a 50 % step change (`refactor_drift`)",
        alternative: "0.2 (the default)",
        change: |o, _| o.refactor_drift = 0.2,
    },
    Setting {
        name: "friction deformations settled in Newton (`settle_local_states`)",
        alternative: "off",
        change: |o, _| o.settle_local_states = false,
    },
    Setting {
        name: "velocity tolerance 1e-4 m/s, rad/s (a wedge's 1e-3 rad/s)",
        alternative: "50x tighter: 2e-6",
        change: |o, vehicle| {
            let atol = o.atol_per_state.as_mut().expect("the wagon's tolerances");
            for (i, a) in atol.iter_mut().enumerate() {
                if StateKind::of(&vehicle.state_name(i)) == StateKind::Velocity {
                    *a /= 50.0;
                }
            }
        },
    },
];

/// The rig's settings and their alternatives.
const RIG_SETTINGS: &[(&str, &str, fn(&mut ParkOptions))] = &[
    (
        "the rig's settings (`models/src/rig.rs`, `solver_options`)",
        "-",
        |_| {},
    ),
    (
        "Newton matrix condensed onto the wedges' speeds (`condense`)",
        "off: faer's sparse LU",
        |o| o.condense = false,
    ),
    (
        "no step cap after a Newton failure (`nonsmooth` off)",
        "on, as the wagon",
        |o| o.nonsmooth = true,
    ),
    (
        "friction deformations settled in Newton (`settle_local_states`)",
        "off",
        |o| o.settle_local_states = false,
    ),
];

fn main() {
    studies::vehicle::install(vehicles::REGISTRY);
    wagon_settings();
    rig_settings();
}

fn rig_settings() {
    let case = RigCase {
        kc: 58e6,
        duration: 10.0,
        ..RigCase::new(Direction::Vertical, Load::Empty)
    };
    println!(
        "| rig setting (10 s vertical empty, 58 MN/m) | alternative | steps | Newton failures | Jacobians | wall | energy per cycle |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (name, alternative, change) in RIG_SETTINGS {
        let mut options = rig::solver_options();
        change(&mut options);
        assert!(
            *alternative == "-" || options != rig::solver_options(),
            "{name}: the alternative changes nothing"
        );
        let r = rig::run_with(&case, &options, |_| {}).expect("the rig runs");
        let s = &r.summary.solver;
        println!(
            "| {name} | {alternative} | {} | {} | {} | {:.2} s | {:.3} J |",
            s.steps,
            s.newton_failures,
            s.jac_evals,
            r.summary.wall_time,
            r.summary.dissipated_energy_per_cycle
        );
    }
    println!();
}

fn wagon_settings() {
    let case = HuntingCase {
        speed: 23.0,
        disturbance: 5e-3,
        duration: 4.0,
    };
    let flange = standard_onset().expect("the flange onset");
    println!(
        "| setting (4 s of the main job) | alternative | steps | Newton failures | Jacobians | wall | amplitude, last second |"
    );
    println!("|---|---|---|---|---|---|---|");
    for setting in SETTINGS {
        let mut wagon = vehicle::vehicle(vehicle::DEFAULT_MODEL)
            .and_then(|v| v.build())
            .expect("the default wagon builds");
        let mut options = wagon.solver_options();
        (setting.change)(&mut options, wagon.as_ref());
        assert!(
            setting.alternative == "-" || options != wagon.solver_options(),
            "{}: the alternative changes nothing",
            setting.name
        );
        let r = run_hunting_with(wagon.as_mut(), &case, flange, options, |_| {})
            .expect("the run completes");
        let s = &r.summary.solver;
        println!(
            "| {} | {} | {} | {} | {} | {:.1} s | {:.2} mm |",
            setting.name,
            setting.alternative,
            s.steps,
            s.newton_failures,
            s.jac_evals,
            r.summary.wall_time_s,
            r.summary.analysis.last_second_amplitude_m * 1e3
        );
    }
    println!();
}
