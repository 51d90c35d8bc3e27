//! Where a command's results go: an output folder with CSV tables (a header
//! of named columns with units), `summary.json`, plots; and a progress bar
//! for runs that take longer than a second.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;
use std::fmt;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Why results could not be written.
#[derive(Debug)]
pub enum OutputError {
    /// The results folder could not be made.
    CreateFolder {
        path: PathBuf,
        error: std::io::Error,
    },
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    /// Columns of one table differ in length.
    ColumnLength {
        file: String,
        column: String,
        len: usize,
        expected: usize,
    },
    /// A column name or unit that would break the CSV header.
    BadHeader(String),
    /// NaN or infinity in a column: a failed run should say so, not write it.
    NotFinite {
        file: String,
        column: String,
        row: usize,
    },
    Json(String),
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OutputError::CreateFolder { path, error } => write!(
                f,
                "cannot create the results folder {}: {error}; give --out a folder that can be written",
                path.display()
            ),
            OutputError::Io { path, error } => write!(f, "{}: {error}", path.display()),
            OutputError::ColumnLength {
                file,
                column,
                len,
                expected,
            } => write!(
                f,
                "{file}: column '{column}' has {len} rows, the first column {expected}"
            ),
            OutputError::BadHeader(h) => {
                write!(
                    f,
                    "CSV header '{h}' must not contain commas, quotes or newlines"
                )
            }
            OutputError::NotFinite { file, column, row } => {
                write!(f, "{file}: column '{column}' row {row} is not finite")
            }
            OutputError::Json(e) => write!(f, "cannot write JSON: {e}"),
        }
    }
}

impl std::error::Error for OutputError {}

/// One CSV column: its name, unit (e.g. "m/s", "" for a pure number) and values.
#[derive(Clone, Copy, Debug)]
pub struct Column<'a> {
    pub name: &'a str,
    pub unit: &'a str,
    pub values: &'a [f64],
}

impl Column<'_> {
    /// "time [s]", or the bare name for a pure number.
    fn header(&self) -> String {
        if self.unit.is_empty() {
            self.name.to_string()
        } else {
            format!("{} [{}]", self.name, self.unit)
        }
    }
}

/// A results folder, created if absent.
#[derive(Clone, Debug)]
pub struct OutputDir {
    path: PathBuf,
}

