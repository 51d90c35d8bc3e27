//! Unilateral point-plane contact with stick-slip friction (reference-wagon.md section 3).
//!
//! # The call
//! [`point_plane_contact`] evaluates one contact point: a point of body A
//! against a plane of body B. Inputs, all plain `f64`:
//! - `delta`: penetration of the point into the plane (> 0 in contact);
//! - `delta_rate`: its time derivative;
//! - `v_t`: velocity of the point relative to the plane, in the plane's
//!   2-D tangent basis;
//! - `z`: the contact's friction deformation, an ODE state of the model
//!   (two per contact point), in the same basis.
//!
//! Outputs ([`ContactOutput`]): the normal force `F_N >= 0` on A along the
//! plane normal (out of the plane), the tangential force `F_t` on A (B gets
//! the opposite), `dz/dt` for the state equation, and the 5 x 6 array of
//! partial derivatives of these five outputs with respect to the six inputs
//! (index constants [`FN`], [`FT_X`], ... and [`DELTA`], [`DELTA_RATE`], ...)
//! for the chain rule of the model's Jacobian. No allocation, no branching on
//! anything but the inputs; parameters are checked once by
//! [`ContactParams::validate`].
//!
//! # Normal law
//! `F_N = max(0, Kc Delta + Cc dDelta/dt)` for `Delta > 0`, else 0 ([`normal`]).
//!
//! # Friction: an elasto-plastic bristle (why this one)
//! The stick phase is a spring-damper of deformation `z` in series with a
//! slider (slip velocity `w`): `dz/dt = v_t - w` and
//!
//! `F_t = -kt (z + tau_t dz/dt)`, with `kt = mu0 F_N / z_stick`.
//!
//! The slip follows the elasto-plastic model of Dupont, Hayward, Armstrong
//! and Altpeter, "Single state elastoplastic friction models", IEEE Trans.
//! Automatic Control 47(5), 2002, carried to two dimensions
//! ([`friction::bristle_rate`]): with `z_max = (mu_s(|v|)/mu0) z_stick` and
//! utilisation `s = |z| / z_max`, `w = alpha(s) s (v . n)+ n`, `n = z/|z|`,
//! where `alpha` is 0 up to `s = 0.98` ([`friction::STICK_LIMIT`]), rises as a
//! cubic smoothstep and is 1 from `s = 1`. So:
//! - a stuck contact does not creep: below the stick limit `w = 0` exactly,
//!   and `z` changes only with the relative motion, so a sub-threshold load
//!   settles (the LuGre and Dahl models, Canudas de Wit et al., IEEE TAC
//!   40(3), 1995, slip at any load and drift under vibration);
//! - sliding starts when the stuck force reaches mu0 F_N (`mu_s(0) = mu0`)
//!   and runs at `|F_t| = mu_s(|v|) F_N` (`dz/dt = 0` at `|z| = z_max`), with
//!   the Stribeck law of [`friction::stribeck`]. Under a rising load the
//!   presliding creep in the band `0.98 < s < 1` meets the Stribeck fall and
//!   the contact breaks away a little early: at 0.996 mu0 F_N for a wedge
//!   contact loaded at 100 N/s (test `breakaway_at_mu0_then_sliding_at_mu_inf`);
//! - a limitation of a bristle with one (2-D) state: the Stribeck fall is a
//!   function of the whole relative speed, and while stuck that is the stick
//!   element's loading rate `|dF_t/dt| / kt`. A stuck contact loaded at that
//!   rate holds only up to `mu_s(rate) F_N`, so mu0 shows as breakaway only
//!   where the loading rate is well below v_str (test
//!   `stick_slip_on_a_belt_matches_the_analytic_cycle`); a wedge contact on a
//!   plane reversing at 5 mm, 5.47 Hz peaks at 0.288 F_N after a reversal,
//!   not at mu0 = 0.30 (test `harmonically_driven_plane_dissipates_4_mu_fn_a`).
//!   Telling static from kinetic
//!   friction at any loading rate needs a memory of slip (a third state, e.g.
//!   a filtered slip speed), which this law does not have;
//! - re-sticking needs no switch: when `v . z` turns negative the slip stops
//!   and the bristle unloads elastically (the finite stick slope);
//! - everything is continuous in the inputs, `alpha` is C1, and the only
//!   kinks are at `v . z = 0` and `|v| = 0`, where `w` itself is zero; the
//!   deformation is an ODE state, so the implicit solver's Newton iteration
//!   updates it with the positions and no discrete stick/slip flag exists
//!   to be reset between iterations. This is the smooth counterpart of the
//!   reset integrator of Haessig and Friedland, "On the modeling and
//!   simulation of friction", ASME J. Dyn. Sys. Meas. Control 113(3), 1991,
//!   whose hard reset would collapse a multistep solver's step.
//!
//! The stick stiffness is proportional to the normal force (a fixed
//! presliding displacement `z_stick`, as in Dahl's model): the stuck force
//! can then never exceed mu0 F_N, also while the normal force falls or the
//! point lifts off, with no rate of F_N needed. Out of contact `F_t = 0`
//! while `z` keeps following the sliding velocity (bounded by `z_max`), so a
//! point that lands while sliding slides at once.

