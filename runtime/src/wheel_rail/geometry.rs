//! Contact geometry: where a wheel touches its rail, for any wheelset pose.
//!
//! Track layout: two rails inclined toward the track centre, placed by their
//! gauge points (on the gauge face, `gauge_depth` below the rail top) at
//! `y = +-gauge/2`, the rail tops at `z = 0`. Wheels: the flange backs at
//! `+-flange_back_spacing/2` from the wheelset centre, the tread datum
//! (radius `r0`) `flange_back_offset` outboard of the flange back.
//!
//! Method ("elastic" multi-point contact): the wheel profile, rolled with the
//! wheelset, is compared with the rail in the track's cross-section through
//! the axle. The vertical gap g(s) between wheel and rail surfaces is scanned
//! on a coarse grid of the wheel profile ([`SCAN_STEP`]); every local minimum is
//! refined by a safeguarded Newton iteration on g'(s) = 0 (exact to 1e-10 m
//! on the sampled profiles). Each minimum with g < 0 is a contact patch, so
//! tread and flange give two patches when both penetrate; a minimum's depth
//! is limited by its prominence (see `wheel_contacts`) so that patches
//! appear and merge without jumps in the normal force. The yaw angle
//! does not enter the search (its effect on the contact point, the lead of
//! the flange contact, is of order yaw * tan(angle) * r0 and neglected); it
//! enters the creepages. Penetration along the normal is -g cos(angle).
//!
//! Everything is computed for the left wheel on the left rail; the right
//! wheel uses the mirror image (y -> -y, roll -> -roll).

use std::fmt;

use super::profile::{
    ProfileError, ProfilePoint, RailProfile, SampledProfile, WheelProfile, SAMPLE_STEP,
};

/// Spacing of the coarse gap scan along the wheel profile [m].
pub const SCAN_STEP: f64 = 1.0e-3;
/// Patches per wheel kept at most (the deepest ones).
pub const MAX_PATCHES: usize = 3;
/// Coarse minima farther than this from touching are not refined [m].
const REFINE_GAP: f64 = 1.0e-3;
/// Largest number of coarse scan points (a wheel profile up to 0.5 m wide).
const MAX_SCAN_POINTS: usize = 512;
/// Local minima of the gap examined per wheel at most.
const MAX_CANDIDATES: usize = 8;

/// A contact-evaluation error (pose outside the profiles, bad input).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactError {
    kind: ContactErrorKind,
    message: String,
}

/// What kind of end a contact evaluation came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactErrorKind {
    /// The wheel touches the rail at the end of a profile: contact ends
    /// there (a table stops at it), not a fault of the inputs.
    LeftTheRail,
    /// Anything else: bad input, a pose the profiles cannot evaluate.
    Invalid,
}

impl ContactError {
    /// An error of kind [`ContactErrorKind::Invalid`].
    pub fn new(message: impl Into<String>) -> Self {
        ContactError {
            kind: ContactErrorKind::Invalid,
            message: message.into(),
        }
    }

    /// The wheel has run off the profiles; `message` says where.
    pub fn left_the_rail(message: impl Into<String>) -> Self {
        ContactError {
            kind: ContactErrorKind::LeftTheRail,
            message: message.into(),
        }
    }

    pub fn kind(&self) -> ContactErrorKind {
        self.kind
    }

    /// Whether contact ended at the end of a profile ([`ContactErrorKind::LeftTheRail`]).
    pub fn wheel_left_the_rail(&self) -> bool {
        self.kind == ContactErrorKind::LeftTheRail
    }
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ContactError {}

/// Track and wheelset dimensions (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackLayout {
    /// Track gauge, between the gauge points [m].
    pub gauge: f64,
    /// Depth of the gauge point below the rail top [m].
    pub gauge_depth: f64,
    /// Rail inclination toward the track centre, as tan(angle) (1/40).
    pub inclination: f64,
    /// Distance between the wheels' flange backs [m].
    pub flange_back_spacing: f64,
    /// Distance from the flange back to the profile's tread datum [m].
    pub flange_back_offset: f64,
    /// Nominal rolling radius at the tread datum [m].
    pub wheel_radius: f64,
}

