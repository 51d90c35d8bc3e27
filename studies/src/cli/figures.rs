//! `wagon figures`: the documented figures, written from the runs that
//! produce them. Each case runs as the user would run it (this program,
//! its own results folder under `--out`), and the tables between
//! `<!-- figures:NAME begin -->` and `<!-- figures:NAME end -->` in
//! `docs/validation.md` and `docs/performance.md` are written from the
//! cases' `summary.json` files, stamped with the commit. `--check` writes
//! nothing and fails when a documented figure differs from what the code
//! now computes (README's test command runs it on the quick cases).
//! `--bench` runs the benchmarks behind docs/performance.md's and
//! docs/results.md's benchmark tables instead (`cargo bench`, about ten
//! minutes on a quiet machine; `--only` picks some) and writes those tables
//! from divan's results and the tables the benchmarks print.

use super::CliError;
use serde_json::Value;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Compare the documents with the runs instead of writing them; exit 1
    /// naming each figure that differs.
    #[arg(long)]
    pub check: bool,
    /// Only the quick cases (seconds): springs, profiles, the rig. Without
    /// it the main job also runs on the three backends (a few minutes).
    #[arg(long, conflicts_with = "bench")]
    pub quick: bool,
    /// The benchmarks' tables of docs/performance.md and docs/results.md
    /// instead: runs `cargo bench` for each (from the repository's root;
    /// builds the benchmarks first) and writes their results, timings never
    /// checked.
    #[arg(long)]
    pub bench: bool,
    /// docs/performance.md's Build table instead: clones `--old` and this
    /// repository's HEAD under `--out`, builds each from a cold `target/`
    /// one after the other, then the rebuilds, then each one's `.ci/run`
    /// from a fresh clone (about an hour on 2 cores; run it on an otherwise
    /// idle machine).
    #[arg(long, conflicts_with_all = ["bench", "check", "quick"])]
    pub build_cost: bool,
    /// With `--build-cost`, the commit the build is compared with.
    #[arg(long, requires = "build_cost", default_value = BUILD_BASELINE)]
    pub old: String,
    /// With `--bench`, only these benchmarks (`bench-rig`, ...; repeat or
    /// separate with commas) and the tables written from them.
    #[arg(long, requires = "bench", value_delimiter = ',')]
    pub only: Vec<String>,
    /// The documentation folder.
    #[arg(long, default_value = "docs")]
    pub docs: PathBuf,
    /// Where the cases' results folders go.
    #[arg(long, default_value = "out/figures")]
    pub out: PathBuf,
}

/// The benchmarks whose output feeds the documents, by name and bench
/// target: divan's table and the markdown tables a benchmark's own report
/// prints. Each runs as `cargo bench --workspace --bench TARGET`, so that
/// its dependencies resolve the features of README's test build and reuse
/// what it compiled (`-p PACKAGE` alone would compile them again).
const BENCHES: &[(&str, &str)] = &[
    ("bench-wagon", "wagon"),
    ("bench-backends", "backends"),
    ("bench-stability", "stability"),
    ("bench-wheel-rail", "wheel_rail"),
    ("bench-contact", "contact"),
    ("bench-solver", "solver"),
    ("bench-scaling", "scaling"),
    ("bench-rig", "rig"),
    ("bench-solvers", "solvers"),
    ("bench-settings", "settings"),
];

/// The Build table's baseline: main before the build's levers (four
/// compiled wagon models, no feature unification).
const BUILD_BASELINE: &str = "d9a2a37";

/// A run whose `summary.json` feeds the documents.
struct Case {
    name: &'static str,
    args: &'static [&'static str],
    quick: bool,
    /// The command prints its summary as JSON (no results folder).
    json_on_stdout: bool,
}

const CASES: &[Case] = &[
    Case {
        name: "springs",
        args: &["springs", "--json"],
        quick: true,
        json_on_stdout: true,
    },
    Case {
        name: "profiles",
        args: &["profiles"],
        quick: true,
        json_on_stdout: false,
    },
    Case {
        name: "rig-vertical-empty",
        args: &["rig", "--direction", "vertical", "--load", "empty"],
        quick: true,
        json_on_stdout: false,
    },
    Case {
        name: "rig-vertical-loaded",
        args: &["rig", "--direction", "vertical", "--load", "loaded"],
        quick: true,
        json_on_stdout: false,
    },
    Case {
        name: "rig-lateral-loaded",
        args: &["rig", "--direction", "lateral", "--load", "loaded"],
        quick: true,
        json_on_stdout: false,
    },
    Case {
        name: "main-compiled",
        args: &["hunting", "--backend", "compiled"],
        quick: false,
        json_on_stdout: false,
    },
    Case {
        name: "main-jit",
        args: &["hunting", "--backend", "jit"],
        quick: false,
        json_on_stdout: false,
    },
    Case {
        name: "main-interpreter",
        args: &["hunting", "--backend", "interpreter"],
        quick: false,
        json_on_stdout: false,
    },
];

/// The cases' summaries by case name.
type Runs = BTreeMap<&'static str, Value>;

/// One row of a generated table. A row that is not `checked` (a wall
/// time) is written but `--check` compares only its first cell.
struct Row {
    cells: Vec<String>,
    checked: bool,
}

/// Which runs a table is written from.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Source {
    /// The quick cases.
    Quick,
    /// The main job on the three backends.
    Runs,
    /// One of the benchmarks (`--bench`), by its name in `BENCHES`.
    Bench(&'static str),
    /// The build from cold folders (`--build-cost`).
    BuildCost,
}

/// A generated table: its marker name, its document, its header.
struct Block {
    name: &'static str,
    doc: &'static str,
    source: Source,
    header: &'static [&'static str],
    rows: fn(&Runs) -> Result<Vec<Row>, String>,
}

