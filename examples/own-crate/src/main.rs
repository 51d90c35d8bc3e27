//! A compiled simulator in your own program: a model, simulated with Park's
//! method, its result compared with the analytic value.

use model_dsl::model;
use runtime::solver::{Park, ParkOptions, Recorder};
use runtime::System;

model! {
    /// A 596 kg block on a vertical spring: the bolster on its nest.
    pub struct Bounce;
    params {
        /// Vertical stiffness of the nest.
        k: 2930 kN/m in [100 kN/m, 10 MN/m],
    }
    body block {
        mass: 596 kg,
        inertia: (323, 7.25, 326.3) kg m2,
        at: (0, 0, 0.701 m),
        marker bottom at (0, 0, -0.2 m);
    }
    body ground {
        marker seat at (0, 0, 0.501 m);
    }
    spring nest: bushing(ground.seat -> block.bottom) {
        k: (2397 kN/m, 2397 kN/m, k, 73 kN m/rad, 97 kN m/rad, 25 kN m/rad),
    }
    output z = block.z;
}

/// The bounce period [s] of the block on a nest of stiffness `k` [N/m],
/// from the upward crossings of its mean height over 2 s.
fn bounce_period(k: f64) -> Result<f64, String> {
    let mut bounce = Bounce::new();
    bounce.params.k = k;
    let mut y = vec![0.0; bounce.n_states()];
    bounce.initial_state(&mut y);
    let mut record = Recorder::every(1e-4);
    let options = ParkOptions {
        rtol: 1e-9,
        atol: 1e-12,
        h_max: 1e-3,
        ..ParkOptions::default()
    };
    Park::new(options)
        .integrate(&mut bounce, 0.0, 2.0, &mut y, &mut record)
        .map_err(|e| e.to_string())?;
    let (t, z) = (record.times(), record.output("z").ok_or("no output z")?);
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let up: Vec<f64> = (1..z.len())
        .filter(|&i| z[i - 1] < mean && z[i] >= mean)
        .map(|i| t[i - 1] + (mean - z[i - 1]) / (z[i] - z[i - 1]) * (t[i] - t[i - 1]))
        .collect();
    if up.len() < 2 {
        return Err("fewer than two periods in 2 s".into());
    }
    Ok((up[up.len() - 1] - up[0]) / (up.len() - 1) as f64)
}

fn main() {
    let k = 2930e3;
    match bounce_period(k) {
        Ok(period) => {
            let analytic = 2.0 * std::f64::consts::PI * (596.0 / k).sqrt();
            println!("bounce period {period:.5} s, analytic 2 pi sqrt(m/k) = {analytic:.5} s");
        }
        Err(e) => {
            eprintln!("own-crate: {e}");
            std::process::exit(1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bounce_has_the_analytic_period() {
        for k in [585e3_f64, 2930e3] {
            let analytic = 2.0 * std::f64::consts::PI * (596.0 / k).sqrt();
            let period = bounce_period(k).unwrap();
            assert!(
                (period / analytic - 1.0).abs() < 2e-3,
                "{period} against {analytic}"
            );
        }
    }

    /// docs/authoring.md shows this crate as it is.
    #[test]
    fn the_authoring_guide_quotes_this_crate() {
        let guide = include_str!("../../../docs/authoring.md");
        assert!(
            guide.contains(include_str!("main.rs")),
            "docs/authoring.md: update section 8 from examples/own-crate/src/main.rs"
        );
        assert!(
            guide.contains(include_str!("../Cargo.toml")),
            "docs/authoring.md: update section 8 from examples/own-crate/Cargo.toml"
        );
    }
}
