//! The point-plane contact law in small dynamic systems, integrated by the
//! Park solver, each against an analytic answer: sub-threshold hold,
//! breakaway, the Stribeck curve, the harmonically driven plane, stick-slip
//! on a belt and the coefficient of restitution.

use runtime::contact::normal;
use runtime::contact::presets::WEDGE_SIDE_FRAME;
use runtime::contact::{
    point_plane_contact, ContactParams, DELTA, DELTA_RATE, FN, FT_X, V_X, Z_RATE_X, Z_X,
};
use runtime::solver::{Park, ParkOptions, Recorder, SolveStats};
use runtime::{SparsityPattern, System};
use std::f64::consts::PI;

// State layout of the block rig.
const X: usize = 0; // tangential position (2: x, y)
const H: usize = 2; // height of the block's bottom above the plane
const VX: usize = 3; // tangential velocity (2)
const VH: usize = 5; // vertical velocity
const ZX: usize = 6; // friction deformation (2)
const E: usize = 8; // energy dissipated by friction
const N: usize = 9;

/// A block on a plane: pressed down by a force `press + press_rate t`, optionally held in
/// the plane by a spring to a fixed anchor or not allowed to move in the
/// plane at all (a force gauge); the plane moves in its own plane with a
/// prescribed velocity; an external tangential force may act on the block.
struct BlockOnPlane {
    p: ContactParams,
    mass: f64,
    press: f64,
    press_rate: f64,
    hold_stiffness: f64,
    tangentially_fixed: bool,
    plane_velocity: Box<dyn Fn(f64) -> [f64; 2]>,
    applied: Box<dyn Fn(f64) -> [f64; 2]>,
    initial: [f64; N],
    pattern: SparsityPattern,
}

/// What the rig evaluates at one state: contact outputs and the rates.
struct Eval {
    dy: [f64; N],
    jac: [[f64; N]; N],
    outputs: [f64; 5],
}

impl BlockOnPlane {
    fn new(p: ContactParams, mass: f64, press: f64) -> Self {
        let mut initial = [0.0; N];
        initial[H] = -press / p.kc; // resting at its static penetration
        Self {
            p,
            mass,
            press,
            press_rate: 0.0,
            hold_stiffness: 0.0,
            tangentially_fixed: false,
            plane_velocity: Box::new(|_| [0.0, 0.0]),
            applied: Box::new(|_| [0.0, 0.0]),
            initial,
            pattern: SparsityPattern::dense(N),
        }
    }

    fn eval(&self, t: f64, y: &[f64]) -> Eval {
        let plane = (self.plane_velocity)(t);
        let v_t = [y[VX] - plane[0], y[VX + 1] - plane[1]];
        let c = point_plane_contact(&self.p, -y[H], -y[VH], v_t, [y[ZX], y[ZX + 1]]);
        let mut dy = [0.0; N];
        let mut jac = [[0.0; N]; N];
        // d(contact output o) / d(state): penetration = -height, its rate = -vertical speed.
        let d_out = |o: usize| {
            let mut row = [0.0; N];
            row[H] = -c.jacobian[o][DELTA];
            row[VH] = -c.jacobian[o][DELTA_RATE];
            row[VX..VX + 2].copy_from_slice(&c.jacobian[o][V_X..V_X + 2]);
            row[ZX..ZX + 2].copy_from_slice(&c.jacobian[o][Z_X..Z_X + 2]);
            row
        };
        if !self.tangentially_fixed {
            let load = (self.applied)(t);
            for i in 0..2 {
                dy[X + i] = y[VX + i];
                jac[X + i][VX + i] = 1.0;
                let spring = -self.hold_stiffness * y[X + i];
                dy[VX + i] = (c.tangential_force[i] + load[i] + spring) / self.mass;
                jac[VX + i] = d_out(FT_X + i).map(|d| d / self.mass);
                jac[VX + i][X + i] -= self.hold_stiffness / self.mass;
            }
        }
        dy[H] = y[VH];
        jac[H][VH] = 1.0;
        dy[VH] = (c.normal_force - self.press - self.press_rate * t) / self.mass;
        jac[VH] = d_out(FN).map(|d| d / self.mass);
        for i in 0..2 {
            dy[ZX + i] = c.z_rate[i];
            jac[ZX + i] = d_out(Z_RATE_X + i);
        }
        // Friction power: minus the force on the block times the sliding velocity.
        let ft = c.tangential_force;
        dy[E] = -(ft[0] * v_t[0] + ft[1] * v_t[1]);
        let (dfx, dfy) = (d_out(FT_X), d_out(FT_X + 1));
        for s in 0..N {
            jac[E][s] = -(dfx[s] * v_t[0] + dfy[s] * v_t[1]);
        }
        jac[E][VX] -= ft[0];
        jac[E][VX + 1] -= ft[1];
        Eval {
            dy,
            jac,
            outputs: [c.normal_force, ft[0], ft[1], v_t[0], v_t[1]],
        }
    }
}