const BLOCKS: &[Block] = &[
    Block {
        name: "quick-cases",
        doc: "validation.md",
        source: Source::Quick,
        header: &["figure", "independent value", "computed", "reproduced by"],
        rows: quick_rows,
    },
    Block {
        name: "main-job",
        doc: "validation.md",
        source: Source::Runs,
        header: &[
            "figure",
            "reference (section 6)",
            "computed",
            "reproduced by",
        ],
        rows: main_job_rows,
    },
    Block {
        name: "backends",
        doc: "performance.md",
        source: Source::Runs,
        header: &[
            "main job (`wagon hunting --backend B`)",
            "compiled",
            "jit",
            "interpreter",
        ],
        rows: backend_rows,
    },
    Block {
        name: "bench-backends",
        doc: "performance.md",
        source: Source::Bench("bench-backends"),
        header: &[
            "`cargo bench -p wagon --bench backends` (one sample)",
            "compiled",
            "jit",
            "interpreter",
        ],
        rows: bench_backend_rows,
    },
    Block {
        name: "bench-wagon",
        doc: "performance.md",
        source: Source::Bench("bench-wagon"),
        header: &[
            "`cargo bench -p models --bench wagon`",
            "compiled",
            "jit",
            "interpreter",
            "jit / compiled",
        ],
        rows: bench_wagon_rows,
    },
    Block {
        name: "bench-stability",
        doc: "performance.md",
        source: Source::Bench("bench-stability"),
        header: &[
            "`cargo bench -p wagon --bench stability` (one sample)",
            "wall time",
            "ratio",
        ],
        rows: bench_stability_rows,
    },
    Block {
        name: "bench-wheel-rail",
        doc: "results.md",
        source: Source::Bench("bench-wheel-rail"),
        header: &[
            "evaluation (median of 100 samples of 64 wheelset states)",
            "per wheelset",
            "ratio to baseline",
        ],
        rows: bench_wheel_rail_rows,
    },
    Block {
        name: "bench-newton-matrix",
        doc: "results.md",
        source: Source::Bench("bench-wagon"),
        header: &[
            "the wagon's Newton matrix `I - c J`, factor + one solve",
            "fastest",
            "median",
            "ratio (median)",
        ],
        rows: bench_newton_matrix_rows,
    },
    Block {
        name: "bench-contact",
        doc: "results.md",
        source: Source::Bench("bench-contact"),
        header: &[
            "one point-plane contact (median over 1024 points)",
            "per point",
            "ratio to the spring-damper",
        ],
        rows: bench_contact_rows,
    },
    Block {
        name: "bench-solver",
        doc: "results.md",
        source: Source::Bench("bench-solver"),
        header: SOLVER_RATIOS,
        rows: |runs| printed_table(runs, "bench-solver", SOLVER_RATIOS),
    },
    Block {
        name: "bench-solvers",
        doc: "results.md",
        source: Source::Bench("bench-solvers"),
        header: MODEL_SOLVER_RATIOS,
        rows: |runs| printed_table(runs, "bench-solvers", MODEL_SOLVER_RATIOS),
    },
    Block {
        name: "bench-scaling",
        doc: "results.md",
        source: Source::Bench("bench-scaling"),
        header: SCALING,
        rows: |runs| printed_table(runs, "bench-scaling", SCALING),
    },
    Block {
        name: BUILD_COST,
        doc: "performance.md",
        source: Source::BuildCost,
        header: &["what", "command", "old", "new", "new / old", "target"],
        rows: build_cost_rows,
    },
    Block {
        name: "bench-settings",
        doc: "performance.md",
        source: Source::Bench("bench-settings"),
        header: SOLVER_SETTINGS,
        rows: |runs| printed_table(runs, "bench-settings", SOLVER_SETTINGS),
    },
    Block {
        name: "bench-rig-settings",
        doc: "results.md",
        source: Source::Bench("bench-settings"),
        header: RIG_SETTINGS,
        rows: |runs| printed_table(runs, "bench-settings", RIG_SETTINGS),
    },
    Block {
        name: "bench-rig",
        doc: "results.md",
        source: Source::Bench("bench-rig"),
        header: &[
            "10 s vertical empty (real time 10.05 s)",
            "median wall",
            "real time / wall",
            "steps (rejected)",
            "mean step",
            "source's mean step",
        ],
        rows: bench_rig_rows,
    },
];

/// The headers of the tables the benchmarks print in the documents' form
/// (`solver-comparison/benches/solver.rs` and `solvers.rs`,
/// `codegen/benches/scaling.rs`, `models/benches/rig.rs`,
/// `wagon/benches/settings.rs`).
const SOLVER_RATIOS: &[&str] = &[
    "problem",
    "error",
    "steps",
    "rhs evals",
    "time",
    "time per step, Park / diffsol",
];
const MODEL_SOLVER_RATIOS: &[&str] = &[
    "model",
    "target error",
    "steps",
    "rhs evals",
    "time",
    "Park",
    "diffsol",
];
const SCALING: &[&str] = &["figure", "value"];
const SOLVER_SETTINGS: &[&str] = &[
    "setting (4 s of the main job)",
    "alternative",
    "steps",
    "Newton failures",
    "Jacobians",
    "wall",
    "amplitude, last second",
];
const RIG_SETTINGS: &[&str] = &[
    "rig setting (10 s vertical empty, 58 MN/m)",
    "alternative",
    "steps",
    "Newton failures",
    "Jacobians",
    "wall",
    "energy per cycle",
];
const RIG_STEPS: &[&str] = &["Kc", "steps", "rejected", "mean step [ms]"];

