//! Stribeck law and the elasto-plastic bristle that carries the stick
//! deformation `z` of a contact point (formulation: see the module doc of
//! [`crate::contact`]).

use super::ContactParams;

/// Utilisation `s = |z| / z_max` up to which a stuck contact does not slip at
/// all. Between it and 1 the slip fades in smoothly (presliding); at 1 the
/// contact slides. Dupont et al. (2002) call the two ends `z_ba` and `z_ss`.
/// The band is narrow because presliding creep meets the Stribeck fall and
/// breaks the contact away early: measured on a wedge contact (test
/// `breakaway_at_mu0_then_sliding_at_mu_inf`) loaded at 1 kN/s, a limit of
/// 0.9 breaks away at 0.979 mu0 F_N, 0.95 at 0.986, 0.98 at 0.992, 0.99 at
/// 0.995 (with the half-sine blend used until session 9; the cubic gives
/// the same 0.992 at 0.98); at 100 N/s 0.98 gives 0.996. Narrower still
/// would make the slip onset a near switch.
pub const STICK_LIMIT: f64 = 0.98;

/// Stribeck velocity used when Table 2.3 gives `v_str = 0` ("breakaway at
/// mu0, sliding at mu_inf"): a smooth law needs a velocity over which the
/// coefficient drops; 0.1 mm/s is a tenth of the wedges' 1 mm/s.
pub const ABRUPT_STRIBECK_VELOCITY: f64 = 1e-4;

/// Sliding coefficient `mu_s(v) = mu_inf + (mu0 - mu_inf) exp(-(v / v_str)^delta)`
/// at speed `v >= 0`, and `d mu_s / dv`.
pub fn stribeck(p: &ContactParams, speed: f64) -> (f64, f64) {
    let v_str = if p.v_str > 0.0 {
        p.v_str
    } else {
        ABRUPT_STRIBECK_VELOCITY
    };
    let x = speed / v_str;
    // x^delta and d(x^delta)/dv = delta x^(delta-1) / v_str, finite at v = 0
    // because `validate` refuses delta < 1; Table 2.3 has only delta = 1,
    // which skips the costly `powf`.
    let (x_pow, dx_pow) = if p.stribeck_exponent == 1.0 {
        (x, 1.0 / v_str)
    } else {
        let x_pow_1 = x.powf(p.stribeck_exponent - 1.0);
        (x_pow_1 * x, p.stribeck_exponent * x_pow_1 / v_str)
    };
    let decay = (-x_pow).exp();
    let mu = p.mu_inf + (p.mu0 - p.mu_inf) * decay;
    (mu, -(p.mu0 - p.mu_inf) * decay * dx_pow)
}

/// Blend `alpha(s)` of the slip onset: 0 up to [`STICK_LIMIT`], then the
/// cubic smoothstep `3 u^2 - 2 u^3` of `u = (s - STICK_LIMIT) / (1 - STICK_LIMIT)`
/// up to 1, then 1; continuous with its first derivative. Dupont et al.
/// (2002) use a half sine; the cubic has the same ends and a peak slope
/// within 5 % of it (1.5 against pi / 2 per band width) and needs no
/// trigonometry, which cost the rig and the wagon measurable run time
/// (docs/performance.md, "Why the solver is set as it is").
/// Returns `(alpha, d alpha / ds)`.
fn slip_blend(s: f64) -> (f64, f64) {
    if s <= STICK_LIMIT {
        (0.0, 0.0)
    } else if s >= 1.0 {
        (1.0, 0.0)
    } else {
        let width = 1.0 - STICK_LIMIT;
        let u = (s - STICK_LIMIT) / width;
        (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / width)
    }
}

/// Rate of the stick deformation and its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BristleRate {
    /// `dz/dt = v - w`, with `w` the slip velocity.
    pub z_rate: [f64; 2],
    /// `d z_rate[i] / d v[j]`.
    pub d_velocity: [[f64; 2]; 2],
    /// `d z_rate[i] / d z[j]`.
    pub d_deformation: [[f64; 2]; 2],
}

