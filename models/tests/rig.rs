//! The friction-wedge rig (reference-wagon.md section 4) against a hand calculation of
//! the wedge damper, and its generated code against the interpreter and
//! finite differences.

use interp::RunTimeModel;
use models::rig::{self, Direction, Load, RigCase, WedgeRig, WedgeRigParams};
use runtime::solver::{Park, Recorder};
use tests::{check_jacobian, max_difference, perturbed};

const G: f64 = 9.81;

/// Quasi-static contact force of the wedges on the bolster, written out by
/// hand: per wedge the force its spring S = K_w (d0 - z) minus its weight
/// passes through the slope, raised or lowered by the column friction
/// mu N_A (slope taken frictionless). Wedge equilibrium gives
/// N_A = (S - m g) / (1 -+ mu) for the bolster moving down (up).
/// Returns (force moving down, force moving up) at bolster displacement z.
fn hand_force(z: f64, d0: f64) -> (f64, f64) {
    let (k_wedge, m_wedge, mu) = (585e3, 21.6, 0.30);
    let pressing = k_wedge * (d0 - z) - m_wedge * G;
    (4.0 * pressing / (1.0 - mu), 4.0 * pressing / (1.0 + mu))
}

/// The force along the drive the bolster gets from contacts and nests.
fn with_nests(r: &rig::RigResult) -> Vec<f64> {
    let nest = match r.case.direction {
        Direction::Vertical => &r.vertical_nest_force,
        Direction::Lateral => &r.lateral_nest_force,
    };
    r.force().iter().zip(nest).map(|(c, n)| c + n).collect()
}

/// The nests are elastic: over a cycle they return what they take, so the
/// energy per cycle (of the contact force) is the same with their force added.
fn assert_nests_return_their_energy(r: &rig::RigResult) {
    let power: Vec<f64> = with_nests(r)
        .iter()
        .zip(&r.velocity)
        .map(|(f, v)| f * v)
        .collect();
    let (a, b) = r.last_cycle_times();
    let e = -rig::cycle_integral(&r.time, &power, a, b);
    let expected = r.summary.dissipated_energy_per_cycle;
    assert!(
        (e - expected).abs() < 1e-3 * expected,
        "{:?} {:?}: energy with the nests {e} J vs {expected} J",
        r.case.direction,
        r.case.load
    );
}

#[test]
fn vertical_empty_rig_is_a_friction_damper_of_the_hand_calculated_size() {
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    let r = rig::run(&case, |_| {}).expect("the rig runs");
    let s = &r.summary;
    let d0 = Load::Empty.static_deflection();
    let a = case.amplitude;
    // Range: largest moving down at the bottom, smallest moving up at the top.
    let hand_range = hand_force(-a, d0).0 - hand_force(a, d0).1;
    // Energy: the area between the two branches, integrated in closed form.
    let mu: f64 = 0.30;
    let hand_energy =
        4.0 * (585e3 * d0 - 21.6 * G) * 2.0 * a * (1.0 / (1.0 - mu) - 1.0 / (1.0 + mu));
    eprintln!(
        "range {:.1} kN (hand {:.1}), energy {:.1} J (hand {:.1}), {} steps, mean {:.3e} s, wall {:.2} s",
        s.force_range / 1e3,
        hand_range / 1e3,
        s.dissipated_energy_per_cycle,
        hand_energy,
        s.solver.steps,
        s.solver.h_mean,
        s.wall_time
    );
    assert!(
        s.dissipated_energy_per_cycle > 0.0,
        "the loop must dissipate"
    );
    assert!(
        (s.force_range / hand_range - 1.0).abs() < 0.2,
        "force range {} N vs hand estimate {hand_range} N",
        s.force_range
    );
    assert!(
        (s.dissipated_energy_per_cycle / hand_energy - 1.0).abs() < 0.35,
        "energy per cycle {} J vs hand estimate {hand_energy} J",
        s.dissipated_energy_per_cycle
    );
    // The mean of contact and nest force is the static load of the
    // springs: car body share and bolster, less the four wedges' weight
    // that their own springs carry (friction, larger going down, raises it
    // by a few per cent).
    let cycle = r.last_cycle();
    let total = with_nests(&r);
    let mean = total[cycle.clone()].iter().sum::<f64>() / cycle.len() as f64;
    let static_load = (596.0 + 0.5 * 12_400.0 - 4.0 * 21.6) * G;
    assert!(
        (mean / static_load - 1.0).abs() < 0.1,
        "mean force {mean} N vs static load {static_load} N"
    );
    assert_nests_return_their_energy(&r);
}

