//! `wagon springs [--json]`: the wedge spring set and the bolster spring nest
//! (reference-wagon.md section 2, Table 2.2) from their coil designs, with the inputs used.

use super::CliError;
use runtime::springs::{
    bolster_bounce_frequency, Coil, Nest, SetPosition, SpringError, SpringSet, SpringStiffness,
};
use serde::Serialize;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print JSON (SI units: N/m, N m/rad) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// A coil's design as printed and written to JSON (SI units).
#[derive(Serialize)]
struct CoilInput {
    wire_diameter: f64,
    mean_radius: f64,
    active_coils: f64,
    height: f64,
    youngs_modulus: f64,
    poisson_ratio: f64,
}

impl From<&Coil> for CoilInput {
    fn from(c: &Coil) -> Self {
        CoilInput {
            wire_diameter: c.wire_diameter,
            mean_radius: c.mean_radius,
            active_coils: c.active_coils,
            height: c.height,
            youngs_modulus: c.material.youngs_modulus,
            poisson_ratio: c.material.poisson_ratio,
        }
    }
}

#[derive(Serialize)]
struct Inputs {
    /// Coils of one set, inner first.
    set_coils: Vec<CoilInput>,
    /// Positions of the bolster nest's sets from its centre, m.
    nest_positions: Vec<SetPosition>,
}

/// Masses of Table 2.1 (reference-wagon.md section 1), kg.
const BOLSTER_MASS: f64 = 596.0;
const CAR_BODY_EMPTY_MASS: f64 = 12_400.0;
const CARGO_MASS: f64 = 58_000.0;
/// The source's resonance figures (reference-wagon.md section 4), Hz.
const SOURCE_EMPTY_HZ: f64 = 5.47;
const SOURCE_LOADED_HZ: f64 = 2.41;

/// The bolster's bounce resonance on the rig from these springs (reference-wagon.md section 4).
#[derive(Serialize)]
struct BounceResonance {
    empty_hz: f64,
    loaded_hz: f64,
    source_empty_hz: f64,
    source_loaded_hz: f64,
    bolster_mass: f64,
    car_body_empty_mass: f64,
    cargo_mass: f64,
}

#[derive(Serialize)]
struct Report {
    wedge_spring: SpringStiffness,
    bolster_nest: SpringStiffness,
    bolster_bounce: BounceResonance,
    inputs: Inputs,
}

fn report() -> Result<Report, CliError> {
    let set = SpringSet::three_piece_bogie();
    let nest = Nest::bolster_nest();
    let failed = |e: SpringError| CliError::Failed(e.to_string());
    let wedge_spring = set.stiffness().map_err(failed)?;
    let bolster_nest = nest.stiffness().map_err(failed)?;
    let bounce = |car_body| {
        bolster_bounce_frequency(bolster_nest.kz, wedge_spring.kz, BOLSTER_MASS, car_body)
            .map_err(failed)
    };
    Ok(Report {
        wedge_spring,
        bolster_nest,
        bolster_bounce: BounceResonance {
            empty_hz: bounce(CAR_BODY_EMPTY_MASS)?,
            loaded_hz: bounce(CAR_BODY_EMPTY_MASS + CARGO_MASS)?,
            source_empty_hz: SOURCE_EMPTY_HZ,
            source_loaded_hz: SOURCE_LOADED_HZ,
            bolster_mass: BOLSTER_MASS,
            car_body_empty_mass: CAR_BODY_EMPTY_MASS,
            cargo_mass: CARGO_MASS,
        },
        inputs: Inputs {
            set_coils: set.coils.iter().map(CoilInput::from).collect(),
            nest_positions: nest.positions,
        },
    })
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let report = report()?;
    if args.json {
        let text = serde_json::to_string_pretty(&report)
            .map_err(|e| CliError::Failed(format!("cannot write JSON: {e}")))?;
        println!("{text}");
    } else {
        print!("{}", table(&report));
    }
    Ok(())
}

fn table(r: &Report) -> String {
    let mut out = String::from(
        "Spring sets of the three-piece bogie (reference-wagon.md section 2, Table 2.2)\n\n\
         A set is an inner and an outer coil in parallel:\n\
         coil     d [mm]  R [mm]      n  H [mm]  E [GPa]    nu\n",
    );
    for (name, c) in ["inner", "outer"].iter().zip(&r.inputs.set_coils) {
        out += &format!(
            "{name:<7}{:>8.1}{:>8.1}{:>7.2}{:>8.1}{:>9.1}{:>6.2}\n",
            c.wire_diameter * 1e3,
            c.mean_radius * 1e3,
            c.active_coils,
            c.height * 1e3,
            c.youngs_modulus * 1e-9,
            c.poisson_ratio
        );
    }
    let positions: Vec<String> = r
        .inputs
        .nest_positions
        .iter()
        .map(|p| format!("({:.0}, {:.0})", p.x * 1e3, p.y * 1e3))
        .collect();
    out += &format!(
        "\nWedge spring: one set. Bolster nest: {} sets at (x, y) [mm] {}\n\
         (an equivalent layout that reproduces the source's bending of the nest).\n\n",
        positions.len(),
        positions.join(", ")
    );
    out += "element         k_z      k_x      k_y  k_theta   k_beta    k_psi\n\
            \x20               [kN/m]   [kN/m]   [kN/m]  [kN m/rad, about y, x, z]\n";
    for (name, k) in [
        ("wedge spring", &r.wedge_spring),
        ("bolster nest", &r.bolster_nest),
    ] {
        out += &format!(
            "{name:<13}{:>8.1}{:>9.1}{:>9.1}{:>9.1}{:>9.1}{:>9.1}\n",
            k.kz / 1e3,
            k.kx / 1e3,
            k.ky / 1e3,
            k.ktheta / 1e3,
            k.kbeta / 1e3,
            k.kpsi / 1e3
        );
    }
    out += "\nk_theta resists rotation about y (longitudinal deformation), k_beta about x\n\
            (lateral deformation), k_psi about the spring axis.\n";
    let b = &r.bolster_bounce;
    out += &format!(
        "\nBolster bounce on the rig, sqrt((2 K_zb + 4 K_zw) / (m_b + 0.5 m_c)) / (2 pi)\n\
         (reference-wagon.md section 4; m_b = {:.0} kg, m_c = {:.0} kg empty, + {:.0} kg cargo):\n\
         \x20 empty  {:.2} Hz (source: {:.2} Hz)\n\
         \x20 loaded {:.2} Hz (source: {:.2} Hz)\n",
        b.bolster_mass,
        b.car_body_empty_mass,
        b.cargo_mass,
        b.empty_hz,
        b.source_empty_hz,
        b.loaded_hz,
        b.source_loaded_hz
    );
    out
}