impl Block {
    fn wanted(&self, args: &Args) -> bool {
        match self.source {
            Source::Bench(b) => {
                args.bench && (args.only.is_empty() || args.only.iter().any(|o| o == b))
            }
            Source::BuildCost => args.build_cost,
            Source::Quick => !args.bench && !args.build_cost,
            Source::Runs => !args.bench && !args.build_cost && !args.quick,
        }
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if let Some(bad) = args
        .only
        .iter()
        .find(|o| !BENCHES.iter().any(|(name, _)| name == o))
    {
        let names: Vec<&str> = BENCHES.iter().map(|(name, _)| *name).collect();
        return Err(CliError::BadInput(format!(
            "--only {bad}: no such benchmark; the benchmarks are {}",
            names.join(", ")
        )));
    }
    let blocks: Vec<&Block> = BLOCKS.iter().filter(|b| b.wanted(args)).collect();
    // Every document and marker first: a typo should not cost the runs.
    let mut docs: BTreeMap<&str, String> = BTreeMap::new();
    for b in &blocks {
        if !docs.contains_key(b.doc) {
            let path = args.docs.join(b.doc);
            let text = fs::read_to_string(&path).map_err(|e| {
                CliError::BadInput(format!(
                    "--docs: {}: {e}; run from the repository's root or give --docs",
                    path.display()
                ))
            })?;
            docs.insert(b.doc, text);
        }
        block_span(&docs[b.doc], b.name)
            .map_err(|e| CliError::BadInput(format!("--docs: {}: {e}", b.doc)))?;
    }
    let runs = if args.bench {
        run_benches(args)?
    } else if args.build_cost {
        let dir = args.out.join(BUILD_COST);
        let value = super::build_cost::measure(repository_root(args), &dir, &args.old)?;
        let summary = dir.join("summary.json");
        let text =
            serde_json::to_string_pretty(&value).map_err(|e| CliError::Failed(e.to_string()))?;
        fs::write(&summary, text)
            .map_err(|e| CliError::Failed(format!("{}: {e}", summary.display())))?;
        Runs::from([(BUILD_COST, value)])
    } else {
        run_cases(args)?
    };
    // Read again: the runs take minutes to an hour, and the documents may
    // have been edited meanwhile.
    for (doc, text) in docs.iter_mut() {
        let path = args.docs.join(doc);
        *text = fs::read_to_string(&path)
            .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
    }
    let commit = commit(&args.docs);
    let mut stale = Vec::new();
    for b in &blocks {
        let rows = (b.rows)(&runs).map_err(CliError::Failed)?;
        let text = docs.get_mut(b.doc).expect("read above");
        let (start, end) = block_span(text, b.name).map_err(CliError::Failed)?;
        if args.check {
            stale.extend(
                differences(&text[start..end], &rows)
                    .into_iter()
                    .map(|d| format!("{} ({}): {d}", b.doc, b.name)),
            );
        } else {
            let body = render(b, &rows, &commit);
            text.replace_range(start..end, &body);
        }
    }
    if args.check {
        if stale.is_empty() {
            println!(
                "the documented figures of {} tables agree with the runs",
                blocks.len()
            );
            return Ok(());
        }
        return Err(CliError::Failed(format!(
            "documented figures differ from what the code computes (run `wagon figures{}` \
             and review the change):\n  {}",
            if args.quick { " --quick" } else { "" },
            stale.join("\n  ")
        )));
    }
    for (doc, text) in &docs {
        let path = args.docs.join(doc);
        fs::write(&path, text).map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Runs each case with this program and reads its summary.
fn run_cases(args: &Args) -> Result<Runs, CliError> {
    let exe = std::env::current_exe()
        .map_err(|e| CliError::Failed(format!("cannot find this program: {e}")))?;
    let mut runs = Runs::new();
    for case in CASES.iter().filter(|c| c.quick || !args.quick) {
        let dir = args.out.join(case.name);
        fs::create_dir_all(&dir).map_err(|e| {
            CliError::BadInput(format!(
                "--out: cannot create {}: {e}; give --out a folder that can be written",
                dir.display()
            ))
        })?;
        let mut command = Command::new(&exe);
        command.args(case.args);
        if !case.json_on_stdout {
            command.arg("--out").arg(&dir);
        }
        eprintln!("figures: wagon {}", case.args.join(" "));
        let started = std::time::Instant::now();
        let output = command
            .output()
            .map_err(|e| CliError::Failed(format!("wagon {}: {e}", case.args.join(" "))))?;
        if !output.status.success() {
            return Err(CliError::Failed(format!(
                "wagon {} failed: {}",
                case.args.join(" "),
                String::from_utf8_lossy(&output.stderr).trim()
            )));
        }
        let summary = dir.join("summary.json");
        if case.json_on_stdout {
            fs::write(&summary, &output.stdout)
                .map_err(|e| CliError::Failed(format!("{}: {e}", summary.display())))?;
        }
        let text = fs::read_to_string(&summary)
            .map_err(|e| CliError::Failed(format!("{}: {e}", summary.display())))?;
        let mut value: Value = serde_json::from_str(&text)
            .map_err(|e| CliError::Failed(format!("{}: {e}", summary.display())))?;
        // The whole command's wall time, set-up and compilation included.
        value[COMMAND_WALL] = started.elapsed().as_secs_f64().into();
        runs.insert(case.name, value);
    }
    Ok(runs)
}

/// Runs each benchmark with cargo from the repository's root (the
/// documents' parent folder) and reads its tables; keeps its output and
/// the numbers read from it in the benchmark's folder under `--out`.
fn run_benches(args: &Args) -> Result<Runs, CliError> {
    let root = repository_root(args);
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut runs = Runs::new();
    for &(name, target) in BENCHES
        .iter()
        .filter(|(name, _)| args.only.is_empty() || args.only.iter().any(|o| o == name))
    {
        let dir = args.out.join(name);
        fs::create_dir_all(&dir).map_err(|e| {
            CliError::BadInput(format!(
                "--out: cannot create {}: {e}; give --out a folder that can be written",
                dir.display()
            ))
        })?;
        let cargo_args = ["bench", "--workspace", "--bench", target];
        let line = format!("cargo {}", cargo_args.join(" "));
        eprintln!("figures: {line}");
        let output = Command::new(&cargo)
            .args(cargo_args)
            .current_dir(root)
            .stderr(std::process::Stdio::inherit())
            .output()
            .map_err(|e| CliError::Failed(format!("{line}: {e}")))?;
        let text = String::from_utf8_lossy(&output.stdout);
        if !output.status.success() {
            return Err(CliError::Failed(format!("{line} failed")));
        }
        // A benchmark prints divan's table, its own tables, or both.
        let printed = super::bench_output::markdown_tables(&text);
        let table = match super::bench_output::divan_table(&text) {
            Ok(table) => table,
            Err(_) if !printed.is_empty() => Default::default(),
            Err(e) => return Err(CliError::Failed(format!("{line}: {e}"))),
        };
        let write = |file: &str, contents: &[u8]| {
            let path = dir.join(file);
            fs::write(&path, contents)
                .map_err(|e| CliError::Failed(format!("{}: {e}", path.display())))
        };
        write("output.txt", text.as_bytes())?;
        // divan's benchmarks by name, and the printed tables beside them.
        let mut value =
            serde_json::to_value(&table).map_err(|e| CliError::Failed(e.to_string()))?;
        value[PRINTED_TABLES] =
            serde_json::to_value(printed).map_err(|e| CliError::Failed(e.to_string()))?;
        write(
            "summary.json",
            serde_json::to_string_pretty(&value)
                .map_err(|e| CliError::Failed(e.to_string()))?
                .as_bytes(),
        )?;
        runs.insert(name, value);
    }
    Ok(runs)
}

/// The repository's root: the documents' parent folder.
fn repository_root(args: &Args) -> &Path {
    args.docs
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// The build's measurement, by its name in the runs.
const BUILD_COST: &str = "build-cost";

/// The key of a case's whole command's wall time [s] in its summary as read.
const COMMAND_WALL: &str = "figures_command_wall_s";

/// The key of a benchmark's printed tables in its `summary.json`.
const PRINTED_TABLES: &str = "printed_tables";

/// The commit of the documents' working tree, as `git` names it.
fn commit(docs: &Path) -> String {
    super::build_cost::git(docs, &["rev-parse", "--short=10", "HEAD"])
        .unwrap_or_else(|_| "unknown".to_string())
}

fn begin_marker(name: &str) -> String {
    format!("<!-- figures:{name} begin")
}

fn end_marker(name: &str) -> String {
    format!("<!-- figures:{name} end -->")
}

/// The byte range of the block's body: after its begin line, up to its end
/// marker.
fn block_span(text: &str, name: &str) -> Result<(usize, usize), String> {
    let begin = begin_marker(name);
    let end = end_marker(name);
    let b = text
        .find(&begin)
        .ok_or_else(|| format!("no `{begin} -->` marker"))?;
    let body = b
        + text[b..]
            .find('\n')
            .ok_or("the begin marker ends the file")?
        + 1;
    let e = text[body..]
        .find(&end)
        .ok_or_else(|| format!("no `{end}` marker after `{begin}`"))?;
    Ok((body, body + e))
}

/// The commit stamp line: not compared by `--check`.
const STAMP: &str = "Written by `wagon figures` from the runs' `summary.json` at commit ";
/// The stamp of the benchmarks' tables.
const BENCH_STAMP: &str =
    "Written by `wagon figures --bench` from the benchmarks' tables at commit ";
/// The stamp of the Build table.
const BUILD_STAMP: &str =
    "Written by `wagon figures --build-cost` from the builds' `summary.json` at commit ";

fn row_line(cells: &[String]) -> String {
    format!("| {} |", cells.join(" | "))
}

fn render(block: &Block, rows: &[Row], commit: &str) -> String {
    let stamp = match block.source {
        Source::Bench(_) => BENCH_STAMP,
        Source::BuildCost => BUILD_STAMP,
        Source::Quick | Source::Runs => STAMP,
    };
    let mut out = format!("{stamp}{commit}.\n\n");
    out.push_str(&row_line(
        &block
            .header
            .iter()
            .map(|h| h.to_string())
            .collect::<Vec<_>>(),
    ));
    out.push('\n');
    out.push_str(&row_line(&vec!["---".to_string(); block.header.len()]));
    out.push('\n');
    for r in rows {
        out.push_str(&row_line(&r.cells));
        out.push('\n');
    }
    out
}

/// What differs between a document's block and freshly computed rows.
fn differences(body: &str, rows: &[Row]) -> Vec<String> {
    // The table's data rows: after the header and its rule.
    let lines: Vec<&str> = body
        .lines()
        .filter(|l| l.starts_with('|'))
        .skip(2)
        .collect();
    let mut out = Vec::new();
    if lines.len() != rows.len() {
        out.push(format!(
            "{} rows in the document, {} computed",
            lines.len(),
            rows.len()
        ));
    }
    for (line, row) in lines.iter().zip(rows) {
        let now = row_line(&row.cells);
        let same = if row.checked {
            *line == now
        } else {
            line.split('|').nth(1) == now.split('|').nth(1)
        };
        if !same {
            out.push(format!("document `{line}`, computed `{now}`"));
        }
    }
    out
}

/// The number at `path` (dotted keys) in a summary.
fn number(runs: &Runs, case: &str, path: &str) -> Result<f64, String> {
    let mut v = runs
        .get(case)
        .ok_or_else(|| format!("case {case} did not run"))?;
    for key in path.split('.') {
        v = v
            .get(key)
            .ok_or_else(|| format!("{case}/summary.json has no {path}"))?;
    }
    v.as_f64()
        .ok_or_else(|| format!("{case}/summary.json: {path} is not a number"))
}

fn row(cells: [&str; 4], computed: String) -> Row {
    Row {
        cells: vec![
            cells[0].to_string(),
            cells[1].to_string(),
            computed,
            cells[3].to_string(),
        ],
        checked: true,
    }
}

fn quick_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |case: &str, path: &str| number(runs, case, path);
    let springs = "`wagon springs`";
    let k = |path: &str, scale: f64, unit: &str, digits: usize| -> Result<String, String> {
        Ok(format!("{:.digits$} {unit}", n("springs", path)? / scale))
    };
    let energy = |case: &str| n(case, "dissipated_energy_per_cycle");
    Ok(vec![
        row(
            [
                "wedge spring set, k_z",
                "Table 2.2: 585 kN/m (583 checked)",
                "",
                springs,
            ],
            k("wedge_spring.kz", 1e3, "kN/m", 1)?,
        ),
        row(
            [
                "wedge spring set, k_x = k_y",
                "Table 2.2: 479 kN/m (478 checked)",
                "",
                springs,
            ],
            k("wedge_spring.kx", 1e3, "kN/m", 1)?,
        ),
        row(
            [
                "wedge spring set, k_theta = k_beta",
                "Table 2.2: 12 kN m/rad (11.8 checked)",
                "",
                springs,
            ],
            k("wedge_spring.ktheta", 1e3, "kN m/rad", 2)?,
        ),
        row(
            [
                "wedge spring set, k_psi",
                "Table 2.2: 5 kN m/rad (4.5 checked)",
                "",
                springs,
            ],
            k("wedge_spring.kpsi", 1e3, "kN m/rad", 2)?,
        ),
        row(
            ["bolster nest, k_z", "Table 2.2: 2 930 kN/m", "", springs],
            k("bolster_nest.kz", 1e3, "kN/m", 0)?,
        ),
        row(
            [
                "bolster nest, k_x = k_y",
                "Table 2.2: 2 397 kN/m",
                "",
                springs,
            ],
            k("bolster_nest.kx", 1e3, "kN/m", 0)?,
        ),
        row(
            [
                "bolster nest, k_theta / k_beta",
                "Table 2.2: 73 / 97 kN m/rad",
                "",
                springs,
            ],
            format!(
                "{:.1} / {:.1} kN m/rad",
                n("springs", "bolster_nest.ktheta")? / 1e3,
                n("springs", "bolster_nest.kbeta")? / 1e3
            ),
        ),
        row(
            ["bolster nest, k_psi", "Table 2.2: 25 kN m/rad", "", springs],
            k("bolster_nest.kpsi", 1e3, "kN m/rad", 1)?,
        ),
        row(
            [
                "bolster bounce, empty / loaded",
                "section 4: 5.47 / 2.41 Hz",
                "",
                springs,
            ],
            format!(
                "{:.2} / {:.2} Hz",
                n("springs", "bolster_bounce.empty_hz")?,
                n("springs", "bolster_bounce.loaded_hz")?
            ),
        ),
        row(
            [
                "S1002 on UIC 60, 1/40: equivalent conicity at 3 mm, Klingel",
                "EN 15302's harmonic linearisation of the same Delta r",
                "",
                "`wagon profiles`",
            ],
            format!(
                "{:.3} against {:.3}",
                n("profiles", "conicity_3mm_klingel")?,
                n("profiles", "conicity_3mm_harmonic")?
            ),
        ),
        row(
            [
                "S1002 on UIC 60: flange contact from",
                "section 5: 6.7 mm",
                "",
                "`wagon profiles`",
            ],
            format!(
                "{:.2} / {:.2} mm (left / right)",
                n("profiles", "flange_contact_left_m")? * 1e3,
                n("profiles", "flange_contact_right_m")? * 1e3
            ),
        ),
        row(
            [
                "rig, vertical 5 mm: energy per cycle, empty / loaded",
                "section 4: more dissipated loaded than empty",
                "",
                "`wagon rig --direction vertical --load empty` and `loaded`",
            ],
            format!(
                "{:.1} / {:.1} J",
                energy("rig-vertical-empty")?,
                energy("rig-vertical-loaded")?
            ),
        ),
        row(
            [
                "rig, lateral 5 mm at 1 Hz, loaded: force on the bolster",
                "section 4: within about +-30 kN",
                "",
                "`wagon rig --direction lateral --load loaded`",
            ],
            format!(
                "{:.1} .. {:.1} kN",
                n("rig-lateral-loaded", "lateral_force_min")? / 1e3,
                n("rig-lateral-loaded", "lateral_force_max")? / 1e3
            ),
        ),
    ])
}

fn main_job_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |path: &str| number(runs, "main-compiled", path);
    let cmd = "`wagon` (the main job)";
    Ok(vec![
        row(
            [
                "leading wheelset amplitude, 23 m/s after 5 mm",
                "about 7 mm, held by the flange",
                "",
                cmd,
            ],
            format!("{:.2} mm", n("amplitude_m")? * 1e3),
        ),
        row(
            ["peak lateral velocity", "about 150 mm/s", "", cmd],
            format!("{:.0} mm/s", n("peak_lateral_velocity_m_per_s")? * 1e3),
        ),
        row(
            ["frequency of the limit cycle", "not given", "", cmd],
            format!("{:.2} Hz", n("frequency_hz")?),
        ),
        row(
            [
                "share of the window in flange contact",
                "the flange holds the cycle",
                "",
                cmd,
            ],
            format!("{:.0} %", n("flange_contact_share")? * 100.0),
        ),
    ])
}

fn backend_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let backends = ["main-compiled", "main-jit", "main-interpreter"];
    let base = number(runs, backends[0], "wall_time_s")?;
    let command_base = number(runs, backends[0], COMMAND_WALL)?;
    let mut wall = vec!["the run's wall time".to_string()];
    let mut command =
        vec!["the whole command (set-up and run-time compilation included)".to_string()];
    let mut result = vec!["steps, amplitude, peak lateral velocity".to_string()];
    let with_ratio = |t: f64, base: f64, first: bool| {
        if first {
            format!("{t:.1} s")
        } else {
            format!("{t:.1} s ({:.2}x)", t / base)
        }
    };
    for b in backends {
        let first = b == backends[0];
        wall.push(with_ratio(number(runs, b, "wall_time_s")?, base, first));
        command.push(with_ratio(
            number(runs, b, COMMAND_WALL)?,
            command_base,
            first,
        ));
        result.push(format!(
            "{}, {:.2} mm, {:.0} mm/s",
            number(runs, b, "solver.steps")?,
            number(runs, b, "amplitude_m")? * 1e3,
            number(runs, b, "peak_lateral_velocity_m_per_s")? * 1e3
        ));
    }
    Ok(vec![
        timing_row(wall),
        timing_row(command),
        Row {
            cells: result,
            checked: true,
        },
    ])
}

/// A time with three significant digits and its unit.
fn time(seconds: f64) -> String {
    let (value, unit) = if seconds >= 1.0 {
        (seconds, "s")
    } else if seconds >= 1e-3 {
        (seconds * 1e3, "ms")
    } else if seconds >= 1e-6 {
        (seconds * 1e6, "us")
    } else {
        (seconds * 1e9, "ns")
    };
    let digits = if value >= 100.0 {
        0
    } else if value >= 10.0 {
        1
    } else {
        2
    };
    format!("{value:.digits$} {unit}")
}

/// A row of timings, never compared by `--check` but for its label.
fn timing_row(cells: Vec<String>) -> Row {
    Row {
        cells,
        checked: false,
    }
}

const BACKENDS: [&str; 3] = ["compiled", "jit", "interpreter"];

fn bench_backend_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |path: &str| number(runs, "bench-backends", path);
    let mut rows = Vec::new();
    for (label, bench) in [
        ("the simulator's set-up", "build_simulator"),
        ("the main job's run", "main_job_run"),
    ] {
        let base = n(&format!("{bench}/compiled.fastest_s"))?;
        let mut cells = vec![label.to_string()];
        for b in BACKENDS {
            let t = n(&format!("{bench}/{b}.fastest_s"))?;
            cells.push(if b == "compiled" || bench == "build_simulator" {
                time(t)
            } else {
                format!("{} ({:.2}x)", time(t), t / base)
            });
        }
        rows.push(timing_row(cells));
    }
    Ok(rows)
}

