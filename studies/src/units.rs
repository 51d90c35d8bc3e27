//! Quantities with unit suffixes as a person writes them ("58MN/m", "5 mm",
//! "6.98kN s/m", "1/40") parsed into SI values, with errors that say which
//! units fit the quantity expected. Used by the command line and model files;
//! the symbols and their SI values are the project's one table, `model_core::units`.
//!
//! Grammar: a number (`5`, `-1.5e3`, or a fraction `1/40`), then an optional
//! unit: factors separated by spaces, `*` or `·`, each an optional SI prefix
//! and a unit symbol with an optional exponent (`m2`, `m^2`, `s^-1`, `m²`).
//! Everything after a single `/` is in the denominator, so `N s/m` is
//! N·s·m⁻¹ and `W/m2 K` is W·m⁻²·K⁻¹ (the way it is written by hand).

use std::fmt;

/// Exponents of the base dimensions: length, mass, time, plane angle.
/// The angle is kept apart so that "N m/rad" is not taken for a force times
/// a length, and "rad/s" is not a frequency in Hz.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Dimension([i8; 4]);

/// Index of the angle's exponent in a [`Dimension`].
const ANGLE: usize = 3;

impl Dimension {
    const NONE: Dimension = Dimension([0; 4]);

    fn of(length: i8, mass: i8, time: i8, angle: i8) -> Dimension {
        Dimension([length, mass, time, angle])
    }

    /// The dimension without its angle: the models' units carry none (an
    /// angle is a pure number to them, "N m" stands for "N m/rad" too).
    fn without_angle(self) -> Dimension {
        let mut d = self.0;
        d[ANGLE] = 0;
        Dimension(d)
    }

    fn times(self, other: Dimension, power: i8) -> Dimension {
        let mut d = self.0;
        for (a, b) in d.iter_mut().zip(other.0) {
            *a += b * power;
        }
        Dimension(d)
    }
}

impl fmt::Display for Dimension {
    /// Written in base units, e.g. "kg m s^-1", for dimensions with no name.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let symbols = ["m", "kg", "s", "rad"];
        let parts: Vec<String> = symbols
            .iter()
            .zip(self.0)
            .filter(|(_, e)| *e != 0)
            .map(|(s, e)| {
                if e == 1 {
                    s.to_string()
                } else {
                    format!("{s}^{e}")
                }
            })
            .collect();
        if parts.is_empty() {
            write!(f, "dimensionless")
        } else {
            write!(f, "{}", parts.join(" "))
        }
    }
}

/// The kinds of quantity a command line or model expects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Length,
    Mass,
    Time,
    Frequency,
    Speed,
    Acceleration,
    Force,
    /// Translational stiffness, N/m.
    Stiffness,
    /// Viscous damping coefficient, N s/m.
    Damping,
    /// Rotational stiffness, N m/rad.
    RotationalStiffness,
    Angle,
    /// Young's or shear modulus, pressure: Pa.
    Modulus,
    /// A pure number: damping ratio, rail inclination "1/40", "10%".
    Ratio,
}

impl Kind {
    const ALL: [Kind; 13] = [
        Kind::Length,
        Kind::Mass,
        Kind::Time,
        Kind::Frequency,
        Kind::Speed,
        Kind::Acceleration,
        Kind::Force,
        Kind::Stiffness,
        Kind::Damping,
        Kind::RotationalStiffness,
        Kind::Angle,
        Kind::Modulus,
        Kind::Ratio,
    ];

    fn dimension(self) -> Dimension {
        match self {
            Kind::Length => Dimension::of(1, 0, 0, 0),
            Kind::Mass => Dimension::of(0, 1, 0, 0),
            Kind::Time => Dimension::of(0, 0, 1, 0),
            Kind::Frequency => Dimension::of(0, 0, -1, 0),
            Kind::Speed => Dimension::of(1, 0, -1, 0),
            Kind::Acceleration => Dimension::of(1, 0, -2, 0),
            Kind::Force => Dimension::of(1, 1, -2, 0),
            Kind::Stiffness => Dimension::of(0, 1, -2, 0),
            Kind::Damping => Dimension::of(0, 1, -1, 0),
            Kind::RotationalStiffness => Dimension::of(2, 1, -2, -1),
            Kind::Angle => Dimension::of(0, 0, 0, 1),
            Kind::Modulus => Dimension::of(-1, 1, -2, 0),
            Kind::Ratio => Dimension::NONE,
        }
    }

