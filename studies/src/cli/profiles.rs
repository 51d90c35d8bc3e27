//! `wagon profiles`: the contact geometry of a wheel and rail profile pair
//! (reference-wagon.md section 5): a table against the wheelset's lateral displacement
//! (rolling-radius difference, contact angles, contact positions, number
//! of patches, and for a yawed wheelset the contacts' lead ahead of the
//! axle), the equivalent conicity against the amplitude (EN 15302:
//! harmonic linearisation and the Klingel wavelength), `summary.json` and
//! plots.
//!
//! The table is computed by the virtual penetration method (the rigid pose
//! lowered by the static penetration under `--wheel-load`), so that
//! two-point contact shows as two patches.

use std::path::{Path, PathBuf};

use runtime::wheel_rail::conicity::{
    contact_lead, contact_table_to_edge, rigid_contact, static_penetration, DeltaR, TableEnd,
    TableRow, WheelRow,
};
use runtime::wheel_rail::{
    read_rail, read_wheel, s1002, uic60, ContactParameters, RailProfile, Side, TrackLayout,
    WheelProfile, WheelRailElement,
};
use serde::Serialize;

use super::output::{Column, OutputDir};
use super::CliError;
use crate::flange::first_flange_contact;
use crate::plot::{self, PlotSpec, Series};
use crate::units;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Wheel profile: S1002 or a file (.prw SIMPACK, two-column y z text in mm).
    #[arg(long, default_value = "S1002")]
    pub wheel: String,
    /// Rail profile: UIC60 or a file (.prr SIMPACK, .ban MiniProf, y z text), upright.
    #[arg(long, default_value = "UIC60")]
    pub rail: String,
    /// Rail inclination toward the track centre (tan), e.g. 1/40; 0 for pre-inclined files.
    #[arg(long, default_value = "1/40", value_parser = units::ratio)]
    pub inclination: f64,
    /// Track gauge, measured 14 mm below the rail top.
    #[arg(long, default_value = "1435mm", value_parser = units::length)]
    pub gauge: f64,
    /// Distance between the wheels' flange backs.
    #[arg(long, default_value = "1360mm", value_parser = units::length)]
    pub flange_back: f64,
    /// Nominal wheel radius at the tread datum.
    #[arg(long, default_value = "475mm", value_parser = units::length)]
    pub wheel_radius: f64,
    /// Wheel load setting the virtual penetration (the static one under this load).
    #[arg(long, default_value = "50kN", value_parser = units::force)]
    pub wheel_load: f64,
    /// Yaw of the wheelset (its angle of attack, positive turning its nose
    /// to the left), for the contact points' lead ahead of the axle.
    #[arg(long, allow_hyphen_values = true, default_value = "0mrad", value_parser = units::angle)]
    pub yaw: f64,
    /// Yaw added per millimetre of lateral displacement (a curving
    /// wheelset's angle of attack grows as it runs toward its flange).
    #[arg(long, allow_hyphen_values = true, default_value = "0mrad", value_parser = units::angle)]
    pub yaw_per_mm: f64,
    /// Largest lateral displacement of the table (both directions).
    #[arg(long, default_value = "9mm", value_parser = units::length)]
    pub max_displacement: f64,
    /// Output folder (created if needed).
    #[arg(long)]
    pub out: PathBuf,
}

/// Lateral step of the table [m].
const STEP: f64 = 0.05e-3;
/// Amplitude at which the conicity is summarised (EN 15302 reference, 3 mm).
const SUMMARY_AMPLITUDE: f64 = 3e-3;