fn bench_wagon_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |path: &str| number(runs, "bench-wagon", path);
    let mut rows = Vec::new();
    for (label, bench) in [("rhs", "rhs"), ("Jacobian", "jacobian")] {
        for (stat, key) in [("fastest", "fastest_s"), ("median", "median_s")] {
            let get = |b: &str| {
                let name = if b == "interpreter" { "interpreted" } else { b };
                n(&format!("{bench}_{name}.{key}"))
            };
            let mut cells = vec![format!("{label}, {stat}")];
            for b in BACKENDS {
                cells.push(time(get(b)?));
            }
            cells.push(format!("{:.2}", get("jit")? / get("compiled")?));
            rows.push(timing_row(cells));
        }
    }
    for (label, bench) in [
        ("the wagon's source to programs, fastest", "compile_source"),
        ("the JIT of its four programs, fastest", "compile_jit"),
    ] {
        let t = n(&format!("{bench}.fastest_s"))?;
        let cells = match bench {
            "compile_jit" => vec![
                label.to_string(),
                "-".into(),
                time(t),
                "-".into(),
                "-".into(),
            ],
            _ => vec![label.to_string(), "-".into(), time(t), time(t), "-".into()],
        };
        rows.push(timing_row(cells));
    }
    Ok(rows)
}