    /// "a length", "an acceleration": for error messages.
    fn article_name(self) -> &'static str {
        match self {
            Kind::Length => "a length",
            Kind::Mass => "a mass",
            Kind::Time => "a time",
            Kind::Frequency => "a frequency",
            Kind::Speed => "a speed",
            Kind::Acceleration => "an acceleration",
            Kind::Force => "a force",
            Kind::Stiffness => "a stiffness",
            Kind::Damping => "a damping coefficient",
            Kind::RotationalStiffness => "a rotational stiffness",
            Kind::Angle => "an angle",
            Kind::Modulus => "a modulus",
            Kind::Ratio => "a ratio",
        }
    }

    /// Units a person would use for this kind, first the usual one.
    pub fn usual_units(self) -> &'static str {
        match self {
            Kind::Length => "mm, m, km",
            Kind::Mass => "kg, t",
            Kind::Time => "s, ms, min, h",
            Kind::Frequency => "Hz, kHz",
            Kind::Speed => "m/s, km/h",
            Kind::Acceleration => "m/s2",
            Kind::Force => "N, kN, MN",
            Kind::Stiffness => "MN/m, kN/m, N/m, kN/mm",
            Kind::Damping => "kN s/m, N s/m",
            Kind::RotationalStiffness => "kN m/rad, N m/rad",
            Kind::Angle => "deg, rad, mrad",
            Kind::Modulus => "GPa, MPa, Pa",
            Kind::Ratio => "a plain number, a fraction like 1/40, or %",
        }
    }

    /// The unit values of this kind are shown in, and its size in SI.
    fn display_unit(self) -> (&'static str, f64) {
        match self {
            Kind::Length => ("mm", 1e-3),
            Kind::Mass => ("kg", 1.0),
            Kind::Time => ("s", 1.0),
            Kind::Frequency => ("Hz", 1.0),
            Kind::Speed => ("m/s", 1.0),
            Kind::Acceleration => ("m/s2", 1.0),
            Kind::Force => ("kN", 1e3),
            Kind::Stiffness => ("MN/m", 1e6),
            Kind::Damping => ("kN s/m", 1e3),
            Kind::RotationalStiffness => ("kN m/rad", 1e3),
            Kind::Angle => ("deg", std::f64::consts::PI / 180.0),
            Kind::Modulus => ("GPa", 1e9),
            Kind::Ratio => ("", 1.0),
        }
    }

    /// A typical value with its unit, to show how to write one.
    fn example(self) -> &'static str {
        match self {
            Kind::Length => "5 mm",
            Kind::Mass => "596 kg",
            Kind::Time => "10 s",
            Kind::Frequency => "5.47 Hz",
            Kind::Speed => "23 m/s",
            Kind::Acceleration => "9.81 m/s2",
            Kind::Force => "30 kN",
            Kind::Stiffness => "58 MN/m",
            Kind::Damping => "6.98 kN s/m",
            Kind::RotationalStiffness => "73 kN m/rad",
            Kind::Angle => "45 deg",
            Kind::Modulus => "206 GPa",
            Kind::Ratio => "0.1",
        }
    }

    /// Kinds that are negative only by mistake.
    fn must_be_non_negative(self) -> bool {
        matches!(
            self,
            Kind::Mass
                | Kind::Frequency
                | Kind::Stiffness
                | Kind::Damping
                | Kind::RotationalStiffness
                | Kind::Modulus
        )
    }

    fn named(dimension: Dimension) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.dimension() == dimension)
    }
}

/// A parsed value in SI units with its dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI base units (m, kg, s, rad).
    pub si: f64,
    dimension: Dimension,
    /// False for a bare number, so a missing unit can be reported.
    has_unit: bool,
}