#[derive(Serialize)]
struct Summary {
    wheel: String,
    rail: String,
    inclination: f64,
    gauge_m: f64,
    flange_back_spacing_m: f64,
    wheel_radius_m: f64,
    wheel_load_n: f64,
    virtual_penetration_m: f64,
    /// Half the distance between the contact points of the centred wheelset.
    contact_half_distance_m: f64,
    /// Equivalent conicity at 3 mm amplitude, Klingel wavelength method.
    conicity_3mm_klingel: f64,
    /// Equivalent conicity at 3 mm amplitude, harmonic linearisation.
    conicity_3mm_harmonic: f64,
    /// Smallest lateral displacement with flange contact (contact angle > 45 deg)
    /// of the leading wheel, to the left (+y) and to the right (-y).
    flange_contact_left_m: Option<f64>,
    flange_contact_right_m: Option<f64>,
    /// Lateral displacements (y >= 0) where the left wheel has two patches.
    two_point_left_m: Vec<f64>,
    /// The table's range: it ends short of --max-displacement where a
    /// wheel leaves the rail (`table_end_note` says where and why).
    table_from_m: f64,
    table_to_m: f64,
    table_end_note: Option<String>,
    /// The wheelset's yaw at y = 0 and its growth per metre of y (the
    /// table's `contact_lead_*` columns).
    yaw_rad: f64,
    yaw_per_m_rad: f64,
}

/// Where the table stopped short of the range asked for, in words.
fn end_note(end: &TableEnd) -> String {
    let at = |y: Option<f64>| y.map(|y| format!("{:.2} mm", y * 1e3));
    let sides: Vec<String> = [at(end.below), at(end.above)]
        .into_iter()
        .flatten()
        .collect();
    format!(
        "the table ends where contact does, at y = {}: {}",
        sides.join(" and "),
        end.reason
    )
}

fn wheel_profile(name: &str) -> Result<WheelProfile, CliError> {
    if name.eq_ignore_ascii_case("S1002") {
        return Ok(s1002());
    }
    read_wheel(Path::new(name)).map_err(|e| {
        CliError::BadInput(format!(
            "--wheel: {e} (or give S1002 for the built-in profile)"
        ))
    })
}

