//! Clean failures, bad input, the recorder and the step observer.

use crate::solver_systems;

use runtime::solver::{Park, ParkOptions, Recorder, SolveError, StopReason};
use runtime::{SparsityPattern, System};
use solver_systems::Linear;

/// A scalar `y' = f(y)` with a named state.
struct Scalar {
    f: fn(f64) -> f64,
    df: fn(f64) -> f64,
    y0: f64,
    /// An added time-dependent rate.
    time_rate: Option<fn(f64) -> f64>,
    pattern: SparsityPattern,
}

impl Scalar {
    fn new(f: fn(f64) -> f64, df: fn(f64) -> f64, y0: f64) -> Self {
        Self {
            f,
            df,
            y0,
            time_rate: None,
            pattern: SparsityPattern::dense(1),
        }
    }
}

impl System for Scalar {
    fn n_states(&self) -> usize {
        1
    }
    fn state_name(&self, _i: usize) -> String {
        "tank.level".into()
    }
    fn initial_state(&self, y0: &mut [f64]) {
        y0[0] = self.y0;
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = (self.f)(y[0]) + self.time_rate.map_or(0.0, |g| g(t));
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.pattern
    }
    fn jacobian(&mut self, _t: f64, y: &[f64], v: &mut [f64]) {
        v[0] = (self.df)(y[0]);
    }
    fn output_names(&self) -> Vec<String> {
        vec!["twice_level".into()]
    }
    fn outputs(&mut self, _t: f64, y: &[f64], out: &mut [f64]) {
        out[0] = 2.0 * y[0];
    }
}

fn stopped(e: SolveError) -> Box<runtime::solver::Stopped> {
    match e {
        SolveError::Stopped(s) => s,
        other => panic!("expected a stopped run, got {other}"),
    }
}

/// `y' = y^2`, `y(0) = 1` has the solution `1 / (1 - t)`, which blows up at t = 1.
#[test]
fn blow_up_stops_near_the_singularity_naming_the_state_and_keeps_the_record() {
    let mut sys = Scalar::new(|y| y * y, |y| 2.0 * y, 1.0);
    let mut y = [1.0];
    let mut rec = Recorder::every(0.01);
    let opts = ParkOptions {
        rtol: 1e-6,
        atol: 1e-6,
        ..ParkOptions::default()
    };
    let err = Park::new(opts)
        .integrate(&mut sys, 0.0, 2.0, &mut y, &mut rec)
        .unwrap_err();
    let msg = err.to_string();
    println!("{msg}");
    let s = stopped(err);
    assert!(s.t > 0.99 && s.t < 1.0, "stopped at {}", s.t);
    assert!(msg.contains("tank.level") && msg.contains("t = "), "{msg}");
    assert_eq!(s.worst[0].name, "tank.level");
    // the record up to the failure survives and follows 1 / (1 - t) (the
    // error grows as (1 - t)^-2 near the pole: compare up to y = 20)
    assert!(rec.len() >= 99 && rec.times().last().unwrap() < &1.0);
    for (k, &t) in rec.times().iter().enumerate().filter(|(_, &t)| t <= 0.95) {
        let exact = 1.0 / (1.0 - t);
        let rel = (rec.state(0)[k] - exact).abs() / exact;
        assert!(rel < 1e-2, "t = {t}: relative error {rel}");
    }
    // y holds the last accepted state
    assert_eq!(y[0], s.worst[0].value);
}