impl Default for TrackLayout {
    /// reference-wagon.md sections 5 and 7: standard gauge 1435 mm measured 14 mm below the
    /// rail top, inclination 1/40, flange back spacing 1360 mm, S1002 datum
    /// 70 mm from the flange back, wheel radius 0.475 m.
    fn default() -> Self {
        Self {
            gauge: 1.435,
            gauge_depth: 0.014,
            inclination: 1.0 / 40.0,
            flange_back_spacing: 1.360,
            flange_back_offset: 0.070,
            wheel_radius: 0.475,
        }
    }
}

impl TrackLayout {
    fn check(&self) -> Result<(), ProfileError> {
        let positive = [
            ("gauge", self.gauge),
            ("gauge depth", self.gauge_depth),
            ("flange back spacing", self.flange_back_spacing),
            ("wheel radius", self.wheel_radius),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ProfileError(format!("{name} must be positive, got {v} m")));
            }
        }
        if !(self.flange_back_spacing < self.gauge) {
            return Err(ProfileError(format!(
                "flange back spacing {} m must be less than the gauge {} m",
                self.flange_back_spacing, self.gauge
            )));
        }
        if !(self.inclination.is_finite() && self.inclination.abs() <= 0.1) {
            return Err(ProfileError(format!(
                "rail inclination {} is outside -0.1..0.1 (give it as tan, e.g. 1/40)",
                self.inclination
            )));
        }
        if !(self.flange_back_offset.is_finite() && self.flange_back_offset >= 0.0) {
            return Err(ProfileError(format!(
                "flange back offset {} m must not be negative",
                self.flange_back_offset
            )));
        }
        Ok(())
    }
}

/// Wheelset position relative to the track used by the search [m, rad].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelsetPose {
    /// Lateral displacement of the wheelset centre (y, left positive).
    pub lateral: f64,
    /// Height of the axle centre minus the nominal radius (z).
    pub vertical: f64,
    /// Roll angle about x.
    pub roll: f64,
}

/// Offset of one rail from its nominal position (track irregularity) [m].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailOffset {
    pub lateral: f64,
    pub vertical: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// +1 for the left wheel, -1 for the right (mirror factor on y).
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// One contact point found by the search, in track-frame coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactPoint {
    /// Wheel profile coordinate of the contact (from the tread datum) [m].
    pub wheel_s: f64,
    /// Rail coordinate from the gauge point, positive toward the field side [m].
    pub rail_v: f64,
    /// Track-frame lateral position of the contact point [m].
    pub lateral: f64,
    /// Track-frame height of the contact point (on the wheel) [m].
    pub height: f64,
    /// Vertical gap (negative: penetration) [m].
    pub gap: f64,
    /// Contact angle, positive when the contact moves toward the flange [rad].
    pub angle: f64,
    /// Rolling radius at the contact point [m].
    pub rolling_radius: f64,
    /// Penetration along the normal: the depth (-gap, at most the
    /// prominence of the minimum) times cos(angle) [m].
    pub penetration: f64,
    /// Relative principal curvature in the rolling direction, 1/R_wheel [1/m].
    pub curvature_longitudinal: f64,
    /// Relative principal curvature across the rail (wheel + rail convexity) [1/m].
    pub curvature_lateral: f64,
}

/// The contact points of one wheel (fixed capacity: no allocation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelContacts {
    pub count: usize,
    pub points: [ContactPoint; MAX_PATCHES],
}

impl WheelContacts {
    pub fn as_slice(&self) -> &[ContactPoint] {
        &self.points[..self.count]
    }
}

/// Profiles placed on the track, ready for the contact search.
#[derive(Clone, Debug)]
pub struct ContactGeometry {
    layout: TrackLayout,
    wheel: SampledProfile,
    /// Inclined rail, height from the rail top against v = y - (gauge point).
    rail: SampledProfile,
    /// Coarse scan points of the wheel profile: (s, radius increase).
    scan: Vec<(f64, f64)>,
    wheel_name: String,
    rail_name: String,
}

