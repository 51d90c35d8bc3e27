//! A benchmark's output read back into numbers, so that `wagon figures
//! --bench` writes the documents' benchmark tables from a run of the
//! benchmarks rather than by hand: divan's result table (divan prints no
//! machine-readable output), and the markdown tables a benchmark's own
//! report prints in the documents' form.
//!
//! Divan's table is a tree: the binary's name, then one line per benchmark
//! or group, drawn with `├─`, `╰─` and `│`, and the columns fastest,
//! slowest, median, mean (times with their unit), samples and iterations
//! separated by `│`. A benchmark with arguments is a group whose children
//! are the arguments, printed as divan formats them (`8290000`,
//! `("stuck", 0.5, 0.001, 0.0001)`).

use serde::Serialize;
use std::collections::BTreeMap;

/// One benchmark's times [s] and counts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Measured {
    pub fastest_s: f64,
    pub slowest_s: f64,
    pub median_s: f64,
    pub mean_s: f64,
    pub samples: u64,
    pub iters: u64,
}

/// Every benchmark of a divan run, by its path below the binary joined with
/// `/` (`main_job_run/jit`), the names in lower case.
pub fn divan_table(output: &str) -> Result<BTreeMap<String, Measured>, String> {
    let mut path: Vec<String> = Vec::new();
    let mut found = BTreeMap::new();
    for line in output.lines() {
        // Depth: three characters of tree drawing per level.
        let prefix = line
            .chars()
            .take_while(|c| matches!(c, '│' | '├' | '╰' | '─' | ' '))
            .count();
        let rest: String = line.chars().skip(prefix).collect();
        let columns: Vec<&str> = rest.split('│').map(str::trim).collect();
        let (name, fastest) = name_and_time(columns[0]);
        let words: Vec<&str> = columns[0].split_whitespace().collect();
        let is_throughput =
            fastest.is_none() && words.len() == 2 && words[0].parse::<f64>().is_ok();
        if name.is_empty() || rest.contains("fastest") || is_throughput {
            // Blank lines, the header's column names and throughput lines
            // are not benchmarks.
            continue;
        }
        if prefix == 0 {
            // The binary's own line, or divan's preamble.
            path.clear();
            continue;
        }
        let depth = prefix / 3;
        path.truncate(depth - 1);
        path.push(name.to_lowercase());
        let Some(fastest) = fastest else {
            // A group: its children carry the numbers.
            continue;
        };
        if columns.len() < 6 {
            return Err(format!(
                "`{line}`: {} columns, divan prints 6",
                columns.len()
            ));
        }
        let time = |k: usize| seconds(columns[k]).ok_or_else(|| format!("`{line}`: column {k}"));
        let count = |k: usize| {
            columns[k]
                .parse::<u64>()
                .map_err(|_| format!("`{line}`: column {k} is not a count"))
        };
        found.insert(
            path.join("/"),
            Measured {
                fastest_s: fastest,
                slowest_s: time(1)?,
                median_s: time(2)?,
                mean_s: time(3)?,
                samples: count(4)?,
                iters: count(5)?,
            },
        );
    }
    if found.is_empty() {
        return Err("no benchmark results in the output (is it divan's table?)".into());
    }
    Ok(found)
}

/// A first column, `name   3.22 s`: the name, and the fastest time when the
/// line is a benchmark's rather than a group's.
fn name_and_time(cell: &str) -> (&str, Option<f64>) {
    let split = cell.rsplit_once(' ').and_then(|(head, unit)| {
        let (name, value) = head.trim_end().rsplit_once(' ')?;
        seconds(&format!("{value} {unit}")).map(|t| (name.trim_end(), t))
    });
    match split {
        Some((name, t)) => (name, Some(t)),
        None => (cell, None),
    }
}

/// A markdown table printed by a benchmark: its header's cells and its
/// rows' cells, trimmed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PrintedTable {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// Every markdown table in a benchmark's output: runs of lines that start
/// and end with `|`, the second of which is the header's rule.
pub fn markdown_tables(output: &str) -> Vec<PrintedTable> {
    let cells = |line: &str| -> Vec<String> {
        let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
        inner.split('|').map(|c| c.trim().to_string()).collect()
    };
    let is_row = |line: &str| {
        let l = line.trim();
        l.len() > 1 && l.starts_with('|') && l.ends_with('|')
    };
    let lines: Vec<&str> = output.lines().collect();
    let mut tables = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        let rule = lines.get(k + 1).is_some_and(|l| {
            is_row(l)
                && cells(l)
                    .iter()
                    .all(|c| !c.is_empty() && c.chars().all(|ch| matches!(ch, '-' | ':')))
        });
        if !(is_row(lines[k]) && rule) {
            k += 1;
            continue;
        }
        let header = cells(lines[k]);
        k += 2;
        let mut rows = Vec::new();
        while k < lines.len() && is_row(lines[k]) {
            rows.push(cells(lines[k]));
            k += 1;
        }
        tables.push(PrintedTable { header, rows });
    }
    tables
}

