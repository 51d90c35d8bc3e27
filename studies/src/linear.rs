//! Linear analysis of a wagon (`runtime::linear`): its modes about the
//! settled state at one speed (`wagon modes`), and the root locus over a
//! list of speeds with the linear critical speed (`wagon stability`).
//!
//! The state linearised about is the wagon settled on straight, smooth
//! track ([`LINEARISATION_SETTLING`]): the static equilibrium, which on
//! straight track is also the steady state of the running wagon at every
//! speed (the wheelsets centred, no creep). It is settled once, and its
//! residual (the largest acceleration it leaves) is reported at each speed.

use crate::hunting::IRREGULARITY_WAVELENGTH;
use crate::vehicle::HuntingVehicle;
use models::wagon::StateKind;
use rayon::prelude::*;
use runtime::laws::FrictionLinearisation;
use runtime::linear::{
    jacobian_matrix, kinetic_weights, modes, spectrum, Locus, Mode, Modes, StateInertia,
};
use runtime::solver::SolveError;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Settling time before a linearisation [s]: the nests' settling damping
/// (about critical) leaves the bounce at e^-20 of its start after 1 s.
pub const LINEARISATION_SETTLING: f64 = 3.0;

/// What each friction linearisation means, for summaries.
pub fn friction_description(friction: FrictionLinearisation) -> &'static str {
    match friction {
        FrictionLinearisation::Stuck => {
            "stuck: every friction point on its elastic stick law (dz/dt = v_t, \
             F_t = -kt (z + tau_t v_t)), the linearisation for small motions"
        }
        FrictionLinearisation::Held => {
            "held: every friction point's force held at its static value (a point \
             sliding fast against the perturbation at a constant coefficient: no \
             stiffness, no damping), the springs and normal contacts alone"
        }
        FrictionLinearisation::Law => "the friction law as it is at the state",
    }
}

/// Why a linear analysis failed.
#[derive(Debug)]
pub enum LinearStudyError {
    Settling(SolveError),
    Analysis(String),
}

impl std::fmt::Display for LinearStudyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Settling(e) => write!(f, "settling the wagon before linearising: {e}"),
            Self::Analysis(e) => write!(f, "linear analysis: {e}"),
        }
    }
}

impl std::error::Error for LinearStudyError {}

/// The wagon at `speed` on straight, smooth track.
fn on_smooth_track(vehicle: &mut dyn HuntingVehicle, speed: f64) {
    vehicle.set_speed(speed);
    vehicle.set_irregularity(0.0, IRREGULARITY_WAVELENGTH, 0.0);
}

/// The state to linearise about: the wagon settled at `speed`.
pub fn settled_state(
    vehicle: &mut dyn HuntingVehicle,
    speed: f64,
) -> Result<Vec<f64>, LinearStudyError> {
    on_smooth_track(vehicle, speed);
    let (y, _) = vehicle
        .settle(LINEARISATION_SETTLING)
        .map_err(LinearStudyError::Settling)?;
    Ok(y)
}

/// The largest acceleration of a body coordinate at the state [m/s^2 or
/// rad/s^2], and that velocity state's name: how far the state is from an
/// equilibrium.
pub fn equilibrium_residual(vehicle: &mut dyn HuntingVehicle, y: &[f64]) -> (f64, String) {
    let mut dy = vec![0.0; y.len()];
    vehicle.rhs(0.0, y, &mut dy);
    let (i, r) = (0..y.len())
        .filter(|&i| StateKind::of(&vehicle.state_name(i)) == StateKind::Velocity)
        .map(|i| (i, dy[i].abs()))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    (r, vehicle.state_name(i))
}

/// Renames a mode whose top share is a bogie's body (`front.bolster`,
/// `front.side_frame_left`) when its twins (the other bogie's, the other
/// side's or end's) each carry at least half as much of the same
/// coordinate: the mode is theirs together (`bolster bounce`,
/// `front.side_frames yaw`, `wheelsets lateral`).
fn name_by_twins(mode: &mut Mode) {
    let Some(top) = mode.energy.first() else {
        return;
    };
    let Some((bogie, part)) = top.body.split_once('.') else {
        return;
    };
    if part.contains('.') {
        return;
    }
    let family = |part: &str| {
        ["_left", "_right", "_front", "_rear"]
            .iter()
            .fold(part.to_string(), |p, s| p.replace(s, ""))
    };
    let base = family(part);
    let twins: Vec<(&str, &str)> = mode
        .energy
        .iter()
        .filter(|e| e.coordinate == top.coordinate && e.share >= 0.5 * top.share)
        .filter_map(|e| e.body.split_once('.'))
        .filter(|(_, p)| !p.contains('.') && family(p) == base)
        .collect();
    let both_bogies = twins.iter().any(|(b, _)| *b != bogie);
    let both_members = twins.iter().any(|(_, p)| *p != part);
    if !(both_bogies || both_members) {
        return;
    }
    let body = match (both_bogies, both_members) {
        (true, true) => format!("{base}s"),
        (true, false) => part.to_string(),
        _ => format!("{bogie}.{base}s"),
    };
    mode.name = mode.name.replacen(&top.body, &body, 1);
}