impl Quantity {
    /// The kind of quantity this is, if it has a name.
    pub fn kind(&self) -> Option<Kind> {
        Kind::named(self.dimension)
    }
}

/// Why a text is not the quantity wanted. The message says how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitError(String);

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UnitError {}

/// Parses a quantity of any kind: "58MN/m" -> 5.8e7 N/m.
pub fn parse(text: &str) -> Result<Quantity, UnitError> {
    let trimmed = text.trim();
    let (number, rest) = leading_number(trimmed)
        .ok_or_else(|| UnitError(format!("'{trimmed}' does not start with a number")))?;
    if !number.is_finite() {
        return Err(UnitError(format!("'{trimmed}' is out of range")));
    }
    let rest = rest.trim_start();
    // A fraction of two numbers, "1/40": only when a number follows the slash.
    let (number, rest) = match rest.strip_prefix('/').map(str::trim_start) {
        Some(after) if after.starts_with(|c: char| c.is_ascii_digit() || c == '.') => {
            let (denominator, rest) = leading_number(after)
                .ok_or_else(|| UnitError(format!("'{trimmed}': bad denominator")))?;
            if denominator == 0.0 {
                return Err(UnitError(format!("'{trimmed}' divides by zero")));
            }
            (number / denominator, rest.trim_start())
        }
        _ => (number, rest),
    };
    if rest.is_empty() {
        return Ok(Quantity {
            si: number,
            dimension: Dimension::NONE,
            has_unit: false,
        });
    }
    if rest == "%" {
        return Ok(Quantity {
            si: number / 100.0,
            dimension: Dimension::NONE,
            has_unit: true,
        });
    }
    let (factor, dimension) =
        parse_unit(rest).map_err(|why| UnitError(format!("'{trimmed}': {why}")))?;
    let si = number * factor;
    if !si.is_finite() {
        return Err(UnitError(format!("'{trimmed}' is out of range")));
    }
    Ok(Quantity {
        si,
        dimension,
        has_unit: true,
    })
}

/// Parses a quantity in the dimension of the SI unit `si_unit` (as the
/// models name their parameters' units: "m", "N s/m", "1 (dimensionless)"),
/// into its SI value: "2mm" for "m" -> 0.002. The models' units hold no
/// angles, so an angle is taken where a pure number is due ("37.5 deg" ->
/// 0.654 rad) and "kN m/rad" where "N m" is.
pub fn parse_in(text: &str, si_unit: &str) -> Result<f64, UnitError> {
    // The models write a pure number's unit "1 (dimensionless)".
    let want = if si_unit.trim().is_empty() || si_unit.trim_start().starts_with('1') {
        Dimension::NONE
    } else {
        parse_unit(si_unit)
            .map_err(|why| UnitError(format!("unit '{si_unit}' not understood: {why}")))?
            .1
    };
    let q = parse(text)?;
    let shown = text.trim();
    if q.dimension.without_angle() == want.without_angle() {
        return Ok(q.si);
    }
    Err(UnitError(if want == Dimension::NONE {
        format!("{shown} should be a pure number or an angle")
    } else if !q.has_unit {
        format!("{shown} has no unit; give it in {si_unit} or a multiple of it (for example {shown}{si_unit})")
    } else {
        format!("{shown} is not in units of {si_unit}")
    }))
}

/// Parses a quantity that must be of `kind`, into its SI value.
pub fn parse_as(text: &str, kind: Kind) -> Result<f64, UnitError> {
    let q = parse(text)?;
    let shown = text.trim();
    if q.dimension != kind.dimension() {
        if !q.has_unit {
            return Err(UnitError(format!(
                "{shown} has no unit; {} needs one, like {} ({})",
                kind.article_name(),
                kind.example(),
                kind.usual_units()
            )));
        }
        let actual = match q.kind() {
            Some(k) => format!("is {}", k.article_name()),
            None => format!("has the dimension {}", q.dimension),
        };
        return Err(UnitError(format!(
            "{shown} {actual}, expected {} like {} ({})",
            kind.article_name(),
            kind.example(),
            kind.usual_units()
        )));
    }
    if kind.must_be_non_negative() && q.si < 0.0 {
        return Err(UnitError(format!(
            "{shown}: {} cannot be negative",
            kind.article_name()
        )));
    }
    Ok(q.si)
}

