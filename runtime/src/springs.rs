//! Helical spring sets and nests: coil design to 6-axis stiffness (reference-wagon.md section 2).
//!
//! A coil's axial, shear, bending and torsion stiffness follow from its wire
//! diameter d, mean coil radius R, active coils n, height H and material
//! (formulas restated in reference-wagon.md section 2 from the source thesis; the end
//! rotation with both ends held is Timoshenko's beam with shear, the coil
//! modelled as an equivalent column, cf. Timoshenko & Gere, *Theory of
//! Elastic Stability*, 1961, section 2.20 on helical springs). Concentric coils
//! of a set act in parallel; the sets of a nest act in parallel at their
//! positions, which adds the parallel-axis term k_z x^2 (or y^2) to bending.
//!
//! Axes: z along the spring axis (up), x forward, y lateral. `ktheta` resists
//! rotation about y (pitch: the nest bent by a longitudinal deformation),
//! `kbeta` rotation about x (roll: lateral deformation), `kpsi` about z.

use serde::Serialize;
use std::fmt;

/// Spring steel: elastic constants of a coil's wire.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson ratio nu.
    pub poisson_ratio: f64,
}

impl Material {
    /// E = 206 GPa, nu = 0.3 (reference-wagon.md section 2).
    pub const SPRING_STEEL: Material = Material {
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
    };

    /// G = E / (2 (1 + nu)).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// One helical coil.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coil {
    /// Wire diameter d, m.
    pub wire_diameter: f64,
    /// Mean coil radius R (axis to wire centre), m.
    pub mean_radius: f64,
    /// Number of active coils n.
    pub active_coils: f64,
    /// Working height H, m.
    pub height: f64,
    pub material: Material,
}

/// Stiffness of a spring element along its six axes (SI: N/m, N m/rad).
/// Couplings between shear and bending are neglected, as in the source.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpringStiffness {
    /// Axial (vertical), N/m.
    pub kz: f64,
    /// Shear, longitudinal, N/m.
    pub kx: f64,
    /// Shear, lateral, N/m.
    pub ky: f64,
    /// Rotation about y (pitch), N m/rad.
    pub ktheta: f64,
    /// Rotation about x (roll), N m/rad.
    pub kbeta: f64,
    /// Torsion about the spring axis (yaw), N m/rad.
    pub kpsi: f64,
}

impl SpringStiffness {
    const ZERO: SpringStiffness = SpringStiffness {
        kz: 0.0,
        kx: 0.0,
        ky: 0.0,
        ktheta: 0.0,
        kbeta: 0.0,
        kpsi: 0.0,
    };

    /// Springs in parallel: stiffnesses add.
    fn plus(self, o: SpringStiffness) -> SpringStiffness {
        SpringStiffness {
            kz: self.kz + o.kz,
            kx: self.kx + o.kx,
            ky: self.ky + o.ky,
            ktheta: self.ktheta + o.ktheta,
            kbeta: self.kbeta + o.kbeta,
            kpsi: self.kpsi + o.kpsi,
        }
    }
}

/// Why a spring design was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum SpringError {
    /// A dimension or constant is zero, negative or not finite.
    NotPositive { what: &'static str, value: f64 },
    /// Poisson ratio outside (-1, 0.5].
    PoissonRatio(f64),
    /// The wire is as thick as the coil is wide: 2R must exceed d.
    WireTooThick {
        wire_diameter: f64,
        mean_radius: f64,
    },
    /// A set or nest without springs.
    Empty(&'static str),
    /// Set positions not measured from the nest's centre.
    NotCentred { x: f64, y: f64 },
}

impl fmt::Display for SpringError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpringError::NotPositive { what, value } => {
                write!(f, "spring {what} must be positive and finite, got {value}")
            }
            SpringError::PoissonRatio(nu) => {
                write!(f, "Poisson ratio must lie in (-1, 0.5], got {nu}")
            }
            SpringError::WireTooThick {
                wire_diameter,
                mean_radius,
            } => write!(
                f,
                "wire diameter {wire_diameter} m is not less than the coil's mean diameter {} m",
                2.0 * mean_radius
            ),
            SpringError::Empty(what) => write!(f, "a {what} needs at least one spring"),
            SpringError::NotCentred { x, y } => write!(
                f,
                "spring set positions must be measured from the nest's centre; \
                 their mean is ({x} m, {y} m)"
            ),
        }
    }
}

impl std::error::Error for SpringError {}

fn positive(what: &'static str, value: f64) -> Result<f64, SpringError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SpringError::NotPositive { what, value })
    }
}

impl Coil {
    /// The coil's six stiffnesses (reference-wagon.md section 2).
    pub fn stiffness(&self) -> Result<SpringStiffness, SpringError> {
        let d = positive("wire diameter", self.wire_diameter)?;
        let r = positive("mean radius", self.mean_radius)?;
        let n = positive("number of active coils", self.active_coils)?;
        let h = positive("height", self.height)?;
        let e = positive("Young's modulus", self.material.youngs_modulus)?;
        let nu = self.material.poisson_ratio;
        if !(nu > -1.0 && nu <= 0.5) {
            return Err(SpringError::PoissonRatio(nu));
        }
        if d >= 2.0 * r {
            return Err(SpringError::WireTooThick {
                wire_diameter: d,
                mean_radius: r,
            });
        }
        let g = self.material.shear_modulus();
        let d4 = d.powi(4);
        let kz = g * d4 / (64.0 * n * r.powi(3));
        let kpsi = e * d4 / (128.0 * n * r);
        // Pure bending stiffness of the coil as an equivalent column.
        let bending = 2.0 * kpsi / (2.0 + nu);
        // Shear: the column's shear compliance plus its bending compliance
        // with both ends held parallel.
        let k_shear = 1.0 / (1.0 / (2.0 * (1.0 + nu) * kz) + h * h * (2.0 + nu) / (24.0 * kpsi));
        // End rotation with the ends held (Timoshenko beam); Phi is the ratio
        // of bending to shear flexibility.
        let phi = 12.0 * bending / (2.0 * (1.0 + nu) * kz * h * h);
        let k_rotation = bending * (4.0 + phi) / (1.0 + phi);
        Ok(SpringStiffness {
            kz,
            kx: k_shear,
            ky: k_shear,
            ktheta: k_rotation,
            kbeta: k_rotation,
            kpsi,
        })
    }
}

