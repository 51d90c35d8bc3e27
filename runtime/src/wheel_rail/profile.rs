//! Wheel and rail profiles sampled on a uniform grid.
//!
//! The contact search evaluates profiles millions of times, so every profile
//! (analytical or imported) is sampled once on a uniform grid of
//! [`SAMPLE_STEP`] with its value, slope and second derivative. Between nodes
//! the value and slope come from the cubic Hermite interpolant (error
//! h^4 f''''/384, below 1e-9 m for the analytical S1002 and UIC60 at
//! h = 0.1 mm) and the second derivative is interpolated linearly.

use std::fmt;

/// Grid spacing of sampled profiles [m].
pub const SAMPLE_STEP: f64 = 1.0e-4;

/// A profile error: what was wrong with the input and how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileError(pub String);

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ProfileError {}

/// Value, slope and second derivative of a profile at one lateral position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfilePoint {
    pub value: f64,
    pub slope: f64,
    pub second: f64,
}

/// A function sampled on a uniform grid (SI units).
#[derive(Clone, Debug)]
pub struct SampledProfile {
    start: f64,
    step: f64,
    inverse_step: f64,
    /// (value, slope, second derivative) at each node, kept together so an
    /// evaluation touches two adjacent entries.
    nodes: Vec<[f64; 3]>,
}

impl SampledProfile {
    /// Sample `f(u) -> (value, slope, second)` on `[start, end]`.
    pub fn from_function(start: f64, end: f64, mut f: impl FnMut(f64) -> ProfilePoint) -> Self {
        let n = ((end - start) / SAMPLE_STEP).floor() as usize + 1;
        let nodes = (0..n)
            .map(|i| {
                let p = f(start + i as f64 * SAMPLE_STEP);
                [p.value, p.slope, p.second]
            })
            .collect();
        Self {
            start,
            step: SAMPLE_STEP,
            inverse_step: 1.0 / SAMPLE_STEP,
            nodes,
        }
    }

    /// Natural cubic spline through points with strictly increasing abscissae
    /// (checked by the caller), sampled on the uniform grid.
    pub fn from_points(points: &[(f64, f64)]) -> Self {
        let n = points.len();
        let h: Vec<f64> = points.windows(2).map(|w| w[1].0 - w[0].0).collect();
        // Second derivatives M_i of the natural spline: tridiagonal system,
        // solved by the Thomas algorithm.
        let mut m = vec![0.0; n];
        let mut c_prime = vec![0.0; n];
        let mut d_prime = vec![0.0; n];
        for i in 1..n - 1 {
            let a = h[i - 1];
            let b = 2.0 * (h[i - 1] + h[i]);
            let c = h[i];
            let d = 6.0
                * ((points[i + 1].1 - points[i].1) / h[i]
                    - (points[i].1 - points[i - 1].1) / h[i - 1]);
            let denom = b - a * c_prime[i - 1];
            c_prime[i] = c / denom;
            d_prime[i] = (d - a * d_prime[i - 1]) / denom;
        }
        for i in (1..n - 1).rev() {
            m[i] = d_prime[i] - c_prime[i] * m[i + 1];
        }
        let start = points[0].0;
        let end = points[n - 1].0;
        let mut segment = 0;
        Self::from_function(start, end, |u| {
            while segment + 2 < n && u > points[segment + 1].0 {
                segment += 1;
            }
            let (x0, y0) = points[segment];
            let (x1, y1) = points[segment + 1];
            let hs = x1 - x0;
            let (m0, m1) = (m[segment], m[segment + 1]);
            let a = (x1 - u) / hs;
            let b = (u - x0) / hs;
            ProfilePoint {
                value: a * y0
                    + b * y1
                    + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * hs * hs / 6.0,
                slope: (y1 - y0) / hs - (3.0 * a * a - 1.0) / 6.0 * hs * m0
                    + (3.0 * b * b - 1.0) / 6.0 * hs * m1,
                second: a * m0 + b * m1,
            }
        })
    }

