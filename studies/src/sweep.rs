//! A sweep of hunting cases over speeds and disturbances (reference-wagon.md section 6,
//! the source's Figure 2.8): the case grid, its deterministic shards, the
//! folder of case files that makes a sweep resumable and mergeable, and the
//! threshold disturbance per speed.
//!
//! A sweep folder holds `sweep.json` (the settings) and `cases/`, one JSON
//! file per finished case, written to a temporary name and renamed, so a
//! killed sweep leaves only whole files. A case file records its model and
//! case; a folder's settings never change (a different sweep is refused).

use crate::hunting::{Analysis, HuntingCase};
use serde::{Deserialize, Serialize};
use std::fs;
use std::path::{Path, PathBuf};

/// What a sweep is: every (speed, disturbance) pair, simulated `duration`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepSettings {
    pub model: String,
    pub duration_s: f64,
    pub speeds_m_per_s: Vec<f64>,
    pub disturbances_m: Vec<f64>,
    /// The model's run-time parameters changed for every case
    /// (`--set NAME=VALUE`, as given).
    #[serde(default)]
    pub set: Vec<String>,
}

/// Largest number of values in a range (a typo like `1..6:0.0005` would
/// otherwise queue ten thousand runs).
const MAX_RANGE_VALUES: usize = 1000;

/// Parses `from..to:step` (inclusive) or a single value, in the unit the
/// caller multiplies by `scale` (1 for m/s, 1e-3 for mm).
pub fn parse_range(text: &str, scale: f64) -> Result<Vec<f64>, String> {
    let number = |s: &str| -> Result<f64, String> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{s}' in '{text}' is not a number"))
    };
    let Some((from, rest)) = text.split_once("..") else {
        return Ok(vec![number(text)? * scale]);
    };
    let (to, step) = rest
        .split_once(':')
        .ok_or_else(|| format!("'{text}': write a range as from..to:step, e.g. 19..24:1"))?;
    let (from, to, step) = (number(from)?, number(to)?, number(step)?);
    if to < from {
        return Err(format!(
            "'{text}': the end {to} is below the start {from}; write the smaller first ({to}..{from}:{step})"
        ));
    }
    if step <= 0.0 {
        return Err(format!("'{text}': the step must be positive, got {step}"));
    }
    // Steps that end within a millionth of a step of `to` reach it.
    let n = ((to - from) / step + 1e-6).floor() as usize;
    if n + 1 > MAX_RANGE_VALUES {
        return Err(format!(
            "'{text}' has {} values, more than {MAX_RANGE_VALUES}: use a coarser step",
            n + 1
        ));
    }
    // Rounded to 1e-9 of the unit so that 19 + 3 x 0.1 is written 19.3.
    Ok((0..=n)
        .map(|i| ((from + i as f64 * step) * 1e9).round() / 1e9 * scale)
        .collect())
}

/// The `i`-th of `count` shares of a sweep's cases (0-based, as Slurm's
/// `--array=0-(N-1)` and Kubernetes' completion index count).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `i/N` with 0 <= i < N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard '{text}': write i/N with 0 <= i < N, e.g. 0/4 .. 3/4");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether case number `k` of the sweep belongs to this shard: round
    /// robin, so shards of a speed-major grid get a mix of speeds (and of
    /// run times).
    pub fn has(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

impl SweepSettings {
    pub fn check(&self) -> Result<(), String> {
        if self.speeds_m_per_s.is_empty() || self.disturbances_m.is_empty() {
            return Err("a sweep needs at least one speed and one disturbance".into());
        }
        Ok(())
    }

    /// Every case, speed-major, in a fixed order (the shards depend on it).
    pub fn cases(&self) -> Vec<HuntingCase> {
        self.speeds_m_per_s
            .iter()
            .flat_map(|&speed| {
                self.disturbances_m
                    .iter()
                    .map(move |&disturbance| HuntingCase {
                        speed,
                        disturbance,
                        duration: self.duration_s,
                    })
            })
            .collect()
    }

    /// The cases of one shard.
    pub fn shard_cases(&self, shard: Shard) -> Vec<HuntingCase> {
        self.cases()
            .into_iter()
            .enumerate()
            .filter(|(k, _)| shard.has(*k))
            .map(|(_, c)| c)
            .collect()
    }
}

/// One finished case, as stored in its file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    pub model: String,
    pub case: HuntingCase,
    pub analysis: Analysis,
    pub steps: usize,
    pub wall_time_s: f64,
}