/// The wheelset and rail of one side in the left-side frame, with the roll's
/// sine and cosine computed once per wheel.
struct Placement {
    lateral: f64,
    axle_height: f64,
    sin: f64,
    cos: f64,
    /// Lateral position of the rail's gauge point.
    rail_lateral: f64,
    rail_vertical: f64,
}

/// Local state of the gap function at one wheel profile coordinate.
struct GapPoint {
    gap: f64,
    d1: f64,
    d2: f64,
    lateral: f64,
    height: f64,
    wheel: ProfilePoint,
    rail: ProfilePoint,
    rail_v: f64,
}

impl ContactGeometry {
    pub fn new(
        wheel: &WheelProfile,
        rail: &RailProfile,
        layout: TrackLayout,
    ) -> Result<Self, ProfileError> {
        layout.check()?;
        let rail_sampled = incline_and_place(rail, &layout)?;
        let w = &wheel.sampled;
        let n = ((w.end() - w.start()) / SCAN_STEP).floor() as usize + 1;
        if n > MAX_SCAN_POINTS {
            return Err(ProfileError(format!(
                "wheel profile '{}' is {:.0} mm wide; at most {} mm are supported",
                wheel.name,
                (w.end() - w.start()) * 1e3,
                (MAX_SCAN_POINTS - 1) as f64 * SCAN_STEP * 1e3
            )));
        }
        let scan = (0..n)
            .map(|i| {
                let s = (w.start() + i as f64 * SCAN_STEP).min(w.end());
                (s, w.eval(s).map_or(0.0, |p| p.value))
            })
            .collect();
        Ok(Self {
            layout,
            wheel: wheel.sampled.clone(),
            rail: rail_sampled,
            scan,
            wheel_name: wheel.name.clone(),
            rail_name: rail.name.clone(),
        })
    }

    pub fn layout(&self) -> &TrackLayout {
        &self.layout
    }

    pub fn wheel_name(&self) -> &str {
        &self.wheel_name
    }

    pub fn rail_name(&self) -> &str {
        &self.rail_name
    }

    /// The wheel profile (s -> radius increase).
    pub fn wheel_profile(&self) -> &SampledProfile {
        &self.wheel
    }

    /// The inclined rail as placed on the left side: height (rail top = 0)
    /// against v = y - gauge/2 (gauge point at v = 0, field side v > 0).
    pub fn placed_rail(&self) -> &SampledProfile {
        &self.rail
    }

    /// Lateral position of the wheel profile datum (s = 0) from the wheelset centre [m].
    pub fn wheel_datum(&self) -> f64 {
        0.5 * self.layout.flange_back_spacing + self.layout.flange_back_offset
    }

    /// Gap and its derivatives at wheel coordinate `s` (left-side frame).
    #[inline]
    fn gap_at(&self, s: f64, at: &Placement) -> Option<GapPoint> {
        let wheel = self.wheel.eval(s)?;
        let (sin, cos) = (at.sin, at.cos);
        let eta = self.wheel_datum() + s;
        let zeta = -(self.layout.wheel_radius + wheel.value);
        let lateral = at.lateral + eta * cos - zeta * sin;
        let height = at.axle_height + eta * sin + zeta * cos;
        let rail_v = lateral - at.rail_lateral;
        let r = self.rail.eval(rail_v)?;
        let (y1, y2) = (cos + wheel.slope * sin, wheel.second * sin);
        let (z1, z2) = (sin - wheel.slope * cos, -wheel.second * cos);
        Some(GapPoint {
            gap: height - r.value - at.rail_vertical,
            d1: z1 - r.slope * y1,
            d2: z2 - r.second * y1 * y1 - r.slope * y2,
            lateral,
            height,
            wheel,
            rail: r,
            rail_v,
        })
    }