/// A divan time, `631.2 µs`, in seconds.
fn seconds(text: &str) -> Option<f64> {
    let (value, unit) = text.split_once(' ')?;
    let scale = match unit.trim() {
        "ps" => 1e-12,
        "ns" => 1e-9,
        "µs" | "us" => 1e-6,
        "ms" => 1e-3,
        "s" => 1.0,
        "m" => 60.0,
        _ => return None,
    };
    value.parse::<f64>().ok().map(|v| v * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table as divan 0.1 prints it, with a group of arguments and a
    /// throughput line.
    const TABLE: &str = "\
Timer precision: 20 ns
wagon                       fastest       │ slowest       │ median        │ mean          │ samples │ iters
├─ compile_jit              3.22 s        │ 3.5 s         │ 3.3 s         │ 3.34 s        │ 3       │ 3
├─ main_job_run                           │               │               │               │         │
│  ├─ Compiled              20.96 s       │ 20.96 s       │ 20.96 s       │ 20.96 s       │ 1       │ 1
│  ╰─ Jit                   22.49 s       │ 22.49 s       │ 22.49 s       │ 22.49 s       │ 1       │ 1
╰─ rhs_jit                  45.8 µs       │ 61.2 µs       │ 46.1 µs       │ 47 µs         │ 100     │ 800
                            65.12 MB/s    │ 45.36 MB/s    │ 62.89 MB/s    │ 61.19 MB/s    │         │
";

    #[test]
    fn divan_s_table_reads_back_into_seconds() {
        let t = divan_table(TABLE).unwrap();
        let keys: Vec<&str> = t.keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "compile_jit",
                "main_job_run/compiled",
                "main_job_run/jit",
                "rhs_jit"
            ]
        );
        assert_eq!(t["compile_jit"].fastest_s, 3.22);
        assert_eq!(t["main_job_run/jit"].median_s, 22.49);
        let rhs = &t["rhs_jit"];
        assert!((rhs.fastest_s - 45.8e-6).abs() < 1e-18 && (rhs.mean_s - 47e-6).abs() < 1e-18);
        assert_eq!((rhs.samples, rhs.iters), (100, 800));
    }

    /// Arguments as divan prints them: numbers, and tuples by `Debug`.
    const ARGS: &str = "\
contact                         fastest       │ slowest       │ median        │ mean          │ samples │ iters
├─ point_plane                                │               │               │               │         │
│  ├─ (\"open\", 0.5, 0.001, -0.0001)  9.1 µs    │ 12 µs         │ 9.5 µs        │ 9.6 µs        │ 100     │ 100
│  │                             112.5 Mitem/s │ 85.3 Mitem/s  │ 107.7 Mitem/s │ 106.6 Mitem/s │         │
│  ╰─ (\"stuck\", 0.5, 0.001, 0.0001)  18 µs    │ 25 µs         │ 18.5 µs       │ 19 µs         │ 100     │ 100
╰─ vertical_empty_10s                         │               │               │               │         │
   ╰─ 8290000                   1.013 s       │ 1.1 s         │ 1.02 s        │ 1.03 s        │ 7       │ 7
";

    #[test]
    fn arguments_with_spaces_and_numbers_are_names() {
        let t = divan_table(ARGS).unwrap();
        let keys: Vec<&str> = t.keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "point_plane/(\"open\", 0.5, 0.001, -0.0001)",
                "point_plane/(\"stuck\", 0.5, 0.001, 0.0001)",
                "vertical_empty_10s/8290000"
            ]
        );
        assert!(
            (t["point_plane/(\"stuck\", 0.5, 0.001, 0.0001)"].median_s - 18.5e-6).abs() < 1e-18
        );
        assert_eq!(t["vertical_empty_10s/8290000"].samples, 7);
    }

    #[test]
    fn printed_markdown_tables_are_read_with_their_headers() {
        let out = "Park\n| problem | error |\n|---|---:|\n| a | 1e-3 |\n| b |  |\n\n| x |\nnot a table\n| k | v |\n| --- | --- |\n";
        let t = markdown_tables(out);
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].header, ["problem", "error"]);
        assert_eq!(t[0].rows, [vec!["a", "1e-3"], vec!["b", ""]]);
        assert_eq!(t[1].header, ["k", "v"]);
        assert!(t[1].rows.is_empty());
    }

    #[test]
    fn text_that_is_not_a_table_is_an_error() {
        assert!(divan_table("error: could not compile").is_err());
        assert!(divan_table(
            "wagon   fastest │ slowest\n├─ x   3 parsecs │ 1 s │ 1 s │ 1 s │ 1 │ 1\n"
        )
        .is_err());
        assert_eq!(seconds("1.5 ms"), Some(1.5e-3));
        assert_eq!(seconds("12"), None);
    }
}