fn bench_stability_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |path: &str| number(runs, "bench-stability", path);
    let run = n("hunting_run_15_s.fastest_s")?;
    let scan = n("scan_71_speeds.fastest_s")?;
    Ok(vec![
        timing_row(vec![
            "one 15 s hunting run (the main job)".into(),
            time(run),
            "1".into(),
        ]),
        timing_row(vec![
            "the 71-speed linear scan (settle once, 71 Jacobians and eigendecompositions)".into(),
            time(scan),
            format!("{:.2}", scan / run),
        ]),
    ])
}

/// Wheelset states per sample of `runtime/benches/wheel_rail.rs`.
const WHEEL_RAIL_STATES: f64 = 64.0;

fn bench_wheel_rail_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let per_wheelset = |bench: &str| {
        number(runs, "bench-wheel-rail", &format!("{bench}.median_s"))
            .map(|t| t / WHEEL_RAIL_STATES)
    };
    ratio_rows(
        &[
            (
                "baseline: search + Hertz + Kalker's linear law",
                "baseline_wheelset_linear_kalker",
            ),
            (
                "search + Hertz + FASTSIM 10 x 20 (both wheels, all patches)",
                "wheelset_fastsim_10x20",
            ),
            ("FASTSIM 40 x 80 cells", "wheelset_fastsim_40x80"),
            (
                "10 x 20 with the 6 x 12 partials",
                "wheelset_fastsim_10x20_with_jacobian",
            ),
        ],
        per_wheelset,
        2,
    )
}

