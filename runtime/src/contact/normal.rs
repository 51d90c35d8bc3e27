//! Unilateral normal law of the point-plane contact (reference-wagon.md section 3):
//! `F_N = Kc Delta + Cc dDelta/dt` while the point penetrates the plane
//! (`Delta > 0`), zero otherwise, and never negative.

/// Normal force and its partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalForce {
    /// `F_N >= 0`, pushing the point out of the plane.
    pub force: f64,
    /// `dF_N / dDelta`.
    pub d_delta: f64,
    /// `dF_N / d(dDelta/dt)`.
    pub d_delta_rate: f64,
}

/// Spring-damper normal force with penetration `delta` (> 0 in contact).
///
/// The clamp at zero means no adhesion: while the point separates quickly the
/// damper would pull (`Cc dDelta/dt < -Kc Delta`), and the contact releases
/// instead. The law is continuous except at first touch, where the damper
/// term `Cc dDelta/dt` of the arriving point appears at once, as in the
/// source's law; the solver's step control resolves that instant.
pub fn normal_force(kc: f64, cc: f64, delta: f64, delta_rate: f64) -> NormalForce {
    let force = kc * delta + cc * delta_rate;
    if delta > 0.0 && force > 0.0 {
        NormalForce {
            force,
            d_delta: kc,
            d_delta_rate: cc,
        }
    } else {
        NormalForce {
            force: 0.0,
            d_delta: 0.0,
            d_delta_rate: 0.0,
        }
    }
}

/// Coefficient of restitution of the clamped spring-damper law for an impact
/// without external force, valid for `zeta < 1/sqrt(2)`.
///
/// With `w0 = sqrt(Kc/m)`, `g = zeta w0` and `w = sqrt(w0^2 - g^2)` the
/// penetration is `Delta = (v0/w) exp(-g t) sin(w t)`; the force vanishes (and
/// the point leaves) at `w t* = pi - atan(2 g w / (w^2 - g^2))`, before
/// `Delta` returns to zero, and there the rebound speed is exactly
/// `v0 exp(-g t*)`. Schwager and Poeschel, "Coefficient of restitution and
/// linear-dashpot model revisited", Granular Matter 9 (2007) 465-469, eq. 20.
pub fn restitution_coefficient(zeta: f64) -> f64 {
    let g_over_w = zeta / (1.0 - zeta * zeta).sqrt();
    let w_t_star = std::f64::consts::PI - (2.0 * g_over_w / (1.0 - g_over_w * g_over_w)).atan();
    (-g_over_w * w_t_star).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_spring_plus_damper_in_contact() {
        let f = normal_force(58e6, 6.98e3, 1e-4, 0.1);
        assert_eq!(f.force, 58e6 * 1e-4 + 6.98e3 * 0.1);
        assert_eq!((f.d_delta, f.d_delta_rate), (58e6, 6.98e3));
    }

    #[test]
    fn no_force_out_of_contact_and_no_adhesion() {
        assert_eq!(normal_force(58e6, 6.98e3, -1e-4, -1.0).force, 0.0);
        assert_eq!(normal_force(58e6, 6.98e3, -1e-4, 1.0).force, 0.0);
        // Separating fast: the damper would pull; the law gives zero, not a negative force.
        let f = normal_force(58e6, 6.98e3, 1e-5, -1.0);
        assert_eq!((f.force, f.d_delta, f.d_delta_rate), (0.0, 0.0, 0.0));
    }

    #[test]
    fn restitution_limits() {
        // No damping: elastic rebound.
        assert!((restitution_coefficient(0.0) - 1.0).abs() < 1e-15);
        // Small damping: the clamp changes the classical exp(-pi zeta / sqrt(1 - zeta^2))
        // only to second order, the release angle moving by 2 zeta.
        let zeta: f64 = 1e-3;
        let classical = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        let release_shift = (2.0 * zeta * zeta).exp();
        assert!((restitution_coefficient(zeta) / classical / release_shift - 1.0).abs() < 1e-8);
    }
}
