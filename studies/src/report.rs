//! A run's results folder as one self-contained HTML page: the summary
//! table, the parameters as run and the solver statistics (all read from
//! `summary.json`), and every plot of the folder inline as SVG. For a
//! reviewer who would rather look than read JSON; nothing on the page is
//! fetched from anywhere.
//!
//! The page counts its own plots when it loads and writes the count into
//! `<body data-plots="shown/total">`, so a browser test can check that
//! every plot is there (`.ci/check-report`).

use serde_json::{Map, Value};
use std::fmt::{self, Write as _};
use std::fs;
use std::path::{Path, PathBuf};

/// Why a report was not written.
#[derive(Debug)]
pub enum ReportError {
    /// The folder has no readable `summary.json`.
    NoSummary { path: PathBuf, reason: String },
    /// `summary.json` is not a JSON object.
    BadSummary { path: PathBuf, reason: String },
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReportError::NoSummary { path, reason } => write!(
                f,
                "{}: {reason}; give the results folder of a run (hunting, sweep, stability...)",
                path.display()
            ),
            ReportError::BadSummary { path, reason } => {
                write!(f, "{}: not a run summary: {reason}", path.display())
            }
            ReportError::Io { path, error } => write!(f, "{}: {error}", path.display()),
        }
    }
}

impl std::error::Error for ReportError {}

/// The file a report is written to, inside the results folder.
pub const REPORT_FILE: &str = "report.html";

/// Rows of one table shown on the page; the rest are in `summary.json`.
const MAX_ROWS: usize = 200;

/// Writes `dir/report.html` from `dir/summary.json` and the folder's SVG
/// plots, titled `title` (e.g. "wagon hunting"), and returns its path.
pub fn write(dir: &Path, title: &str) -> Result<PathBuf, ReportError> {
    let summary_path = dir.join("summary.json");
    let text = fs::read_to_string(&summary_path).map_err(|e| ReportError::NoSummary {
        path: summary_path.clone(),
        reason: e.to_string(),
    })?;
    let summary: Value = serde_json::from_str(&text).map_err(|e| ReportError::BadSummary {
        path: summary_path.clone(),
        reason: e.to_string(),
    })?;
    let Value::Object(summary) = summary else {
        return Err(ReportError::BadSummary {
            path: summary_path,
            reason: "it is not a JSON object".to_string(),
        });
    };
    let plots = plots(dir)?;
    let html = page(title, &summary, &plots);
    let path = dir.join(REPORT_FILE);
    fs::write(&path, html).map_err(|error| ReportError::Io {
        path: path.clone(),
        error,
    })?;
    Ok(path)
}

/// A plot to show: its file name and its SVG text.
struct Plot {
    name: String,
    svg: String,
}