/// Rows of `(label, benchmark)`: the benchmark's time by `time_of` and its
/// ratio to the first row's, the baseline, with `digits` decimals.
fn ratio_rows(
    rows: &[(&str, &str)],
    time_of: impl Fn(&str) -> Result<f64, String>,
    digits: usize,
) -> Result<Vec<Row>, String> {
    let base = time_of(rows[0].1)?;
    rows.iter()
        .map(|&(label, bench)| {
            let t = time_of(bench)?;
            Ok(timing_row(vec![
                label.to_string(),
                time(t),
                format!("{:.digits$}", t / base),
            ]))
        })
        .collect()
}

fn build_cost_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |path: &str| number(runs, BUILD_COST, path);
    let built = |path: &str| -> Result<String, String> {
        let crates = runs[BUILD_COST][path]["compiled"]
            .as_array()
            .ok_or_else(|| format!("build-cost/summary.json has no {path}.compiled"))?;
        let names: Vec<&str> = crates.iter().filter_map(Value::as_str).collect();
        let t = n(&format!("{path}.seconds"))?;
        Ok(if names.is_empty() {
            format!("{t:.1} s, nothing compiled")
        } else {
            format!("{t:.1} s, compiled: {}", names.join(", "))
        })
    };
    let old = n("first_build_old.seconds")?;
    let new = n("first_build_new.seconds")?;
    let rebuild = n("rebuild_after_edit.seconds")?;
    let (ci_old, ci_new) = (n("ci_old.seconds")?, n("ci_new.seconds")?);
    let program = "`cargo build --release -p wagon`".to_string();
    let dash = || "-".to_string();
    Ok(vec![
        timing_row(vec![
            "first build of the program".into(),
            program.clone(),
            format!("{old:.0} s"),
            format!("{new:.0} s"),
            format!("{:.2}", new / old),
            "0.4".into(),
        ]),
        timing_row(vec![
            format!(
                "rebuild after editing a compiled model (`{}` -> `{}` in `{}`)",
                super::build_cost::EDIT_FROM,
                super::build_cost::EDIT_TO,
                super::build_cost::EDITED_FILE
            ),
            program.clone(),
            dash(),
            format!("{rebuild:.0} s"),
            format!("{:.2} of old's first build", rebuild / old),
            "0.1".into(),
        ]),
        timing_row(vec![
            "first build of README's test command".into(),
            "`cargo test --workspace --release --no-run`".into(),
            dash(),
            format!("{:.0} s", n("first_test_build.seconds")?),
            dash(),
            dash(),
        ]),
        timing_row(vec![
            "README's main command after its test command".into(),
            format!("{program} after `cargo test --workspace --release --no-run`"),
            dash(),
            built("main_after_tests")?,
            dash(),
            "nothing but the binary".into(),
        ]),
        timing_row(vec![
            "one test package after a workspace test build".into(),
            "`cargo test --release -p models --test rig_snapshot --no-run`".into(),
            dash(),
            built("one_test_package")?,
            dash(),
            dash(),
        ]),
        timing_row(vec![
            "CI on a clean clone (README's test command and the checks beside it)".into(),
            "`bash .ci/run`".into(),
            format!("{ci_old:.0} s"),
            format!("{ci_new:.0} s"),
            format!("{:.2}", ci_new / ci_old),
            "0.4".into(),
        ]),
    ])
}

