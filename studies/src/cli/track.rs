//! The track's irregularities as a run takes them (`--irregularities`,
//! `--irregularity-spectrum`): read or generated, placed ahead of the
//! settled wagon, and registered for the model's wheel/rail law
//! (`runtime::track::irregularity`).

use super::CliError;
use crate::hunting::SETTLING_TIME;
use crate::units;
use crate::vehicle::{HuntingVehicle, LEADING_WHEELSET_X};
use runtime::track::irregularity::{register, Sample, CSV_HEADER};
use runtime::track::{Irregularity, Spectrum};
use std::path::PathBuf;

/// The published spectra a track can be generated from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SpectrumArg {
    /// ORE B176 (ERRI), low level: good track.
    ErriLow,
    /// ORE B176 (ERRI), high level: poor track.
    ErriHigh,
}

/// Wavelengths the generated irregularities cover [m] (EN 13848's D1 and
/// D2 bands: 3-70 m, and on to 100 m).
pub const WAVELENGTHS: [f64; 2] = [3.0, 100.0];
/// Spacing of the generated samples [m].
pub const SAMPLE_STEP: f64 = 0.25;
/// Length over which the irregularities fade in at their start and out at
/// their end (a half cosine), so that the wagon meets no step [m].
pub const FADE: f64 = 20.0;

#[derive(clap::Args, Debug, Default)]
pub struct TrackArgs {
    /// Measured irregularities: a CSV file with the columns
    /// distance_m,alignment_m,level_m,cross_level_m,gauge_m, its first
    /// sample just ahead of the settled wagon's leading wheelset, faded in
    /// and out over 20 m.
    #[arg(
        long,
        value_name = "FILE.csv",
        conflicts_with = "irregularity_spectrum"
    )]
    pub irregularities: Option<PathBuf>,
    /// Irregularities generated from a spectrum (alignment, vertical
    /// level, cross level and gauge, wavelengths 3-100 m), from the same
    /// place on.
    #[arg(long, value_enum)]
    pub irregularity_spectrum: Option<SpectrumArg>,
    /// Seed of the generated irregularities: the same seed, the same track.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Length of the generated irregularities.
    #[arg(long, value_parser = units::length, default_value = "2km")]
    pub irregularity_length: f64,
}

impl TrackArgs {
    /// The irregularities asked for, in words for summary.json (none for
    /// smooth track).
    pub fn describe(&self) -> Option<String> {
        match (&self.irregularities, self.irregularity_spectrum) {
            (Some(path), _) => Some(format!("file {}", path.display())),
            (None, Some(s)) => Some(format!(
                "{s:?} spectrum, seed {}, {} m",
                self.seed, self.irregularity_length
            )),
            (None, None) => None,
        }
    }

    fn table(&self) -> Result<Option<Irregularity>, CliError> {
        if let Some(path) = &self.irregularities {
            let text = std::fs::read_to_string(path).map_err(|e| {
                CliError::BadInput(format!("--irregularities {}: {e}", path.display()))
            })?;
            return Irregularity::from_csv(&text).map(Some).map_err(|e| {
                CliError::BadInput(format!(
                    "--irregularities {}: {e} (the columns are {CSV_HEADER})",
                    path.display()
                ))
            });
        }
        let Some(spectrum) = self.irregularity_spectrum else {
            return Ok(None);
        };
        let spectrum = match spectrum {
            SpectrumArg::ErriLow => Spectrum::ErriLow,
            SpectrumArg::ErriHigh => Spectrum::ErriHigh,
        };
        if !(self.irregularity_length >= 2.0 * WAVELENGTHS[1] && self.irregularity_length <= 1e5) {
            return Err(CliError::BadInput(format!(
                "--irregularity-length {} m: give 200 m to 100 km",
                self.irregularity_length
            )));
        }
        Irregularity::from_spectrum(
            spectrum,
            self.irregularity_length,
            SAMPLE_STEP,
            WAVELENGTHS,
            self.seed,
        )
        .map(Some)
        .map_err(|e| CliError::BadInput(format!("--irregularity-spectrum: {e}")))
    }

    /// Registers the irregularities for `vehicle` at `speed`, their
    /// distance 0 where the leading wheelset is at the end of settling, so
    /// that settling is on smooth track, faded in and out over [`FADE`].
    pub fn apply(&self, vehicle: &mut dyn HuntingVehicle, speed: f64) -> Result<(), CliError> {
        let Some(table) = self.table()? else {
            return Ok(());
        };
        let start = speed * SETTLING_TIME + LEADING_WHEELSET_X;
        let samples = table.samples();
        let (first, last) = (samples[0].distance, samples[samples.len() - 1].distance);
        let fade = |s: f64| {
            let d = ((s - first).min(last - s) / FADE).clamp(0.0, 1.0);
            0.5 - 0.5 * (std::f64::consts::PI * d).cos()
        };
        let shifted: Vec<Sample> = samples
            .iter()
            .map(|s| {
                let f = fade(s.distance);
                Sample {
                    distance: s.distance - first + start,
                    alignment: f * s.alignment,
                    level: f * s.level,
                    cross_level: f * s.cross_level,
                    gauge: f * s.gauge,
                }
            })
            .collect();
        let table = Irregularity::new(shifted).map_err(|e| CliError::Failed(e.to_string()))?;
        vehicle
            .set_parameter("irregularity_table", register(table))
            .map_err(|e| CliError::BadInput(format!("--irregularities: {e}")))
    }
}