/// The modes of the wagon at its current speed about `y`.
pub fn modes_about(
    vehicle: &mut dyn HuntingVehicle,
    y: &[f64],
    friction: FrictionLinearisation,
    weights: &[Option<StateInertia>],
) -> Result<Modes, LinearStudyError> {
    let a =
        jacobian_matrix(vehicle, 0.0, y, friction).map_err(|e| LinearStudyError::Analysis(e.0))?;
    let s = spectrum(a.as_ref()).map_err(|e| LinearStudyError::Analysis(e.0))?;
    let mut found = modes(&s, weights);
    found.mechanical.iter_mut().for_each(name_by_twins);
    Ok(found)
}

/// What the locus does not keep of one speed's modes.
pub struct SpeedModes {
    pub speed: f64,
    /// Eigenvalues counted apart as static ([`Modes::static_count`]).
    pub static_count: usize,
    /// The aperiodic modes with a positive real part (divergences, kept
    /// out of the locus: hunting is an oscillation).
    pub divergent: Vec<Mode>,
    /// [`equilibrium_residual`] at this speed.
    pub residual: (f64, String),
}

/// A root locus over speeds.
pub struct StabilityScan {
    /// The speeds asked for that a stop (`go_on`) left out; the speeds
    /// scanned are the locus's `parameter`.
    pub not_run: Vec<f64>,
    /// The oscillatory modes (damped frequency above zero).
    pub locus: Locus,
    pub at_speed: Vec<SpeedModes>,
    pub weights: Vec<Option<StateInertia>>,
    pub state_names: Vec<String>,
}

/// The wagon's modes at each of `speeds` (ascending), linearised about the
/// state settled at the first speed, in parallel over speeds; each worker
/// builds its own simulator with `build`. `progress(done)` after each speed;
/// a speed is not started once `go_on()` is false (Ctrl-C), and the scan
/// holds the speeds finished by then.
/// The locus follows the oscillatory modes (its first crossing is the
/// linear critical speed, a Hopf bifurcation); divergences are listed per
/// speed apart.
pub fn stability_scan(
    build: &(dyn Fn() -> Result<Box<dyn HuntingVehicle>, String> + Sync),
    speeds: &[f64],
    friction: FrictionLinearisation,
    progress: &(dyn Fn(usize) + Sync),
    go_on: &(dyn Fn() -> bool + Sync),
) -> Result<StabilityScan, LinearStudyError> {
    let mut first = build().map_err(LinearStudyError::Analysis)?;
    let y = settled_state(first.as_mut(), speeds[0])?;
    let weights = kinetic_weights(first.as_ref());
    let state_names = (0..first.n_states()).map(|i| first.state_name(i)).collect();
    let done = AtomicUsize::new(0);
    let scanned: Vec<Option<(Vec<Mode>, SpeedModes)>> = speeds
        .par_iter()
        .map(|&speed| {
            if !go_on() {
                return Ok(None);
            }
            let mut vehicle = build().map_err(LinearStudyError::Analysis)?;
            on_smooth_track(vehicle.as_mut(), speed);
            let residual = equilibrium_residual(vehicle.as_mut(), &y);
            let modes = modes_about(vehicle.as_mut(), &y, friction, &weights)?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            let (oscillating, aperiodic): (Vec<Mode>, Vec<Mode>) = modes
                .mechanical
                .into_iter()
                .partition(|m| m.frequency_hz > 0.0);
            let divergent = aperiodic
                .into_iter()
                .filter(|m| m.eigenvalue.re > 0.0)
                .collect();
            let rest = SpeedModes {
                speed,
                static_count: modes.static_count,
                divergent,
                residual,
            };
            Ok(Some((oscillating, rest)))
        })
        .collect::<Result<_, LinearStudyError>>()?;
    let not_run = speeds
        .iter()
        .zip(&scanned)
        .filter(|(_, s)| s.is_none())
        .map(|(&v, _)| v)
        .collect();
    let (oscillating, at_speed): (Vec<Vec<Mode>>, Vec<SpeedModes>) =
        scanned.into_iter().flatten().unzip();
    let speeds = at_speed.iter().map(|s| s.speed).collect();
    let locus = Locus::new(speeds, oscillating, &weights);
    Ok(StabilityScan {
        not_run,
        locus,
        at_speed,
        weights,
        state_names,
    })
}