fn rail_profile(name: &str) -> Result<RailProfile, CliError> {
    if name.eq_ignore_ascii_case("UIC60") {
        return Ok(uic60());
    }
    read_rail(Path::new(name)).map_err(|e| {
        CliError::BadInput(format!(
            "--rail: {e} (or give UIC60 for the built-in profile)"
        ))
    })
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if !(args.max_displacement > 0.0 && args.max_displacement <= 0.03) {
        return Err(CliError::BadInput(format!(
            "--max-displacement {} mm must be in 0..30 mm",
            args.max_displacement * 1e3
        )));
    }
    let yaw = |y: f64| args.yaw + args.yaw_per_mm * 1e3 * y;
    let widest = yaw(args.max_displacement)
        .abs()
        .max(yaw(-args.max_displacement).abs());
    if !(widest <= 0.1) {
        return Err(CliError::BadInput(format!(
            "--yaw {} mrad, --yaw-per-mm {} mrad: the yaw reaches {:.0} mrad over the table;              keep it within 100 mrad",
            args.yaw * 1e3,
            args.yaw_per_mm * 1e3,
            widest * 1e3
        )));
    }
    let layout = TrackLayout {
        gauge: args.gauge,
        inclination: args.inclination,
        flange_back_spacing: args.flange_back,
        wheel_radius: args.wheel_radius,
        ..TrackLayout::default()
    };
    let wheel = wheel_profile(&args.wheel)?;
    let rail = rail_profile(&args.rail)?;
    let element = WheelRailElement::new(&wheel, &rail, layout, ContactParameters::default())
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    let failed = |e: runtime::wheel_rail::ContactError| CliError::Failed(e.to_string());
    let penetration = static_penetration(&element, args.wheel_load).map_err(failed)?;
    let steps = (2.0 * args.max_displacement / STEP).round() as usize;
    let contact = contact_table_to_edge(&element, args.max_displacement, steps, penetration)
        .map_err(failed)?;
    let table = contact.rows;
    let note = contact.ends.as_ref().map(end_note);
    if let Some(note) = &note {
        eprintln!("wagon profiles: {note}");
    }
    let centre_index = table.iter().position(|r| r.lateral >= -1e-15).unwrap_or(0);
    let centre = &table[centre_index];
    let e0 = 0.5 * (centre.left.lateral - centre.right.lateral);
    let delta_r = DeltaR::from_table(&table).map_err(failed)?;

    // Conicity against amplitude, as far as the table reaches both ways.
    let reach = delta_r.max_amplitude().min(args.max_displacement);
    let amplitudes: Vec<f64> = (1..=(reach / 0.25e-3 + 1e-9) as usize)
        .map(|k| k as f64 * 0.25e-3)
        .collect();
    let mut klingel = Vec::with_capacity(amplitudes.len());
    let mut harmonic = Vec::with_capacity(amplitudes.len());
    for &a in &amplitudes {
        klingel.push(
            delta_r
                .klingel_conicity(a, e0, args.wheel_radius)
                .map_err(failed)?,
        );
        harmonic.push(delta_r.harmonic_conicity(a).map_err(failed)?);
    }
    let at_3mm = |f: &dyn Fn(f64) -> Result<f64, runtime::wheel_rail::ContactError>| {
        if args.max_displacement < SUMMARY_AMPLITUDE {
            Err(CliError::BadInput(
                "--max-displacement must be at least 3 mm for the conicity at 3 mm".into(),
            ))
        } else if reach < SUMMARY_AMPLITUDE {
            Err(CliError::Failed(format!(
                "contact reaches only {:.2} mm, short of the 3 mm of the conicity summary ({})",
                reach * 1e3,
                note.as_deref().unwrap_or("")
            )))
        } else {
            f(SUMMARY_AMPLITUDE).map_err(failed)
        }
    };
    let conicity_3mm_klingel = at_3mm(&|a| delta_r.klingel_conicity(a, e0, args.wheel_radius))?;
    let conicity_3mm_harmonic = at_3mm(&|a| delta_r.harmonic_conicity(a))?;

    let out = OutputDir::create(&args.out)?;
    write_table(&out, &element, &table, &yaw)?;
    let mm: Vec<f64> = amplitudes.iter().map(|a| a * 1e3).collect();
    out.write_csv(
        "conicity.csv",
        &[
            Column {
                name: "amplitude",
                unit: "mm",
                values: &mm,
            },
            Column {
                name: "conicity_klingel",
                unit: "",
                values: &klingel,
            },
            Column {
                name: "conicity_harmonic",
                unit: "",
                values: &harmonic,
            },
        ],
    )?;
    let (flange_contact_left_m, flange_contact_right_m) = first_flange_contact(&table);
    let summary = Summary {
        wheel: wheel.name.clone(),
        rail: rail.name.clone(),
        inclination: args.inclination,
        gauge_m: args.gauge,
        flange_back_spacing_m: args.flange_back,
        wheel_radius_m: args.wheel_radius,
        wheel_load_n: args.wheel_load,
        virtual_penetration_m: penetration,
        contact_half_distance_m: e0,
        conicity_3mm_klingel,
        conicity_3mm_harmonic,
        flange_contact_left_m,
        flange_contact_right_m,
        two_point_left_m: table[centre_index..]
            .iter()
            .filter(|r| r.left.patches >= 2)
            .map(|r| r.lateral)
            .collect(),
        table_from_m: table[0].lateral,
        table_to_m: table[table.len() - 1].lateral,
        table_end_note: note.clone(),
        yaw_rad: args.yaw,
        yaw_per_m_rad: args.yaw_per_mm * 1e3,
    };
    out.write_json("summary.json", &summary)?;
    plots(&out, &element, &table, &summary, &mm, &klingel, &harmonic)?;
    println!(
        "{} on {} at {}: equivalent conicity at 3 mm {:.3} (Klingel), {:.3} (harmonic); \
         flange contact from y = {} mm; results in {}",
        summary.wheel,
        summary.rail,
        args.inclination,
        conicity_3mm_klingel,
        conicity_3mm_harmonic,
        summary
            .flange_contact_left_m
            .map_or("-".to_string(), |y| format!("{:.2}", y * 1e3)),
        out.path().display()
    );
    Ok(())
}