pub mod friction;
pub mod normal;
pub mod presets;

use std::fmt;

/// Parameters of one contact point (Table 2.3 columns plus the stick element).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// Normal stiffness Kc, N/m.
    pub kc: f64,
    /// Normal damping Cc, N s/m.
    pub cc: f64,
    /// Breakaway (static) coefficient mu0.
    pub mu0: f64,
    /// Coefficient at high sliding speed, mu_inf.
    pub mu_inf: f64,
    /// Stribeck exponent (Table 2.3's delta), >= 1.
    pub stribeck_exponent: f64,
    /// Stribeck velocity, m/s; 0 means a drop from mu0 to mu_inf over
    /// [`friction::ABRUPT_STRIBECK_VELOCITY`].
    pub v_str: f64,
    /// Stick deformation at which a stuck contact carries mu0 F_N, m.
    pub z_stick: f64,
    /// Time constant of the stick damper, s (damping = kt tau_t).
    pub tau_t: f64,
}

/// A contact parameter or derivation input that cannot be used, with what to change.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactParamError(pub String);

impl fmt::Display for ContactParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ContactParamError {}

impl ContactParams {
    /// Check that the law can be evaluated without division by zero or NaN.
    pub fn validate(&self) -> Result<(), ContactParamError> {
        let checks: [(&str, f64, bool, &str); 8] = [
            ("kc", self.kc, self.kc > 0.0, "a positive stiffness in N/m"),
            ("cc", self.cc, self.cc >= 0.0, "a damping >= 0 in N s/m"),
            (
                "mu0",
                self.mu0,
                self.mu0 > 0.0,
                "a breakaway coefficient > 0",
            ),
            (
                "mu_inf",
                self.mu_inf,
                self.mu_inf > 0.0,
                "a sliding coefficient > 0",
            ),
            (
                "stribeck_exponent",
                self.stribeck_exponent,
                self.stribeck_exponent >= 1.0,
                ">= 1 (below 1 the Stribeck slope is infinite at v = 0)",
            ),
            (
                "v_str",
                self.v_str,
                self.v_str >= 0.0,
                "a Stribeck velocity >= 0 in m/s (0: abrupt drop)",
            ),
            (
                "z_stick",
                self.z_stick,
                self.z_stick > 0.0,
                "a stick deformation > 0 in m",
            ),
            (
                "tau_t",
                self.tau_t,
                self.tau_t >= 0.0,
                "a stick damper time constant >= 0 in s",
            ),
        ];
        for (name, value, ok, want) in checks {
            if !(value.is_finite() && ok) {
                return Err(ContactParamError(format!(
                    "contact parameter {name} = {value}: must be {want}"
                )));
            }
        }
        Ok(())
    }
}

/// Input indices (columns of [`ContactOutput::jacobian`]).
pub const DELTA: usize = 0;
pub const DELTA_RATE: usize = 1;
pub const V_X: usize = 2;
pub const V_Y: usize = 3;
pub const Z_X: usize = 4;
pub const Z_Y: usize = 5;
/// Output indices (rows of [`ContactOutput::jacobian`]).
pub const FN: usize = 0;
pub const FT_X: usize = 1;
pub const FT_Y: usize = 2;
pub const Z_RATE_X: usize = 3;
pub const Z_RATE_Y: usize = 4;

/// Forces, deformation rate and their partial derivatives at one contact point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactOutput {
    /// Normal force on the point, >= 0.
    pub normal_force: f64,
    /// Tangential force on the point, in the plane's tangent basis.
    pub tangential_force: [f64; 2],
    /// `dz/dt`, the right-hand side of the deformation states.
    pub z_rate: [f64; 2],
    /// `jacobian[output][input]`: d(F_N, F_t, dz/dt) / d(delta, delta_rate, v_t, z).
    pub jacobian: [[f64; 6]; 5],
}

/// How a linearisation treats the friction of the contact points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FrictionLinearisation {
    /// The law as it is at the state (a point in the slip band slips).
    #[default]
    Law,
    /// Every point stuck, whatever its utilisation: `dz/dt = v_t`, the
    /// elastic stick law `F_t = -kt (z + tau_t v_t)`.
    Stuck,
    /// Every point's tangential force held at its value, and its
    /// deformation with it: the limit of a point sliding fast against the
    /// perturbation with a constant coefficient (no stiffness, no damping).
    Held,
}