impl System for BlockOnPlane {
    fn n_states(&self) -> usize {
        N
    }
    fn initial_state(&self, y0: &mut [f64]) {
        y0.copy_from_slice(&self.initial);
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy.copy_from_slice(&self.eval(t, y).dy);
    }
    fn jacobian_pattern(&self) -> &SparsityPattern {
        &self.pattern
    }
    fn jacobian(&mut self, t: f64, y: &[f64], values: &mut [f64]) {
        let jac = self.eval(t, y).jac;
        for (row, col, k) in self.pattern.iter() {
            values[k] = jac[row][col];
        }
    }
    fn output_names(&self) -> Vec<String> {
        ["normal_force", "ft_x", "ft_y", "v_x", "v_y"]
            .map(String::from)
            .to_vec()
    }
    fn outputs(&mut self, t: f64, y: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&self.eval(t, y).outputs);
    }
}

/// The source's integration settings (reference-wagon.md section 4): steps 1e-12 to 1e-3 s,
/// error tolerance 1e-8; positions, deformations and energy absolute to 1e-12.
fn source_options() -> ParkOptions {
    let mut atol = vec![1e-8; N];
    for i in [X, X + 1, H, ZX, ZX + 1] {
        atol[i] = 1e-12;
    }
    ParkOptions {
        rtol: 1e-8,
        atol_per_state: Some(atol),
        h_init: 1e-7,
        h_min: 1e-12,
        h_max: 1e-3,
        ..ParkOptions::default()
    }
}

fn run(sys: &mut BlockOnPlane, t1: f64, rec: &mut Recorder) -> ([f64; N], SolveStats) {
    let mut y = [0.0; N];
    sys.initial_state(&mut y);
    let stats = Park::new(source_options())
        .integrate(sys, 0.0, t1, &mut y, rec)
        .unwrap();
    (y, stats)
}

