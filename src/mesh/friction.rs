//! The EHL friction coefficient of Xu & Kahraman (2007) (model §8):
//! μ = e^f P_h^b2 |SR|^b3 V_e^b6 ν0^b7 R^b8,
//! f = b1 + b4 |SR| P_h log10 ν0 + b5 e^(−|SR| P_h log10 ν0) + b9 e^S,
//! with P_h in GPa, V_e in m/s, ν0 in mPa s, R in m and S in μm. The sign follows the
//! sliding speed u_s, so μ = 0 at the pitch point and changes sign there.

/// Inputs of the friction formula at one contact, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionInputs {
    /// Maximum Hertz pressure, Pa.
    pub p_hertz_pa: f64,
    /// Slide-to-roll ratio SR = u_s/u_e (signed).
    pub slide_roll: f64,
    /// Entrainment speed u_e, m/s.
    pub u_e: f64,
    /// Dynamic viscosity of the lubricant at ambient pressure and the contact temperature, Pa s.
    pub viscosity_pa_s: f64,
    /// Equivalent radius R, m.
    pub radius_m: f64,
    /// Composite rms roughness S, μm.
    pub roughness_um: f64,
}

/// The signed friction coefficient for constants `b` = b1…b9.
pub fn xu_kahraman(x: &FrictionInputs, b: &[f64; 9]) -> f64 {
    let sr = x.slide_roll.abs();
    if sr == 0.0 {
        return 0.0;
    }
    let ph = x.p_hertz_pa * 1e-9;
    let nu = x.viscosity_pa_s * 1e3;
    let load = sr * ph * nu.log10();
    let f = b[0] + b[3] * load + b[4] * (-load).exp() + b[8] * x.roughness_um.exp();
    let mu = f.exp()
        * ph.powf(b[1])
        * sr.powf(b[2])
        * x.u_e.abs().powf(b[5])
        * nu.powf(b[6])
        * x.radius_m.powf(b[7]);
    mu.copysign(x.slide_roll)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::FrictionConfig;

    fn table4() -> FrictionInputs {
        FrictionInputs {
            p_hertz_pa: 0.82e9,
            slide_roll: 0.45,
            u_e: 2.65,
            viscosity_pa_s: 0.08,
            radius_m: 0.0279,
            roughness_um: 0.4,
        }
    }

    #[test]
    fn model_md_reference_value() {
        // model §8: μ ≈ 0.0377 at these inputs (R in metres)
        let mu = xu_kahraman(&table4(), &FrictionConfig::default().xu_kahraman_b);
        assert!((mu - 0.0377).abs() < 5e-5, "{mu}");
    }

    #[test]
    fn sign_follows_sliding_and_vanishes_at_the_pitch_point() {
        let b = FrictionConfig::default().xu_kahraman_b;
        let mut x = table4();
        let pos = xu_kahraman(&x, &b);
        x.slide_roll = -0.45;
        assert_eq!(xu_kahraman(&x, &b), -pos);
        x.slide_roll = 0.0;
        assert_eq!(xu_kahraman(&x, &b), 0.0);
    }

    #[test]
    fn hotter_thinner_oil_changes_friction() {
        let b = FrictionConfig::default().xu_kahraman_b;
        let cold = xu_kahraman(&table4(), &b);
        let hot = xu_kahraman(
            &FrictionInputs {
                viscosity_pa_s: 0.02,
                ..table4()
            },
            &b,
        );
        assert!(hot.is_finite() && hot > 0.0 && (hot - cold).abs() > 1e-4);
    }
}