/// A number at the start of `text` and the rest of it.
fn leading_number(text: &str) -> Option<(f64, &str)> {
    let bytes = text.as_bytes();
    let mut end = 0;
    if end < bytes.len() && (bytes[end] == b'-' || bytes[end] == b'+') {
        end += 1;
    }
    let digits_start = end;
    while end < bytes.len() && (bytes[end].is_ascii_digit() || bytes[end] == b'.') {
        end += 1;
    }
    if end == digits_start {
        return None;
    }
    // An exponent only if digits follow: "5e3" yes, "5 m" no.
    if end < bytes.len() && (bytes[end] == b'e' || bytes[end] == b'E') {
        let mut e = end + 1;
        if e < bytes.len() && (bytes[e] == b'-' || bytes[e] == b'+') {
            e += 1;
        }
        let exp_digits = e;
        while e < bytes.len() && bytes[e].is_ascii_digit() {
            e += 1;
        }
        if e > exp_digits {
            end = e;
        }
    }
    let value: f64 = text[..end].parse().ok()?;
    Some((value, &text[end..]))
}

/// The SI factor and dimension of a unit expression such as "kN s/m".
fn parse_unit(text: &str) -> Result<(f64, Dimension), String> {
    let mut parts = text.split('/');
    let numerator = parts.next().unwrap_or("");
    let denominator = parts.next();
    if parts.next().is_some() {
        return Err("use at most one '/' in a unit (write N s/m, not N/m/s)".into());
    }
    let (mut factor, mut dimension) = parse_factors(numerator, 1)?;
    if let Some(den) = denominator {
        if den.trim().is_empty() {
            return Err("nothing after '/'".into());
        }
        let (f, d) = parse_factors(den, -1)?;
        factor *= f;
        dimension = dimension.times(d, 1);
    }
    Ok((factor, dimension))
}

/// Product of space- or `*`-separated factors, each raised to `sign`.
fn parse_factors(text: &str, sign: i8) -> Result<(f64, Dimension), String> {
    let mut factor = 1.0;
    let mut dimension = Dimension::NONE;
    let tokens = text
        .split(|c: char| c.is_whitespace() || c == '*' || c == '·' || c == '.')
        .filter(|t| !t.is_empty());
    let mut any = false;
    for token in tokens {
        any = true;
        let (f, d, power) = parse_factor(token)?;
        let power = power * sign;
        factor *= f.powi(power as i32);
        dimension = dimension.times(d, power);
    }
    // "1/s" has an empty numerator; that is fine, an empty denominator is not.
    if !any && sign < 0 {
        return Err("nothing after '/'".into());
    }
    Ok((factor, dimension))
}

/// One factor: prefix, symbol, exponent ("mm", "m2", "s^-1", "m²").
fn parse_factor(token: &str) -> Result<(f64, Dimension, i8), String> {
    let (symbol, power) = split_exponent(token)?;
    if let Some(u) = model_core::units::resolve(symbol) {
        let d = u.dim;
        return Ok((
            u.factor,
            Dimension::of(d.length, d.mass, d.time, u.angle),
            power,
        ));
    }
    let known: Vec<&str> = model_core::units::SYMBOLS
        .iter()
        .map(|u| u.symbol)
        .filter(|s| s.is_ascii())
        .collect();
    let prefixes: Vec<&str> = model_core::units::PREFIXES
        .iter()
        .map(|(p, _)| *p)
        .filter(|p| p.is_ascii())
        .collect();
    Err(format!(
        "unknown unit '{symbol}' (known: {}, %, with prefixes {})",
        known.join(", "),
        prefixes.join(", ")
    ))
}