/// The lateral drive, 5 mm at 1 Hz, by hand: each wedge sticks on its
/// column until the bolster has crossed its 1 mm pocket gap (the slope's
/// friction, 0.12 x 6.4 kN, cannot drag it against the column's,
/// 0.3 x 4.5 kN), then rides with the bolster, shearing its spring
/// (479 kN/m) and sliding on the column at mu N_A with N_A = S - m g
/// (frictionless statics of the 45 deg wedge). At the end of the stroke
/// each wedge is 4 mm out: contact force 4 (479 kN/m x 4 mm + mu N_A),
/// mu between mu_inf = 0.25 (sliding at up to 31 mm/s) and mu0 = 0.30.
/// Energy: the column friction over 4 x 4 mm of sliding per wedge and cycle.
#[test]
fn lateral_rig_rides_the_wedges_on_their_columns_after_the_pocket_gap() {
    for load in [Load::Empty, Load::Loaded] {
        let case = RigCase::new(Direction::Lateral, load);
        let r = rig::run(&case, |_| {}).expect("the rig runs");
        let s = &r.summary;
        let n_a = 585e3 * load.static_deflection() - 21.6 * G;
        let stroke = case.amplitude - 1e-3;
        let peak = |mu: f64| 4.0 * (479e3 * stroke + mu * n_a);
        let energy = |mu: f64| 4.0 * mu * n_a * 4.0 * stroke;
        let measured_peak = s.force_max.max(-s.force_min);
        eprintln!(
            "{load:?}: peak {:.2} kN (hand {:.2}..{:.2}), energy {:.1} J (hand {:.1}..{:.1})",
            measured_peak / 1e3,
            peak(0.25) / 1e3,
            peak(0.30) / 1e3,
            s.dissipated_energy_per_cycle,
            energy(0.25),
            energy(0.30)
        );
        assert!(
            measured_peak > 0.95 * peak(0.25) && measured_peak < 1.05 * peak(0.30),
            "{load:?}: lateral contact force peak {measured_peak} N"
        );
        assert!(
            s.dissipated_energy_per_cycle > 0.9 * energy(0.25)
                && s.dissipated_energy_per_cycle < 1.1 * energy(0.30),
            "{load:?}: energy per cycle {} J",
            s.dissipated_energy_per_cycle
        );
        assert_nests_return_their_energy(&r);
    }
}

