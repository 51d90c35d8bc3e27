//! Kalker's FASTSIM: tangential traction in a Hertz ellipse by the
//! simplified theory (Kalker, "A fast algorithm for the simplified theory of
//! rolling contact", Vehicle System Dynamics 11, 1982).
//!
//! Surface displacement = flexibility * traction, with three flexibilities
//! chosen so that without saturation the forces equal Kalker's linear theory:
//!   L1 = 8a / (3 G C11),  L2 = 8a / (3 G C22),  L3 = pi a sqrt(a/b) / (4 G C23).
//! The ellipse is cut into `lateral` strips, each into `longitudinal` cells
//! of its own length (the cells fit the ellipse). Traction is evaluated at
//! the cell centres, marching from the leading edge x = +a(y) (material
//! enters there when rolling forward): the adhesion increment between two
//! points is the rigid slip integrated exactly,
//!   dpx = (xi/L1 - phi y/L3) dx,  dpy = (eta/L2) dx + phi/(2 L3) d(x^2),
//! and the traction is bounded by mu times the normal pressure. Forces are
//! the midpoint sums. The normal pressure is the Hertz (elliptic) one or
//! Kalker's parabolic one, normalised on the cells so that it sums to N
//! exactly (the saturated force is then mu N for any cell count).
//!
//! Sign convention: forces act on the wheel, in the contact frame (x rolling
//! direction, y lateral, z the normal from rail to wheel); creepages are the
//! wheel's slip relative to the rail divided by the speed; F = -G a b C11 xi
//! at small creepage.

use std::f64::consts::PI;

use super::geometry::ContactError;
use super::kalker::KalkerCoefficients;

/// Largest cell count in either direction (stack buffers, no allocation).
pub const MAX_CELLS: usize = 256;

/// Normal pressure shape used as the traction bound.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TractionBound {
    /// Hertz: p ~ sqrt(1 - x^2/a^2 - y^2/b^2).
    #[default]
    Elliptic,
    /// Kalker's recommendation for FASTSIM: p ~ 1 - x^2/a^2 - y^2/b^2.
    Parabolic,
}

/// Cells of the FASTSIM discretisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FastsimGrid {
    /// Cells along the rolling direction in each strip.
    pub longitudinal: usize,
    /// Strips across the ellipse.
    pub lateral: usize,
}

impl Default for FastsimGrid {
    /// reference-wagon.md section 5: 10 x 20 cells, as 10 strips of 20 cells along the
    /// rolling direction: the marching along x is first-order accurate once
    /// part of the strip slides, so the cells go where they matter (against
    /// 40 x 80, the forces differ by < 0.5 % of mu N this way, by up to 1.3 %
    /// with 10 cells along x).
    fn default() -> Self {
        Self {
            longitudinal: 20,
            lateral: 10,
        }
    }
}

impl FastsimGrid {
    pub fn new(longitudinal: usize, lateral: usize) -> Result<Self, ContactError> {
        for (name, n) in [("longitudinal", longitudinal), ("lateral", lateral)] {
            if n == 0 || n > MAX_CELLS {
                return Err(ContactError::new(format!(
                    "FASTSIM {name} cell count {n} must be 1..{MAX_CELLS}"
                )));
            }
        }
        Ok(Self {
            longitudinal,
            lateral,
        })
    }
}

/// Creepages of one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Creepages {
    /// Longitudinal creepage xi [-].
    pub longitudinal: f64,
    /// Lateral creepage eta [-].
    pub lateral: f64,
    /// Spin creepage phi [1/m].
    pub spin: f64,
}

/// Tangential forces on the wheel in the contact frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CreepForces {
    pub longitudinal: f64,
    pub lateral: f64,
    /// Moment about the contact normal [N m].
    pub spin_moment: f64,
}

/// Inputs of one FASTSIM evaluation.
#[derive(Clone, Copy, Debug)]
pub struct FastsimInput {
    /// Semi-axis in the rolling direction [m].
    pub a: f64,
    /// Lateral semi-axis [m].
    pub b: f64,
    pub normal_force: f64,
    pub friction: f64,
    /// Shear modulus [Pa].
    pub shear_modulus: f64,
    pub coefficients: KalkerCoefficients,
}