/// Concentric coils (inner and outer) acting in parallel.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringSet {
    pub coils: Vec<Coil>,
}

impl SpringSet {
    /// The source's set (reference-wagon.md section 2): inner d = 20 mm, R = 56 mm,
    /// n = 6.45 and outer d = 30 mm, R = 85 mm, n = 4; H = 256 mm; spring steel.
    pub fn three_piece_bogie() -> SpringSet {
        let coil = |d, r, n| Coil {
            wire_diameter: d,
            mean_radius: r,
            active_coils: n,
            height: 0.256,
            material: Material::SPRING_STEEL,
        };
        SpringSet {
            coils: vec![coil(0.020, 0.056, 6.45), coil(0.030, 0.085, 4.0)],
        }
    }

    pub fn stiffness(&self) -> Result<SpringStiffness, SpringError> {
        if self.coils.is_empty() {
            return Err(SpringError::Empty("spring set"));
        }
        self.coils
            .iter()
            .try_fold(SpringStiffness::ZERO, |sum, c| Ok(sum.plus(c.stiffness()?)))
    }
}

/// Where a set stands in its nest, from the nest's centre, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SetPosition {
    pub x: f64,
    pub y: f64,
}

/// Identical spring sets standing side by side between two plates.
#[derive(Clone, Debug, PartialEq)]
pub struct Nest {
    pub set: SpringSet,
    pub positions: Vec<SetPosition>,
}

impl Nest {
    /// The bolster nest of the source: five sets (reference-wagon.md section 2). The source
    /// gives no layout; this one, a set at the centre and four at
    /// (x, y) = (+-78, +-128) mm, is the layout that reproduces the source's
    /// bending stiffnesses 73 / 97 kN m/rad (Table 2.2). It is an equivalent
    /// layout, not a drawing: with 200 mm outer coils the corner sets would
    /// overlap the centre one. The most compact buildable five-set nest
    /// gives 80 / 117 kN m/rad (see `runtime/tests/springs.rs`).
    pub fn bolster_nest() -> Nest {
        let (a, b) = (0.078, 0.128);
        let p = |x, y| SetPosition { x, y };
        Nest {
            set: SpringSet::three_piece_bogie(),
            positions: vec![p(0.0, 0.0), p(a, b), p(a, -b), p(-a, b), p(-a, -b)],
        }
    }

    /// Parallel sets: translations add; bending adds each set's own bending
    /// and the parallel-axis term k_z x^2 (pitch) or k_z y^2 (roll) of its
    /// position. Torsion is the sum of the sets' own torsion, as in the
    /// source (Table 2.2 gives 25 = 5 x 5 kN m/rad for the nest); the shear
    /// parallel-axis term k_x y^2 + k_y x^2 is left out like there. It is
    /// small against what restrains the bolster's yaw in a bogie, the lateral
    /// shear of the two nests 2 x 0.978 m apart.
    pub fn stiffness(&self) -> Result<SpringStiffness, SpringError> {
        let count = self.positions.len();
        if count == 0 {
            return Err(SpringError::Empty("spring nest"));
        }
        let set = self.set.stiffness()?;
        let mean_x = self.positions.iter().map(|p| p.x).sum::<f64>() / count as f64;
        let mean_y = self.positions.iter().map(|p| p.y).sum::<f64>() / count as f64;
        let spread = self
            .positions
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        if !(mean_x.abs() <= 1e-9 * spread.max(1.0) && mean_y.abs() <= 1e-9 * spread.max(1.0)) {
            return Err(SpringError::NotCentred {
                x: mean_x,
                y: mean_y,
            });
        }
        Ok(self.positions.iter().fold(SpringStiffness::ZERO, |sum, p| {
            sum.plus(SpringStiffness {
                ktheta: set.ktheta + set.kz * p.x * p.x,
                kbeta: set.kbeta + set.kz * p.y * p.y,
                ..set
            })
        }))
    }
}

/// The bolster's vertical (bounce) resonance on the rig (reference-wagon.md section 4):
/// f_z = sqrt((2 K_zb + 4 K_zw) / (m_b + 0.5 m_c)) / (2 pi), with K_zb the
/// vertical stiffness of one bolster nest, K_zw of one wedge spring, m_b the
/// bolster mass and m_c the car body mass (half of it rests on each bogie).
/// Returns Hz.
pub fn bolster_bounce_frequency(
    nest_kz: f64,
    wedge_spring_kz: f64,
    bolster_mass: f64,
    car_body_mass: f64,
) -> Result<f64, SpringError> {
    let kzb = positive("nest stiffness", nest_kz)?;
    let kzw = positive("wedge spring stiffness", wedge_spring_kz)?;
    let mb = positive("bolster mass", bolster_mass)?;
    let mc = positive("car body mass", car_body_mass)?;
    Ok(((2.0 * kzb + 4.0 * kzw) / (mb + 0.5 * mc)).sqrt() / (2.0 * std::f64::consts::PI))
}
