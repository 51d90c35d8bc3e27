//! Park's method against diffsol's BDF (variable-order NDF, orders 1 to 5)
//! at equal accuracy on the project's models:
//!
//! - the friction-wedge rig, vertical empty case (5 mm at 5.47 Hz,
//!   zeta = 0.1) at each contact stiffness of the source's study, driven
//!   for 1 s after the 0.05 s settling; compared: the contact force on the
//!   bolster over the last drive cycle, sampled as the rig records it (every 0.2 ms);
//!   diffsol with dense matrices (144 states);
//! - the empty wagon at 23 m/s, settled, its leading wheelset pushed 5 mm
//!   aside, for 0.2 s; compared: the leading wheelset's lateral motion,
//!   every 1 ms; diffsol with faer's sparse LU (588 states).
//!
//! Accuracy: RMS difference from a reference run as a fraction of the
//! reference's range. The reference is Park at tolerances a thousand
//! (rig) or a hundred (wagon) times tighter than the model's own, checked
//! against diffsol at the same tight tolerances (an independent code).
//! Both solvers get the model's tolerances (per kind of state) times one
//! factor, the scale; for each accuracy target each gets the loosest scale
//! on a half-decade grid whose run meets it, and is timed (median of three
//! runs of the integration). Both call the same generated `rhs` and
//! `jacobian` and evaluate the same outputs on the same time grid; Park
//! also settles the friction deformations in its Newton iterations (its
//! default).
//!
//! Run: `cargo bench -p solver-comparison --bench solvers`

use std::ops::Range;
use std::sync::OnceLock;
use std::time::Instant;

use diffsol_bdf::{DiffsolSettings, LinearAlgebra};
use models::rig::{self, Direction, Load, RigCase, DRIVE_START};
use models::wagon::FreightWagon;
use runtime::solver::{Park, ParkOptions, Recorder};
use runtime::System;
use vehicle_empty::Wagon;

/// One run: the compared output on the grid, the solver's work and the
/// integration's wall time.
struct Outcome {
    signal: Vec<f64>,
    steps: usize,
    rhs_evals: usize,
    jac_evals: usize,
    factorizations: usize,
    seconds: f64,
}

/// A model started from a given state, one of its outputs on a grid.
struct Run {
    sys: Box<dyn System>,
    y0: Vec<f64>,
    t0: f64,
    t_end: f64,
    sample: f64,
    output: &'static str,
}

impl Run {
    /// The recorder's grid: `t0 + k dt` up to the end time, a last point
    /// within rounding of it taken as the end time.
    fn grid(&self) -> Vec<f64> {
        (0..)
            .map(|k| self.t0 + k as f64 * self.sample)
            .take_while(|&t| t <= self.t_end + 1e-9 * self.sample)
            .map(|t| t.min(self.t_end))
            .collect()
    }

    fn park(mut self, opts: ParkOptions) -> Option<Outcome> {
        let mut y = self.y0.clone();
        let mut rec = Recorder::every(self.sample).outputs_only();
        let start = Instant::now();
        let s = Park::new(opts)
            .integrate(self.sys.as_mut(), self.t0, self.t_end, &mut y, &mut rec)
            .ok()?;
        let seconds = start.elapsed().as_secs_f64();
        Some(Outcome {
            signal: rec.output(self.output)?.to_vec(),
            steps: s.steps,
            rhs_evals: s.rhs_evals,
            jac_evals: s.jac_evals,
            factorizations: s.factorizations,
            seconds,
        })
    }

    fn diffsol(
        mut self,
        rtol: f64,
        atol: Vec<f64>,
        linear_algebra: LinearAlgebra,
    ) -> Option<Outcome> {
        let times = self.grid();
        let names = self.sys.output_names();
        let i = names.iter().position(|n| n == self.output)?;
        let mut out = vec![0.0; names.len()];
        let mut signal = Vec::with_capacity(times.len());
        let settings = DiffsolSettings {
            rtol,
            atol,
            h0: 1e-6,
            t0: self.t0,
            t_end: self.t_end,
            sample_times: &times,
            linear_algebra,
        };
        let start = Instant::now();
        let run = diffsol_bdf::run(self.sys.as_mut(), &self.y0, &settings, |sys, t, y| {
            sys.outputs(t, y, &mut out);
            signal.push(out[i]);
        })?;
        let seconds = start.elapsed().as_secs_f64();
        Some(Outcome {
            signal,
            steps: run.steps,
            rhs_evals: run.rhs_evals,
            jac_evals: run.jac_evals,
            factorizations: run.factorizations,
            seconds,
        })
    }
}