/// Newton-failure handling for recurring kinks (`ParkOptions::nonsmooth`:
/// halve before a new Jacobian, cap the steps after) on the harmonically
/// driven block: the same dissipated energy per cycle (4 mu_inf F_N A),
/// more and shorter steps, fewer Jacobians.
#[test]
fn nonsmooth_newton_handling_keeps_the_response() {
    let p = WEDGE_SIDE_FRAME;
    let (amplitude, omega) = (5e-3, 2.0 * PI * 5.47);
    let period = 2.0 * PI / omega;
    let run_with = |cap: bool| {
        let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
        sys.tangentially_fixed = true;
        sys.plane_velocity = Box::new(move |t| [amplitude * omega * (omega * t).cos(), 0.0]);
        let mut y = [0.0; N];
        sys.initial_state(&mut y);
        let opts = ParkOptions {
            nonsmooth: cap,
            ..source_options()
        };
        let mut rec = Recorder::every(period / 2000.0);
        let stats = Park::new(opts)
            .integrate(&mut sys, 0.0, 3.0 * period, &mut y, &mut rec)
            .unwrap();
        let energy = rec.state(E);
        let last = energy.len() - 1;
        (energy[last] - energy[last - 2000], stats)
    };
    let (free, free_stats) = run_with(false);
    let (capped, capped_stats) = run_with(true);
    let expected = 4.0 * p.mu_inf * PRESS * amplitude;
    for dissipated in [free, capped] {
        assert!(
            (dissipated / expected - 1.0).abs() < 0.02,
            "{dissipated} vs {expected}"
        );
    }
    assert!(capped_stats.newton_failures > 0);
    assert!(
        capped_stats.steps > free_stats.steps,
        "capped {capped_stats:?} against {free_stats:?}"
    );
    // fewer Jacobians for at most 30 % more rhs evaluations (21 against 40
    // Jacobians, 8 023 against 6 398 rhs with the smoothstep slip blend)
    assert!(
        capped_stats.jac_evals < free_stats.jac_evals,
        "capped {capped_stats:?} against {free_stats:?}"
    );
    assert!(
        10 * capped_stats.rhs_evals < 13 * free_stats.rhs_evals,
        "capped {capped_stats:?} against {free_stats:?}"
    );
}