fn write_table(
    out: &OutputDir,
    element: &WheelRailElement,
    table: &[TableRow],
    yaw: &dyn Fn(f64) -> f64,
) -> Result<(), CliError> {
    let col = |f: &dyn Fn(&TableRow) -> f64| table.iter().map(f).collect::<Vec<f64>>();
    let profile = element.geometry().wheel_profile();
    // The lead of the most loaded patch, from the wheel profile's slope there.
    let lead = |r: &TableRow, side: Side, w: &WheelRow| {
        let slope = profile.eval(w.wheel_s).map_or(0.0, |p| p.slope);
        contact_lead(side, w.rolling_radius, slope, yaw(r.lateral)) * 1e3
    };
    let yaw_mrad = col(&|r| yaw(r.lateral) * 1e3);
    let lead_l = col(&|r| lead(r, Side::Left, &r.left));
    let lead_r = col(&|r| lead(r, Side::Right, &r.right));
    let y = col(&|r| r.lateral * 1e3);
    let dr = col(&|r| r.delta_r * 1e3);
    let roll = col(&|r| r.roll * 1e3);
    let angle_l = col(&|r| r.left.angle);
    let angle_r = col(&|r| r.right.angle);
    let wheel_l = col(&|r| r.left.wheel_s * 1e3);
    let wheel_r = col(&|r| r.right.wheel_s * 1e3);
    let rail_l = col(&|r| r.left.rail_v * 1e3);
    let rail_r = col(&|r| r.right.rail_v * 1e3);
    let patches_l = col(&|r| r.left.patches as f64);
    let patches_r = col(&|r| r.right.patches as f64);
    let flange_l = col(&|r| f64::from(u8::from(r.left.flange)));
    let flange_r = col(&|r| f64::from(u8::from(r.right.flange)));
    out.write_csv(
        "contact_table.csv",
        &[
            Column {
                name: "lateral_displacement",
                unit: "mm",
                values: &y,
            },
            Column {
                name: "rolling_radius_difference",
                unit: "mm",
                values: &dr,
            },
            Column {
                name: "roll",
                unit: "mrad",
                values: &roll,
            },
            Column {
                name: "contact_angle_left",
                unit: "rad",
                values: &angle_l,
            },
            Column {
                name: "contact_angle_right",
                unit: "rad",
                values: &angle_r,
            },
            Column {
                name: "wheel_position_left",
                unit: "mm",
                values: &wheel_l,
            },
            Column {
                name: "wheel_position_right",
                unit: "mm",
                values: &wheel_r,
            },
            Column {
                name: "rail_position_left",
                unit: "mm",
                values: &rail_l,
            },
            Column {
                name: "rail_position_right",
                unit: "mm",
                values: &rail_r,
            },
            Column {
                name: "patches_left",
                unit: "",
                values: &patches_l,
            },
            Column {
                name: "patches_right",
                unit: "",
                values: &patches_r,
            },
            Column {
                name: "flange_left",
                unit: "",
                values: &flange_l,
            },
            Column {
                name: "flange_right",
                unit: "",
                values: &flange_r,
            },
            Column {
                name: "yaw",
                unit: "mrad",
                values: &yaw_mrad,
            },
            Column {
                name: "contact_lead_left",
                unit: "mm",
                values: &lead_l,
            },
            Column {
                name: "contact_lead_right",
                unit: "mm",
                values: &lead_r,
            },
        ],
    )?;
    Ok(())
}