    /// Minimise the gap on `[lo, hi]` (a bracket of a coarse minimum).
    fn refine(&self, mut lo: f64, mut hi: f64, at: &Placement) -> Option<(f64, GapPoint)> {
        let mut s = 0.5 * (lo + hi);
        let mut p = self.gap_at(s, at)?;
        for _ in 0..40 {
            if p.d1 > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let newton = s - p.d1 / p.d2;
            let next = if p.d2 > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            let step = (next - s).abs();
            s = next;
            p = self.gap_at(s, at)?;
            if step < 1e-11 || hi - lo < 1e-11 {
                break;
            }
        }
        Some((s, p))
    }

    /// All contact patches of one wheel (penetrating minima of the gap).
    ///
    /// `pose` is the wheelset's pose in the track frame; the mirror for the
    /// right wheel is applied here. Returned positions are track-frame.
    pub fn wheel_contacts(
        &self,
        side: Side,
        pose: &WheelsetPose,
        rail: &RailOffset,
    ) -> Result<WheelContacts, ContactError> {
        let sign = side.sign();
        let at = self.placement(side, pose, rail);
        let n = self.scan.len();
        let mut gaps = [0.0; MAX_SCAN_POINTS];
        for (g, point) in gaps.iter_mut().zip(&self.scan) {
            *g = self.coarse_gap(point, &at);
        }
        // Refined penetrating minima: (coarse index, point).
        let mut minima = [(0usize, ContactPoint::default()); MAX_CANDIDATES];
        let mut found = 0;
        for i in 0..n {
            let g = gaps[i];
            let g_prev = if i > 0 { gaps[i - 1] } else { f64::INFINITY };
            let g_next = if i + 1 < n {
                gaps[i + 1]
            } else {
                f64::INFINITY
            };
            if !(g.is_finite() && g <= g_prev && g < g_next && g < REFINE_GAP) {
                continue;
            }
            // Bracket within the points where the rail is defined.
            let lo = self.scan[if g_prev.is_finite() { i - 1 } else { i }].0;
            let hi = self.scan[if g_next.is_finite() { i + 1 } else { i }].0;
            let Some((s, p)) = self.refine(lo, hi, &at) else {
                continue;
            };
            if !(p.gap < 0.0) {
                continue;
            }
            // A minimum pressed against the end of the profiles (the gap
            // still falling outward) is a wheel off its rail.
            let at_edge = (!g_prev.is_finite() && s - lo < 1e-9 && p.d1 > 0.0)
                || (!g_next.is_finite() && hi - s < 1e-9 && p.d1 < 0.0);
            if at_edge {
                return Err(ContactError::left_the_rail(format!(
                    "{:?} wheel touches the rail at the edge of the wheel profile or rail \
                     head (s = {:.1} mm, wheelset y = {:.1} mm, roll = {:.4} rad): \
                     the wheel has left the rail",
                    side,
                    s * 1e3,
                    pose.lateral * 1e3,
                    pose.roll
                )));
            }
            if found < MAX_CANDIDATES {
                minima[found] = (i, self.contact_point(sign, s, &p));
                found += 1;
            }
        }
        // Effective depth of each minimum: its penetration, but no more than
        // its prominence (the rise of the gap to the ridge toward a deeper
        // minimum). A patch then fades out continuously when its minimum
        // merges into a deeper one, and two separate patches keep their
        // full penetrations.
        let mut out = WheelContacts::default();
        for k in 0..found {
            let (i, mut point) = minima[k];
            let mut depth = -point.gap;
            for &(j, other) in &minima[..found] {
                if other.gap < point.gap {
                    let (from, to) = if i < j { (i, j) } else { (j, i) };
                    let ridge = gaps[from..=to]
                        .iter()
                        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
                    depth = depth.min(ridge - point.gap);
                }
            }
            if !(depth > 0.0) {
                continue;
            }
            point.penetration = depth * point.angle.cos();
            if out.count < MAX_PATCHES {
                out.points[out.count] = point;
                out.count += 1;
            } else {
                // Keep the deepest patches.
                let shallowest = (0..MAX_PATCHES)
                    .min_by(|&a, &b| {
                        out.points[a]
                            .penetration
                            .total_cmp(&out.points[b].penetration)
                    })
                    .unwrap_or(0);
                if point.penetration > out.points[shallowest].penetration {
                    out.points[shallowest] = point;
                }
            }
        }
        Ok(out)
    }