/// `0 -> 1` over `[0, t_ramp]` with zero slope at both ends.
fn smooth_ramp(t: f64, t_ramp: f64) -> f64 {
    let s = (t / t_ramp).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// Stribeck law of reference-wagon.md section 3, written out again here.
fn mu_stribeck(p: &ContactParams, v: f64) -> f64 {
    p.mu_inf + (p.mu0 - p.mu_inf) * (-(v / p.v_str).powf(p.stribeck_exponent)).exp()
}

/// A wedge-sized block (21.6 kg) pressed with 10 kN.
const WEDGE_MASS: f64 = 21.6;
const PRESS: f64 = 10e3;

#[test]
fn sub_threshold_force_holds_without_drift() {
    // 80% of mu0 F_N plus a 5% vibration at 20 Hz: below the stick limit.
    let p = WEDGE_SIDE_FRAME;
    let limit = p.mu0 * PRESS;
    let (mean, vibration, omega) = (0.8 * limit, 0.05 * limit, 2.0 * PI * 20.0);
    let load = move |t: f64| {
        mean * smooth_ramp(t, 0.1) + vibration * (omega * t).sin() * smooth_ramp(t, 0.1)
    };
    let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
    sys.applied = Box::new(move |t| [load(t), 0.0]);
    let mut rec = Recorder::every(0.05); // whole vibration periods
    run(&mut sys, 10.0, &mut rec);
    let x = rec.state(X);
    let times = rec.times();
    let at = |t: f64| x[times.iter().position(|&s| (s - t).abs() < 1e-9).unwrap()];
    // The stuck block sits on the stick spring kt = mu0 F_N / z_stick (the vibration is far
    // below the stick mode, sqrt(kt / m) / 2 pi = 590 Hz, so it is quasi-static).
    let kt = p.mu0 * PRESS / p.z_stick;
    assert!(
        (at(1.0) / (mean / kt) - 1.0).abs() < 1e-3,
        "{} vs {}",
        at(1.0),
        mean / kt
    );
    let drift = (at(10.0) - at(1.0)).abs();
    eprintln!(
        "hold: x = {:.4e} m, drift 1..10 s = {drift:.2e} m",
        at(10.0)
    );
    assert!(drift < 1e-9, "stuck block drifted {drift} m");
}

#[test]
fn breakaway_at_mu0_then_sliding_at_mu_inf() {
    // Tangential force rising at 100 N/s: mu0 F_N = 3 kN is reached at 30 s.
    let p = WEDGE_SIDE_FRAME;
    let rate = 100.0;
    let t1 = p.mu0 * PRESS / rate + 0.1;
    let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
    sys.applied = Box::new(move |t| [rate * t, 0.0]);
    // Largest friction coefficient over the accepted steps (they are short at breakaway).
    let mut peak = (0.0, 0.0);
    let mut y = [0.0; N];
    sys.initial_state(&mut y);
    Park::new(source_options())
        .integrate_with(&mut sys, 0.0, t1, &mut y, &mut Recorder::none(), |t, y| {
            let c = point_plane_contact(&p, -y[H], -y[VH], [y[VX], y[VX + 1]], [y[ZX], y[ZX + 1]]);
            let mu = -c.tangential_force[0] / c.normal_force;
            if mu > peak.0 {
                peak = (mu, t);
            }
        })
        .unwrap();
    eprintln!(
        "breakaway: mu = {:.5} at t = {:.4} s (mu0 = {})",
        peak.0, peak.1, p.mu0
    );
    assert!(
        (peak.0 / p.mu0 - 1.0).abs() < 5e-3,
        "breakaway at {}",
        peak.0
    );
    // 0.1 s later the block slides at far above v_str: the force is mu_inf F_N.
    let c = point_plane_contact(&p, -y[H], -y[VH], [y[VX], y[VX + 1]], [y[ZX], y[ZX + 1]]);
    assert!(y[VX] > 100.0 * p.v_str, "{}", y[VX]);
    let sliding = -c.tangential_force[0] / c.normal_force;
    assert!(
        (sliding / p.mu_inf - 1.0).abs() < 1e-3,
        "sliding at {sliding}"
    );
}

#[test]
fn steady_sliding_follows_the_stribeck_curve_in_any_direction() {
    let p = WEDGE_SIDE_FRAME;
    let heading: f64 = 0.5; // rad: the plane slides diagonally
    for speed_mm_s in [0.1, 0.5, 1.0, 2.0, 5.0, 50.0] {
        let speed = speed_mm_s * 1e-3;
        let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
        sys.tangentially_fixed = true;
        let (vx, vy) = (speed * heading.cos(), speed * heading.sin());
        sys.plane_velocity = Box::new(move |_| [vx, vy]);
        // Long enough to load the bristle (z_stick / v) many times over.
        let t1 = 20.0 * p.z_stick / speed + 0.01;
        let mut rec = Recorder::every(t1 / 10.0);
        run(&mut sys, t1, &mut rec);
        let k = rec.len() - 1;
        let (fx, fy) = (
            rec.output("ft_x").unwrap()[k],
            rec.output("ft_y").unwrap()[k],
        );
        let mu = fx.hypot(fy) / rec.output("normal_force").unwrap()[k];
        let expected = mu_stribeck(&p, speed);
        eprintln!("stribeck: v = {speed_mm_s} mm/s, mu = {mu:.6}, analytic {expected:.6}");
        assert!(
            (mu / expected - 1.0).abs() < 1e-4,
            "v = {speed}: {mu} vs {expected}"
        );
        // The block is dragged along with the plane: force along the plane's motion.
        let angle = fy.atan2(fx) - heading;
        assert!(angle.sin().abs() < 1e-6 && angle.cos() > 0.0, "{angle}");
    }
}

/// Dissipated energy per cycle and the loop of a block held still on a plane
/// moving `A sin(w t)`: a rectangle `+-mu_inf F_N` wide `2 A` whose sides are
/// the stick spring. Also the solver's step statistics at Kc = 58 MN/m.
#[test]
fn harmonically_driven_plane_dissipates_4_mu_fn_a() {
    let p = WEDGE_SIDE_FRAME;
    let (amplitude, f_hz) = (5e-3, 5.47); // the rig's vertical case (reference-wagon.md section 4)
    let omega = 2.0 * PI * f_hz;
    let period = 1.0 / f_hz;
    let cycles = 4.0;
    let driven = |p: ContactParams| {
        let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
        sys.tangentially_fixed = true;
        sys.plane_velocity = Box::new(move |t| [amplitude * omega * (omega * t).cos(), 0.0]);
        sys
    };
    // The source's contact stiffness study (reference-wagon.md section 3): 8.29 MN/m and 20x, zeta = 0.1
    // with 21 kg; step statistics for comparison with the source's 0.1 and 0.025 ms.
    for kc in [8.29e6, 165.8e6] {
        let cc = 2.0 * 0.1 * (kc * 21.0f64).sqrt();
        let mut sys = driven(ContactParams {
            kc,
            cc,
            tau_t: cc / kc,
            ..p
        });
        let (_, stats) = run(&mut sys, cycles * period, &mut Recorder::none());
        eprintln!(
            "harmonic (Kc = {} MN/m): {} steps, mean {:.4} ms, {} rejected",
            kc / 1e6,
            stats.steps,
            stats.h_mean * 1e3,
            stats.rejected_steps
        );
    }
    let mut sys = driven(p);
    let mut rec = Recorder::every(period / 2000.0);
    let (_, stats) = run(&mut sys, cycles * period, &mut rec);
    eprintln!(
        "harmonic (Kc = {} MN/m, {cycles} cycles of {f_hz} Hz, {amplitude} m): {} steps, mean {:.4} ms, \
         min {:.3e} s, max {:.4} ms, {} rejected, {} Newton failures, {} factorisations, {} Jacobians",
        p.kc / 1e6,
        stats.steps,
        stats.h_mean * 1e3,
        stats.h_min,
        stats.h_max * 1e3,
        stats.rejected_steps,
        stats.newton_failures,
        stats.factorizations,
        stats.jac_evals
    );
    assert!(stats.h_mean >= 0.05e-3, "mean step {} s", stats.h_mean);

    // Energy of the last full cycle, from the energy state.
    let energy = rec.state(E);
    let per_cycle = 2000;
    let last = energy.len() - 1;
    let dissipated = energy[last] - energy[last - per_cycle];
    let expected = 4.0 * p.mu_inf * PRESS * amplitude;
    eprintln!("harmonic: dissipated {dissipated:.4} J per cycle, 4 mu_inf F_N A = {expected:.4} J");
    assert!(
        (dissipated / expected - 1.0).abs() < 0.02,
        "{dissipated} vs {expected}"
    );

    // The loop: friction on the plane against the plane's position.
    let kt = p.mu0 * PRESS / p.z_stick;
    let force = rec.output("ft_x").unwrap();
    let times = rec.times();
    for k in (last - per_cycle)..=last {
        let phase = omega * times[k];
        let (position, velocity) = (amplitude * phase.sin(), amplitude * omega * phase.cos());
        let on_plane = -force[k];
        if position.abs() < 0.9 * amplitude {
            // Mid-stroke: sliding, the force is mu_s F_N against the plane's motion.
            let level = mu_stribeck(&p, velocity.abs()) * PRESS;
            assert!(
                (on_plane + level * velocity.signum()).abs() < 1e-3 * level,
                "t = {}: {on_plane}",
                times[k]
            );
        }
    }
    let peak = force[last - per_cycle..]
        .iter()
        .fold(0.0f64, |m, f| m.max(f.abs()))
        / PRESS;
    eprintln!(
        "harmonic: largest |F_t| / F_N over the last cycle {peak:.4} (mu0 {}, mu_inf {})",
        p.mu0, p.mu_inf
    );
    // The sides: after each reversal at w t = pi/2 + n pi the contact sticks and the force
    // follows the stick element, F = F_reversal - kt (dx + tau_t dv), until it nears the
    // opposite limit.
    let reversals = (0..).map(|n| (PI / 2.0 + n as f64 * PI) / omega);
    let mut sides = 0;
    for t_rev in reversals
        .take_while(|&t| t < times[last] - period / 4.0)
        .skip(2)
    {
        let k0 = times.iter().position(|&t| t >= t_rev).unwrap();
        let (x0, f0) = (amplitude * (omega * times[k0]).sin(), -force[k0]);
        for k in k0..k0 + 200 {
            let phase = omega * times[k];
            let (dx, v) = (
                amplitude * phase.sin() - x0,
                amplitude * omega * phase.cos(),
            );
            let stuck = f0 - kt * (dx + p.tau_t * v);
            if stuck.abs() > 0.9 * p.mu_inf * PRESS {
                continue;
            }
            assert!(
                (-force[k] - stuck).abs() < 1e-2 * p.mu_inf * PRESS,
                "t = {}: {} vs {stuck}",
                times[k],
                -force[k]
            );
            sides += 1;
        }
    }
    assert!(sides > 20, "too few samples on the loop's sides: {sides}");
}

/// The plane moves on a circle of radius `A` under the held block: sliding at
/// constant speed `A w` in a turning direction. The bristle, at `|z| = z_max`,
/// turns with the velocity, lagging by `asin(z_max / A)`, and turns at
/// `dz/dt = z_max w` ahead of itself, so the stick damper adds
/// `kt tau_t z_max w` across: the force is `mu_s F_N sqrt(1 + (tau_t w)^2)`
/// at `lag - atan(tau_t w)` from the sliding direction, and the energy per
/// turn `2 pi A` times its component along the sliding.
#[test]
fn circular_sliding_turns_the_force_with_the_velocity() {
    let p = WEDGE_SIDE_FRAME;
    let (radius, f_hz) = (5e-3, 5.47);
    let omega = 2.0 * PI * f_hz;
    let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
    sys.tangentially_fixed = true;
    sys.plane_velocity = Box::new(move |t| {
        let (s, c) = (omega * t).sin_cos();
        [-radius * omega * s, radius * omega * c]
    });
    let period = 1.0 / f_hz;
    let mut rec = Recorder::every(period / 100.0);
    run(&mut sys, 3.0 * period, &mut rec);
    let level = mu_stribeck(&p, radius * omega) * PRESS;
    let z_max = mu_stribeck(&p, radius * omega) / p.mu0 * p.z_stick;
    let lag = (z_max / radius).asin() - (p.tau_t * omega).atan();
    let level = level * (1.0 + (p.tau_t * omega).powi(2)).sqrt();
    let (fx, fy) = (rec.output("ft_x").unwrap(), rec.output("ft_y").unwrap());
    let (vx, vy) = (rec.output("v_x").unwrap(), rec.output("v_y").unwrap());
    for k in rec.len() - 100..rec.len() {
        assert!((fx[k].hypot(fy[k]) / level - 1.0).abs() < 1e-4, "{k}");
        // Angle from the force to minus the sliding velocity: the lag.
        let angle = (-vy[k]).atan2(-vx[k]) - fy[k].atan2(fx[k]);
        assert!(
            (angle.sin() - lag.sin()).abs() < 1e-3 * lag.abs(),
            "{} vs {lag}",
            angle.asin()
        );
    }
    let energy = rec.state(E);
    let turn = energy[rec.len() - 1] - energy[rec.len() - 101];
    let expected = level * 2.0 * PI * radius * lag.cos();
    assert!((turn / expected - 1.0).abs() < 1e-4, "{turn} vs {expected}");
}

/// The pressing force falls linearly through zero under a block pushed
/// sideways (ramped in over 10 ms) with 0.5 mu0 of the initial press: it breaks away once
/// `mu_s F_N` falls below the push (at 0.05 s), then slides with
/// `|F_t| = mu_s(v) F_N(t)` following the falling normal force without lag
/// (the law needs no rate of `F_N`), and after lift-off it accelerates
/// freely at `push / m`.
#[test]
fn falling_normal_force_releases_the_block() {
    let p = WEDGE_SIDE_FRAME;
    let (push, lift_off) = (0.5 * p.mu0 * PRESS, 0.1);
    let mut sys = BlockOnPlane::new(p, WEDGE_MASS, PRESS);
    sys.press_rate = -PRESS / lift_off;
    sys.applied = Box::new(move |t| [push * smooth_ramp(t, 0.01), 0.0]);
    let mut rec = Recorder::every(1e-4);
    run(&mut sys, 0.15, &mut rec);
    let (fx, fn_) = (
        rec.output("ft_x").unwrap(),
        rec.output("normal_force").unwrap(),
    );
    let v = rec.output("v_x").unwrap();
    let x = rec.state(X);
    // The bristle relaxes from z_stick to z_max over a slip of a few z_max: check once
    // the block has slid 20 z_stick since it broke away.
    let start = v.iter().position(|&s| s > p.v_str).unwrap();
    let breakaway = rec.times()[start];
    eprintln!("falling press: breakaway at {breakaway:.5} s (mu0 F_N = push at 0.05 s)");
    assert!((breakaway - 0.05).abs() < 1e-3, "{breakaway}");
    let mut sliding = 0;
    for k in 0..rec.len() {
        if x[k] - x[start] > 20.0 * p.z_stick && fn_[k] > 0.0 {
            let mu = -fx[k] / fn_[k];
            assert!(
                (mu / mu_stribeck(&p, v[k]) - 1.0).abs() < 1e-3,
                "t = {}: mu = {mu}",
                rec.times()[k]
            );
            sliding += 1;
        }
        if fn_[k] == 0.0 {
            assert_eq!(fx[k], 0.0);
        }
    }
    assert!(sliding > 100, "{sliding}");
    // Free flight: the tangential speed grows at push / m.
    let t = rec.times();
    let (k1, k2) = (t.iter().position(|&s| s >= 0.12).unwrap(), rec.len() - 1);
    let acceleration = (v[k2] - v[k1]) / (t[k2] - t[k1]);
    assert!(
        (acceleration / (push / WEDGE_MASS) - 1.0).abs() < 1e-6,
        "{acceleration}"
    );
}

/// A block on a spring `k` dragged by a belt at `v_b` (reference-wagon.md's "stick-slip of a
/// block on a moving belt"). With breakaway at mu0 and sliding at mu_k the
/// cycle is: stick from `x_k - D` to `x_k + D` (`x_k = mu_k N / k`,
/// `D = (mu0 - mu_k) N / k`), then a slip arc of the free oscillator of
/// radius `R = sqrt(D^2 + (v_b / w)^2)` about `x_k`, lasting `(pi + 2 b) / w`
/// with `b = atan(v_b / (w D))`. Period `(pi + 2 b) / w + 2 D / v_b`,
/// peak-to-peak `2 R`. Popp and Stelter, "Stick-slip vibrations and chaos",
/// Phil. Trans. R. Soc. A 332 (1990) 89-105.
///
/// The law's Stribeck fall sees the whole relative speed, and while stuck
/// that is the stick element's loading rate `k v_b / kt`. The two-coefficient
/// solution applies when that is far below `v_str` and `v_str` far below
/// `v_b`: here 7e-6 m/s, 1 mm/s and 0.2 m/s, with a Gaussian fall
/// (exponent 2, flat at zero speed) and a 1 um stick deformation. (With
/// exponent 1, 0.1 mm/s or 10 um the stuck contact's loading rate lowers
/// the breakaway by 1 to 35 %, see the limitation in `runtime::contact`.)
#[test]
fn stick_slip_on_a_belt_matches_the_analytic_cycle() {
    let p = ContactParams {
        mu0: 0.3,
        mu_inf: 0.2,
        stribeck_exponent: 2.0,
        v_str: 1e-3,
        z_stick: 1e-6,
        ..WEDGE_SIDE_FRAME
    };
    let (mass, press, k, belt): (f64, f64, f64, f64) = (1.0, 1e3, 1e4, 0.2);
    let omega = (k / mass).sqrt();
    let x_k = p.mu_inf * press / k;
    let d = (p.mu0 - p.mu_inf) * press / k;
    let b = (belt / (omega * d)).atan();
    let period = (PI + 2.0 * b) / omega + 2.0 * d / belt;
    let radius = d.hypot(belt / omega);

    let mut sys = BlockOnPlane::new(p, mass, press);
    sys.hold_stiffness = k;
    sys.plane_velocity = Box::new(move |_| [belt, 0.0]);
    let mut rec = Recorder::every(1e-5);
    run(&mut sys, 10.0 * period, &mut rec);
    let x = rec.state(X);
    let t = rec.times();
    // Period from the upward crossings of x_k after the first cycle (linear interpolation).
    let crossings: Vec<f64> = (1..x.len())
        .filter(|&i| x[i - 1] < x_k && x[i] >= x_k && t[i] > period)
        .map(|i| t[i - 1] + (x_k - x[i - 1]) / (x[i] - x[i - 1]) * (t[i] - t[i - 1]))
        .collect();
    assert!(crossings.len() >= 5, "{crossings:?}");
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let after = t.iter().position(|&s| s > crossings[0]).unwrap();
    let (lo, hi) = x[after..]
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    eprintln!(
        "belt: period {measured:.6} s (analytic {period:.6}), peak-to-peak {:.4e} m (analytic {:.4e})",
        hi - lo,
        2.0 * radius
    );
    assert!(
        (measured / period - 1.0).abs() < 5e-3,
        "period {measured} vs {period}"
    );
    assert!(
        ((hi - lo) / (2.0 * radius) - 1.0).abs() < 5e-3,
        "amplitude {} vs {}",
        hi - lo,
        2.0 * radius
    );
}

/// A ball (no gravity) meets the plane at `v0`; it leaves when the clamped
/// force vanishes, with `e = exp(-(g/w) (pi - atan(2 g w / (w^2 - g^2))))`,
/// `g = zeta w0`, `w = w0 sqrt(1 - zeta^2)` (Schwager and Poeschel, Granular
/// Matter 9, 2007), not the classical `exp(-pi zeta / sqrt(1 - zeta^2))`.
#[test]
fn ball_drop_restitution_matches_the_clamped_dashpot() {
    let mass = WEDGE_MASS;
    for zeta in [0.01, 0.1, 0.3] {
        let cc = 2.0 * zeta * (WEDGE_SIDE_FRAME.kc * mass).sqrt();
        let p = ContactParams {
            cc,
            ..WEDGE_SIDE_FRAME
        };
        let mut sys = BlockOnPlane::new(p, mass, 0.0);
        let v0 = 1.0;
        sys.initial[H] = 1e-3;
        sys.initial[VH] = -v0;
        let (y, stats) = run(&mut sys, 5e-3, &mut Recorder::none());
        let e = y[VH] / v0;
        let w0 = (p.kc / mass).sqrt();
        let (g, w) = (zeta * w0, w0 * (1.0 - zeta * zeta).sqrt());
        let expected = (-(g / w) * (PI - (2.0 * g * w / (w * w - g * g)).atan())).exp();
        let classical = (-PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        eprintln!(
            "ball: zeta {zeta}: e = {e:.5}, clamped analytic {expected:.5}, classical {classical:.5}; \
             {} steps, {} rejected, min step {:.2e} s",
            stats.steps, stats.rejected_steps, stats.h_min
        );
        // The library's closed form is the same law.
        assert!((normal::restitution_coefficient(zeta) / expected - 1.0).abs() < 1e-12);
        assert!(y[H] > 0.0, "the ball has left the plane");
        assert!(
            (e / expected - 1.0).abs() < 2e-3,
            "zeta {zeta}: e = {e}, expected {expected}"
        );
    }
}