/// `y' = -sqrt(1 - t)`: past t = 1 the model yields NaN, which must stop
/// the run rather than propagate.
#[test]
fn nan_from_the_model_stops_the_run_with_the_state_named() {
    let mut sys = Scalar::new(|_| 0.0, |_| 0.0, 1.0);
    sys.time_rate = Some(|t| -(1.0 - t).sqrt());
    let mut y = [1.0];
    let mut rec = Recorder::every(0.1);
    let opts = ParkOptions {
        rtol: 1e-6,
        atol: 1e-9,
        ..ParkOptions::default()
    };
    let err = Park::new(opts)
        .integrate(&mut sys, 0.0, 3.0, &mut y, &mut rec)
        .unwrap_err();
    let msg = err.to_string();
    let s = stopped(err);
    assert_eq!(s.reason, StopReason::NonFinite, "{msg}");
    assert!(s.t > 1.0 - 1e-6 && s.t <= 1.0, "stopped at {}: {msg}", s.t);
    assert!(msg.contains("tank.level") && msg.contains("NaN"), "{msg}");
    assert!(y[0].is_finite());
    let twice = rec.output("twice_level").unwrap();
    assert_eq!(rec.len(), 11);
    for (k, twice_k) in twice.iter().enumerate() {
        assert_eq!(*twice_k, 2.0 * rec.state(0)[k]);
        // y = 1 - (2/3) (1 - (1 - t)^1.5)
        let exact = 1.0 - 2.0 / 3.0 * (1.0 - (1.0 - rec.times()[k]).powf(1.5));
        assert!(
            (rec.state(0)[k] - exact).abs() < 1e-4,
            "t = {}",
            rec.times()[k]
        );
    }
}

/// An outputs-only record has the same times and outputs as a full one
/// and no state histories.
#[test]
fn outputs_only_record_keeps_the_outputs_and_drops_the_states() {
    let run = |rec: &mut Recorder| {
        let mut sys = Scalar::new(|y| -y, |_| -1.0, 1.0);
        let mut y = [1.0];
        Park::new(ParkOptions::default())
            .integrate(&mut sys, 0.0, 1.0, &mut y, rec)
            .unwrap();
    };
    let (mut full, mut lean) = (Recorder::every(0.1), Recorder::every(0.1).outputs_only());
    run(&mut full);
    run(&mut lean);
    assert_eq!(lean.times(), full.times());
    assert_eq!(lean.output("twice_level"), full.output("twice_level"));
    // y = exp(-t): the outputs are the solution's, not zeros
    let last = *lean.output("twice_level").unwrap().last().unwrap();
    assert!((last - 2.0 * (-1.0f64).exp()).abs() < 1e-3, "{last}");
    assert_eq!(full.state_by_name("tank.level").map(|s| s.len()), Some(11));
    assert_eq!(lean.state_by_name("tank.level"), None);
}

#[test]
fn max_steps_ends_the_run_with_a_hint() {
    let mut sys = Linear::oscillator(1.0, 0.0, 1.0);
    let mut y = sys.y0.clone();
    let opts = ParkOptions {
        fixed_step: Some(0.01),
        max_steps: 10,
        ..ParkOptions::default()
    };
    let err = Park::new(opts)
        .integrate(&mut sys, 0.0, 1.0, &mut y, &mut Recorder::none())
        .unwrap_err();
    assert!(err.to_string().contains("max_steps"), "{err}");
    let s = stopped(err);
    assert_eq!((s.reason, s.stats.steps), (StopReason::TooManySteps, 10));
    assert!((s.t - 0.1).abs() < 1e-12);
}