/// `dz/dt` of the bristle for sliding velocity `v` and deformation `z`.
///
/// Slip `w = alpha(s) s (v . n)+ n` with `n = z/|z|`, `s = |z| / z_max(|v|)`,
/// `z_max = (mu_s(|v|) / mu0) z_stick`: no slip while `s <= STICK_LIMIT` or
/// while the point moves back (`v . z <= 0`, elastic unloading); at `s = 1`
/// the slip takes the whole velocity component along `z`, so `|z|` stays at
/// `z_max` and only turns towards `v`; above 1 (the limit fell as the
/// speed rose) `|z|` relaxes back to `z_max`.
pub fn bristle_rate(p: &ContactParams, v: [f64; 2], z: [f64; 2]) -> BristleRate {
    bristle(p, v, z)
}

/// `dz/dt` alone, as [`bristle_rate`] gives it: the rhs and the implicit
/// step's trials need no partials (inlined, the compiler drops them).
pub fn bristle_z_rate(p: &ContactParams, v: [f64; 2], z: [f64; 2]) -> [f64; 2] {
    bristle(p, v, z).z_rate
}

#[inline(always)]
pub(super) fn bristle(p: &ContactParams, v: [f64; 2], z: [f64; 2]) -> BristleRate {
    let identity = [[1.0, 0.0], [0.0, 1.0]];
    let elastic = BristleRate {
        z_rate: v,
        d_velocity: identity,
        d_deformation: [[0.0; 2]; 2],
    };

    let q = (z[0] * z[0] + z[1] * z[1]).sqrt();
    let along = v[0] * z[0] + v[1] * z[1];
    // Elastic whatever the speed (z_max >= mu_inf / mu0 z_stick): skips the
    // Stribeck exponential for the many points that stick.
    if along <= 0.0 || q <= STICK_LIMIT * p.mu_inf / p.mu0 * p.z_stick {
        return elastic;
    }
    bristle_within(&slip_limit(p, v), v, z)
}

/// The part of the bristle law set by the sliding velocity alone: the
/// deformation limit `z_max(|v|)` and its gradient.
struct SlipLimit {
    z_max: f64,
    dzmax_dv: [f64; 2],
}

#[inline(always)]
fn slip_limit(p: &ContactParams, v: [f64; 2]) -> SlipLimit {
    // Plain sqrt: speeds and deformations are far from overflow, and `hypot` is slow.
    let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
    let (mu, dmu_dspeed) = stribeck(p, speed);
    let z_max = mu / p.mu0 * p.z_stick;
    // d z_max / d v; at v = 0 it multiplies (v . z)+ = 0, so 0 is as good as any.
    let dzmax_dv = if speed > 0.0 {
        let scale = p.z_stick / p.mu0 * dmu_dspeed / speed;
        [scale * v[0], scale * v[1]]
    } else {
        [0.0, 0.0]
    };
    SlipLimit { z_max, dzmax_dv }
}

/// [`bristle`] with the limit of `v` already evaluated.
#[inline(always)]
fn bristle_within(limit: &SlipLimit, v: [f64; 2], z: [f64; 2]) -> BristleRate {
    let identity = [[1.0, 0.0], [0.0, 1.0]];
    let elastic = BristleRate {
        z_rate: v,
        d_velocity: identity,
        d_deformation: [[0.0; 2]; 2],
    };
    let (z_max, dzmax_dv) = (limit.z_max, limit.dzmax_dv);
    let q = (z[0] * z[0] + z[1] * z[1]).sqrt();
    let along = v[0] * z[0] + v[1] * z[1];
    let s = q / z_max;
    if s <= STICK_LIMIT || along <= 0.0 {
        return elastic;
    }

    // w = g z with g = alpha(s) (v . z) / (|z| z_max).
    let (alpha, dalpha) = slip_blend(s);
    let inv = 1.0 / (q * z_max);
    let g = alpha * along * inv;
    let mut dg_dz = [0.0; 2];
    let mut dg_dv = [0.0; 2];
    for j in 0..2 {
        let ds_dz = z[j] / (q * z_max);
        let ds_dv = -s / z_max * dzmax_dv[j];
        dg_dz[j] = dalpha * ds_dz * along * inv + alpha * v[j] * inv - g * z[j] / (q * q);
        dg_dv[j] = dalpha * ds_dv * along * inv + alpha * z[j] * inv - g * dzmax_dv[j] / z_max;
    }
    let mut out = elastic;
    for i in 0..2 {
        out.z_rate[i] = v[i] - g * z[i];
        for j in 0..2 {
            out.d_deformation[i][j] = -g * identity[i][j] - z[i] * dg_dz[j];
            out.d_velocity[i][j] = identity[i][j] - z[i] * dg_dv[j];
        }
    }
    out
}