type Solve = Box<dyn Fn(f64) -> Option<Outcome>>;

struct Problem {
    name: String,
    /// Park, then diffsol, at a tolerance scale.
    solvers: [(&'static str, Solve); 2],
    /// Samples the error is measured over, given the number of samples.
    window: fn(usize) -> Range<usize>,
    reference_scale: f64,
    scales: Vec<f64>,
    targets: [f64; 2],
}

/// Scales `10^(k/2)` for `k` from `hi` down to `lo`, loosest first.
fn half_decades(hi: i32, lo: i32) -> Vec<f64> {
    (lo..=hi)
        .rev()
        .map(|k| 10f64.powf(k as f64 / 2.0))
        .collect()
}

fn scale_options(mut opts: ParkOptions, scale: f64) -> ParkOptions {
    opts.rtol *= scale;
    opts.atol *= scale;
    if let Some(a) = opts.atol_per_state.as_mut() {
        a.iter_mut().for_each(|v| *v *= scale);
    }
    opts
}

fn rig_run(kc: f64) -> Run {
    let case = RigCase {
        kc,
        duration: 1.0,
        ..RigCase::new(Direction::Vertical, Load::Empty)
    };
    let sys = case.model();
    let y0 = case.initial_state(&sys).expect("the rig's initial state");
    Run {
        sys: Box::new(sys),
        y0,
        t0: 0.0,
        t_end: DRIVE_START + case.duration,
        sample: rig::sample_interval(case.frequency),
        output: "bolster_contact_fz",
    }
}

fn rig_problem(kc: f64) -> Problem {
    let park: Solve = Box::new(move |s| rig_run(kc).park(scale_options(rig::solver_options(), s)));
    let diffsol: Solve = Box::new(move |s| {
        let o = scale_options(rig::solver_options(), s);
        let atol = o.atol_per_state.expect("the rig has per-state tolerances");
        rig_run(kc).diffsol(o.rtol, atol, LinearAlgebra::Dense)
    });
    Problem {
        name: format!("rig, Kc = {:.2} MN/m", kc / 1e6),
        solvers: [("Park", park), ("diffsol BDF", diffsol)],
        window: |n| {
            let f = Load::Empty.resonance();
            n - (1.0 / (f * rig::sample_interval(f))).round() as usize..n
        },
        reference_scale: 1e-3,
        scales: half_decades(4, -4),
        targets: [3e-3, 1e-3],
    }
}

/// The settled wagon at 23 m/s with its leading wheelset pushed 5 mm aside
/// (settled once).
fn wagon_run() -> Run {
    static START: OnceLock<Vec<f64>> = OnceLock::new();
    let y0 = START
        .get_or_init(|| {
            let mut wagon = Wagon::at_speed(23.0);
            let (mut y, _) = wagon.settle(0.1, &mut Recorder::none()).expect("settles");
            let i = Wagon::state_index("front.wheelset_front.y").expect("leading wheelset");
            y[i] += 5e-3;
            y
        })
        .clone();
    Run {
        sys: Box::new(Wagon::at_speed(23.0)),
        y0,
        t0: 0.1,
        t_end: 0.3,
        sample: 1e-3,
        output: "lead_lateral",
    }
}

fn wagon_problem() -> Problem {
    let park: Solve = Box::new(|s| wagon_run().park(scale_options(Wagon::solver_options(), s)));
    let diffsol: Solve = Box::new(|s| {
        let o = scale_options(Wagon::solver_options(), s);
        let atol = o
            .atol_per_state
            .expect("the wagon has per-state tolerances");
        wagon_run().diffsol(o.rtol, atol, LinearAlgebra::Sparse)
    });
    Problem {
        name: "wagon, 23 m/s, 5 mm push".into(),
        solvers: [("Park", park), ("diffsol BDF", diffsol)],
        window: |n| 0..n,
        reference_scale: 1e-2,
        scales: half_decades(2, -3),
        targets: [1e-2, 3e-3],
    }
}

/// RMS difference over the window as a fraction of the reference's range.
fn error(window: Range<usize>, f: &[f64], reference: &[f64]) -> f64 {
    let (lo, hi) = reference[window.clone()]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let ms = window
        .clone()
        .map(|k| (f[k] - reference[k]).powi(2))
        .sum::<f64>()
        / window.len() as f64;
    ms.sqrt() / (hi - lo)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let only = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let mut problems: Vec<Problem> = [8.29e6, 58e6, 165.8e6]
        .into_iter()
        .map(rig_problem)
        .collect();
    problems.push(wagon_problem());
    let mut table = vec![
        "| model | target | solver | tolerance scale | error | steps | rhs evals | Jacobian evals | LU | median time |".to_string(),
        "|---|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let mut ratios = vec![
        // docs/results.md's form (`wagon figures --bench`).
        "| model | target error | steps | rhs evals | time | Park | diffsol |".to_string(),
        "|---|---|---|---|---|---|---|".to_string(),
    ];
    for p in problems
        .iter()
        .filter(|p| only.as_ref().is_none_or(|o| p.name.contains(o.as_str())))
    {
        eprintln!("{}", p.name);
        let reference = (p.solvers[0].1)(p.reference_scale)
            .expect("the reference run")
            .signal;
        let n = reference.len();
        let window = (p.window)(n);
        let check = (p.solvers[1].1)(p.reference_scale).expect("diffsol's reference run");
        assert_eq!(check.signal.len(), n, "diffsol's samples against Park's");
        eprintln!(
            "  tight Park vs tight diffsol: {:.1e} of the range",
            error(window.clone(), &check.signal, &reference)
        );
        // every scale's run, with its error
        let curves: Vec<Vec<(f64, Option<(f64, Outcome)>)>> = p
            .solvers
            .iter()
            .map(|(name, solve)| {
                let curve: Vec<_> = p
                    .scales
                    .iter()
                    .map(|&s| {
                        let o = solve(s).filter(|o| o.signal.len() == n);
                        (
                            s,
                            o.map(|o| (error(window.clone(), &o.signal, &reference), o)),
                        )
                    })
                    .collect();
                let points: Vec<String> = curve
                    .iter()
                    .map(|(s, o)| match o {
                        Some((e, o)) => format!("{s:.2}: {e:.1e} ({} steps)", o.steps),
                        None => format!("{s:.2}: stopped"),
                    })
                    .collect();
                eprintln!("  {name}, scale: error: {}", points.join(", "));
                curve
            })
            .collect();
        for target in p.targets {
            // Per solver: its run at the loosest scale that meets the
            // target, or the best error the grid reached.
            let mut met = Vec::new();
            for ((name, solve), curve) in p.solvers.iter().zip(&curves) {
                let Some((scale, e, o)) = curve.iter().find_map(|(s, o)| {
                    o.as_ref()
                        .filter(|(e, _)| *e <= target)
                        .map(|(e, o)| (*s, *e, o))
                }) else {
                    table.push(format!(
                        "| {} | {target:.0e} | {name} | none of the grid meets it | | | | | | |",
                        p.name
                    ));
                    let best = curve
                        .iter()
                        .filter_map(|(s, o)| o.as_ref().map(|(e, _)| (*s, *e)))
                        .min_by(|a, b| a.1.total_cmp(&b.1));
                    met.push(Err(best));
                    continue;
                };
                let t = median(
                    (0..3)
                        .filter_map(|_| solve(scale).map(|o| o.seconds))
                        .collect(),
                );
                table.push(format!(
                    "| {} | {target:.0e} | {name} | {scale:.2} | {e:.1e} | {} | {} | {} | {} | {t:.3} s |",
                    p.name, o.steps, o.rhs_evals, o.jac_evals, o.factorizations
                ));
                met.push(Ok((o.steps as f64, o.rhs_evals as f64, t)));
            }
            let cell = |m: &Result<(f64, f64, f64), Option<(f64, f64)>>| match m {
                Ok((steps, _, t)) => format!("{steps} steps, {t:.3} s"),
                Err(Some((scale, e))) => format!("not met: {e:.1e} at {scale:.2}"),
                Err(None) => "not met: every run stopped".to_string(),
            };
            if let [park, ds] = &met[..] {
                let ratio = |k: usize| match (park, ds) {
                    (Ok(a), Ok(b)) => format!("{:.2}", [a.0, a.1, a.2][k] / [b.0, b.1, b.2][k]),
                    _ => "-".to_string(),
                };
                ratios.push(format!(
                    "| {} | {target:.0e} | {} | {} | {} | {} | {} |",
                    p.name,
                    ratio(0),
                    ratio(1),
                    ratio(2),
                    cell(park),
                    cell(ds)
                ));
            }
        }
    }
    println!("{}\n\n{}", table.join("\n"), ratios.join("\n"));
}