    /// Gap at a coarse scan point (infinite where there is no rail).
    #[inline]
    fn coarse_gap(&self, &(s, f): &(f64, f64), at: &Placement) -> f64 {
        let eta = self.wheel_datum() + s;
        let zeta = -(self.layout.wheel_radius + f);
        let lateral = at.lateral + eta * at.cos - zeta * at.sin;
        let height = at.axle_height + eta * at.sin + zeta * at.cos;
        match self.rail.value(lateral - at.rail_lateral) {
            Some(r) => height - r - at.rail_vertical,
            None => f64::INFINITY,
        }
    }

    /// One side's wheelset and rail in the left-side frame (mirrored for the right).
    fn placement(&self, side: Side, pose: &WheelsetPose, rail: &RailOffset) -> Placement {
        let sign = side.sign();
        let (sin, cos) = (sign * pose.roll).sin_cos();
        Placement {
            lateral: sign * pose.lateral,
            axle_height: self.layout.wheel_radius + pose.vertical,
            sin,
            cos,
            rail_lateral: 0.5 * self.layout.gauge + sign * rail.lateral,
            rail_vertical: rail.vertical,
        }
    }

    /// The smallest gap between one wheel and its rail (negative:
    /// penetration), whether or not they touch: for rigid-contact solutions.
    pub fn min_gap(
        &self,
        side: Side,
        pose: &WheelsetPose,
        rail: &RailOffset,
    ) -> Result<f64, ContactError> {
        let at = self.placement(side, pose, rail);
        let n = self.scan.len();
        let (i, g) = (0..n)
            .map(|i| (i, self.coarse_gap(&self.scan[i], &at)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, f64::INFINITY));
        if !g.is_finite() {
            return Err(ContactError::new(format!(
                "{side:?} wheel is not above its rail (wheelset y = {:.1} mm)",
                pose.lateral * 1e3
            )));
        }
        let lo = self.scan[i.saturating_sub(1)].0;
        let hi = self.scan[(i + 1).min(n - 1)].0;
        Ok(self.refine(lo, hi, &at).map_or(g, |(_, p)| p.gap.min(g)))
    }

    fn contact_point(&self, sign: f64, s: f64, p: &GapPoint) -> ContactPoint {
        let angle = p.rail.slope.atan();
        let wheel_slope2 = 1.0 + p.wheel.slope * p.wheel.slope;
        let rail_slope2 = 1.0 + p.rail.slope * p.rail.slope;
        // Signed curvatures of the surface curves (upward concavity
        // positive); the wheel's is rotation invariant. Convexities toward
        // each other add: wheel (-F'') minus rail (R'').
        let wheel_curvature = -p.wheel.second / (wheel_slope2 * wheel_slope2.sqrt());
        let rail_curvature = p.rail.second / (rail_slope2 * rail_slope2.sqrt());
        let rolling_radius = self.layout.wheel_radius + p.wheel.value;
        ContactPoint {
            wheel_s: s,
            rail_v: p.rail_v,
            lateral: sign * p.lateral,
            height: p.height,
            gap: p.gap,
            angle,
            rolling_radius,
            penetration: -p.gap * angle.cos(),
            // Meusnier: the circumferential normal curvature of a surface of
            // revolution is cos(normal tilt) / r.
            curvature_longitudinal: 1.0 / (rolling_radius * wheel_slope2.sqrt()),
            curvature_lateral: wheel_curvature - rail_curvature,
        }
    }
}

