//! The law stage of a model's right-hand side: every runtime force law of a
//! compiled model evaluated from its inputs `u`, into outputs `w` and, for
//! the Jacobian, partials `d = dw/du` (the layout of `model_core::laws`). Generated
//! code and the interpreter call the same function, so they cannot differ.

use crate::contact::friction::implicit_deformation;
pub use crate::contact::FrictionLinearisation;
use crate::contact::{point_plane_linearised, point_plane_outputs, ContactParams};
use crate::wheel_rail::conicity::rigid_contact;
use crate::wheel_rail::element::TrackInput;
use crate::wheel_rail::{RailOffset, WheelRailElement, WheelsetState};
pub use model_core::laws::{LawCall, LawKind};
use std::cell::Cell;
use std::sync::OnceLock;

/// Contact parameters from a law's parameter inputs, in the order of
/// `model_core::laws::CONTACT_LAW_PARAMS`.
pub fn contact_params(p: &[f64]) -> ContactParams {
    ContactParams {
        kc: p[0],
        cc: p[1],
        mu0: p[2],
        mu_inf: p[3],
        stribeck_exponent: p[4],
        v_str: p[5],
        z_stick: p[6],
        tau_t: p[7],
    }
}

thread_local! {
    static FRICTION_LINEARISATION: Cell<FrictionLinearisation> =
        const { Cell::new(FrictionLinearisation::Law) };
}

/// Runs `f` with the contact points' partials as `friction` says, on this
/// thread: the Jacobians that `f` evaluates are the linearisation with the
/// friction stuck or held (`crate::linear`); right-hand sides and outputs
/// are the law's. A scoped setting, so generated code needs no second
/// Jacobian for it.
pub fn with_friction_linearisation<R>(friction: FrictionLinearisation, f: impl FnOnce() -> R) -> R {
    let before = FRICTION_LINEARISATION.replace(friction);
    let r = f();
    FRICTION_LINEARISATION.set(before);
    r
}

/// Evaluate every law. `d`, when given, receives the partials of each law's
/// outputs with respect to its kinematic inputs (row-major per law).
pub fn evaluate(laws: &[LawCall], u: &[f64], w: &mut [f64], mut d: Option<&mut [f64]>) {
    let friction = if d.is_some() {
        FRICTION_LINEARISATION.get()
    } else {
        FrictionLinearisation::Law
    };
    for law in laws {
        let inputs = &u[law.u_offset..law.u_offset + law.n_kinematic + law.n_params];
        let (kin, params) = inputs.split_at(law.n_kinematic);
        let out = &mut w[law.w_offset..law.w_offset + law.n_outputs];
        match &law.kind {
            LawKind::PointPlane => {
                let p = contact_params(params);
                let (v_t, z) = ([kin[2], kin[3]], [kin[4], kin[5]]);
                match d.as_deref_mut() {
                    None => out.copy_from_slice(&point_plane_outputs(&p, kin[0], kin[1], v_t, z)),
                    Some(d) => {
                        let c = point_plane_linearised(&p, kin[0], kin[1], v_t, z, friction);
                        out.copy_from_slice(&[
                            c.normal_force,
                            c.tangential_force[0],
                            c.tangential_force[1],
                            c.z_rate[0],
                            c.z_rate[1],
                        ]);
                        let dst = &mut d[law.d_offset..law.d_offset + 30];
                        for (i, row) in c.jacobian.iter().enumerate() {
                            dst[i * 6..i * 6 + 6].copy_from_slice(row);
                        }
                    }
                }
            }
            LawKind::WheelRail => {
                let d = d
                    .as_deref_mut()
                    .map(|d| &mut d[law.d_offset..law.d_offset + 72]);
                if wheel_rail(kin, params, out, d).is_err() {
                    // Out of the profiles' range or too slow: a NaN makes the
                    // solver stop and name the wheelset's states.
                    out.fill(f64::NAN);
                }
            }
        }
    }
}

/// Settle every contact point's friction deformation in `x` for the
/// implicit step `x = psi + c f(t, x)`: each point's pair solved with the
/// sliding velocity of the law inputs `u` (evaluated at `x`) held
/// ([`crate::contact::friction::implicit_deformation`]).
pub fn settle_friction(laws: &[LawCall], u: &[f64], c: f64, psi: &[f64], x: &mut [f64]) {
    for law in laws {
        let (LawKind::PointPlane, Some([a, b])) = (&law.kind, law.deformation_states) else {
            continue;
        };
        let inputs = &u[law.u_offset..law.u_offset + law.n_kinematic + law.n_params];
        let p = contact_params(&inputs[law.n_kinematic..]);
        // Far below any tolerance on a deformation (z_stick is micrometres):
        // Newton converges quadratically, so this costs an iteration at most.
        let tol = SETTLE_TOLERANCE * p.z_stick;
        let z = implicit_deformation(&p, [inputs[2], inputs[3]], [psi[a], psi[b]], c, tol);
        x[a] = z[0];
        x[b] = z[1];
    }
}