    pub fn start(&self) -> f64 {
        self.start
    }

    pub fn end(&self) -> f64 {
        self.start + (self.nodes.len() - 1) as f64 * self.step
    }

    /// Node values (heights) in order, from `start()` in steps of [`SAMPLE_STEP`].
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.nodes.iter().map(|n| n[0])
    }

    /// Node interval and position in it of `u`, or `None` outside the profile.
    #[inline]
    fn locate(&self, u: f64) -> Option<(usize, f64)> {
        let x = (u - self.start) * self.inverse_step;
        let last = self.nodes.len() - 1;
        if !(x >= 0.0 && x <= last as f64) {
            return None;
        }
        let i = (x as usize).min(last - 1);
        Some((i, x - i as f64))
    }

    /// Cubic Hermite value on interval `i` at `t` (shared by [`Self::eval`]
    /// and [`Self::value`], so the two agree to the bit).
    #[inline]
    fn hermite_value(&self, i: usize, t: f64) -> f64 {
        let h = self.step;
        let (p, q) = (self.nodes[i], self.nodes[i + 1]);
        let t2 = t * t;
        let t3 = t2 * t;
        (2.0 * t3 - 3.0 * t2 + 1.0) * p[0]
            + (t3 - 2.0 * t2 + t) * (p[1] * h)
            + (-2.0 * t3 + 3.0 * t2) * q[0]
            + (t3 - t2) * (q[1] * h)
    }

    /// Value alone at `u`, or `None` outside the profile: for scans that
    /// need no derivatives.
    #[inline]
    pub fn value(&self, u: f64) -> Option<f64> {
        let (i, t) = self.locate(u)?;
        Some(self.hermite_value(i, t))
    }

    /// Value, slope and second derivative at `u`, or `None` outside the profile.
    #[inline]
    pub fn eval(&self, u: f64) -> Option<ProfilePoint> {
        let (i, t) = self.locate(u)?;
        let h = self.step;
        let (p, q) = (self.nodes[i], self.nodes[i + 1]);
        let (v0, v1) = (p[0], q[0]);
        let (s0, s1) = (p[1] * h, q[1] * h);
        let t2 = t * t;
        let value = self.hermite_value(i, t);
        let slope = ((6.0 * t2 - 6.0 * t) * v0
            + (3.0 * t2 - 4.0 * t + 1.0) * s0
            + (-6.0 * t2 + 6.0 * t) * v1
            + (3.0 * t2 - 2.0 * t) * s1)
            * self.inverse_step;
        let second = p[2] + t * (q[2] - p[2]);
        Some(ProfilePoint {
            value,
            slope,
            second,
        })
    }
}

/// A wheel profile: lateral coordinate `s` [m] from the tread datum, negative
/// toward the flange (the flange back is at `s = -0.070` for standard
/// profiles); value = rolling-radius increase over the nominal radius [m], so
/// the radius at `s` is `r0 + value(s)` (positive toward the flange tip).
#[derive(Clone, Debug)]
pub struct WheelProfile {
    pub name: String,
    pub sampled: SampledProfile,
}

/// An upright (not inclined) rail profile: lateral coordinate `u` [m],
/// negative toward the gauge side; value = surface height [m] (z up). The
/// origin is arbitrary: the track places the rail by its gauge point.
#[derive(Clone, Debug)]
pub struct RailProfile {
    pub name: String,
    pub sampled: SampledProfile,
}

/// Height above the tread datum [m] at which the flange thickness is measured (EN 13715).
pub const FLANGE_THICKNESS_HEIGHT: f64 = 0.010;

impl WheelProfile {
    /// Flange height: highest point of the profile above the tread datum [m].
    pub fn flange_height(&self) -> f64 {
        self.sampled.values().fold(f64::NEG_INFINITY, f64::max)
    }

