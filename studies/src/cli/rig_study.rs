//! `wagon rig-study`: the source's contact-parameter study on the rig
//! (reference-wagon.md sections 3-4) in one command: nine runs, overlaid loops like its
//! Figures 2.4-2.6, and `study.json` with the measures its findings are
//! checked on.

use super::output::OutputDir;
use super::rig::plot_loops;
use super::CliError;
use crate::plot::{self, PlotSpec, Series};
use faer::linalg::solvers::SolveLstsq;
use faer::Mat;
use models::rig::{self, Direction, Load, RigCase, RigError, RigResult};
use serde::Serialize;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct StudyArgs {
    /// Results folder (created if absent).
    #[arg(long)]
    pub out: PathBuf,
}

/// Contact stiffnesses of the source's study: the 100 Hz estimate, 7x and
/// 20x it (reference-wagon.md section 3), N/m; damping ratios.
const STUDY_KC: [f64; 3] = [8.29e6, 58e6, 165.8e6];
const STUDY_ZETA: [f64; 2] = [0.01, 0.1];
/// Bolster speed, as a fraction of its peak, above which the ringing is
/// measured: mid-stroke, away from the reversals, whose stick-slip jumps
/// the source reports apart ("sharp changes in the contact force in the
/// vicinity of low contact velocities").
const MID_STROKE_SPEED: f64 = 0.5;
/// Degree of the polynomial in displacement that stands for the loop's own
/// course over a mid-stroke. On the study's runs degrees 3 to 6 give the
/// same ringing to 0.0005 of the force range; degree 2 leaves some of the
/// loop's shape in the residual (at 165.8 MN/m, zeta 0.1, twice the ringing).
const LOOP_FIT_DEGREE: usize = 3;
/// Centred window of the moving average the whole-cycle ripple is taken
/// against, 5 ms.
const RIPPLE_WINDOW: f64 = 5e-3;
/// Bound of the lateral contact force: the source's "about +-30 kN", the
/// range of its Figure 2.6 axis, on which its loaded and empty loops lie.
const LATERAL_FORCE_BOUND: f64 = 30e3;

/// One case of the study as written to study.json.
#[derive(Serialize)]
struct StudyCase {
    name: String,
    case: RigCase,
    /// RMS difference of the force from the 165.8 MN/m run of the same
    /// zeta over the last cycle, as a fraction of that run's force range
    /// (Kc cases only).
    difference_from_stiffest: Option<f64>,
    /// Mid-stroke ringing: RMS of the force about a cubic in displacement
    /// fitted to each of two strokes, the bolster moving faster than half
    /// its peak speed, as a fraction of the force range. The strokes are
    /// centred on the drive's middle crossings at the start and the middle
    /// of the last cycle (the first begins a sixth of a period before the
    /// cycle). Over a 61 ms stroke the cubic takes up slow variation: the
    /// measure keeps oscillations above about 40 Hz (80 % of one at 30 Hz).
    ringing: f64,
    /// RMS of the force less its 5 ms centred average over the whole last
    /// cycle, as a fraction of the force range. Counts the stick-slip jumps
    /// at the reversals and the ringing after them, and weighs frequencies
    /// unevenly (its 27 samples, 5.4 ms, keep 41 % of a 100 Hz oscillation
    /// and 118 % of a 300 Hz one).
    whole_cycle_ripple: f64,
    dissipated_energy_per_cycle: f64,
    force_min: f64,
    force_max: f64,
    lateral_force_min: f64,
    lateral_force_max: f64,
    mean_step: f64,
    steps: usize,
    wall_time: f64,
}

#[derive(Serialize)]
struct Check {
    finding: &'static str,
    passed: bool,
    detail: String,
}

#[derive(Serialize)]
struct Study {
    /// `completed`, or `interrupted` (Ctrl-C: the finished cases only, no checks).
    status: &'static str,
    cases: Vec<StudyCase>,
    checks: Vec<Check>,
    /// Cases not run or stopped by the interruption.
    not_finished: Vec<String>,
}

