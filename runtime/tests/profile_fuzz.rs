//! The profile importers on damaged files: the shipped SIMPACK (.prw,
//! .prr), MiniProf (.ban) and two-column files with lines deleted,
//! repeated or cut, numbers replaced by NaN, infinities, huge or empty
//! values, and arbitrary text. Each is read as a wheel and as a rail:
//! never a panic; a refusal names the file; a profile that is accepted is
//! finite and builds a wheel/rail element (or is refused there too, with a
//! message). Bounded for the test suite; `PROPTEST_CASES` raises it.

use proptest::prelude::*;
use runtime::wheel_rail::import::{parse_rail, parse_wheel};
use runtime::wheel_rail::{
    s1002, uic60, ContactParameters, ProfileFormat, TrackLayout, WheelRailElement,
};
use std::path::Path;

const CASES: u32 = 400;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|c| c.parse().ok())
            .unwrap_or(CASES),
        ..ProptestConfig::default()
    }
}

/// The shipped files with the format each is read in.
fn files() -> Vec<(&'static str, String, ProfileFormat)> {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    [
        ("profiles/MBench_S1002_v3.prw", ProfileFormat::Simpack),
        ("profiles/MBench_UIC60_v3.prr", ProfileFormat::Simpack),
        ("profiles/MBench_UIC60_v3.ban", ProfileFormat::MiniProf),
        ("en15302/RUIC519A.dat", ProfileFormat::TwoColumn),
        ("en15302/SUIC519A.dat", ProfileFormat::TwoColumn),
    ]
    .into_iter()
    .map(|(name, format)| {
        let text = std::fs::read_to_string(data.join(name)).expect("shipped profile");
        (name, text, format)
    })
    .collect()
}

#[derive(Clone, Debug)]
enum Damage {
    DeleteLine(usize),
    RepeatLine(usize),
    CutAt(usize),
    Number(usize, &'static str),
    InsertLine(usize, String),
}

const NUMBERS: &[&str] = &[
    "NaN", "inf", "-inf", "1e308", "-1e308", "", "1e-308", "0", "x", "1,5", "--1",
];

fn damage() -> impl Strategy<Value = Damage> {
    prop_oneof![
        any::<usize>().prop_map(Damage::DeleteLine),
        any::<usize>().prop_map(Damage::RepeatLine),
        any::<usize>().prop_map(Damage::CutAt),
        (any::<usize>(), proptest::sample::select(NUMBERS)).prop_map(|(i, n)| Damage::Number(i, n)),
        (any::<usize>(), ".{0,40}").prop_map(|(i, l)| Damage::InsertLine(i, l)),
    ]
}

fn damaged(text: &str, damages: &[Damage]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for d in damages {
        let n = lines.len().max(1);
        match d {
            Damage::DeleteLine(i) if !lines.is_empty() => {
                lines.remove(i % n);
            }
            Damage::RepeatLine(i) if !lines.is_empty() => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Damage::CutAt(i) => {
                let all = lines.join("\n");
                let mut cut = i % (all.len() + 1);
                while !all.is_char_boundary(cut) {
                    cut -= 1;
                }
                lines = all[..cut].lines().map(str::to_string).collect();
            }
            Damage::Number(i, with) if !lines.is_empty() => {
                // Replace the first number-looking field of a line.
                let l = &mut lines[i % n];
                let fields: Vec<String> = l.split_whitespace().map(str::to_string).collect();
                if let Some(k) = fields.iter().position(|f| f.parse::<f64>().is_ok()) {
                    let mut fields = fields;
                    fields[k] = with.to_string();
                    *l = fields.join(" ");
                }
            }
            Damage::InsertLine(i, text) => lines.insert(i % n.max(1), text.clone()),
            _ => {}
        }
    }
    lines.join("\n")
}

/// Reads `text` as a wheel and as a rail in `format`, checking each outcome.
fn read_both(name: &str, text: &str, format: ProfileFormat) {
    let layout = TrackLayout::default();
    match parse_wheel(name, text, format) {
        Err(e) => assert!(e.to_string().contains(name), "{e}"),
        Ok(wheel) => {
            if let Err(e) =
                WheelRailElement::new(&wheel, &uic60(), layout, ContactParameters::default())
            {
                assert!(!e.to_string().is_empty());
            }
        }
    }
    match parse_rail(name, text, format) {
        Err(e) => assert!(e.to_string().contains(name), "{e}"),
        Ok(rail) => {
            if let Err(e) =
                WheelRailElement::new(&s1002(), &rail, layout, ContactParameters::default())
            {
                assert!(!e.to_string().is_empty());
            }
        }
    }
}

#[test]
fn the_shipped_files_read_as_their_body() {
    for (name, text, format) in files() {
        let wheel = name.contains("S1002") || name.contains("RUIC");
        if wheel {
            parse_wheel(name, &text, format).unwrap_or_else(|e| panic!("{e}"));
        } else {
            parse_rail(name, &text, format).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

#[test]
fn damaged_profile_files_are_refused_or_read_never_a_panic() {
    let files = files();
    proptest!(config(), |(which in 0..files.len(), damages in proptest::collection::vec(damage(), 1..4))| {
        let (name, text, format) = &files[which];
        read_both(name, &damaged(text, &damages), *format);
    });
}

#[test]
fn arbitrary_text_in_every_format_never_panics() {
    proptest!(config(), |(text in "(.{0,30}\n){0,12}", format in proptest::sample::select(vec![
        ProfileFormat::TwoColumn,
        ProfileFormat::Simpack,
        ProfileFormat::MiniProf,
    ]))| {
        read_both("fuzz.txt", &text, format);
    });
}