/// Stick and slip of the column contacts (A) on the vertical run. Mid-stroke
/// each wedge rides with the bolster (its slope contacts slide at about
/// 1 mm/s, a hundredth of the drive speed), so the column slip speed is the
/// bolster's speed, to 8 %: on the downward branch the slope contacts
/// alternate between stick and slip (about 200 Hz at 58 MN/m), and the
/// wedge's vertical speed ripples about the bolster's. Measured: up to 5.8 %
/// at the rig's tolerances (steps of 0.36 ms; samples come from the
/// solver's interpolant), 3 % at tolerances a hundred times tighter. At a reversal the column friction must swing from
/// +mu N_A to -mu N_A before the wedge slides back: it sticks while the
/// bolster takes up that force change elastically, at most twice the
/// stick deformation at the column (2 x 10 um) plus the slope contacts'
/// compression under 2 mu N_A (N_A = 4.5 kN per wedge, 4 Kc at 45 deg:
/// 2.7 kN / 116 MN/m = 23 um), about 45 um. Starting from rest at the
/// reversal at the drive's acceleration A w^2 = 5.9 m/s2 that takes
/// sqrt(2 x 45 um / 5.9 m/s2) = 3.9 ms.
#[test]
fn column_contacts_stick_at_the_reversals_and_slide_with_the_bolster_in_between() {
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    let r = rig::run(&case, |_| {}).expect("the rig runs");
    // The last two drive cycles.
    let period = 1.0 / case.frequency;
    let first = r
        .time
        .partition_point(|&t| t < r.time[r.time.len() - 1] - 2.0 * period);
    let (t, v) = (&r.time[first..], &r.velocity[first..]);
    let peak = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let reversals: Vec<f64> = (1..v.len())
        .filter(|&i| v[i - 1].signum() != v[i].signum())
        .map(|i| t[i - 1] + v[i - 1] / (v[i - 1] - v[i]) * (t[i] - t[i - 1]))
        .collect();
    assert!(reversals.len() >= 3, "reversals at {reversals:?}");
    let mut stuck_share = Vec::new();
    let mut worst: f64 = 0.0;
    for wedge in rig::WEDGES {
        let name = format!("{wedge}.column_slip");
        let (_, slip) = r.wedge_slip.iter().find(|(n, _)| *n == name).expect(&name);
        let slip = &slip[first..];
        for i in (0..t.len()).filter(|&i| v[i].abs() > 0.5 * peak) {
            worst = worst.max((slip[i] / v[i].abs() - 1.0).abs());
            assert!(
                (slip[i] / v[i].abs() - 1.0).abs() < 0.08,
                "{name}: slip {} m/s at bolster speed {} m/s, t = {}",
                slip[i],
                v[i],
                t[i]
            );
        }
        for &tr in &reversals {
            // The stuck interval around the reversal: exactly zero slip.
            let at = t.partition_point(|&s| s < tr);
            let start = (0..at).rev().find(|&i| slip[i] > 0.0).map_or(0, |i| i + 1);
            let end = (at..t.len())
                .find(|&i| slip[i] > 0.0)
                .unwrap_or(t.len() - 1);
            let (begins, lasts) = (t[start] - tr, t[end] - t[start]);
            assert!(
                begins.abs() < 5e-4 && (0.5..2.0).contains(&(lasts / 3.9e-3)),
                "{name}: stuck from {begins:e} s after the reversal for {lasts:e} s (hand estimate 3.9 ms)"
            );
        }
        stuck_share.push(slip.iter().filter(|&&s| s == 0.0).count() as f64 / slip.len() as f64);
    }
    eprintln!(
        "share of the last two cycles the columns stick: {stuck_share:?}; mid-stroke slip vs bolster speed: {:.1} % at worst",
        100.0 * worst
    );
}

/// The rig's tolerances (`rig::solver_options`) against a run with a
/// relative tolerance of 1e-8 and absolute ones of 1e-11: the last cycle's
/// force to 0.2 % of its range (RMS), the energy per cycle to 0.5 %.
/// Measured: 0.05 % and 0.07 %.
#[test]
fn rig_tolerances_reproduce_a_tight_reference() {
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    let tight = runtime::solver::ParkOptions {
        rtol: 1e-8,
        atol: 1e-11,
        h_max: 1e-3,
        ..Default::default()
    };
    let reference = rig::run_with(&case, &tight, |_| {}).expect("the tight run");
    let r = rig::run(&case, |_| {}).expect("the rig runs");
    let (f, g) = (
        &r.force()[r.last_cycle()],
        &reference.force()[reference.last_cycle()],
    );
    assert_eq!(f.len(), g.len());
    let rms = (f.iter().zip(g).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / f.len() as f64).sqrt()
        / reference.summary.force_range;
    let energy =
        r.summary.dissipated_energy_per_cycle / reference.summary.dissipated_energy_per_cycle - 1.0;
    eprintln!(
        "against the tight run: force {:.3} % of range (RMS), energy {:+.3} %; {} steps against {}",
        100.0 * rms,
        100.0 * energy,
        r.summary.solver.steps,
        reference.summary.solver.steps
    );
    assert!(rms < 2e-3, "force differs by {rms} of the range (RMS)");
    assert!(energy.abs() < 5e-3, "energy per cycle differs by {energy}");
}

/// The interpreter with the parameters of `rig`.
fn interpreted(rig: &WedgeRig) -> RunTimeModel {
    let mut m = RunTimeModel::interpreted(
        codegen::compile_source(WedgeRig::SOURCE).expect("the rig compiles"),
    );
    for (name, value) in WedgeRigParams::NAMES.iter().zip(rig.params.to_array()) {
        m.set_param(name, value).expect("same parameters");
    }
    m
}