/// A case whose integration failed: recorded, so that a resumed sweep does
/// not run it again (delete its file to retry it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailedCase {
    pub model: String,
    pub case: HuntingCase,
    /// The solver's report: time, step, worst states.
    pub reason: String,
}

/// A sweep folder (see the module doc).
pub struct SweepDir {
    path: PathBuf,
    pub settings: SweepSettings,
}

fn io_error(path: &Path, e: std::io::Error) -> String {
    format!("{}: {e}", path.display())
}

/// Writes `text` to `path` via a temporary file in the same folder and a
/// rename, so readers see the old file or the whole new one.
fn write_atomically(path: &Path, text: &str) -> Result<(), String> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = path.with_file_name(format!(
        ".{name}.{}.{:?}.tmp",
        std::process::id(),
        std::thread::current().id()
    ));
    fs::write(&tmp, text).map_err(|e| io_error(&tmp, e))?;
    fs::rename(&tmp, path).map_err(|e| io_error(path, e))
}

/// Removes the temporary files a killed run left in `dir` (a writer's
/// process id is in the name; those of running processes are kept, where
/// the system shows which are running).
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let proc = Path::new("/proc");
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !(name.starts_with('.') && name.ends_with(".tmp")) {
            continue;
        }
        let pid = name.rsplit('.').nth(2).and_then(|p| p.parse::<u32>().ok());
        let running = match pid {
            Some(pid) if proc.is_dir() => proc.join(pid.to_string()).exists(),
            _ => true,
        };
        if !running {
            let _ = fs::remove_file(entry.path());
        }
    }
}

const SETTINGS_FILE: &str = "sweep.json";
const CASES: &str = "cases";