/// [`point_plane_contact`] with the friction linearised as `friction` says
/// (the outputs are the law's; only the partials change).
pub fn point_plane_linearised(
    p: &ContactParams,
    delta: f64,
    delta_rate: f64,
    v_t: [f64; 2],
    z: [f64; 2],
    friction: FrictionLinearisation,
) -> ContactOutput {
    let mut c = contact(p, delta, delta_rate, v_t, z);
    match friction {
        FrictionLinearisation::Law => {}
        FrictionLinearisation::Stuck => {
            let kt_per_newton = p.mu0 / p.z_stick;
            let kt = kt_per_newton * c.normal_force;
            for i in 0..2 {
                let stretch = z[i] + p.tau_t * v_t[i];
                let row = FT_X + i;
                c.jacobian[row][DELTA] = -kt_per_newton * c.jacobian[FN][DELTA] * stretch;
                c.jacobian[row][DELTA_RATE] = -kt_per_newton * c.jacobian[FN][DELTA_RATE] * stretch;
                for j in 0..2 {
                    let unit = if i == j { 1.0 } else { 0.0 };
                    c.jacobian[row][V_X + j] = -kt * p.tau_t * unit;
                    c.jacobian[row][Z_X + j] = -kt * unit;
                    c.jacobian[Z_RATE_X + i][V_X + j] = unit;
                    c.jacobian[Z_RATE_X + i][Z_X + j] = 0.0;
                }
                c.jacobian[Z_RATE_X + i][DELTA] = 0.0;
                c.jacobian[Z_RATE_X + i][DELTA_RATE] = 0.0;
            }
        }
        FrictionLinearisation::Held => {
            for row in [FT_X, FT_Y, Z_RATE_X, Z_RATE_Y] {
                c.jacobian[row] = [0.0; 6];
            }
        }
    }
    c
}

/// One point-plane contact (see the module doc for inputs, outputs and law).
pub fn point_plane_contact(
    p: &ContactParams,
    delta: f64,
    delta_rate: f64,
    v_t: [f64; 2],
    z: [f64; 2],
) -> ContactOutput {
    contact(p, delta, delta_rate, v_t, z)
}

/// The outputs of [`point_plane_contact`] without its partials, in the
/// order of the output indices: `[F_N, F_t x, F_t y, dz/dt x, y]`.
pub fn point_plane_outputs(
    p: &ContactParams,
    delta: f64,
    delta_rate: f64,
    v_t: [f64; 2],
    z: [f64; 2],
) -> [f64; 5] {
    // inlined, the compiler drops the partials nobody reads
    let c = contact(p, delta, delta_rate, v_t, z);
    [
        c.normal_force,
        c.tangential_force[0],
        c.tangential_force[1],
        c.z_rate[0],
        c.z_rate[1],
    ]
}

#[inline(always)]
fn contact(
    p: &ContactParams,
    delta: f64,
    delta_rate: f64,
    v_t: [f64; 2],
    z: [f64; 2],
) -> ContactOutput {
    let normal = normal::normal_force(p.kc, p.cc, delta, delta_rate);
    let bristle = friction::bristle(p, v_t, z);
    let kt_per_newton = p.mu0 / p.z_stick;
    let kt = kt_per_newton * normal.force;

    let mut jacobian = [[0.0; 6]; 5];
    jacobian[FN][DELTA] = normal.d_delta;
    jacobian[FN][DELTA_RATE] = normal.d_delta_rate;
    let mut tangential_force = [0.0; 2];
    for i in 0..2 {
        let stretch = z[i] + p.tau_t * bristle.z_rate[i];
        tangential_force[i] = -kt * stretch;
        let row = FT_X + i;
        jacobian[row][DELTA] = -kt_per_newton * normal.d_delta * stretch;
        jacobian[row][DELTA_RATE] = -kt_per_newton * normal.d_delta_rate * stretch;
        for j in 0..2 {
            let unit = if i == j { 1.0 } else { 0.0 };
            jacobian[row][V_X + j] = -kt * p.tau_t * bristle.d_velocity[i][j];
            jacobian[row][Z_X + j] = -kt * (unit + p.tau_t * bristle.d_deformation[i][j]);
            jacobian[Z_RATE_X + i][V_X + j] = bristle.d_velocity[i][j];
            jacobian[Z_RATE_X + i][Z_X + j] = bristle.d_deformation[i][j];
        }
    }
    ContactOutput {
        normal_force: normal.force,
        tangential_force,
        z_rate: bristle.z_rate,
        jacobian,
    }
}