/// Residual of a settled deformation, relative to the stick deformation.
const SETTLE_TOLERANCE: f64 = 1e-7;

/// S1002 / UIC 60 at 1/40, standard gauge (reference-wagon.md section 5), built once,
/// with the height of the centred wheelset's axle (relative to r0) at which
/// the wheels just touch the rails.
fn standard_wheel_rail() -> Option<&'static (WheelRailElement, f64)> {
    static ELEMENT: OnceLock<Option<(WheelRailElement, f64)>> = OnceLock::new();
    ELEMENT
        .get_or_init(|| {
            let element = WheelRailElement::standard().ok()?;
            let touch = rigid_contact(element.geometry(), 0.0).ok()?.vertical;
            Some((element, touch))
        })
        .as_ref()
}

/// Lateral offset of both rails at distance `s` (the half-sine irregularity).
pub fn lateral_irregularity(s: f64, amplitude: f64, wavelength: f64, start: f64) -> f64 {
    let x = s - start;
    if x >= 0.0 && x <= 0.5 * wavelength {
        amplitude * (2.0 * std::f64::consts::PI * x / wavelength).sin()
    } else {
        0.0
    }
}

/// The wheel/rail element on the compiler's generic inputs: the axle frame
/// (`unspun` marker) relative to a track marker at height r0 above the rail
/// top, so that z = 0 is the centred wheelset just touching the rails,
/// `[x, y, z, roll, pitch, yaw, vx, vy, vz, wx, wy, wz]` with the angular
/// velocity of the (spinning) wheelset in track axes. The element takes
/// Cardan rates with the spin as a perturbation of V / r0:
/// w = yaw' e_z + roll' Rz e_x + spin Rz Rx e_y, solved here for the rates.
fn wheel_rail(
    kin: &[f64],
    params: &[f64],
    out: &mut [f64],
    d: Option<&mut [f64]>,
) -> Result<(), ()> {
    let (element, touch) = standard_wheel_rail().ok_or(())?;
    let [speed, amplitude, wavelength, start, position, t] = params[..6] else {
        return Err(());
    };
    let r0 = element.geometry().layout().wheel_radius;
    let (roll, yaw) = (kin[3], kin[5]);
    let (sr, cr) = roll.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let [wx, wy, wz] = [kin[9], kin[10], kin[11]];
    let spin = (-wx * sy + wy * cy) / cr;
    let roll_rate = wx * cy + wy * sy;
    let yaw_rate = wz - spin * sr;
    let state = WheelsetState {
        position: [kin[0], kin[1], kin[2] + touch, roll, 0.0, yaw],
        velocity: [
            kin[6],
            kin[7],
            kin[8],
            roll_rate,
            spin - speed / r0,
            yaw_rate,
        ],
    };
    let s = speed * t + position + kin[0];
    let lateral = lateral_irregularity(s, amplitude, wavelength, start);
    let offset = RailOffset {
        lateral,
        vertical: 0.0,
    };
    let input = TrackInput {
        speed,
        left: offset,
        right: offset,
    };
    let mut patches = Default::default();
    match d {
        None => {
            let w = element
                .evaluate(&state, &input, &mut patches)
                .map_err(|_| ())?;
            out.copy_from_slice(&w.as_array());
        }
        Some(d) => {
            let (w, jac) = element
                .evaluate_with_jacobian(&state, &input, &mut patches)
                .map_err(|_| ())?;
            out.copy_from_slice(&w.as_array());
            // d(state)/d(inputs): identity on positions and linear velocities;
            // the Cardan rates depend on the angular velocity and on roll, yaw.
            let d_spin_dw = [-sy / cr, cy / cr, 0.0];
            let d_spin_droll = spin * sr / cr;
            let d_spin_dyaw = (-wx * cy - wy * sy) / cr;
            let d_roll_rate_dw = [cy, sy, 0.0];
            let d_roll_rate_dyaw = -wx * sy + wy * cy;
            let d_yaw_rate_dw = [-sr * d_spin_dw[0], -sr * d_spin_dw[1], 1.0];
            let d_yaw_rate_droll = -d_spin_droll * sr - spin * cr;
            let d_yaw_rate_dyaw = -d_spin_dyaw * sr;
            for r in 0..6 {
                let row = &jac[r];
                let dst = &mut d[r * 12..r * 12 + 12];
                dst[..9].copy_from_slice(&[
                    row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8],
                ]);
                // Columns of the rates: 9 roll rate, 10 pitch-rate perturbation, 11 yaw rate.
                let (jr, jp, jy) = (row[9], row[10], row[11]);
                dst[3] += jp * d_spin_droll + jy * d_yaw_rate_droll;
                dst[5] += jr * d_roll_rate_dyaw + jp * d_spin_dyaw + jy * d_yaw_rate_dyaw;
                for k in 0..3 {
                    dst[9 + k] = jr * d_roll_rate_dw[k] + jp * d_spin_dw[k] + jy * d_yaw_rate_dw[k];
                }
            }
        }
    }
    Ok(())
}