/// The folder's SVG plots, in the order of their names.
fn plots(dir: &Path) -> Result<Vec<Plot>, ReportError> {
    let io = |error| ReportError::Io {
        path: dir.to_path_buf(),
        error,
    };
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let svg = fs::read_to_string(&path).map_err(|error| ReportError::Io {
                path: path.clone(),
                error,
            })?;
            // Inline SVG needs no XML declaration.
            let svg = match svg.find("<svg") {
                Some(start) => svg[start..].to_string(),
                None => svg,
            };
            let name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            Ok(Plot { name, svg })
        })
        .collect()
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1250px;color:#222}\
table{border-collapse:collapse;margin:0.5em 0 1.5em}\
th,td{border:1px solid #ccc;padding:0.2em 0.6em;text-align:left}\
td.n{text-align:right;font-variant-numeric:tabular-nums}\
th{background:#f0f0f0}figure{margin:1em 0}figure svg{width:100%;height:auto}\
figcaption{color:#555}nav a{margin-right:1em}";

/// Counts the plots that render with a size and writes the count on the
/// body; a missing plot is a console error.
const SCRIPT: &str = "window.addEventListener('load',function(){\
var f=document.querySelectorAll('figure.plot');var shown=0;\
f.forEach(function(x){var s=x.querySelector('svg');\
if(s&&s.getBoundingClientRect().width>0&&s.querySelectorAll('polyline,path,circle,rect').length>0){shown++;}});\
document.body.dataset.plots=shown+'/'+f.length;\
if(shown<f.length){console.error('report: '+(f.length-shown)+' of '+f.length+' plots not shown');}});";

fn page(title: &str, summary: &Map<String, Value>, plots: &[Plot]) -> String {
    let model = summary.get("model").and_then(Value::as_str);
    let heading = match model {
        Some(m) => format!("{title}: {m}"),
        None => title.to_string(),
    };
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n<script>{SCRIPT}</script>\n</head>\n<body>\n\
         <h1>{}</h1>\n<p>Written by wagon {} from <code>summary.json</code> and the plots of this folder.</p>\n",
        escape(&heading),
        escape(&heading),
        env!("CARGO_PKG_VERSION"),
    );
    let sections: Vec<&String> = summary
        .iter()
        .filter(|(_, v)| v.is_object() || v.is_array())
        .map(|(k, _)| k)
        .collect();
    h.push_str("<nav><a href=\"#summary\">summary</a>");
    if !plots.is_empty() {
        h.push_str("<a href=\"#plots\">plots</a>");
    }
    for k in &sections {
        let _ = write!(h, "<a href=\"#{}\">{}</a>", anchor(k), escape(&label(k)));
    }
    h.push_str("</nav>\n<h2 id=\"summary\">Summary</h2>\n");
    let scalars: Vec<(String, &Value)> = summary
        .iter()
        .filter(|(_, v)| !v.is_object() && !v.is_array())
        .map(|(k, v)| (k.clone(), v))
        .collect();
    key_value_table(&mut h, &scalars);
    if !plots.is_empty() {
        h.push_str("<h2 id=\"plots\">Plots</h2>\n");
        for p in plots {
            let _ = write!(
                h,
                "<figure class=\"plot\">{}<figcaption>{}.svg</figcaption></figure>\n",
                p.svg,
                escape(&p.name)
            );
        }
    }
    for k in sections {
        let _ = writeln!(h, "<h2 id=\"{}\">{}</h2>", anchor(k), escape(&label(k)));
        section(&mut h, &summary[k]);
    }
    h.push_str("</body>\n</html>\n");
    h
}

/// An object as a key/value table (nested objects by dotted keys), an array
/// of objects as a table with a column per key, an array of values as a list.
fn section(h: &mut String, value: &Value) {
    match value {
        Value::Object(map) => {
            let mut rows = Vec::new();
            flatten("", map, &mut rows);
            key_value_table(h, &rows);
        }
        Value::Array(items) if items.iter().all(Value::is_object) && !items.is_empty() => {
            let mut columns: Vec<String> = Vec::new();
            for item in items {
                for k in item.as_object().into_iter().flat_map(|m| m.keys()) {
                    if !columns.contains(k) {
                        columns.push(k.clone());
                    }
                }
            }
            h.push_str("<table>\n<tr>");
            for c in &columns {
                let _ = write!(h, "<th>{}</th>", escape(&label(c)));
            }
            h.push_str("</tr>\n");
            for item in items.iter().take(MAX_ROWS) {
                h.push_str("<tr>");
                for c in &columns {
                    cell(h, item.get(c).unwrap_or(&Value::Null));
                }
                h.push_str("</tr>\n");
            }
            h.push_str("</table>\n");
            if items.len() > MAX_ROWS {
                let _ = writeln!(
                    h,
                    "<p>The first {MAX_ROWS} of {} rows; all are in <code>summary.json</code>.</p>",
                    items.len()
                );
            }
        }
        Value::Array(items) => {
            let text: Vec<String> = items.iter().map(scalar_text).collect();
            let _ = writeln!(h, "<p>{}</p>", escape(&text.join(", ")));
        }
        other => {
            let _ = writeln!(h, "<p>{}</p>", escape(&scalar_text(other)));
        }
    }
}

fn flatten<'a>(prefix: &str, map: &'a Map<String, Value>, rows: &mut Vec<(String, &'a Value)>) {
    for (k, v) in map {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Object(inner) => flatten(&key, inner, rows),
            _ => rows.push((key, v)),
        }
    }
}

fn key_value_table(h: &mut String, rows: &[(String, &Value)]) {
    h.push_str("<table>\n");
    for (k, v) in rows {
        let _ = write!(h, "<tr><th>{}</th>", escape(&label(k)));
        cell(h, v);
        h.push_str("</tr>\n");
    }
    h.push_str("</table>\n");
}

fn cell(h: &mut String, v: &Value) {
    let class = if v.is_number() { " class=\"n\"" } else { "" };
    let _ = write!(h, "<td{class}>{}</td>", escape(&scalar_text(v)));
}

/// A value as the page shows it: numbers to six significant digits.
fn scalar_text(v: &Value) -> String {
    match v {
        Value::Null => "—".to_string(),
        Value::Bool(b) => if *b { "yes" } else { "no" }.to_string(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.to_string(),
            (None, Some(f)) => number(f),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Six significant digits, without trailing zeros; scientific notation
/// outside 1e-4..1e9.
fn number(f: f64) -> String {
    if f == 0.0 || !f.is_finite() {
        return f.to_string();
    }
    let magnitude = f.abs().log10().floor() as i32;
    if !(-4..9).contains(&magnitude) {
        return format!("{f:.5e}");
    }
    let decimals = (5 - magnitude).max(0) as usize;
    let text = format!("{f:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Unit suffixes of summary.json's keys and the units they stand for.
const UNIT_SUFFIXES: [(&str, &str); 9] = [
    ("_m_per_s", "m/s"),
    ("_per_s", "1/s"),
    ("_mm", "mm"),
    ("_m", "m"),
    ("_s", "s"),
    ("_hz", "Hz"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_n", "N"),
];

/// A key as a column heading: `amplitude_m` is "amplitude [m]".
fn label(key: &str) -> String {
    let (path, last) = match key.rsplit_once('.') {
        Some((p, l)) => (format!("{p}."), l),
        None => (String::new(), key),
    };
    for (suffix, unit) in UNIT_SUFFIXES {
        if let Some(stem) = last.strip_suffix(suffix) {
            if !stem.is_empty() {
                return format!("{path}{} [{unit}]", stem.replace('_', " "));
            }
        }
    }
    format!("{path}{}", last.replace('_', " "))
}

fn anchor(key: &str) -> String {
    key.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect()
}

fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("wagon-report-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_summary_becomes_tables_and_every_svg_a_figure() {
        let dir = scratch("tables");
        fs::write(
            dir.join("summary.json"),
            r#"{"model": "empty", "amplitude_m": 0.0063285, "hunting": true,
               "solver": {"steps": 7192, "h_min": 1e-6},
               "parameters": [{"name": "speed", "unit": "m/s", "value": 23.0},
                              {"name": "car_body_mass", "unit": "kg", "value": 12400.0}]}"#,
        )
        .unwrap();
        fs::write(
            dir.join("b.svg"),
            "<?xml version=\"1.0\"?>\n<svg><path d=\"M0 0\"/></svg>",
        )
        .unwrap();
        fs::write(dir.join("a.svg"), "<svg><polyline/></svg>").unwrap();
        let path = write(&dir, "wagon hunting").unwrap();
        let html = fs::read_to_string(path).unwrap();
        assert!(html.contains("<h1>wagon hunting: empty</h1>"));
        assert!(html.contains("<tr><th>amplitude [m]</th><td class=\"n\">0.0063285</td></tr>"));
        assert!(html.contains("<tr><th>hunting</th><td>yes</td></tr>"));
        assert!(html.contains("<tr><th>h min</th><td class=\"n\">1.00000e-6</td></tr>"));
        assert!(html.contains("<th>name</th><th>unit</th><th>value</th>"));
        assert!(html.contains("<td>car_body_mass</td><td>kg</td><td class=\"n\">12400</td>"));
        assert_eq!(html.matches("<figure class=\"plot\"><svg>").count(), 2);
        assert!(!html.contains("<?xml"));
        assert!(html.find("a.svg").unwrap() < html.find("b.svg").unwrap());
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_folder_without_a_summary_is_refused_with_what_to_give() {
        let dir = scratch("empty");
        let e = write(&dir, "wagon hunting").unwrap_err().to_string();
        assert!(e.contains("summary.json"), "{e}");
        assert!(e.contains("give the results folder of a run"), "{e}");
        fs::write(dir.join("summary.json"), "[1, 2]").unwrap();
        let e = write(&dir, "wagon hunting").unwrap_err().to_string();
        assert!(e.contains("not a run summary"), "{e}");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn numbers_keep_six_significant_digits_and_text_is_escaped() {
        assert_eq!(number(23.0), "23");
        assert_eq!(number(0.14052437382), "0.140524");
        assert_eq!(number(12400.000001), "12400");
        assert_eq!(number(2.5e-7), "2.50000e-7");
        assert_eq!(escape("a < b & \"c\""), "a &lt; b &amp; &quot;c&quot;");
        assert_eq!(
            label("peak_lateral_velocity_m_per_s"),
            "peak lateral velocity [m/s]"
        );
        assert_eq!(label("case.speed_m_per_s"), "case.speed [m/s]");
        assert_eq!(label("m"), "m");
    }
}
