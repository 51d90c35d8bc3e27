//! `wagon springs` run as a program: Table 2.2 of the source within 3%.

use crate::common::{assert_ok, wagon};

/// Table 2.2 (reference-wagon.md section 2) in SI units: kz, kx = ky, ktheta / kbeta, kpsi.
const WEDGE_SPRING: [(&str, f64); 6] = [
    ("kz", 585e3),
    ("kx", 479e3),
    ("ky", 479e3),
    ("ktheta", 12e3),
    ("kbeta", 12e3),
    ("kpsi", 5e3),
];
const BOLSTER_NEST: [(&str, f64); 6] = [
    ("kz", 2930e3),
    ("kx", 2397e3),
    ("ky", 2397e3),
    ("ktheta", 73e3),
    ("kbeta", 97e3),
    ("kpsi", 25e3),
];

#[test]
fn springs_json_is_table_2_2() {
    let out = wagon(&["springs", "--json"]);
    assert_ok(&out);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    for (element, table) in [
        ("wedge_spring", WEDGE_SPRING),
        ("bolster_nest", BOLSTER_NEST),
    ] {
        for (key, expected) in table {
            let value = json[element][key]
                .as_f64()
                .unwrap_or_else(|| panic!("{element}.{key} missing"));
            let error = (value - expected).abs() / expected;
            // Table 2.2 prints k_psi to one or two figures, rounded from
            // 4.55 kN m/rad per set (reference-wagon.md: "checked 4.5"): 5 and 25 (= 5 x 5).
            // Every other value is within 3%.
            let tolerance = if key == "kpsi" { 0.10 } else { 0.03 };
            assert!(
                error <= tolerance,
                "{element}.{key} = {value}, Table 2.2 {expected} ({:.1}%)",
                100.0 * error
            );
        }
    }
    // reference-wagon.md section 4: the formula gives 5.53 Hz empty (source 5.47 Hz) and
    // 2.41 Hz loaded with Table 2.2's springs; ours are within 0.5% of those.
    let bounce = &json["bolster_bounce"];
    let empty = bounce["empty_hz"].as_f64().unwrap();
    let loaded = bounce["loaded_hz"].as_f64().unwrap();
    assert!((empty - 5.53).abs() < 0.005 * 5.53, "empty {empty}");
    assert!((loaded - 2.41).abs() < 0.005 * 2.41, "loaded {loaded}");
    assert_eq!(bounce["source_empty_hz"], 5.47);
    // The inputs used are part of the answer.
    let coils = json["inputs"]["set_coils"].as_array().unwrap();
    assert_eq!(coils.len(), 2);
    assert_eq!(coils[1]["wire_diameter"], 0.03);
    assert_eq!(
        json["inputs"]["nest_positions"].as_array().unwrap().len(),
        5
    );
}

#[test]
fn springs_table_shows_inputs_and_results() {
    let out = wagon(&["springs"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for part in [
        "inner",
        "outer",
        "6.45",
        "206.0",
        "wedge spring",
        "bolster nest",
        "(78, 128)",
    ] {
        assert!(text.contains(part), "missing '{part}' in:\n{text}");
    }
    let nest = text
        .lines()
        .find(|l| l.starts_with("bolster nest"))
        .unwrap();
    let numbers: Vec<f64> = nest
        .split_whitespace()
        .skip(2)
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(numbers.len(), 6, "{nest}");
    assert!((numbers[0] - 2930.0).abs() < 0.03 * 2930.0, "{nest}");
}

#[test]
fn bad_usage_exits_with_code_2_and_a_message() {
    let out = wagon(&["springs", "--jsn"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--json"),
        "clap suggests the right flag: {err}"
    );
    let out = wagon(&["no-such-command"]);
    assert_eq!(out.status.code(), Some(2));
}