/// Deformation `z` after an implicit step of the bristle: the root of
/// `z = psi + c dz/dt(v, z)` for a sliding velocity `v` held fixed (the
/// return mapping of plasticity: an elastic trial `psi + c v`, exact while
/// the point sticks, then Newton's method on the slip law).
///
/// An implicit integrator meets this equation in every step. Solved by the
/// global Newton iteration with a Jacobian kept over many steps, the slip
/// blend defeats it: `d (dz/dt) / dz` goes from 0 to about `-75 |v| /
/// z_max` within 2 % of `z_max`, so a matrix from a stuck instant
/// mispredicts a point entering slip by a factor `1 + c 75 |v| / z_max`
/// (7 for 10 mm/s in a 60 us step) and the iteration diverges. Solved here
/// per point, exactly, the global iteration only has to find the speeds.
/// Returns the iterate with the smallest residual if Newton has not met
/// `tol` (absolute, m) in its iterations; a NaN input gives NaN.
pub fn implicit_deformation(
    p: &ContactParams,
    v: [f64; 2],
    psi: [f64; 2],
    c: f64,
    tol: f64,
) -> [f64; 2] {
    let trial = [psi[0] + c * v[0], psi[1] + c * v[1]];
    let z_rate = bristle_z_rate(p, v, trial);
    if z_rate == v {
        return trial; // the point sticks: the elastic trial is exact
    }
    // v is held: its Stribeck limit once for all the iterations
    let limit = slip_limit(p, v);
    if let Some(z) = saturated_step(&limit, v, trial, c) {
        return z;
    }
    let residual = |z: [f64; 2]| {
        let r = bristle_within(&limit, v, z).z_rate;
        [z[0] - psi[0] - c * r[0], z[1] - psi[1] - c * r[1]]
    };
    let norm = |r: [f64; 2]| (r[0] * r[0] + r[1] * r[1]).sqrt();
    let mut r = residual(trial);
    let mut z = trial;
    let mut size = norm(r);
    // Newton with backtracking: the blend's slope varies by orders of
    // magnitude across its band, so a full step may overshoot it.
    for _ in 0..IMPLICIT_ITERS {
        if !(size > tol) {
            break;
        }
        let d = bristle_within(&limit, v, z).d_deformation;
        let m = [
            [1.0 - c * d[0][0], -c * d[0][1]],
            [-c * d[1][0], 1.0 - c * d[1][1]],
        ];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if !(det.abs() > 0.0) || !det.is_finite() {
            break;
        }
        let step = [
            (m[1][1] * r[0] - m[0][1] * r[1]) / det,
            (m[0][0] * r[1] - m[1][0] * r[0]) / det,
        ];
        let mut scale = 1.0;
        let mut improved = false;
        for _ in 0..IMPLICIT_BACKTRACKS {
            let trial_z = [z[0] - scale * step[0], z[1] - scale * step[1]];
            let r_new = residual(trial_z);
            let size_new = norm(r_new);
            if size_new < size {
                (z, r, size) = (trial_z, r_new, size_new);
                improved = true;
                break;
            }
            scale *= 0.5;
        }
        if !improved {
            break;
        }
    }
    z
}

/// The step's root when it lies beyond the slip band (`alpha = 1`), where
/// the law is `dz/dt = v - (v . n) |z| n / z_max` with `n = z / |z|`: then
/// `z (1 + c (v . n) / z_max) = psi + c v`, so `z` is parallel to the
/// trial `psi + c v` and `|z| = |trial| / (1 + c (v . n) / z_max)`. Exact
/// when that length is at least `z_max` and the point slides forward
/// (`v . n > 0`); `None` otherwise (the root lies in the band: Newton).
/// The common case of a point sliding on: no iterations.
#[inline(always)]
fn saturated_step(limit: &SlipLimit, v: [f64; 2], trial: [f64; 2], c: f64) -> Option<[f64; 2]> {
    let length = (trial[0] * trial[0] + trial[1] * trial[1]).sqrt();
    if !(length > 0.0) {
        return None;
    }
    let n = [trial[0] / length, trial[1] / length];
    let along = v[0] * n[0] + v[1] * n[1];
    let q = length / (1.0 + c * along / limit.z_max);
    (along > 0.0 && q >= limit.z_max).then(|| [q * n[0], q * n[1]])
}