/// The rows of the table a benchmark printed under `header`, as printed.
fn printed_table(runs: &Runs, bench: &str, header: &[&str]) -> Result<Vec<Row>, String> {
    let tables = runs
        .get(bench)
        .and_then(|v| v.get(PRINTED_TABLES))
        .and_then(Value::as_array)
        .ok_or_else(|| format!("benchmark {bench} did not run"))?;
    let cells = |v: &Value| -> Vec<String> {
        v.as_array()
            .into_iter()
            .flatten()
            .map(|c| c.as_str().unwrap_or_default().to_string())
            .collect()
    };
    let table = tables
        .iter()
        .find(|t| cells(&t["header"]) == header)
        .ok_or_else(|| {
            format!(
                "{bench} printed no table headed `{}`",
                row_line(&header.iter().map(|h| h.to_string()).collect::<Vec<_>>())
            )
        })?;
    let rows: Vec<Row> = table["rows"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|r| timing_row(cells(r)))
        .collect();
    if rows.is_empty() {
        return Err(format!(
            "{bench}'s table `{}` has no rows",
            header.join(" | ")
        ));
    }
    Ok(rows)
}

/// The one divan benchmark of `bench` whose path starts with `prefix`
/// (arguments are printed as divan formats them).
fn median_by_prefix(runs: &Runs, bench: &str, prefix: &str) -> Result<f64, String> {
    let map = runs
        .get(bench)
        .and_then(Value::as_object)
        .ok_or_else(|| format!("benchmark {bench} did not run"))?;
    let mut found = map.iter().filter(|(k, _)| k.starts_with(prefix));
    match (found.next(), found.next()) {
        (Some((_, v)), None) => v["median_s"]
            .as_f64()
            .ok_or_else(|| format!("{bench}: {prefix}: no median")),
        (None, _) => Err(format!("{bench} has no benchmark {prefix}...")),
        (Some(_), Some(_)) => Err(format!("{bench}: more than one benchmark {prefix}...")),
    }
}

