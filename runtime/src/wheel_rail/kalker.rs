//! Kalker's creepage and spin coefficients C11, C22, C23 (linear theory).
//!
//! Table E.3 of Kalker (1990), Three-dimensional elastic bodies in rolling
//! contact (data/kalker_coefficients.csv, with its source lines), against the
//! semi-axis ratio a/b (a in the rolling direction) for Poisson ratios 0,
//! 0.25 and 0.5. The table is interpolated quadratically in nu (Lagrange
//! through the three columns) once, at construction, and linearly in
//! ln(a/b) at run time; outside a/b = 0.1..10 the end values are used.

use super::geometry::ContactError;

const TABLE: &str = include_str!("../../data/kalker_coefficients.csv");

/// Kalker's coefficients for one semi-axis ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KalkerCoefficients {
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
}

/// The coefficient table for one Poisson ratio.
#[derive(Clone, Debug)]
pub struct KalkerTable {
    /// (ln(a/b), coefficients), increasing in a/b.
    rows: Vec<(f64, KalkerCoefficients)>,
}

impl KalkerTable {
    pub fn new(nu: f64) -> Result<Self, ContactError> {
        if !(0.0..=0.5).contains(&nu) {
            return Err(ContactError::new(format!(
                "Poisson ratio {nu} is outside Kalker's table (0 .. 0.5)"
            )));
        }
        // Lagrange weights for the columns nu = 0, 0.25, 0.5.
        let (n0, n1, n2) = (0.0, 0.25, 0.5);
        let w = [
            (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2)),
            (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2)),
            (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1)),
        ];
        let mut rows = Vec::new();
        for (i, line) in TABLE.lines().enumerate() {
            if line.starts_with('#') || line.starts_with("case") || line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').collect();
            let bad =
                || ContactError::new(format!("kalker_coefficients.csv line {}: '{line}'", i + 1));
            if fields.len() < 11 {
                return Err(bad());
            }
            let v: Vec<f64> = fields[1..11]
                .iter()
                .map(|f| f.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad())?;
            let g = v[0];
            let ratio = match fields[0] {
                "a<b" | "a=b" => g,
                "a>b" => 1.0 / g,
                _ => return Err(bad()),
            };
            let column = |k: usize| w[0] * v[k] + w[1] * v[k + 1] + w[2] * v[k + 2];
            rows.push((
                ratio.ln(),
                KalkerCoefficients {
                    c11: column(1),
                    c22: column(4),
                    c23: column(7),
                },
            ));
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(Self { rows })
    }

    /// Coefficients at the semi-axis ratio a/b.
    pub fn at(&self, a_over_b: f64) -> KalkerCoefficients {
        let x = a_over_b.ln();
        let n = self.rows.len();
        if !(x > self.rows[0].0) {
            return self.rows[0].1;
        }
        if x >= self.rows[n - 1].0 {
            return self.rows[n - 1].1;
        }
        let i = self.rows.partition_point(|r| r.0 <= x) - 1;
        let (x0, p) = self.rows[i];
        let (x1, q) = self.rows[i + 1];
        let t = (x - x0) / (x1 - x0);
        KalkerCoefficients {
            c11: p.c11 + t * (q.c11 - p.c11),
            c22: p.c22 + t * (q.c22 - p.c22),
            c23: p.c23 + t * (q.c23 - p.c23),
        }
    }
}