fn last_cycle_force(r: &RigResult) -> &[f64] {
    &r.force()[r.last_cycle()]
}

/// RMS difference of two runs' forces over their last cycles (same sampling).
fn difference(a: &RigResult, reference: &RigResult) -> f64 {
    let (fa, fr) = (last_cycle_force(a), last_cycle_force(reference));
    let n = fa.len().min(fr.len());
    let rms = (fa[..n]
        .iter()
        .zip(&fr[..n])
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt();
    rms / reference.summary.force_range
}

/// Mid-stroke ringing of a run, as a fraction of its force range (see
/// `StudyCase::ringing`).
fn ringing(r: &RigResult) -> f64 {
    rms_of(&mid_stroke_residuals(r)) / r.summary.force_range
}

/// A run's mid-stroke residuals (see `mid_stroke_residuals_of`) in its last cycle.
fn mid_stroke_residuals(r: &RigResult) -> [MidStroke; 2] {
    let (cycle_start, _) = r.last_cycle_times();
    mid_stroke_residuals_of(
        &r.time,
        &r.displacement,
        r.force(),
        cycle_start,
        1.0 / r.case.frequency,
    )
}

/// One mid-stroke: time from the drive's middle crossing, s, and the
/// force less the loop's fitted course, N.
struct MidStroke {
    time: Vec<f64>,
    residual: Vec<f64>,
}

/// RMS of the residuals of both strokes together, N.
fn rms_of(strokes: &[MidStroke]) -> f64 {
    let n: usize = strokes.iter().map(|s| s.residual.len()).sum();
    if n == 0 {
        return 0.0;
    }
    let sum_sq: f64 = strokes
        .iter()
        .flat_map(|s| &s.residual)
        .map(|r| r * r)
        .sum();
    (sum_sq / n as f64).sqrt()
}

/// `force` less a polynomial of degree `LOOP_FIT_DEGREE` in `displacement`,
/// fitted apart to the two mid-strokes of the cycle that starts at
/// `cycle_start`: the drive `sin(2 pi (t - cycle_start) / period)` crosses
/// its middle at phases 0 and pi, and its speed exceeds `MID_STROKE_SPEED`
/// of its peak within `acos(MID_STROKE_SPEED)` of them.
fn mid_stroke_residuals_of(
    time: &[f64],
    displacement: &[f64],
    force: &[f64],
    cycle_start: f64,
    period: f64,
) -> [MidStroke; 2] {
    let half_width = MID_STROKE_SPEED.acos() / (2.0 * std::f64::consts::PI) * period;
    [cycle_start, cycle_start + 0.5 * period].map(|centre| {
        let first = time.partition_point(|&t| t < centre - half_width);
        let last = time.partition_point(|&t| t <= centre + half_width);
        let residual = polynomial_residual(
            &displacement[first..last],
            &force[first..last],
            LOOP_FIT_DEGREE,
        );
        let time = match residual.is_empty() {
            true => Vec::new(),
            false => time[first..last].iter().map(|t| t - centre).collect(),
        };
        MidStroke { time, residual }
    })
}

/// `y` less its least-squares polynomial of degree `degree` in `x`
/// (x scaled to [-1, 1] for conditioning). Empty if there are not more
/// points than coefficients.
fn polynomial_residual(x: &[f64], y: &[f64], degree: usize) -> Vec<f64> {
    let terms = degree + 1;
    if x.len() <= terms {
        return Vec::new();
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let (mid, half_span) = (0.5 * (lo + hi), (0.5 * (hi - lo)).max(f64::MIN_POSITIVE));
    let basis = Mat::from_fn(x.len(), terms, |i, j| {
        ((x[i] - mid) / half_span).powi(j as i32)
    });
    let rhs = Mat::from_fn(y.len(), 1, |i, _| y[i]);
    let coefficients = basis.qr().solve_lstsq(&rhs);
    let fit = &basis * &coefficients;
    let residual: Vec<f64> = (0..y.len()).map(|i| y[i] - fit[(i, 0)]).collect();
    // Repeated abscissae leave the basis rank-deficient: no fit, as for too few points.
    if residual.iter().all(|r| r.is_finite()) {
        residual
    } else {
        Vec::new()
    }
}

/// The mid-stroke residuals the ringing is the RMS of, one curve per run
/// and stroke, in `ringing{suffix}.png`.
fn plot_ringing(
    out: &OutputDir,
    runs: &[(&str, &RigResult)],
    suffix: &str,
) -> Result<(), CliError> {
    let curves: Vec<(String, Vec<f64>, Vec<f64>)> = runs
        .iter()
        .flat_map(|(name, r)| {
            let [up, down] = mid_stroke_residuals(r);
            [(up, "upstroke"), (down, "downstroke")].map(|(s, stroke)| {
                (
                    format!("{name}, {stroke}"),
                    s.time.iter().map(|t| t * 1e3).collect(),
                    s.residual.iter().map(|f| f / 1e3).collect(),
                )
            })
        })
        .collect();
    let series: Vec<Series> = curves
        .iter()
        .map(|(name, x, y)| Series { name, x, y })
        .collect();
    plot::lines(
        &out.file(&format!("ringing{suffix}.png")),
        &PlotSpec {
            title:
                "Friction-wedge rig: mid-stroke ringing (force less its cubic fit in displacement)",
            x_label: "time from the bolster's middle crossing (last cycle's start or middle) [ms]",
            y_label: "contact force less the loop's course [kN]",
            series: &series,
        },
    )?;
    Ok(())
}

/// RMS of a run's force less its centred moving average over the last
/// cycle, as a fraction of the force range (see `StudyCase::whole_cycle_ripple`).
fn whole_cycle_ripple(r: &RigResult) -> f64 {
    let f = last_cycle_force(r);
    let dt = r.time[1] - r.time[0];
    let half = ((0.5 * RIPPLE_WINDOW / dt).round() as usize).max(1);
    let n = f.len();
    let sum_sq: f64 = (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(half), (k + half + 1).min(n));
            let mean = f[a..b].iter().sum::<f64>() / (b - a) as f64;
            (f[k] - mean).powi(2)
        })
        .sum();
    (sum_sq / n as f64).sqrt() / r.summary.force_range
}