/// A state a short way into the drive, wedges sliding on their columns.
fn running_state(case: &RigCase) -> (WedgeRig, f64, Vec<f64>) {
    let mut sys = case.model();
    let mut y = case.initial_state(&sys).expect("initial state");
    let t = rig::DRIVE_START + 0.3 / case.frequency;
    Park::new(rig::solver_options())
        .integrate(&mut sys, 0.0, t, &mut y, &mut Recorder::none())
        .expect("runs");
    (sys, t, y)
}

#[test]
fn generated_rig_matches_interpreter() {
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    let (mut sys, t, y) = running_state(&case);
    let mut reference = interpreted(&sys);
    for seed in 0..3 {
        let ys = perturbed(&y, 1e-7, seed);
        let diff = max_difference(&mut sys, &mut reference, t, &ys);
        assert!(diff < 1e-12, "generated vs interpreter differ by {diff:e}");
    }
}

/// The friction deformations settled inside Newton (`System::settle_local_states`)
/// by the generated code and by the interpreter, at a running state with
/// points sticking and sliding: the same deformations, and each solves its
/// implicit step `z = psi + c dz/dt(z)` with `dz/dt` as the rhs evaluates it
/// at the settled state (the settle's own law, checked through the model's).
#[test]
fn settled_deformations_match_the_interpreter_and_solve_the_step_equation() {
    use runtime::System;
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    let (mut sys, t, y) = running_state(&case);
    let mut reference = interpreted(&sys);
    // A step of 0.2 ms in Park's formula (c = 2 h / 3 at a constant step),
    // from a history 1 um off the current deformations.
    let c = 2.0 / 3.0 * 2e-4;
    let psi = perturbed(&y, 1e-6, 7);
    let (mut x_gen, mut x_int) = (y.clone(), y.clone());
    assert!(sys.settle_local_states(t, c, &psi, &mut x_gen));
    assert!(reference.settle_local_states(t, c, &psi, &mut x_int));
    let deformations: Vec<usize> = WedgeRig::STATE_NAMES
        .iter()
        .enumerate()
        .filter(|(_, n)| n.ends_with(".zx") || n.ends_with(".zy"))
        .map(|(i, _)| i)
        .collect();
    assert_eq!(deformations.len(), 96, "two per contact point");
    let mut f = vec![0.0; y.len()];
    sys.rhs(t, &x_gen, &mut f);
    let mut moved = 0;
    for i in 0..y.len() {
        let name = WedgeRig::STATE_NAMES[i];
        if !deformations.contains(&i) {
            assert_eq!(x_gen[i], y[i], "{name} is not a local state");
            continue;
        }
        assert!(
            (x_gen[i] - x_int[i]).abs() <= 1e-15,
            "{name}: generated {} vs interpreter {}",
            x_gen[i],
            x_int[i]
        );
        let residual = x_gen[i] - psi[i] - c * f[i];
        assert!(
            residual.abs() < 1e-11,
            "{name}: step residual {residual:e} m"
        );
        if (x_gen[i] - y[i]).abs() > 1e-9 {
            moved += 1;
        }
    }
    assert!(moved > 48, "only {moved} deformations moved");
}

/// The Jacobian against finite differences at a running state. The
/// bristle states of sliding points sit exactly on their stick limit
/// (|z| = z_max, where the slip blend has a kink), so central differences
/// straddle a kink there (e.g. `c4.zx` by `c4.zy` of the out-of-contact
/// pocket-wall points: Jacobian -5.8, central differences 361): such
/// entries are checked against the one-sided differences
/// (`tests::check_jacobian`).
#[test]
fn rig_jacobian_matches_finite_differences() {
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    // Finite differences at a soft contact (see tests/tests/validation.rs:
    // at 58 MN/m round-off swamps the smaller entries). The friction law
    // has kinks where a point's sliding velocity is zero (runtime::contact),
    // which differences cannot straddle: the wedges' velocities are moved by
    // up to 2 mm/s so that no point sits on one, every other state by up to
    // 0.1 um (a bristle deformation of exactly zero is on the kink of its norm).
    // Measured: up to 1.5e-4 (wedge roll acceleration by a slope bristle),
    // above the 1e-5 of the single-block contact test; reported, bound 1e-3.
    let soft = RigCase { kc: 2e6, ..case };
    let (mut sys, t, y) = running_state(&soft);
    let speeds = perturbed(&vec![0.0; y.len()], 2e-3, 99);
    for seed in 0..3 {
        let mut ys = perturbed(&y, 1e-7, seed);
        for (i, name) in WedgeRig::STATE_NAMES.iter().enumerate() {
            if name.contains(".wedge.v") || name.contains(".wedge.w") {
                ys[i] += speeds[i];
            }
        }
        let jc = check_jacobian(&mut sys, t, &ys);
        jc.assert_within(1e-3, &sys);
    }
}