fn bench_newton_matrix_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let n = |path: &str| number(runs, "bench-wagon", path);
    let base = n("newton_matrix_condensed.median_s")?;
    [
        (
            "condensed onto the 114 speeds (`runtime/src/solver/condensed.rs`)",
            "newton_matrix_condensed",
        ),
        ("faer's general sparse LU", "newton_matrix_sparse_lu"),
    ]
    .into_iter()
    .map(|(label, bench)| {
        let median = n(&format!("{bench}.median_s"))?;
        Ok(timing_row(vec![
            label.to_string(),
            time(n(&format!("{bench}.fastest_s"))?),
            time(median),
            format!("{:.2}", median / base),
        ]))
    })
    .collect()
}

/// Contact points per sample of `runtime/benches/contact.rs`.
const CONTACT_POINTS: f64 = 1024.0;

fn bench_contact_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let per_point =
        |prefix: &str| median_by_prefix(runs, "bench-contact", prefix).map(|t| t / CONTACT_POINTS);
    ratio_rows(
        &[
            (
                "baseline: the normal spring-damper alone",
                "baseline_normal_spring_damper",
            ),
            ("stuck (elastic bristles)", "point_plane/(\"stuck\""),
            ("presliding band", "point_plane/(\"presliding\""),
            ("sliding", "point_plane/(\"sliding\""),
            ("out of contact", "point_plane/(\"open\""),
        ],
        per_point,
        1,
    )
}

/// The rig's 10 s driven after its 0.05 s settling phase.
const RIG_REAL_TIME_S: f64 = 10.05;

/// The source's mean steps at the study's contact stiffnesses
/// (docs/reference-wagon.md, the rig), by Kc in MN/m as the bench prints it.
const RIG_SOURCE_MEAN_STEP: [(&str, &str); 2] =
    [("8.29", "about 0.1 ms"), ("165.8", "about 0.025 ms")];

fn bench_rig_rows(runs: &Runs) -> Result<Vec<Row>, String> {
    let wall = |bench: &str| number(runs, "bench-rig", &format!("{bench}.median_s"));
    let row = |label: String, t: f64, rest: [String; 3]| {
        let mut cells = vec![label, time(t), format!("{:.1}x", RIG_REAL_TIME_S / t)];
        cells.extend(rest);
        timing_row(cells)
    };
    let mut rows = Vec::new();
    for steps in printed_table(runs, "bench-rig", RIG_STEPS)? {
        let [kc, steps, rejected, mean_ms] = &steps.cells[..] else {
            return Err(format!(
                "bench-rig: the row `{}` has not 4 cells",
                steps.cells.join(" | ")
            ));
        };
        let newton_per_m: f64 = kc
            .parse::<f64>()
            .map_err(|_| format!("bench-rig: Kc `{kc}` is not a number"))?
            * 1e6;
        let t = wall(&format!(
            "vertical_empty_10s/{}",
            newton_per_m.round() as u64
        ))?;
        let source = RIG_SOURCE_MEAN_STEP
            .iter()
            .find(|(k, _)| k == kc)
            .map_or("-", |(_, step)| step);
        rows.push(row(
            format!("Kc = {kc} MN/m"),
            t,
            [
                format!("{steps} ({rejected})"),
                format!("{mean_ms} ms"),
                source.to_string(),
            ],
        ));
    }
    for (label, bench) in [
        (
            "baseline: 58 MN/m with nothing recorded (the solver alone)",
            "baseline_58_nothing_recorded",
        ),
        (
            "baseline: 58 MN/m recording every state and output each 0.1 ms",
            "baseline_58_every_state_each_0_1_ms",
        ),
    ] {
        let dash = || "-".to_string();
        rows.push(row(
            label.to_string(),
            wall(bench)?,
            [dash(), dash(), dash()],
        ));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "intro\n<!-- figures:t begin -->\nstamp\n\n| a | b |\n|---|---|\n| x | 1 |\n| t | 2 s |\n<!-- figures:t end -->\nafter\n";

    fn rows(one: &str, time: &str) -> Vec<Row> {
        vec![
            Row {
                cells: vec!["x".into(), one.into()],
                checked: true,
            },
            Row {
                cells: vec!["t".into(), time.into()],
                checked: false,
            },
        ]
    }

    #[test]
    fn a_changed_figure_is_stale_and_a_changed_wall_time_is_not() {
        let (s, e) = block_span(DOC, "t").unwrap();
        assert!(differences(&DOC[s..e], &rows("1", "9 s")).is_empty());
        let d = differences(&DOC[s..e], &rows("1.5", "2 s"));
        assert_eq!(d, vec!["document `| x | 1 |`, computed `| x | 1.5 |`"]);
        let d = differences(&DOC[s..e], &rows("1", "2 s")[..1]);
        assert_eq!(d[0], "2 rows in the document, 1 computed");
    }

    #[test]
    fn every_benchmark_table_is_written_from_a_benchmark_that_runs() {
        for block in BLOCKS {
            if let Source::Bench(name) = block.source {
                assert!(
                    BENCHES.iter().any(|(b, _)| *b == name),
                    "{}: {name} is not in BENCHES",
                    block.name
                );
            }
        }
        for &(name, _) in BENCHES {
            assert!(
                BLOCKS.iter().any(|b| b.source == Source::Bench(name)),
                "{name} feeds no table"
            );
        }
    }

    #[test]
    fn a_missing_marker_is_named() {
        assert!(block_span(DOC, "u")
            .unwrap_err()
            .contains("figures:u begin"));
        let cut = &DOC[..DOC.find("<!-- figures:t end").unwrap()];
        assert!(block_span(cut, "t").unwrap_err().contains("figures:t end"));
    }
}