/// Newton iterations and halvings per iteration of [`implicit_deformation`].
const IMPLICIT_ITERS: usize = 20;
const IMPLICIT_BACKTRACKS: usize = 12;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::presets::WEDGE_SIDE_FRAME;

    #[test]
    fn stribeck_ends_and_one_over_e() {
        let p = WEDGE_SIDE_FRAME;
        assert_eq!(stribeck(&p, 0.0).0, p.mu0);
        assert!((stribeck(&p, 1.0).0 - p.mu_inf).abs() < 1e-12);
        // At v = v_str the excess over mu_inf has fallen to 1/e (delta = 1).
        let excess = stribeck(&p, p.v_str).0 - p.mu_inf;
        assert!((excess - (p.mu0 - p.mu_inf) / std::f64::consts::E).abs() < 1e-15);
    }

    #[test]
    fn stribeck_derivative_matches_finite_difference() {
        for exponent in [1.0, 1.5, 2.0] {
            let p = ContactParams {
                stribeck_exponent: exponent,
                ..WEDGE_SIDE_FRAME
            };
            // At v = 0 a fractional exponent has an unbounded second derivative,
            // so the forward difference converges too slowly to compare there.
            let speeds: &[f64] = if exponent == 1.5 {
                &[2e-4, 1e-3, 4e-3]
            } else {
                &[0.0, 2e-4, 1e-3, 4e-3]
            };
            for &speed in speeds {
                let h = 1e-9;
                let lo = stribeck(&p, speed).0;
                let hi = stribeck(&p, speed + h).0;
                let d = stribeck(&p, speed).1;
                assert!(
                    ((hi - lo) / h - d).abs() < 1e-4 * (1.0 + d.abs()),
                    "{exponent} {speed}"
                );
            }
        }
    }

    #[test]
    fn blend_is_c1() {
        // A step h inside either end: the value moves by O(h^2), the slope by O(h),
        // against a peak slope of 1.5 / (1 - STICK_LIMIT).
        let h = 1e-6;
        let peak = slip_blend(0.5 * (1.0 + STICK_LIMIT)).1;
        assert!((peak - 1.5 / (1.0 - STICK_LIMIT)).abs() < 1e-9 * peak);
        let (a0, d0) = slip_blend(STICK_LIMIT + h);
        let (a1, d1) = slip_blend(1.0 - h);
        let quadratic = 3.0 * (h / (1.0 - STICK_LIMIT)).powi(2); // 3 (h/W)^2
        assert!(a0 < quadratic && d0 < 1e-3 * peak, "{a0} {d0}");
        assert!(1.0 - a1 < quadratic && d1 < 1e-3 * peak, "{a1} {d1}");
        assert_eq!(slip_blend(STICK_LIMIT), (0.0, 0.0));
        assert_eq!(slip_blend(1.0), (1.0, 0.0));
    }

    #[test]
    fn stuck_bristle_follows_the_velocity_and_never_slips() {
        let p = WEDGE_SIDE_FRAME;
        let z = [0.5 * p.z_stick, 0.3 * p.z_stick];
        let r = bristle_rate(&p, [1e-3, -2e-3], z);
        assert_eq!(r.z_rate, [1e-3, -2e-3]);
    }

    #[test]
    fn saturated_bristle_keeps_its_length_while_sliding() {
        let p = WEDGE_SIDE_FRAME;
        let v = [0.2, 0.0];
        let z_max = stribeck(&p, 0.2).0 / p.mu0 * p.z_stick;
        let r = bristle_rate(&p, v, [z_max, 0.0]);
        assert!(r.z_rate[0].abs() < 1e-15 && r.z_rate[1] == 0.0);
        // Beyond z_max it shrinks back.
        let r = bristle_rate(&p, v, [1.1 * z_max, 0.0]);
        assert!(r.z_rate[0] < 0.0);
    }

    /// The largest residual of `z = psi + c dz/dt` over trial states that
    /// stick, enter the slip band, slide and re-stick.
    #[test]
    fn implicit_deformation_solves_the_step_equation() {
        let p = WEDGE_SIDE_FRAME;
        let c = 6e-5;
        let mut worst: f64 = 0.0;
        for &speed in &[0.0, 1e-5, 1e-3, 1e-2, 0.1, 1.0] {
            for k in 0..24 {
                let angle = k as f64 * 0.27;
                let v = [speed * angle.cos(), speed * angle.sin()];
                for &u in &[0.0, 0.5, 0.97, 0.985, 0.995, 1.0, 1.2, 3.0] {
                    let psi = [
                        u * p.z_stick * (angle + 1.0).cos(),
                        u * p.z_stick * (angle + 1.0).sin(),
                    ];
                    let z = implicit_deformation(&p, v, psi, c, 1e-16);
                    let r = bristle_rate(&p, v, z).z_rate;
                    let res = ((z[0] - psi[0] - c * r[0]).powi(2)
                        + (z[1] - psi[1] - c * r[1]).powi(2))
                    .sqrt();
                    worst = worst.max(res / p.z_stick);
                }
            }
        }
        assert!(worst < 1e-9, "worst relative residual {worst:e}");
    }

    #[test]
    fn implicit_deformation_of_a_stuck_point_is_the_elastic_trial() {
        let p = WEDGE_SIDE_FRAME;
        let (v, psi, c) = ([1e-3, -2e-3], [2e-6, 1e-6], 1e-4);
        let z = implicit_deformation(&p, v, psi, c, 0.0);
        assert_eq!(z, [psi[0] + c * v[0], psi[1] + c * v[1]]);
    }

    /// Sliding at an angle to the deformation, beyond the slip band: the
    /// closed form solves the step equation to rounding, and
    /// `implicit_deformation` returns it.
    #[test]
    fn saturated_step_solves_the_step_equation_in_two_dimensions() {
        let p = WEDGE_SIDE_FRAME;
        let c = 1e-4;
        let mut taken = 0;
        for &speed in &[0.01, 0.1, 1.0] {
            for k in 0..12 {
                let angle = k as f64 * 0.5;
                let v = [speed * angle.cos(), speed * angle.sin()];
                let psi = [
                    p.z_stick * (angle + 0.7).cos(),
                    p.z_stick * (angle + 0.7).sin(),
                ];
                let trial = [psi[0] + c * v[0], psi[1] + c * v[1]];
                let Some(z) = saturated_step(&slip_limit(&p, v), v, trial, c) else {
                    continue;
                };
                taken += 1;
                let r = bristle_rate(&p, v, z).z_rate;
                let res = ((z[0] - psi[0] - c * r[0]).powi(2) + (z[1] - psi[1] - c * r[1]).powi(2))
                    .sqrt();
                assert!(
                    res < 1e-12 * p.z_stick,
                    "speed {speed}, angle {angle}: {res}"
                );
                assert_eq!(implicit_deformation(&p, v, psi, c, 1e-16), z);
            }
        }
        // at 0.1 and 1 m/s every case slides beyond the band; at 10 mm/s
        // (c v = z_stick / 10) some roots lie in it, left to Newton
        assert!(taken >= 24, "{taken}");
    }

    /// Sliding in one direction: the step equation has the closed form of
    /// the saturated law, `|z| = z_max` reached from beyond.
    #[test]
    fn implicit_deformation_while_sliding_matches_the_saturated_law() {
        let p = WEDGE_SIDE_FRAME;
        let (speed, c) = (0.05, 1e-4);
        let z_max = stribeck(&p, speed).0 / p.mu0 * p.z_stick;
        // From z = z_max the trial psi + c v lies beyond the band; with alpha = 1
        // the equation is linear: z = (psi + c v) / (1 + c v / z_max).
        let psi = [z_max, 0.0];
        let z = implicit_deformation(&p, [speed, 0.0], psi, c, 1e-18);
        let exact = (psi[0] + c * speed) / (1.0 + c * speed / z_max);
        assert!(
            (z[0] - exact).abs() < 1e-12 * z_max && z[1] == 0.0,
            "{} {}",
            z[0],
            exact
        );
    }
}