/// The left wheel's surface in the track cross-section at lateral
/// displacement `y` in rigid contact, and the left rail, in mm.
fn profiles_in_contact(
    element: &WheelRailElement,
    y: f64,
) -> Result<[(Vec<f64>, Vec<f64>); 2], CliError> {
    let g = element.geometry();
    let layout = g.layout();
    let pose = rigid_contact(g, y).map_err(|e| CliError::Failed(e.to_string()))?;
    let (sin, cos) = pose.roll.sin_cos();
    let w = g.wheel_profile();
    let (mut wy, mut wz) = (Vec::new(), Vec::new());
    for (i, f) in w.values().enumerate().step_by(5) {
        let s = w.start() + i as f64 * runtime::wheel_rail::profile::SAMPLE_STEP;
        let eta = g.wheel_datum() + s;
        let zeta = -(layout.wheel_radius + f);
        wy.push((y + eta * cos - zeta * sin) * 1e3);
        wz.push((layout.wheel_radius + pose.vertical + eta * sin + zeta * cos) * 1e3);
    }
    let r = g.placed_rail();
    let (mut ry, mut rz) = (Vec::new(), Vec::new());
    for (i, z) in r.values().enumerate().step_by(5) {
        let v = r.start() + i as f64 * runtime::wheel_rail::profile::SAMPLE_STEP;
        ry.push((0.5 * layout.gauge + v) * 1e3);
        rz.push(z * 1e3);
    }
    Ok([(wy, wz), (ry, rz)])
}

