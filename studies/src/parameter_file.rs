//! Parameter files: run-time parameters of a compiled model with their
//! units, as TOML (`--params FILE.toml`, and the numeric variants in
//! `models/variants/`):
//!
//! ```toml
//! description = "the empty wagon with 37.5 deg wedges"   # optional
//! model = "empty"                                         # optional: the compiled model
//!
//! [params]
//! wedge_angle = "37.5 deg"
//! axle_box_friction = 0.3
//! ```
//!
//! Every name and value is checked before a run: a name the model does not
//! have, a value in the wrong unit or outside the parameter's declared range
//! is refused with the file, the key and what the model allows.

use crate::units;
use crate::vehicle::HuntingVehicle;

/// A parsed parameter file.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterFile {
    /// Where it came from, for messages (a path).
    pub origin: String,
    pub description: Option<String>,
    /// The compiled model it is written for, if it names one.
    pub model: Option<String>,
    /// `[params]`: name and value as written (`"37.5 deg"`, `"0.3"`).
    pub params: Vec<(String, String)>,
}

impl ParameterFile {
    /// Parses `text`; `origin` names it in errors.
    pub fn parse(origin: &str, text: &str) -> Result<Self, String> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| format!("{origin}: not a valid TOML file: {e}"))?;
        let mut file = ParameterFile {
            origin: origin.to_string(),
            description: None,
            model: None,
            params: Vec::new(),
        };
        for (key, value) in table {
            match (key.as_str(), value) {
                ("description", toml::Value::String(s)) => file.description = Some(s),
                ("model", toml::Value::String(s)) => file.model = Some(s),
                ("params", toml::Value::Table(params)) => {
                    for (name, value) in params {
                        let written = match value {
                            toml::Value::String(s) => s,
                            toml::Value::Float(v) => v.to_string(),
                            toml::Value::Integer(v) => v.to_string(),
                            other => {
                                return Err(format!(
                                    "{origin}: [params] {name}: expected a value with its unit as a string (\"37.5 deg\") or a pure number, found {}",
                                    other.type_str()
                                ))
                            }
                        };
                        file.params.push((name, written));
                    }
                }
                (key @ ("description" | "model"), other) => {
                    return Err(format!(
                        "{origin}: {key} must be a string, found {}",
                        other.type_str()
                    ))
                }
                ("params", other) => {
                    return Err(format!(
                        "{origin}: params must be a table (`[params]` followed by `name = \"value unit\"` lines), found {}",
                        other.type_str()
                    ))
                }
                (key, _) => {
                    return Err(format!(
                        "{origin}: unknown key `{key}`; a parameter file has `description`, `model` and a `[params]` table"
                    ))
                }
            }
        }
        Ok(file)
    }

    /// Reads and parses the file at `path`.
    pub fn read(path: &std::path::Path) -> Result<Self, String> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read the parameter file {origin}: {e}"))?;
        Self::parse(&origin, &text)
    }

    /// The values in SI units, each checked against `vehicle`'s parameters
    /// (name, unit, range), in file order; `reserved` names parameters the
    /// caller sets itself (refused here with `why`).
    pub fn values(
        &self,
        vehicle: &dyn HuntingVehicle,
        reserved: &[&str],
        why: &str,
    ) -> Result<Vec<(&'static str, f64)>, String> {
        let known = vehicle.parameters();
        let ranges = vehicle.parameter_ranges();
        let (_, ranges_written) = vehicle.parameters_as_written();
        let origin = &self.origin;
        let mut values = Vec::new();
        for (name, written) in &self.params {
            if reserved.contains(&name.as_str()) {
                return Err(format!("{origin}: [params] {name}: {why}"));
            }
            let Some(i) = known.iter().position(|(n, _, _)| n == name) else {
                let names: Vec<&str> = known
                    .iter()
                    .map(|(n, _, _)| *n)
                    .filter(|n| !reserved.contains(n))
                    .collect();
                return Err(format!(
                    "{origin}: [params] {name}: the model has no such parameter; it has {}",
                    names.join(", ")
                ));
            };
            let (pname, unit, _) = known[i];
            let value = units::parse_in(written, unit)
                .map_err(|e| format!("{origin}: [params] {name} = \"{written}\": {e}"))?;
            if let Some((lo, hi)) = ranges[i] {
                if !(lo..=hi).contains(&value) {
                    return Err(format!(
                        "{origin}: [params] {name} = \"{written}\" lies outside the range the model allows, {}",
                        ranges_written[i]
                    ));
                }
            }
            values.push((pname, value));
        }
        Ok(values)
    }

    /// Sets every parameter of the file on `vehicle`, after checking them all.
    pub fn apply(
        &self,
        vehicle: &mut dyn HuntingVehicle,
        reserved: &[&str],
        why: &str,
    ) -> Result<(), String> {
        for (name, value) in self.values(vehicle, reserved, why)? {
            vehicle
                .set_parameter(name, value)
                .map_err(|e| format!("{}: [params] {name}: {e}", self.origin))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_parses_into_its_model_and_values_as_written() {
        let f = ParameterFile::parse(
            "v.toml",
            "description = \"d\"\nmodel = \"empty\"\n[params]\nwedge_angle = \"37.5 deg\"\nmu = 0.3\nn = 2\n",
        )
        .unwrap();
        assert_eq!(f.model.as_deref(), Some("empty"));
        assert_eq!(f.description.as_deref(), Some("d"));
        assert_eq!(
            f.params,
            // In name order (TOML tables are maps; each value is set alone).
            vec![
                ("mu".to_string(), "0.3".to_string()),
                ("n".to_string(), "2".to_string()),
                ("wedge_angle".to_string(), "37.5 deg".to_string()),
            ]
        );
    }

    #[test]
    fn malformed_files_are_refused_with_the_file_and_key() {
        let cases = [
            ("[params\n", "not a valid TOML file"),
            ("modle = \"empty\"\n", "unknown key `modle`"),
            ("model = 3\n", "model must be a string"),
            ("params = 3\n", "params must be a table"),
            (
                "[params]\nwedge_angle = true\n",
                "[params] wedge_angle: expected a value",
            ),
        ];
        for (text, expected) in cases {
            let e = ParameterFile::parse("bad.toml", text).unwrap_err();
            assert!(
                e.starts_with("bad.toml: ") && e.contains(expected),
                "{text:?}: {e}"
            );
        }
    }
}