/// Incline an upright rail toward the track centre and place it: the rail
/// top at height 0 and the gauge point at v = 0 (left-side frame, field side
/// positive).
fn incline_and_place(
    rail: &RailProfile,
    layout: &TrackLayout,
) -> Result<SampledProfile, ProfileError> {
    let r = &rail.sampled;
    let angle = layout.inclination.atan();
    let (sin, cos) = angle.sin_cos();
    // Rotation by +angle tilts the top's normal toward -y (the track centre
    // for the left rail). Upright u -> inclined (y, z).
    let rotate = |u: f64| -> Option<(f64, f64, ProfilePoint)> {
        let p = r.eval(u)?;
        let dy = cos - p.slope * sin;
        Some((
            u * cos - p.value * sin,
            u * sin + p.value * cos,
            ProfilePoint {
                value: 0.0,
                slope: (sin + p.slope * cos) / dy,
                second: p.second / (dy * dy * dy),
            },
        ))
    };
    // The part that stays a function of y after rotation (dy/du > 0.05).
    let n = ((r.end() - r.start()) / SAMPLE_STEP) as usize;
    let u_at = |i: usize| (r.start() + i as f64 * SAMPLE_STEP).min(r.end());
    let monotonic = |u: f64| r.eval(u).is_some_and(|p| cos - p.slope * sin > 0.05);
    let top = (0..=n)
        .max_by(|&a, &b| {
            let za = rotate(u_at(a)).map_or(f64::NEG_INFINITY, |x| x.1);
            let zb = rotate(u_at(b)).map_or(f64::NEG_INFINITY, |x| x.1);
            za.total_cmp(&zb)
        })
        .ok_or_else(|| ProfileError(format!("rail profile '{}' is empty", rail.name)))?;
    let mut first = top;
    while first > 0 && monotonic(u_at(first - 1)) {
        first -= 1;
    }
    let mut last = top;
    while last < n && monotonic(u_at(last + 1)) {
        last += 1;
    }
    let (u_lo, u_hi) = (u_at(first), u_at(last));
    let z_top = rotate(u_at(top)).map_or(0.0, |x| x.1);
    // Gauge point: on the gauge side (u < u_top), depth gauge_depth below the top.
    let depth_at = |u: f64| z_top - rotate(u).map_or(f64::NEG_INFINITY, |x| x.1);
    if depth_at(u_lo) < layout.gauge_depth {
        return Err(ProfileError(format!(
            "rail profile '{}' reaches only {:.1} mm below its top on the gauge side; \
             the gauge point is {:.1} mm below the top",
            rail.name,
            depth_at(u_lo) * 1e3,
            layout.gauge_depth * 1e3
        )));
    }
    let (mut a, mut b) = (u_lo, u_at(top));
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if depth_at(m) > layout.gauge_depth {
            a = m;
        } else {
            b = m;
        }
    }
    let y_gauge = rotate(0.5 * (a + b)).map_or(0.0, |x| x.0);
    let y_lo = rotate(u_lo).map_or(0.0, |x| x.0);
    let y_hi = rotate(u_hi).map_or(0.0, |x| x.0);
    // Resample on a uniform grid in y: invert y(u) by Newton from the
    // previous solution (y(u) is monotonic on [u_lo, u_hi]).
    let mut u = u_lo;
    Ok(SampledProfile::from_function(
        y_lo - y_gauge,
        y_hi - y_gauge,
        |v| {
            let y = v + y_gauge;
            for _ in 0..50 {
                let Some(p) = r.eval(u) else { break };
                let f = u * cos - p.value * sin - y;
                let step = f / (cos - p.slope * sin);
                u = (u - step).clamp(u_lo, u_hi);
                if step.abs() < 1e-13 {
                    break;
                }
            }
            let (_, z, d) = rotate(u).unwrap_or((
                0.0,
                z_top,
                ProfilePoint {
                    value: 0.0,
                    slope: 0.0,
                    second: 0.0,
                },
            ));
            ProfilePoint {
                value: z - z_top,
                slope: d.slope,
                second: d.second,
            }
        },
    ))
}