impl SweepDir {
    /// Reads the settings of an existing sweep folder.
    pub fn read_settings(path: &Path) -> Result<SweepSettings, String> {
        let file = path.join(SETTINGS_FILE);
        let text = fs::read_to_string(&file).map_err(|e| {
            format!(
                "{} is not a sweep folder (cannot read {SETTINGS_FILE}: {e})",
                path.display()
            )
        })?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))
    }

    /// Opens (or starts) the sweep folder at `path` for `settings`; a folder
    /// holding a different sweep is refused.
    pub fn open(path: &Path, settings: &SweepSettings) -> Result<SweepDir, String> {
        settings.check()?;
        let cases = path.join(CASES);
        fs::create_dir_all(&cases).map_err(|e| io_error(&cases, e))?;
        remove_stale_temporaries(path);
        remove_stale_temporaries(&cases);
        if path.join(SETTINGS_FILE).exists() {
            let old = Self::read_settings(path)?;
            if &old != settings {
                return Err(format!(
                    "{} holds a sweep with other settings ({}); \
                     give another --out, or delete the folder to start over",
                    path.display(),
                    differences(&old, settings)
                ));
            }
        } else {
            let text = serde_json::to_string_pretty(settings).map_err(|e| e.to_string())?;
            write_atomically(&path.join(SETTINGS_FILE), &(text + "\n"))?;
        }
        Ok(SweepDir {
            path: path.to_path_buf(),
            settings: settings.clone(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    fn case_file(&self, case: &HuntingCase) -> PathBuf {
        self.path.join(CASES).join(format!(
            "v{:.3}_d{:.4}mm.json",
            case.speed,
            case.disturbance * 1e3
        ))
    }

    /// The JSON file of `case` at `file`, if it exists, read as `T` whose
    /// model and case are `of(&T)`. A file for another case or model is an
    /// error (the folder was tampered with).
    fn read_case<T: serde::de::DeserializeOwned>(
        &self,
        file: &Path,
        case: &HuntingCase,
        of: impl Fn(&T) -> (&str, &HuntingCase),
    ) -> Result<Option<T>, String> {
        let text = match fs::read_to_string(file) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(io_error(file, e)),
        };
        let value: T =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
        let (model, written_for) = of(&value);
        if model != self.settings.model || written_for != case {
            return Err(format!(
                "{} was written for another case or model ({model} {written_for:?}); delete it \
                 to rerun the case",
                file.display()
            ));
        }
        Ok(Some(value))
    }

    /// The record of a finished case, if its file exists.
    pub fn done(&self, case: &HuntingCase) -> Result<Option<CaseRecord>, String> {
        self.read_case(&self.case_file(case), case, |r: &CaseRecord| {
            (&r.model, &r.case)
        })
    }

    /// Stores a finished case (atomically).
    pub fn store(&self, record: &CaseRecord) -> Result<(), String> {
        let text = serde_json::to_string_pretty(record).map_err(|e| e.to_string())?;
        write_atomically(&self.case_file(&record.case), &(text + "\n"))
    }

    /// The file of a failed case, beside where its record would be.
    pub fn failure_file(&self, case: &HuntingCase) -> PathBuf {
        self.case_file(case).with_extension("failed.json")
    }

    /// The record of a case whose integration failed, if there is one.
    pub fn failed(&self, case: &HuntingCase) -> Result<Option<FailedCase>, String> {
        self.read_case(&self.failure_file(case), case, |f: &FailedCase| {
            (&f.model, &f.case)
        })
    }

    /// Stores a failed case (atomically).
    pub fn store_failure(&self, failed: &FailedCase) -> Result<(), String> {
        let text = serde_json::to_string_pretty(failed).map_err(|e| e.to_string())?;
        write_atomically(&self.failure_file(&failed.case), &(text + "\n"))
    }

    /// Whether a case has been run: finished or failed.
    pub fn has_run(&self, case: &HuntingCase) -> Result<bool, String> {
        Ok(self.done(case)?.is_some() || self.failed(case)?.is_some())
    }

    /// Every case of the sweep in case order: the finished ones' records,
    /// the failed ones, and the cases not run yet.
    pub fn collect(&self) -> Result<Collected, String> {
        let mut all = Collected::default();
        for case in self.settings.cases() {
            if let Some(r) = self.done(&case)? {
                all.finished.push(r);
            } else if let Some(f) = self.failed(&case)? {
                all.failed.push(f);
            } else {
                all.missing.push(case);
            }
        }
        Ok(all)
    }
}

/// A sweep folder's cases by outcome ([`SweepDir::collect`]).
#[derive(Debug, Default)]
pub struct Collected {
    pub finished: Vec<CaseRecord>,
    pub failed: Vec<FailedCase>,
    pub missing: Vec<HuntingCase>,
}

/// The settings that differ, for the refusal message.
fn differences(old: &SweepSettings, new: &SweepSettings) -> String {
    let mut d = Vec::new();
    if old.model != new.model {
        d.push(format!("model {} there, {} asked", old.model, new.model));
    }
    if old.duration_s != new.duration_s {
        d.push(format!(
            "duration {} s there, {} s asked",
            old.duration_s, new.duration_s
        ));
    }
    if old.speeds_m_per_s != new.speeds_m_per_s {
        d.push(format!(
            "speeds {:?} m/s there, {:?} asked",
            old.speeds_m_per_s, new.speeds_m_per_s
        ));
    }
    if old.disturbances_m != new.disturbances_m {
        d.push(format!(
            "disturbances {:?} m there, {:?} asked",
            old.disturbances_m, new.disturbances_m
        ));
    }
    if old.set != new.set {
        d.push(format!("--set {:?} there, {:?} asked", old.set, new.set));
    }
    d.join("; ")
}

/// The hunting threshold at one speed: between the largest decaying case
/// below the smallest hunting one and that hunting case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Threshold {
    pub speed_m_per_s: f64,
    pub largest_decaying_m: Option<f64>,
    pub smallest_hunting_m: Option<f64>,
    /// Midpoint of the two, when both exist.
    pub threshold_m: Option<f64>,
    /// Every case above the smallest hunting one hunts too.
    pub monotonic: bool,
}

/// Thresholds per speed, from the records of a whole sweep.
pub fn thresholds(settings: &SweepSettings, records: &[CaseRecord]) -> Vec<Threshold> {
    settings
        .speeds_m_per_s
        .iter()
        .map(|&speed| {
            let mut at: Vec<(f64, bool)> = records
                .iter()
                .filter(|r| r.case.speed == speed)
                .map(|r| (r.case.disturbance, r.analysis.hunting))
                .collect();
            at.sort_by(|a, b| a.0.total_cmp(&b.0));
            let first_hunting = at.iter().position(|c| c.1);
            let smallest_hunting_m = first_hunting.map(|i| at[i].0);
            let below = &at[..first_hunting.unwrap_or(at.len())];
            let largest_decaying_m = below.last().map(|c| c.0);
            Threshold {
                speed_m_per_s: speed,
                largest_decaying_m,
                smallest_hunting_m,
                threshold_m: largest_decaying_m
                    .zip(smallest_hunting_m)
                    .map(|(a, b)| 0.5 * (a + b)),
                monotonic: at[first_hunting.unwrap_or(at.len())..].iter().all(|c| c.1),
            }
        })
        .collect()
}

/// `bifurcation.csv`: one row per case (an empty frequency when none was found).
pub fn bifurcation_csv(records: &[CaseRecord]) -> String {
    let mut text = String::from(
        "speed [m/s],disturbance [mm],amplitude [mm],hunting,last_second_amplitude [mm],\
         frequency [Hz],peak_lateral_velocity [mm/s],flange_contact_share\n",
    );
    for r in records {
        let a = &r.analysis;
        text += &format!(
            "{},{},{},{},{},{},{},{}\n",
            r.case.speed,
            r.case.disturbance * 1e3,
            a.amplitude_m * 1e3,
            u8::from(a.hunting),
            a.last_second_amplitude_m * 1e3,
            a.frequency_hz.map(|f| f.to_string()).unwrap_or_default(),
            a.peak_lateral_velocity_m_per_s * 1e3,
            a.flange_contact_share
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> SweepSettings {
        SweepSettings {
            model: "empty-wagon".into(),
            duration_s: 1.0,
            speeds_m_per_s: vec![19.0, 20.0],
            disturbances_m: vec![1e-3, 2e-3, 3e-3],
            set: vec!["side_frame_brace_stiffness=1MN/m".into()],
        }
    }

    fn record(speed: f64, disturbance: f64, hunting: bool) -> CaseRecord {
        CaseRecord {
            model: "empty-wagon".into(),
            case: HuntingCase {
                speed,
                disturbance,
                duration: 1.0,
            },
            analysis: Analysis {
                amplitude_m: 0.0,
                last_second_amplitude_m: 0.0,
                previous_window_amplitude_m: None,
                hunting,
                frequency_hz: None,
                peak_lateral_velocity_m_per_s: 0.0,
                flange_contact_share: 0.0,
                window_s: 1.0,
            },
            steps: 1,
            wall_time_s: 0.0,
        }
    }

    #[test]
    fn ranges_are_inclusive_and_bad_ones_say_how_to_write_them() {
        assert_eq!(parse_range("19..24:1", 1.0).unwrap().len(), 6);
        let d = parse_range("1..6:0.5", 1e-3).unwrap();
        assert_eq!(d.len(), 11);
        assert_eq!(d[10], 6e-3);
        assert_eq!(parse_range("1.5", 1e-3).unwrap(), vec![1.5e-3]);
        assert!(parse_range("24..19:1", 1.0)
            .unwrap_err()
            .contains("write the smaller first (19..24:1)"));
        assert!(parse_range("1..2:0", 1.0).unwrap_err().contains("positive"));
        assert!(parse_range("1..2", 1.0)
            .unwrap_err()
            .contains("from..to:step"));
        assert!(parse_range("1..x:1", 1.0)
            .unwrap_err()
            .contains("not a number"));
        assert!(parse_range("1..6:0.0001", 1.0)
            .unwrap_err()
            .contains("coarser"));
    }

    #[test]
    fn a_folder_refuses_a_sweep_with_other_parameters() {
        let dir = std::env::temp_dir().join(format!("sweep-set-{}", std::process::id()));
        fs::remove_dir_all(&dir).ok();
        let s = settings();
        SweepDir::open(&dir, &s).unwrap();
        SweepDir::open(&dir, &s).unwrap();
        let other = SweepSettings { set: vec![], ..s };
        let e = SweepDir::open(&dir, &other).err().unwrap();
        assert!(
            e.contains("--set [\"side_frame_brace_stiffness=1MN/m\"] there"),
            "{e}"
        );
        fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn shards_partition_the_cases() {
        assert_eq!(Shard::parse("1/3").unwrap(), Shard { index: 1, count: 3 });
        for bad in ["3/2", "2/2", "1/0", "a/2", "1"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        let s = settings();
        let mut all: Vec<HuntingCase> = (0..4)
            .flat_map(|i| s.shard_cases(Shard { index: i, count: 4 }))
            .collect();
        assert_eq!(all.len(), 6);
        let key = |c: &HuntingCase| (c.speed, c.disturbance);
        all.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
        assert_eq!(all, s.cases());
    }

    #[test]
    fn the_threshold_lies_between_the_largest_decaying_and_smallest_hunting_case() {
        let s = settings();
        let records = [
            record(19.0, 1e-3, false),
            record(19.0, 2e-3, false),
            record(19.0, 3e-3, true),
            record(20.0, 1e-3, false),
            record(20.0, 2e-3, true),
            record(20.0, 3e-3, false),
        ];
        let t = thresholds(&s, &records);
        assert_eq!(t[0].threshold_m, Some(2.5e-3));
        assert!(t[0].monotonic);
        assert_eq!(t[1].smallest_hunting_m, Some(2e-3));
        assert_eq!(t[1].largest_decaying_m, Some(1e-3));
        assert!(!t[1].monotonic);
    }
}