fn split_exponent(token: &str) -> Result<(&str, i8), String> {
    for (sup, power) in [("²", 2), ("³", 3)] {
        if let Some(symbol) = token.strip_suffix(sup) {
            return Ok((symbol, power));
        }
    }
    let (symbol, exponent) = match token.find('^') {
        Some(i) => (&token[..i], &token[i + 1..]),
        None => {
            let i = token
                .find(|c: char| c.is_ascii_digit() || c == '-')
                .unwrap_or(token.len());
            (&token[..i], &token[i..])
        }
    };
    if symbol.is_empty() {
        return Err(format!("'{token}' has no unit symbol"));
    }
    if exponent.is_empty() {
        return Ok((symbol, 1));
    }
    match exponent.parse::<i8>() {
        Ok(p) if p != 0 && p.abs() <= 4 => Ok((symbol, p)),
        _ => Err(format!("bad exponent in '{token}'")),
    }
}

/// An SI value written the way it is read back: "58 MN/m", "5 mm", "0.1"
/// (six significant figures), for echoing inputs and in summaries.
pub fn show(si: f64, kind: Kind) -> String {
    let (unit, size) = kind.display_unit();
    let value = si / size;
    let digits = if value == 0.0 || !value.is_finite() {
        0
    } else {
        (5 - value.abs().log10().floor() as i32).max(0) as usize
    };
    let mut text = format!("{value:.digits$}");
    if text.contains('.') {
        text = text.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if unit.is_empty() {
        text
    } else {
        format!("{text} {unit}")
    }
}

/// Value parsers for clap: `#[arg(long, value_parser = units::stiffness)]`.
/// Each returns the SI value as f64.
macro_rules! value_parsers {
    ($($name:ident => $kind:ident),* $(,)?) => {$(
        #[doc = concat!("Parses ", stringify!($name), " into SI units (clap value parser).")]
        pub fn $name(text: &str) -> Result<f64, UnitError> {
            parse_as(text, Kind::$kind)
        }
    )*};
}

value_parsers! {
    length => Length,
    mass => Mass,
    time => Time,
    frequency => Frequency,
    speed => Speed,
    acceleration => Acceleration,
    force => Force,
    stiffness => Stiffness,
    damping => Damping,
    rotational_stiffness => RotationalStiffness,
    angle => Angle,
    modulus => Modulus,
    ratio => Ratio,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
    }

    #[test]
    fn values_written_by_hand_become_si() {
        let cases = [
            ("58MN/m", Kind::Stiffness, 58e6),
            ("58 MN/m", Kind::Stiffness, 58e6),
            ("8.29 MN/m", Kind::Stiffness, 8.29e6),
            ("58 kN/mm", Kind::Stiffness, 58e6),
            ("5mm", Kind::Length, 5e-3),
            ("1435mm", Kind::Length, 1.435),
            ("0.978 m", Kind::Length, 0.978),
            ("5.47Hz", Kind::Frequency, 5.47),
            ("23m/s", Kind::Speed, 23.0),
            ("90 km/h", Kind::Speed, 25.0),
            ("1/40", Kind::Ratio, 0.025),
            ("0.1", Kind::Ratio, 0.1),
            ("10%", Kind::Ratio, 0.1),
            ("6.98kN s/m", Kind::Damping, 6980.0),
            ("6.98 kN*s/m", Kind::Damping, 6980.0),
            ("15s", Kind::Time, 15.0),
            ("2 min", Kind::Time, 120.0),
            ("0.1 ms", Kind::Time, 1e-4),
            ("596 kg", Kind::Mass, 596.0),
            ("58 t", Kind::Mass, 58e3),
            ("73 kN m/rad", Kind::RotationalStiffness, 73e3),
            ("206 GPa", Kind::Modulus, 206e9),
            ("206e9 N/m2", Kind::Modulus, 206e9),
            ("206e9 N/m^2", Kind::Modulus, 206e9),
            ("9.81 m/s²", Kind::Acceleration, 9.81),
            ("9.81 m s^-2", Kind::Acceleration, 9.81),
            ("-30 kN", Kind::Force, -30e3),
            ("1e-3 s", Kind::Time, 1e-3),
        ];
        for (text, kind, si) in cases {
            let got = parse_as(text, kind).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!(close(got, si), "{text}: got {got}, expected {si}");
        }
        let deg = parse_as("45 deg", Kind::Angle).unwrap();
        assert!(close(deg, std::f64::consts::FRAC_PI_4));
    }

    #[test]
    fn wrong_kind_says_what_it_is_and_what_fits() {
        let e = stiffness("58 mm").unwrap_err().to_string();
        assert_eq!(
            e,
            "58 mm is a length, expected a stiffness like 58 MN/m (MN/m, kN/m, N/m, kN/mm)"
        );
        let e = frequency("5.47 rad/s").unwrap_err().to_string();
        assert!(e.contains("has the dimension s^-1 rad"), "{e}");
        assert!(e.contains("Hz"), "{e}");
    }

    #[test]
    fn missing_unit_is_an_error_except_for_ratios() {
        let e = length("5").unwrap_err().to_string();
        assert!(e.contains("no unit") && e.contains("5 mm"), "{e}");
        assert_eq!(ratio("0.01").unwrap(), 0.01);
        let e = ratio("5 mm").unwrap_err().to_string();
        assert!(e.contains("is a length, expected a ratio"), "{e}");
    }

    #[test]
    fn malformed_text_is_explained() {
        for (text, part) in [
            ("", "does not start with a number"),
            ("MN/m", "does not start with a number"),
            ("58 furlongs", "unknown unit 'furlongs'"),
            ("58 N/m/s", "at most one '/'"),
            ("58 N/", "nothing after '/'"),
            ("1/0", "divides by zero"),
            ("5 m^x", "bad exponent"),
            ("1e400 m", "out of range"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(part), "{text:?}: {e}");
        }
    }

    #[test]
    fn negative_stiffness_is_refused_but_negative_length_is_not() {
        let e = stiffness("-58 MN/m").unwrap_err().to_string();
        assert!(e.contains("cannot be negative"), "{e}");
        assert_eq!(length("-5 mm").unwrap(), -5e-3);
    }

    #[test]
    fn clap_reports_the_parser_message_for_the_option() {
        use clap::Parser;
        #[derive(Parser, Debug)]
        struct Rig {
            #[arg(long, value_parser = stiffness, default_value = "58 MN/m")]
            kc: f64,
            #[arg(long, value_parser = length)]
            amplitude: f64,
        }
        let rig = Rig::try_parse_from(["rig", "--amplitude", "5mm"]).unwrap();
        assert_eq!((rig.kc, rig.amplitude), (58e6, 5e-3));
        let e = Rig::try_parse_from(["rig", "--kc", "58 mm", "--amplitude", "5mm"]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let text = e.to_string();
        assert!(text.contains("--kc"), "{text}");
        assert!(
            text.contains("58 mm is a length, expected a stiffness like 58 MN/m"),
            "{text}"
        );
    }

    #[test]
    fn values_are_read_in_the_dimension_of_a_models_si_unit() {
        assert!(close(parse_in("2mm", "m").unwrap(), 2e-3));
        assert!(close(parse_in("15 kN s/m", "N s/m").unwrap(), 15e3));
        assert!(close(parse_in("0.3", "1 (dimensionless)").unwrap(), 0.3));
        assert!(close(parse_in("30%", "1 (dimensionless)").unwrap(), 0.3));
        // The models' units hold no angles: an angle where a pure number is
        // due, a rotational stiffness where "N m" is.
        let angle = parse_in("37.5 deg", "1 (dimensionless)").unwrap();
        assert!(close(angle, 37.5f64.to_radians()));
        assert!(close(parse_in("12 kN m/rad", "N m").unwrap(), 12e3));
        let no_unit = parse_in("2", "m").unwrap_err().to_string();
        assert!(
            no_unit.contains("has no unit") && no_unit.contains("2m"),
            "{no_unit}"
        );
        let wrong = parse_in("2 kN", "m").unwrap_err().to_string();
        assert!(wrong.contains("not in units of m"), "{wrong}");
        let not_pure = parse_in("2 mm", "1 (dimensionless)")
            .unwrap_err()
            .to_string();
        assert!(not_pure.contains("pure number"), "{not_pure}");
    }

    #[test]
    fn shown_values_read_back() {
        assert_eq!(show(58e6, Kind::Stiffness), "58 MN/m");
        assert_eq!(show(5e-3, Kind::Length), "5 mm");
        assert_eq!(show(6980.0, Kind::Damping), "6.98 kN s/m");
        assert_eq!(show(0.025, Kind::Ratio), "0.025");
        assert_eq!(show(165.8e6, Kind::Stiffness), "165.8 MN/m");
        for kind in Kind::ALL {
            for si in [1.234567e-4, 0.5, 3.0, 1234.5678, 8.29e6] {
                let back = parse_as(&show(si, kind), kind).unwrap();
                assert!((back - si).abs() <= 1e-5 * si, "{kind:?} {si} -> {back}");
            }
        }
    }

    #[test]
    fn prefixes_do_not_shadow_whole_symbols() {
        // "min" is a minute, not milli-"in"; "m" alone is a metre, "ms" a millisecond.
        assert_eq!(time("1 min").unwrap(), 60.0);
        assert!(close(time("1 ms").unwrap(), 1e-3));
        assert_eq!(length("1 m").unwrap(), 1.0);
        // "t" (tonne) takes no prefix: "kt" is not a unit here.
        assert!(mass("1 kt").is_err());
    }

    /// Fuzzing the unit parser: quantities as users write them, damaged
    /// (a character deleted, doubled or replaced), and arbitrary text. Never
    /// a panic; an accepted value is finite and of the kind asked for; a
    /// refusal says why. Bounded for the test suite; `PROPTEST_CASES`
    /// raises it.
    mod fuzz {
        use super::super::*;
        use proptest::prelude::*;

        const WRITTEN: &[&str] = &[
            "58MN/m",
            "5 mm",
            "23m/s",
            "1/40",
            "5.47Hz",
            "0.3",
            "10%",
            "6.98 kN s/m",
            "12 kN m/rad",
            "37.5 deg",
            "206GPa",
            "9.81 m/s2",
            "58t",
            "-30mm",
            "1e-3 s",
        ];

        fn config() -> ProptestConfig {
            ProptestConfig {
                cases: std::env::var("PROPTEST_CASES")
                    .ok()
                    .and_then(|c| c.parse().ok())
                    .unwrap_or(2000),
                ..ProptestConfig::default()
            }
        }

        fn check(text: &str) {
            match parse(text) {
                Ok(q) => assert!(q.si.is_finite(), "{text}: {}", q.si),
                Err(e) => assert!(!e.to_string().is_empty()),
            }
            for kind in Kind::ALL {
                match parse_as(text, kind) {
                    Ok(v) => {
                        assert!(v.is_finite(), "{text}: {v}");
                        assert_eq!(parse(text).unwrap().dimension, kind.dimension(), "{text}");
                    }
                    Err(e) => assert!(!e.to_string().is_empty()),
                }
            }
            for unit in ["m", "N/m", "N s/m", "1 (dimensionless)", "kg m^2"] {
                if let Ok(v) = parse_in(text, unit) {
                    assert!(v.is_finite(), "{text} in {unit}: {v}");
                }
            }
        }

        proptest! {
            #![proptest_config(config())]
            #[test]
            fn damaged_quantities_never_panic(
                which in 0..WRITTEN.len(),
                at in any::<usize>(),
                how in 0..3u8,
                with in proptest::char::any(),
            ) {
                let mut chars: Vec<char> = WRITTEN[which].chars().collect();
                let i = at % chars.len();
                match how {
                    0 => { chars.remove(i); }
                    1 => chars.insert(i, chars[i]),
                    _ => chars[i] = with,
                }
                check(&chars.into_iter().collect::<String>());
            }

            #[test]
            fn arbitrary_text_never_panics(text in "\\PC{0,24}") {
                check(&text);
            }

            #[test]
            fn numbers_with_units_never_panic(n in proptest::num::f64::ANY, unit in "[a-zA-Z/ ^2%°µ]{0,8}") {
                check(&format!("{n}{unit}"));
            }
        }
    }
}