pub fn run_study(args: &StudyArgs) -> Result<(), CliError> {
    use rayon::prelude::*;
    let out = OutputDir::create(&args.out)?;
    let vertical = RigCase::new(Direction::Vertical, Load::Empty);
    let mut cases: Vec<(String, RigCase)> = Vec::new();
    for zeta in STUDY_ZETA {
        for kc in STUDY_KC {
            cases.push((
                format!("Kc = {:.2} MN/m, zeta = {zeta}", kc / 1e6),
                RigCase {
                    kc,
                    zeta,
                    ..vertical.clone()
                },
            ));
        }
    }
    cases.push((
        "vertical loaded".into(),
        RigCase::new(Direction::Vertical, Load::Loaded),
    ));
    cases.push((
        "lateral empty".into(),
        RigCase::new(Direction::Lateral, Load::Empty),
    ));
    cases.push((
        "lateral loaded".into(),
        RigCase::new(Direction::Lateral, Load::Loaded),
    ));
    eprintln!("rig-study: {} runs", cases.len());
    crate::interrupt::install();
    let runs: Vec<Result<RigResult, RigError>> = cases
        .par_iter()
        .map(|(name, case)| {
            let go_on = |_| !crate::interrupt::requested();
            let r = rig::run_until(case, &rig::solver_options(), go_on)?;
            eprintln!(
                "  {name}: {} steps, {:.2} s",
                r.summary.solver.steps, r.summary.wall_time
            );
            Ok(r)
        })
        .collect();
    let mut finished = Vec::new();
    let mut not_finished = Vec::new();
    for ((name, _), run) in cases.iter().zip(runs) {
        match run {
            Ok(r) => finished.push((name.clone(), r)),
            Err(e) if e.interrupted() => not_finished.push(name.clone()),
            Err(e) => return Err(e.into()),
        }
    }
    let study_case = |name: &str, r: &RigResult, stiffest: Option<&RigResult>| StudyCase {
        name: name.to_string(),
        case: r.case.clone(),
        difference_from_stiffest: stiffest.map(|s| difference(r, s)),
        ringing: ringing(r),
        whole_cycle_ripple: whole_cycle_ripple(r),
        dissipated_energy_per_cycle: r.summary.dissipated_energy_per_cycle,
        force_min: r.summary.force_min,
        force_max: r.summary.force_max,
        lateral_force_min: r.summary.lateral_force_min,
        lateral_force_max: r.summary.lateral_force_max,
        mean_step: r.summary.solver.h_mean,
        steps: r.summary.solver.steps,
        wall_time: r.summary.wall_time,
    };
    if !not_finished.is_empty() {
        // Ctrl-C: keep the finished cases; the checks compare cases, so
        // they wait for a whole study.
        let study = Study {
            status: "interrupted",
            cases: finished
                .iter()
                .map(|(name, r)| study_case(name, r, None))
                .collect(),
            checks: Vec::new(),
            not_finished,
        };
        out.write_json("study.json", &study)?;
        return Err(CliError::Interrupted(format!(
            "interrupted: {} of {} rig runs finished, kept in {}; run the study again for the checks",
            study.cases.len(),
            cases.len(),
            out.path().join("study.json").display()
        )));
    }
    let results: Vec<RigResult> = finished.into_iter().map(|(_, r)| r).collect();
    let find = |kc: f64, zeta: f64| {
        results
            .iter()
            .find(|r| {
                r.case
                    == RigCase {
                        kc,
                        zeta,
                        ..vertical.clone()
                    }
            })
            .expect("every study case was run")
    };
    let by_name = |name: &str| {
        &results[cases
            .iter()
            .position(|(n, _)| n == name)
            .expect("named case")]
    };
    let study_cases: Vec<StudyCase> = cases
        .iter()
        .zip(&results)
        .map(|((name, case), r)| {
            let kc_case = case.direction == Direction::Vertical && case.load == Load::Empty;
            study_case(name, r, kc_case.then(|| find(STUDY_KC[2], case.zeta)))
        })
        .collect();
    let mut checks = Vec::new();
    for zeta in STUDY_ZETA {
        let (soft, mid) = (find(STUDY_KC[0], zeta), find(STUDY_KC[1], zeta));
        let (ring_soft, ring_mid) = (ringing(soft), ringing(mid));
        checks.push(Check {
            finding: "ringing at 8.29 MN/m larger than at 58 MN/m",
            passed: ring_soft > ring_mid,
            detail: format!(
                "zeta = {zeta}: mid-stroke {ring_soft:.4} vs {ring_mid:.4} of the force range \
                 (whole-cycle ripple, with the reversals: {:.4} vs {:.4})",
                whole_cycle_ripple(soft),
                whole_cycle_ripple(mid)
            ),
        });
        let d = difference(find(STUDY_KC[1], zeta), find(STUDY_KC[2], zeta));
        checks.push(Check {
            finding: "loops at 58 and 165.8 MN/m differ by less than 5 % of the force range",
            passed: d < 0.05,
            detail: format!("zeta = {zeta}: RMS difference {:.2} %", 100.0 * d),
        });
    }
    for kc in STUDY_KC {
        let (low, high) = (ringing(find(kc, 0.01)), ringing(find(kc, 0.1)));
        checks.push(Check {
            finding: "zeta = 0.1 rings less than zeta = 0.01",
            passed: high < low,
            detail: format!("Kc = {:.2} MN/m: {high:.4} vs {low:.4}", kc / 1e6),
        });
    }
    let energy = |name: &str| by_name(name).summary.dissipated_energy_per_cycle;
    let e_vertical_empty = find(58e6, 0.1).summary.dissipated_energy_per_cycle;
    checks.push(Check {
        finding: "loaded dissipates more energy per cycle than empty, vertically",
        passed: energy("vertical loaded") > e_vertical_empty,
        detail: format!(
            "{:.1} J vs {:.1} J",
            energy("vertical loaded"),
            e_vertical_empty
        ),
    });
    checks.push(Check {
        finding: "loaded dissipates more energy per cycle than empty, laterally",
        passed: energy("lateral loaded") > energy("lateral empty"),
        detail: format!(
            "{:.1} J vs {:.1} J",
            energy("lateral loaded"),
            energy("lateral empty")
        ),
    });
    for name in ["lateral empty", "lateral loaded"] {
        let s = &by_name(name).summary;
        let peak = s.force_min.abs().max(s.force_max.abs());
        checks.push(Check {
            finding: "lateral contact force on the bolster within about +-30 kN at 5 mm / 1 Hz",
            passed: peak <= LATERAL_FORCE_BOUND,
            detail: format!(
                "{name}: {:.1} .. {:.1} kN (bound {:.0} kN)",
                s.force_min / 1e3,
                s.force_max / 1e3,
                LATERAL_FORCE_BOUND / 1e3
            ),
        });
    }
    for zeta in STUDY_ZETA {
        let runs: Vec<(String, &RigResult)> = STUDY_KC
            .iter()
            .map(|&kc| {
                (
                    format!("Kc = {:.2} MN/m, zeta = {zeta}", kc / 1e6),
                    find(kc, zeta),
                )
            })
            .collect();
        let named: Vec<(&str, &RigResult)> = runs.iter().map(|(n, r)| (n.as_str(), *r)).collect();
        plot_loops(&out, &vertical, &named, &format!("_kc_zeta_{zeta}"))?;
        plot_ringing(&out, &named, &format!("_kc_zeta_{zeta}"))?;
    }
    plot_loops(
        &out,
        &vertical,
        &[
            ("empty", find(58e6, 0.1)),
            ("loaded", by_name("vertical loaded")),
        ],
        "_vertical_empty_loaded",
    )?;
    let lateral = RigCase::new(Direction::Lateral, Load::Empty);
    plot_loops(
        &out,
        &lateral,
        &[
            ("empty", by_name("lateral empty")),
            ("loaded", by_name("lateral loaded")),
        ],
        "_lateral_empty_loaded",
    )?;
    let study = Study {
        status: "completed",
        cases: study_cases,
        checks,
        not_finished: Vec::new(),
    };
    out.write_json("study.json", &study)?;
    for c in &study.checks {
        println!(
            "[{}] {}: {}",
            if c.passed { "pass" } else { "FAIL" },
            c.finding,
            c.detail
        );
    }
    println!("results in {}", out.path().display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The residual of a least-squares cubic to x^4 on [-1, 1] is
    /// (8 / 35) P4(x), P4 the Legendre polynomial, whose RMS over the
    /// interval is 1 / 3: 8 / 105.
    #[test]
    fn cubic_fit_leaves_the_legendre_residual_of_x4() {
        let n = 20_001;
        let x: Vec<f64> = (0..n)
            .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
            .collect();
        let y: Vec<f64> = x.iter().map(|v| v.powi(4)).collect();
        let r = polynomial_residual(&x, &y, 3);
        let rms = (r.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
        assert!((rms - 8.0 / 105.0).abs() < 1e-4, "RMS {rms} vs 8/105");
        // Scaled and shifted x fits the same (the basis is rescaled).
        let x_mm: Vec<f64> = x.iter().map(|v| 2e-3 + 5e-3 * v).collect();
        let r_mm = polynomial_residual(&x_mm, &y, 3);
        assert!(r.iter().zip(&r_mm).all(|(a, b)| (a - b).abs() < 1e-9));
    }

    /// One abscissa repeated fits no cubic: no residual, not NaN.
    #[test]
    fn a_repeated_abscissa_gives_no_residual() {
        assert!(polynomial_residual(&[0.3; 10], &[1.0; 10], 3).is_empty());
    }

    /// The ringing order is the model's, not the solver's: with every
    /// error tolerance a hundred times tighter (mean step 0.02-0.12 ms;
    /// the source's was 0.025-0.1 ms) 8.29 MN/m still rings more than 58 MN/m.
    #[test]
    fn ringing_order_holds_at_tighter_tolerances() {
        let mut tight = rig::solver_options();
        tight.atol *= 0.01;
        if let Some(per_state) = tight.atol_per_state.as_mut() {
            per_state.iter_mut().for_each(|a| *a *= 0.01);
        }
        for zeta in STUDY_ZETA {
            let ring = |kc: f64| {
                let case = RigCase {
                    kc,
                    zeta,
                    ..RigCase::new(Direction::Vertical, Load::Empty)
                };
                ringing(&rig::run_with(&case, &tight, |_| {}).expect("the tight run"))
            };
            let (soft, mid) = (ring(STUDY_KC[0]), ring(STUDY_KC[1]));
            eprintln!("zeta {zeta}: ringing {soft:.4} at 8.29 MN/m, {mid:.4} at 58 MN/m");
            assert!(
                soft > mid,
                "zeta {zeta}: {soft} at 8.29 MN/m vs {mid} at 58 MN/m"
            );
        }
    }

    /// A friction loop (spring line, friction jumping at each reversal,
    /// cubic stiffening) with an undamped oscillation of amplitude R on
    /// top: the mid-stroke ringing is R / sqrt 2 whatever its frequency
    /// from 100 to 700 Hz (a moving average of 5 ms would keep 36 % of it
    /// at 100 Hz), and the loop alone gives none.
    #[test]
    fn mid_stroke_ringing_is_the_rms_of_the_oscillation_at_any_frequency() {
        let (f_drive, amplitude, dt) = (5.47, 5e-3, 2e-4);
        let period = 1.0 / f_drive;
        let time: Vec<f64> = (0..=(3.0 * period / dt) as usize)
            .map(|i| i as f64 * dt)
            .collect();
        let x: Vec<f64> = time
            .iter()
            .map(|t| amplitude * (2.0 * PI * f_drive * t).sin())
            .collect();
        let loop_force = |t: f64, x: f64| {
            let v = (2.0 * PI * f_drive * t).cos();
            20e3 - 2.5e6 * x + 6e3 * v.signum() + 4e10 * x.powi(3)
        };
        let cycle_start = 2.0 * period;
        let ringing_of = |r: f64, f_ring: f64| {
            let force: Vec<f64> = time
                .iter()
                .zip(&x)
                .map(|(&t, &x)| loop_force(t, x) + r * (2.0 * PI * f_ring * t).sin())
                .collect();
            rms_of(&mid_stroke_residuals_of(
                &time,
                &x,
                &force,
                cycle_start,
                period,
            ))
        };
        assert!(ringing_of(0.0, 100.0) < 1e-6, "{}", ringing_of(0.0, 100.0));
        let r = 500.0;
        for f_ring in [100.0, 190.0, 300.0, 700.0] {
            let measured = ringing_of(r, f_ring);
            let expected = r / 2f64.sqrt();
            assert!(
                (measured / expected - 1.0).abs() < 0.03,
                "{f_ring} Hz: {measured} N against {expected} N"
            );
        }
    }
}