#[allow(clippy::too_many_arguments)]
fn plots(
    out: &OutputDir,
    element: &WheelRailElement,
    table: &[TableRow],
    summary: &Summary,
    amplitude_mm: &[f64],
    klingel: &[f64],
    harmonic: &[f64],
) -> Result<(), CliError> {
    let y: Vec<f64> = table.iter().map(|r| r.lateral * 1e3).collect();
    let dr: Vec<f64> = table.iter().map(|r| r.delta_r * 1e3).collect();
    let angle_l: Vec<f64> = table.iter().map(|r| r.left.angle.to_degrees()).collect();
    let angle_r: Vec<f64> = table.iter().map(|r| r.right.angle.to_degrees()).collect();
    plot::lines(
        &out.file("delta_r.png"),
        &PlotSpec {
            title: "Rolling-radius difference",
            x_label: "lateral displacement y [mm]",
            y_label: "r_left - r_right [mm]",
            series: &[Series {
                name: "Delta r",
                x: &y,
                y: &dr,
            }],
        },
    )?;
    plot::lines(
        &out.file("contact_angle.png"),
        &PlotSpec {
            title: "Contact angles (most loaded patch)",
            x_label: "lateral displacement y [mm]",
            y_label: "contact angle [deg]",
            series: &[
                Series {
                    name: "left wheel",
                    x: &y,
                    y: &angle_l,
                },
                Series {
                    name: "right wheel",
                    x: &y,
                    y: &angle_r,
                },
            ],
        },
    )?;
    plot::lines(
        &out.file("conicity.png"),
        &PlotSpec {
            title: "Equivalent conicity (EN 15302)",
            x_label: "amplitude [mm]",
            y_label: "equivalent conicity [-]",
            series: &[
                Series {
                    name: "Klingel wavelength",
                    x: amplitude_mm,
                    y: klingel,
                },
                Series {
                    name: "harmonic linearisation",
                    x: amplitude_mm,
                    y: harmonic,
                },
            ],
        },
    )?;
    let centred = profiles_in_contact(element, 0.0)?;
    let flange_y = summary.flange_contact_left_m.unwrap_or(0.0);
    let flanging = profiles_in_contact(element, flange_y)?;
    let flange_name = format!("wheel at y = {:.2} mm (flange contact)", flange_y * 1e3);
    plot::lines(
        &out.file("profiles_in_contact.png"),
        &PlotSpec {
            title: "Left wheel on the left rail (rigid contact)",
            x_label: "track lateral position y [mm]",
            y_label: "height [mm]",
            series: &[
                Series {
                    name: "rail",
                    x: &centred[1].0,
                    y: &centred[1].1,
                },
                Series {
                    name: "wheel at y = 0",
                    x: &centred[0].0,
                    y: &centred[0].1,
                },
                Series {
                    name: &flange_name,
                    x: &flanging[0].0,
                    y: &flanging[0].1,
                },
            ],
        },
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(out: PathBuf) -> Args {
        Args {
            wheel: "S1002".into(),
            rail: "UIC60".into(),
            inclination: 1.0 / 40.0,
            gauge: 1.435,
            flange_back: 1.360,
            wheel_radius: 0.475,
            wheel_load: 50e3,
            yaw: 0.0,
            yaw_per_mm: 0.0,
            max_displacement: 9e-3,
            out,
        }
    }

    /// The command writes its table, summary and plots, with the flange
    /// onset of reference-wagon.md section 5 (about 6-7 mm) on both sides.
    #[test]
    fn writes_results() {
        let out = std::env::temp_dir().join(format!("wagon-profiles-{}", std::process::id()));
        run(&args(out.clone())).unwrap();
        for f in [
            "contact_table.csv",
            "conicity.csv",
            "summary.json",
            "delta_r.png",
            "contact_angle.png",
            "conicity.png",
            "profiles_in_contact.png",
        ] {
            assert!(out.join(f).is_file(), "{f}");
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let onset = summary["flange_contact_left_m"].as_f64().unwrap();
        assert!(onset > 6e-3 && onset < 7e-3, "{onset}");
        // The profiles are symmetric: the same onset to the right.
        let right = summary["flange_contact_right_m"].as_f64().unwrap();
        assert!((right - onset).abs() < 1e-12, "{right}");
        std::fs::remove_dir_all(&out).unwrap();
    }

    /// A wheelset yawed to the left by 5 mrad, 0.5 mrad more per mm: on its
    /// left flange (y = 8 mm, 9 mrad) the left contact leads by r tan(gamma)
    /// tan(yaw), some 6 mm at 54 deg up the flange root, the right one on its
    /// tread (about 1 deg) by a fraction of a millimetre.
    #[test]
    fn a_yawed_wheelset_s_flange_contact_leads() {
        let out = std::env::temp_dir().join(format!("wagon-profiles-yaw-{}", std::process::id()));
        let mut a = args(out.clone());
        a.yaw = 5e-3;
        a.yaw_per_mm = 0.5e-3;
        run(&a).unwrap();
        let text = std::fs::read_to_string(out.join("contact_table.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |name: &str| header.iter().position(|h| h.starts_with(name)).unwrap();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let row = rows
            .iter()
            .find(|r| (r[col("lateral_displacement")] - 8.0).abs() < 1e-6)
            .unwrap();
        assert!((row[col("yaw")] - 9.0).abs() < 1e-9);
        let (left, right) = (
            row[col("contact_lead_left")],
            row[col("contact_lead_right")],
        );
        let angle = row[col("contact_angle_left")];
        let expected = 475.0 * angle.tan() * 9e-3f64.tan();
        assert!(
            angle > std::f64::consts::FRAC_PI_4,
            "on the flange: {angle} rad"
        );
        assert!(
            (left - expected).abs() < 0.1 * expected,
            "{left} mm against {expected} mm"
        );
        assert!(right.abs() < 0.5, "{right} mm");
        std::fs::remove_dir_all(&out).unwrap();
    }

    #[test]
    fn bad_profile_file_is_bad_input() {
        let mut a = args(std::env::temp_dir().join("wagon-profiles-unused"));
        a.wheel = "/nonexistent/wheel.prw".into();
        let e = run(&a).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("S1002"), "{e}");
    }
}