#[test]
fn bad_input_is_reported_not_panicked() {
    let mut sys = Linear::oscillator(1.0, 0.0, 1.0);
    let park = Park::new(ParkOptions::default());
    let check = |r: Result<_, SolveError>, needle: &str| {
        let e = r.unwrap_err();
        assert!(
            matches!(e, SolveError::InvalidInput(_)) && e.to_string().contains(needle),
            "{e}"
        );
    };
    check(
        park.integrate(&mut sys, 0.0, 1.0, &mut [1.0], &mut Recorder::none()),
        "2 states",
    );
    check(
        park.integrate(&mut sys, 1.0, 0.0, &mut [1.0, 0.0], &mut Recorder::none()),
        "forward",
    );
    check(
        park.integrate(
            &mut sys,
            0.0,
            1.0,
            &mut [f64::NAN, 0.0],
            &mut Recorder::none(),
        ),
        "linear.y0",
    );
    check(
        park.integrate(
            &mut sys,
            0.0,
            1.0,
            &mut [1.0, 0.0],
            &mut Recorder::every(0.0),
        ),
        "Recorder::every",
    );
    let bad = |opts: ParkOptions, needle: &str| {
        check(
            Park::new(opts).integrate(
                &mut sys_copy(),
                0.0,
                1.0,
                &mut [1.0, 0.0],
                &mut Recorder::none(),
            ),
            needle,
        )
    };
    bad(
        ParkOptions {
            rtol: -1.0,
            ..ParkOptions::default()
        },
        "rtol",
    );
    bad(
        ParkOptions {
            atol_per_state: Some(vec![1e-6]),
            ..ParkOptions::default()
        },
        "atol_per_state",
    );
    bad(
        ParkOptions {
            h_min: 1.0,
            h_max: 0.1,
            ..ParkOptions::default()
        },
        "h_min",
    );
    bad(
        ParkOptions {
            fixed_step: Some(0.0),
            ..ParkOptions::default()
        },
        "fixed_step",
    );
    bad(
        ParkOptions {
            newton_tol: 0.0,
            ..ParkOptions::default()
        },
        "newton_tol",
    );
    bad(
        ParkOptions {
            refactor_drift: f64::NAN,
            ..ParkOptions::default()
        },
        "refactor_drift",
    );
}

fn sys_copy() -> Linear {
    Linear::oscillator(1.0, 0.0, 1.0)
}

#[test]
fn observer_sees_every_accepted_step_and_stats_serialize() {
    let mut sys = Linear::oscillator(2.0, 0.1, 1.0);
    let mut y = sys.y0.clone();
    let mut seen = Vec::new();
    let mut rec = Recorder::every_step();
    let stats = Park::new(ParkOptions::default())
        .integrate_with(&mut sys, 0.0, 3.0, &mut y, &mut rec, |t, y| {
            seen.push((t, y[0]))
        })
        .unwrap();
    assert_eq!(seen.len(), stats.steps);
    assert_eq!(rec.len(), stats.steps + 1);
    assert_eq!(seen.last().unwrap(), &(3.0, y[0]));
    assert!(seen.windows(2).all(|w| w[1].0 > w[0].0));
    assert!(stats.h_min <= stats.h_mean && stats.h_mean <= stats.h_max);
    assert!((stats.h_mean * stats.steps as f64 - 3.0).abs() < 1e-12);
    let json = serde_json::to_string(&stats).unwrap();
    for key in [
        "steps",
        "rejected_steps",
        "rhs_evals",
        "jac_evals",
        "factorizations",
        "newton_failures",
        "h_mean",
    ] {
        assert!(json.contains(&format!("\"{key}\"")), "{json}");
    }
}

/// An observer that says stop ends the run after that step: the reason is
/// `Interrupted`, no state is blamed, and `y` and the record hold the last
/// accepted state, which is the exact solution there (`cos t`).
#[test]
fn an_observer_can_stop_the_run_keeping_the_last_state() {
    let mut sys = Linear::oscillator(1.0, 0.0, 1.0);
    let mut y = sys.y0.clone();
    let mut rec = Recorder::every_step();
    let opts = ParkOptions {
        fixed_step: Some(1e-3),
        ..ParkOptions::default()
    };
    let err = Park::new(opts)
        .integrate_until(&mut sys, 0.0, 10.0, &mut y, &mut rec, |t, _| t < 0.5)
        .unwrap_err();
    assert!(err.to_string().contains("interrupted"), "{err}");
    let s = stopped(err);
    assert_eq!(s.reason, StopReason::Interrupted);
    assert!(s.worst.is_empty());
    assert!((0.5..0.5 + 1.1e-3).contains(&s.t), "{}", s.t);
    assert_eq!(*rec.times().last().unwrap(), s.t);
    assert_eq!(rec.state_at(rec.len() - 1), y);
    assert!(
        (y[0] - s.t.cos()).abs() < 1e-5,
        "{} against {}",
        y[0],
        s.t.cos()
    );
}