/// Kalker's linear theory (no saturation), for comparison and as a cheap law.
pub fn linear_kalker(input: &FastsimInput, creep: &Creepages) -> CreepForces {
    let (a, b) = (input.a, input.b);
    let gab = input.shear_modulus * a * b;
    let c = input.coefficients;
    CreepForces {
        longitudinal: -gab * c.c11 * creep.longitudinal,
        lateral: -gab * (c.c22 * creep.lateral + (a * b).sqrt() * c.c23 * creep.spin),
        // Kalker's linear spin moment: -G (ab)^(3/2) (-C23 eta + sqrt(ab) C33 phi);
        // C33 is not used by FASTSIM, so the linear law leaves the spin
        // moment out.
        spin_moment: 0.0,
    }
}

/// Partial derivatives of the creep forces (rows: longitudinal, lateral,
/// spin moment) with respect to the creepages (columns: xi, eta, phi).
pub type CreepDerivatives = [[f64; 3]; 3];

/// FASTSIM forces for one contact ellipse.
pub fn fastsim(
    input: &FastsimInput,
    creep: &Creepages,
    grid: FastsimGrid,
    bound: TractionBound,
) -> CreepForces {
    march::<false>(input, creep, grid, bound).0
}

/// FASTSIM forces and their exact partial derivatives with respect to the
/// creepages: the derivative of the discrete algorithm itself (forward mode
/// through the march; a saturated cell projects the increment onto the
/// tangent of its traction bound), for the Jacobian of a model. At a cell
/// exactly on its bound the one-sided (adhesion) derivative is taken.
pub fn fastsim_with_derivatives(
    input: &FastsimInput,
    creep: &Creepages,
    grid: FastsimGrid,
    bound: TractionBound,
) -> (CreepForces, CreepDerivatives) {
    march::<true>(input, creep, grid, bound)
}

/// Strips marched side by side: the strips are independent, so a block of
/// them keeps the processor's vector lanes and pipelines busy (one strip at
/// a time is a chain of dependent additions and a square root per cell).
const BLOCK: usize = 4;