    /// Flange thickness [m]: distance from the flange back (`s = -flange_back_offset`)
    /// to the flange face at [`FLANGE_THICKNESS_HEIGHT`] above the tread datum.
    pub fn flange_thickness(&self, flange_back_offset: f64) -> Result<f64, ProfileError> {
        let v: Vec<f64> = self.sampled.values().collect();
        let tip = (0..v.len())
            .max_by(|&a, &b| v[a].total_cmp(&v[b]))
            .unwrap_or(0);
        // Walk from the flange tip toward the tread until the height falls
        // below the measuring height, then interpolate the crossing.
        for i in tip..v.len() - 1 {
            if v[i] >= FLANGE_THICKNESS_HEIGHT && v[i + 1] < FLANGE_THICKNESS_HEIGHT {
                let s0 = self.sampled.start + i as f64 * self.sampled.step;
                let t = (v[i] - FLANGE_THICKNESS_HEIGHT) / (v[i] - v[i + 1]);
                return Ok(s0 + t * self.sampled.step + flange_back_offset);
            }
        }
        Err(ProfileError(format!(
            "wheel profile '{}' has no flange face crossing {} mm above the tread datum",
            self.name,
            FLANGE_THICKNESS_HEIGHT * 1e3
        )))
    }
}

/// Check imported points (lateral, height) in mm and convert to metres.
///
/// Accepts increasing or decreasing abscissae (reversed if decreasing);
/// rejects non-finite values, repeated or non-monotonic abscissae, gaps
/// wider than `MAX_GAP_MM`, and extents that look like metres.
pub fn check_points(name: &str, points_mm: &[(f64, f64)]) -> Result<Vec<(f64, f64)>, ProfileError> {
    const MAX_GAP_MM: f64 = 5.0;
    const MIN_WIDTH_MM: f64 = 20.0;
    const MAX_WIDTH_MM: f64 = 300.0;
    if points_mm.len() < 4 {
        return Err(ProfileError(format!(
            "profile '{name}': {} points found, at least 4 are needed",
            points_mm.len()
        )));
    }
    if let Some(i) = points_mm
        .iter()
        .position(|p| !p.0.is_finite() || !p.1.is_finite())
    {
        return Err(ProfileError(format!(
            "profile '{name}': point {} is not a finite number",
            i + 1
        )));
    }
    let mut pts = points_mm.to_vec();
    if pts[pts.len() - 1].0 < pts[0].0 {
        pts.reverse();
    }
    for (i, w) in pts.windows(2).enumerate() {
        let dy = w[1].0 - w[0].0;
        if dy <= 0.0 {
            return Err(ProfileError(format!(
                "profile '{name}': lateral coordinate not strictly monotonic at point {} \
                 (y = {} mm then {} mm); a profile must be a function of y (remove \
                 repeated points or loops)",
                i + 2,
                w[0].0,
                w[1].0
            )));
        }
        if dy > MAX_GAP_MM {
            return Err(ProfileError(format!(
                "profile '{name}': gap of {dy:.3} mm between y = {} mm and y = {} mm \
                 (largest allowed {MAX_GAP_MM} mm); the measurement has a hole",
                w[0].0, w[1].0
            )));
        }
    }
    let width = pts[pts.len() - 1].0 - pts[0].0;
    if width < MIN_WIDTH_MM {
        return Err(ProfileError(format!(
            "profile '{name}' is only {width} units wide; profiles are read in mm \
             (a width below {MIN_WIDTH_MM} suggests metres: multiply by 1000)"
        )));
    }
    if width > MAX_WIDTH_MM {
        return Err(ProfileError(format!(
            "profile '{name}' is {width} mm wide (more than {MAX_WIDTH_MM} mm): \
             check the units (mm expected) and that the file holds one profile"
        )));
    }
    Ok(pts.iter().map(|&(y, z)| (y * 1e-3, z * 1e-3)).collect())
}