impl OutputDir {
    pub fn create(path: &Path) -> Result<OutputDir, OutputError> {
        fs::create_dir_all(path).map_err(|error| OutputError::CreateFolder {
            path: path.to_path_buf(),
            error,
        })?;
        Ok(OutputDir {
            path: path.to_path_buf(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of a file in the folder (for plots: `plot::lines(&out.file("x.png"), ..)`).
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Writes a CSV table; every column has as many rows as the first.
    pub fn write_csv(&self, name: &str, columns: &[Column]) -> Result<PathBuf, OutputError> {
        let rows = columns.first().map_or(0, |c| c.values.len());
        for c in columns {
            let header = c.header();
            if header.contains([',', '"', '\n', '\r']) {
                return Err(OutputError::BadHeader(header));
            }
            if c.values.len() != rows {
                return Err(OutputError::ColumnLength {
                    file: name.to_string(),
                    column: c.name.to_string(),
                    len: c.values.len(),
                    expected: rows,
                });
            }
            if let Some(row) = c.values.iter().position(|v| !v.is_finite()) {
                return Err(OutputError::NotFinite {
                    file: name.to_string(),
                    column: c.name.to_string(),
                    row,
                });
            }
        }
        let path = self.file(name);
        let io = |error| OutputError::Io {
            path: path.clone(),
            error,
        };
        let mut w = BufWriter::new(fs::File::create(&path).map_err(io)?);
        let header: Vec<String> = columns.iter().map(Column::header).collect();
        writeln!(w, "{}", header.join(",")).map_err(io)?;
        // Shortest text that reads back to the same f64 (zmij, being
        // faster than `to_string` on the large tables of a rig run).
        let mut number = zmij::Buffer::new();
        let mut line = String::new();
        for row in 0..rows {
            line.clear();
            for (i, c) in columns.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                line.push_str(number.format_finite(c.values[row]));
            }
            line.push('\n');
            w.write_all(line.as_bytes()).map_err(io)?;
        }
        w.flush().map_err(io)?;
        Ok(path)
    }

    /// Writes a CSV table of text cells (names beside numbers): a cell with
    /// a comma is quoted; quotes and line breaks are refused.
    pub fn write_table(
        &self,
        name: &str,
        header: &[&str],
        rows: &[Vec<String>],
    ) -> Result<PathBuf, OutputError> {
        for cell in header
            .iter()
            .copied()
            .chain(rows.iter().flatten().map(String::as_str))
        {
            if cell.contains(['"', '\n', '\r']) {
                return Err(OutputError::BadHeader(cell.to_string()));
            }
        }
        let path = self.file(name);
        let io = |error| OutputError::Io {
            path: path.clone(),
            error,
        };
        let mut w = BufWriter::new(fs::File::create(&path).map_err(io)?);
        let quoted = |c: &str| {
            if c.contains(',') {
                format!("\"{c}\"")
            } else {
                c.to_string()
            }
        };
        let line =
            |cells: &mut dyn Iterator<Item = &str>| cells.map(quoted).collect::<Vec<_>>().join(",");
        writeln!(w, "{}", line(&mut header.iter().copied())).map_err(io)?;
        for row in rows {
            writeln!(w, "{}", line(&mut row.iter().map(String::as_str))).map_err(io)?;
        }
        w.flush().map_err(io)?;
        Ok(path)
    }

    /// Writes `value` as pretty JSON (e.g. `summary.json`).
    pub fn write_json<T: Serialize>(&self, name: &str, value: &T) -> Result<PathBuf, OutputError> {
        let text =
            serde_json::to_string_pretty(value).map_err(|e| OutputError::Json(e.to_string()))?;
        let path = self.file(name);
        fs::write(&path, text + "\n").map_err(|error| OutputError::Io {
            path: path.clone(),
            error,
        })?;
        Ok(path)
    }
}

/// Progress of a simulation in simulated time, on stderr. It appears only
/// once the run has taken a second, and never when stderr is not a terminal.
pub struct Progress {
    bar: ProgressBar,
    end_time: f64,
    started: Instant,
    shown: bool,
}

/// Steps of the bar (it shows the fraction of simulated time done).
const BAR_STEPS: u64 = 1000;

impl Progress {
    /// A run from t = 0 to `end_time` seconds, labelled e.g. "rig, Kc = 58 MN/m".
    pub fn new(label: &str, end_time: f64) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(BAR_STEPS), ProgressDrawTarget::hidden());
        let style = ProgressStyle::with_template(
            "{prefix} [{bar:40}] {msg} (elapsed {elapsed}, left {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(label.to_string());
        Progress {
            bar,
            end_time,
            started: Instant::now(),
            shown: false,
        }
    }

    /// Reports that the simulation has reached time `t`, s.
    pub fn set_time(&mut self, t: f64) {
        if !self.shown && self.started.elapsed() >= Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        let fraction = if self.end_time > 0.0 {
            (t / self.end_time).clamp(0.0, 1.0)
        } else {
            1.0
        };
        self.bar.set_position((fraction * BAR_STEPS as f64) as u64);
        if self.shown {
            self.bar
                .set_message(format!("t = {t:.2} s of {:.2} s", self.end_time));
        }
    }

    /// Removes the bar.
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("wagon-output-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn csv_has_named_columns_with_units_and_reads_back_exactly() {
        let dir = scratch("csv");
        let out = OutputDir::create(&dir.join("nested/run")).unwrap();
        let t = [0.0, 0.1, 0.2];
        let z = [0.0, 1.0 / 3.0, -2.5e-7];
        let state = [0.0, 1.0, 1.0];
        let path = out
            .write_csv(
                "timeseries.csv",
                &[
                    Column {
                        name: "time",
                        unit: "s",
                        values: &t,
                    },
                    Column {
                        name: "bolster_z",
                        unit: "m",
                        values: &z,
                    },
                    Column {
                        name: "wedge_1_sticking",
                        unit: "",
                        values: &state,
                    },
                ],
            )
            .unwrap();
        let text = fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("time [s],bolster_z [m],wedge_1_sticking")
        );
        let second: Vec<f64> = lines
            .nth(1)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(second, vec![0.1, 1.0 / 3.0, 1.0]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_tables_are_refused_and_name_the_column() {
        let dir = scratch("bad");
        let out = OutputDir::create(&dir).unwrap();
        let two = [0.0, 1.0];
        let one = [0.0];
        let nan = [0.0, f64::NAN];
        let e = out
            .write_csv(
                "a.csv",
                &[
                    Column {
                        name: "time",
                        unit: "s",
                        values: &two,
                    },
                    Column {
                        name: "force",
                        unit: "N",
                        values: &one,
                    },
                ],
            )
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.csv: column 'force' has 1 rows, the first column 2"
        );
        let e = out
            .write_csv(
                "b.csv",
                &[Column {
                    name: "force",
                    unit: "N",
                    values: &nan,
                }],
            )
            .unwrap_err();
        assert_eq!(e.to_string(), "b.csv: column 'force' row 1 is not finite");
        let e = out
            .write_csv(
                "c.csv",
                &[Column {
                    name: "a,b",
                    unit: "",
                    values: &one,
                }],
            )
            .unwrap_err();
        assert!(matches!(e, OutputError::BadHeader(_)));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn summary_json_round_trips() {
        let dir = scratch("json");
        let out = OutputDir::create(&dir).unwrap();
        #[derive(Serialize)]
        struct Summary {
            steps: u64,
            mean_step: f64,
        }
        let path = out
            .write_json(
                "summary.json",
                &Summary {
                    steps: 12,
                    mean_step: 1e-4,
                },
            )
            .unwrap();
        let v: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap();
        assert_eq!(v["steps"], 12);
        assert_eq!(v["mean_step"], 1e-4);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn progress_tracks_the_fraction_of_simulated_time() {
        let mut p = Progress::new("test", 10.0);
        p.set_time(2.5);
        assert_eq!(p.bar.position(), 250);
        p.set_time(12.0);
        assert_eq!(p.bar.position(), BAR_STEPS);
        p.finish();
    }

    #[test]
    fn an_unwritable_folder_is_reported_with_its_path() {
        let dir = scratch("file");
        fs::create_dir_all(&dir).unwrap();
        let blocker = dir.join("not_a_folder");
        fs::write(&blocker, "x").unwrap();
        let e = OutputDir::create(&blocker.join("out"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not_a_folder"), "{e}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