/// The FASTSIM march; with `TANGENTS` it carries d(px, py)/d(xi, eta, phi).
fn march<const TANGENTS: bool>(
    input: &FastsimInput,
    creep: &Creepages,
    grid: FastsimGrid,
    bound: TractionBound,
) -> (CreepForces, CreepDerivatives) {
    let (a, b) = (input.a, input.b);
    let mut forces = CreepForces::default();
    let mut derivatives = [[0.0; 3]; 3];
    if !(a > 0.0 && b > 0.0 && input.normal_force > 0.0) {
        return (forces, derivatives);
    }
    let g = input.shear_modulus;
    let c = input.coefficients;
    let l1 = 8.0 * a / (3.0 * g * c.c11);
    let l2 = 8.0 * a / (3.0 * g * c.c22);
    let l3 = PI * a * (a / b).sqrt() / (4.0 * g * c.c23);
    let (nx, ny) = (grid.longitudinal, grid.lateral);
    // Normalised cell centres t = x / a(y) from the leading edge, their
    // steps dt and d(t^2) from the previous centre (the first from the edge
    // t = 1), and the pressure shape along t (the same for every strip).
    let mut t = [0.0; MAX_CELLS];
    let mut dt = [0.0; MAX_CELLS];
    let mut dt2 = [0.0; MAX_CELLS];
    let mut shape_x = [0.0; MAX_CELLS];
    let mut sum_x = 0.0;
    let mut t_prev = 1.0;
    for i in 0..nx {
        t[i] = 1.0 - (2 * i + 1) as f64 / nx as f64;
        dt[i] = t[i] - t_prev;
        dt2[i] = t[i] * t[i] - t_prev * t_prev;
        t_prev = t[i];
        let q = 1.0 - t[i] * t[i];
        shape_x[i] = match bound {
            TractionBound::Elliptic => q.sqrt(),
            TractionBound::Parabolic => q,
        };
        sum_x += shape_x[i];
    }
    let dy = 2.0 * b / ny as f64;
    // Strip j: centre y, half-length a_y = a sqrt(1 - (y/b)^2), pressure
    // shape_y(y); shape(x, y) = shape_y(y) * shape_x(t).
    let strip = |j: usize| {
        let y = -b + (j as f64 + 0.5) * dy;
        let w = 1.0 - (y / b) * (y / b);
        let shape_y = match bound {
            TractionBound::Elliptic => w.sqrt(),
            TractionBound::Parabolic => w,
        };
        (y, a * w.sqrt(), shape_y)
    };
    // Discrete load: sum over strips of shape_y * (2 a_y / nx) * dy * sum_x.
    let load_shape: f64 = (0..ny)
        .map(|j| {
            let (_, a_y, shape_y) = strip(j);
            shape_y * 2.0 * a_y / nx as f64 * dy * sum_x
        })
        .sum();
    let p_scale = input.normal_force / load_shape;
    let mu = input.friction;
    let (xi, eta, phi) = (creep.longitudinal, creep.lateral, creep.spin);
    for first in (0..ny).step_by(BLOCK) {
        // Per strip of the block (padding strips: no length, no area, a
        // positive bound so that nothing divides by zero).
        let mut y = [0.0; BLOCK];
        let mut a_y = [0.0; BLOCK];
        let mut limit_y = [1.0; BLOCK];
        for l in 0..BLOCK.min(ny - first) {
            let (yj, ayj, shape_y) = strip(first + l);
            (y[l], a_y[l], limit_y[l]) = (yj, ayj, mu * p_scale * shape_y);
        }
        // Adhesion increments per unit dt (px) and per dt, d(t^2) (py):
        // dpx = (xi/L1 - phi y/L3) dx, dpy = (eta/L2) dx + phi/(2 L3) d(x^2).
        let gx: [f64; BLOCK] = std::array::from_fn(|l| (xi / l1 - phi * y[l] / l3) * a_y[l]);
        let gy: [f64; BLOCK] = std::array::from_fn(|l| eta / l2 * a_y[l]);
        let hy: [f64; BLOCK] = std::array::from_fn(|l| phi / (2.0 * l3) * a_y[l] * a_y[l]);
        let (mut px, mut py) = ([0.0; BLOCK], [0.0; BLOCK]);
        // Sums along the strip of px, py and t py (forces and spin moment).
        let (mut sum_px, mut sum_py, mut sum_tpy) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
        // Tangents: d px / d(xi, eta, phi) and d py / d(...), and their sums.
        let mut dpx = [[0.0; BLOCK]; 3];
        let mut dpy = [[0.0; BLOCK]; 3];
        let mut sum_dpx = [[0.0; BLOCK]; 3];
        let mut sum_dpy = [[0.0; BLOCK]; 3];
        let mut sum_tdpy = [[0.0; BLOCK]; 3];
        for i in 0..nx {
            for l in 0..BLOCK {
                px[l] += gx[l] * dt[i];
                py[l] += gy[l] * dt[i] + hy[l] * dt2[i];
                if TANGENTS {
                    dpx[0][l] += a_y[l] / l1 * dt[i];
                    dpx[2][l] -= y[l] * a_y[l] / l3 * dt[i];
                    dpy[1][l] += a_y[l] / l2 * dt[i];
                    dpy[2][l] += a_y[l] * a_y[l] / (2.0 * l3) * dt2[i];
                }
                let limit = limit_y[l] * shape_x[i];
                let magnitude2 = px[l] * px[l] + py[l] * py[l];
                // 1 in adhesion; limit / |p| where the traction slides (a
                // zero traction gives infinity, and 1).
                let scale = (limit / magnitude2.sqrt()).min(1.0);
                if TANGENTS {
                    // d(s p) = s (dp - p (p . dp) / |p|^2) on the bound.
                    let k = if scale < 1.0 { 1.0 / magnitude2 } else { 0.0 };
                    for m in 0..3 {
                        let along = k * (px[l] * dpx[m][l] + py[l] * dpy[m][l]);
                        dpx[m][l] = scale * (dpx[m][l] - px[l] * along);
                        dpy[m][l] = scale * (dpy[m][l] - py[l] * along);
                        sum_dpx[m][l] += dpx[m][l];
                        sum_dpy[m][l] += dpy[m][l];
                        sum_tdpy[m][l] += t[i] * dpy[m][l];
                    }
                }
                px[l] *= scale;
                py[l] *= scale;
                sum_px[l] += px[l];
                sum_py[l] += py[l];
                sum_tpy[l] += t[i] * py[l];
            }
        }
        // Cell area (2 a_y / nx) dy; the moment arm of a cell is (x, y)
        // with x = a_y t.
        for l in 0..BLOCK {
            let area = 2.0 * a_y[l] / nx as f64 * dy;
            forces.longitudinal += area * sum_px[l];
            forces.lateral += area * sum_py[l];
            forces.spin_moment += area * (a_y[l] * sum_tpy[l] - y[l] * sum_px[l]);
            if TANGENTS {
                for m in 0..3 {
                    derivatives[0][m] += area * sum_dpx[m][l];
                    derivatives[1][m] += area * sum_dpy[m][l];
                    derivatives[2][m] += area * (a_y[l] * sum_tdpy[m][l] - y[l] * sum_dpx[m][l]);
                }
            }
        }
    }
    (forces, derivatives)
}