#[test]
fn the_rig_uses_table_2_2_within_3_percent() {
    let set = runtime::springs::SpringSet::three_piece_bogie()
        .stiffness()
        .unwrap();
    let nest = runtime::springs::Nest::bolster_nest().stiffness().unwrap();
    let computed = [nest.kz, nest.kx, set.kz, set.kx];
    for ((name, used), c) in rig::SPRING_TABLE.iter().zip(computed) {
        assert!(
            (used / c - 1.0).abs() < 0.03,
            "{name}: rig uses {used}, springs give {c}"
        );
    }
}

#[test]
fn bad_cases_are_refused_with_a_reason() {
    let good = RigCase::new(Direction::Vertical, Load::Empty);
    for (case, word) in [
        (
            RigCase {
                kc: -1.0,
                ..good.clone()
            },
            "kc",
        ),
        (
            RigCase {
                zeta: f64::NAN,
                ..good.clone()
            },
            "zeta",
        ),
        (
            RigCase {
                amplitude: 0.1,
                ..good.clone()
            },
            "amplitude",
        ),
        (
            RigCase {
                duration: 0.01,
                ..good.clone()
            },
            "duration",
        ),
    ] {
        let err = rig::run(&case, |_| {})
            .expect_err("must be refused")
            .to_string();
        assert!(err.contains(word), "{err}");
    }
}

/// The energy integral cuts the samples at the cycle's ends: a linear
/// `p(t)` is integrated exactly over a window that starts and ends between
/// samples, and a sine over one period on a grid that does not divide it
/// comes out at zero.
#[test]
fn cycle_integral_cuts_the_window_between_samples() {
    let t: Vec<f64> = (0..=10).map(|k| k as f64 * 0.1).collect();
    let p: Vec<f64> = t.iter().map(|s| 3.0 * s - 1.0).collect();
    let exact = |s: f64| 1.5 * s * s - s;
    let got = rig::cycle_integral(&t, &p, 0.05, 0.93);
    assert!((got - (exact(0.93) - exact(0.05))).abs() < 1e-14, "{got}");
    let period = 0.0137;
    let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-5).collect();
    let p: Vec<f64> = t
        .iter()
        .map(|s| (2.0 * std::f64::consts::PI * s / period).sin())
        .collect();
    let one_period = rig::cycle_integral(&t, &p, 0.00333, 0.00333 + period);
    // a window cut at the nearest samples would miss up to a 1e-5 s sliver
    // worth up to 1e-5; the cut one leaves the trapezoid's rounding
    assert!(one_period.abs() < 1e-7, "{one_period}");
}

/// A run whose caller stops it ends with an error that says so (Ctrl-C on
/// `wagon rig-study`), at the first step past the stop and not later.
#[test]
fn a_stopped_rig_run_says_it_was_interrupted() {
    let case = RigCase::new(Direction::Vertical, Load::Empty);
    let mut last = 0.0;
    let err = rig::run_until(&case, &rig::solver_options(), |t| {
        last = t;
        t < 0.2
    })
    .unwrap_err();
    assert!(err.interrupted(), "{err}");
    assert!((0.2..0.21).contains(&last), "{last}");
    let bad = RigCase {
        kc: -1.0,
        ..case.clone()
    };
    assert!(!rig::run_until(&bad, &rig::solver_options(), |_| true)
        .unwrap_err()
        .interrupted());
}
