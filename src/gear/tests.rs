//! Gear model tests: ISO 21771 quantities of the study's Table 1 against hand-checkable
//! values, both contact-ratio cases, continuity and sums over one mesh period, and the
//! kinematic identities of model §3; property tests over random valid gear pairs.

use super::*;
use crate::config::{Curvature, GearConfig, SolidsConfig, StiffnessConfig};
use proptest::prelude::*;

fn table1() -> GearPair {
    GearPair::new(&GearConfig::default()).unwrap()
}

/// The study's own ε_α formula, [z1(tan α_at1 − tan α_wt) + z2(tan α_at2 − tan α_wt)] / 2π,
/// independent of the path-of-contact construction.
fn eps_alpha_from_tip_angles(g: &GearPair) -> f64 {
    let tan_at = |i: usize| (g.r_b[i] / g.r_a[i]).acos().tan();
    let t = g.alpha_wt.tan();
    (g.z1 as f64 * (tan_at(0) - t) + g.z2 as f64 * (tan_at(1) - t)) / std::f64::consts::TAU
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn table1_iso_quantities() {
    let g = table1();
    // m_t = 7 / cos 20° = 7.44924 mm
    assert!(rel(g.m_t, 7.0e-3 / 20f64.to_radians().cos()) < 1e-12);
    assert!((g.m_t * 1e3 - 7.449244).abs() < 1e-6);
    // α_t = atan(tan 26° / cos 20°) = 27.4309°
    assert!((g.alpha_t.to_degrees() - 27.430855).abs() < 1e-6);
    // β_b = atan(tan 20° cos α_t) = 17.9030°
    assert!((g.beta_b.to_degrees() - 17.902953).abs() < 1e-6);
    // r1 = m_t z1 / 2 = 108.014 mm, a = 365.013 mm
    assert!((g.r[0] * 1e3 - 108.014044).abs() < 1e-6);
    assert!((g.a * 1e3 - 365.012976).abs() < 1e-6);
    // p_bt = π m_t cos α_t = 20.7713 mm; g_α = 28.2919 mm
    assert!((g.p_bt * 1e3 - 20.771289).abs() < 1e-6);
    assert!((g.g_alpha * 1e3 - 28.291942).abs() < 1e-6);
    // model §1: ε_α ≈ 1.362, ε_β ≈ 1.089
    assert!((g.eps_alpha - 1.36207).abs() < 1e-5);
    assert!(
        (g.eps_beta - 70.0 * 20f64.to_radians().sin() / (std::f64::consts::PI * 7.0)).abs() < 1e-12
    );
    assert!((g.eps_beta - 1.08868).abs() < 1e-5);
    assert!(rel(g.eps_alpha, eps_alpha_from_tip_angles(&g)) < 1e-12);
}

#[test]
fn table1_contact_lines_match_model_md() {
    let g = table1();
    let t = ToothStiffness::new(&g, &StiffnessConfig::default());
    let c = MeshCycle::new(&g, &t, 2000);
    let pairs: Vec<usize> = (0..c.samples).map(|j| c.pairs_in_contact(j)).collect();
    assert_eq!(*pairs.iter().min().unwrap(), 2);
    assert_eq!(*pairs.iter().max().unwrap(), 3);
    let lmin = c.l_total.iter().copied().fold(f64::INFINITY, f64::min) * 1e3;
    let lmax = c.l_total.iter().copied().fold(0.0, f64::max) * 1e3;
    // model §2: between about 98.0 and 104.0 mm
    assert!((lmin - 98.0).abs() < 0.1, "{lmin}");
    assert!((lmax - 104.0).abs() < 0.1, "{lmax}");
    // a full line is b / cos β_b (the study's B / sin β_b is the fix of model §2)
    let full = (0..c.samples * c.slots)
        .map(|k| c.lines[k].length)
        .fold(0.0, f64::max);
    assert!(rel(full, g.b / g.beta_b.cos()) < 1e-12);
}

#[test]
fn table1_blank_mass_ratios_match_model_md() {
    let g = table1();
    let (mp, mg) = Blanks::new(&g, &SolidsConfig::default()).mass_ratios();
    assert!((mp - 0.5337).abs() < 5e-5, "{mp}");
    assert!((mg - 0.1010).abs() < 5e-5, "{mg}");
}

#[test]
fn table1_kinematics_reproduce_table4() {
    // At 555.56 r/min the start and end of contact give the study's Table 4 rows
    // (R = 27.9 / 39.5 mm, u_e = 2.6502 / 3.1268 m/s, |SR| = 0.4525 / 0.3634).
    let g = table1();
    let w = kinematics::omega_from_rpm(555.56);
    let a = kinematics::at(&g, 0.0, w, Curvature::Transverse);
    let e = kinematics::at(&g, g.g_alpha, w, Curvature::Transverse);
    assert!((a.r_equiv * 1e3 - 27.9).abs() < 0.05);
    assert!((e.r_equiv * 1e3 - 39.5).abs() < 0.05);
    assert!((a.u_e - 2.6502).abs() < 1e-3 && (a.u_s.abs() - 1.1992).abs() < 1e-3);
    // (the study's 2-3 point lies a hair before the end of contact: 3e-3 on u_s)
    assert!((e.u_e - 3.1268).abs() < 1e-3 && (e.u_s - 1.1362).abs() < 3e-3);
    assert!((a.slide_roll.abs() - 0.4525).abs() < 1e-3);
    assert!((e.slide_roll - 0.3634).abs() < 1e-3);
}

/// A second pair with ε_α < ε_β (wide, steep helix).
fn wide_helix() -> GearConfig {
    GearConfig {
        teeth_pinion: 23,
        teeth_gear: 47,
        normal_module_mm: 4.0,
        normal_pressure_angle_deg: 20.0,
        helix_angle_deg: 30.0,
        face_width_pinion_mm: 100.0,
        face_width_gear_mm: 100.0,
        ..GearConfig::default()
    }
}

#[test]
fn wide_helix_has_eps_alpha_below_eps_beta() {
    let g = GearPair::new(&wide_helix()).unwrap();
    assert!(g.eps_alpha < g.eps_beta, "{} {}", g.eps_alpha, g.eps_beta);
    assert!((g.eps_beta - 100.0 * 0.5 / (std::f64::consts::PI * 4.0)).abs() < 1e-9);
    let t = ToothStiffness::new(&g, &StiffnessConfig::default());
    let c = MeshCycle::new(&g, &t, 1000);
    check_cycle_invariants(&g, &c);
    // With ε_β > ε_α no line spans the whole face: every line is cut by the path ends.
    let full = g.b / g.beta_b.cos();
    assert!(c.lines.iter().all(|l| l.length < full * (1.0 - 1e-9)));
    // ceil/floor of ε_γ pairs in contact
    let pairs: Vec<usize> = (0..c.samples).map(|j| c.pairs_in_contact(j)).collect();
    assert_eq!(*pairs.iter().max().unwrap(), g.eps_gamma().ceil() as usize);
    assert_eq!(*pairs.iter().min().unwrap(), g.eps_gamma().floor() as usize);
}

#[test]
fn profile_shift_changes_working_angle_consistently() {
    let cfg = GearConfig {
        profile_shift_pinion: 0.3,
        profile_shift_gear: 0.1,
        ..GearConfig::default()
    };
    let g = GearPair::new(&cfg).unwrap();
    let inv = |a: f64| a.tan() - a;
    let expect = inv(g.alpha_t) + 2.0 * g.alpha_n.tan() * 0.4 / 98.0;
    assert!((inv(g.alpha_wt) - expect).abs() < 1e-14);
    assert!(g.alpha_wt > g.alpha_t && g.a > table1().a);
    assert!(rel(g.eps_alpha, eps_alpha_from_tip_angles(&g)) < 1e-12);
    // x1 = −x2: working angle and centre distance unchanged
    let cfg = GearConfig {
        profile_shift_pinion: 0.2,
        profile_shift_gear: -0.2,
        ..GearConfig::default()
    };
    let g2 = GearPair::new(&cfg).unwrap();
    assert!((g2.alpha_wt - g2.alpha_t).abs() < 1e-12);
    assert!(rel(g2.a, table1().a) < 1e-12);
}

#[test]
fn interference_is_an_error() {
    let cfg = GearConfig {
        teeth_pinion: 6,
        normal_pressure_angle_deg: 14.5,
        helix_angle_deg: 0.0,
        ..GearConfig::default()
    };
    assert!(matches!(
        GearPair::new(&cfg),
        Err(GeometryError::Interference { .. })
    ));
}

#[test]
fn stiffness_mean_is_c_gamma_times_face_width() {
    let g = table1();
    let cfg = StiffnessConfig::default();
    let t = ToothStiffness::new(&g, &cfg);
    let c = MeshCycle::new(&g, &t, 4000);
    let target = 20.0e9 * g.b;
    assert!(
        rel(c.k_mean(), target) < 1e-4,
        "{} vs {}",
        c.k_mean(),
        target
    );
    // model §7: c′ ≈ 0.64 c′_p at the root end of the path for Table 1
    let root = t.per_length(0.0) / t.c_peak;
    assert!((root - 0.64).abs() < 0.01, "{root}");
    assert!((t.per_length(g.s_pitch()) - t.c_peak).abs() < 1e-9 * t.c_peak);
}

#[test]
fn quadrature_matches_fine_trapezoid() {
    let g = table1();
    let t = ToothStiffness::new(&g, &StiffnessConfig::default());
    let n = 200_000;
    let h = g.g_alpha / n as f64;
    let trap: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            w * t.per_length(i as f64 * h)
        })
        .sum::<f64>()
        * h;
    assert!(rel(t.integral(0.0, g.g_alpha), trap) < 1e-9);
}

fn check_cycle_invariants(g: &GearPair, c: &MeshCycle) {
    // Σλ = 1 at every phase
    for j in 0..c.samples {
        let sum: f64 = (0..c.slots).map(|i| c.share(j, i)).sum();
        assert!((sum - 1.0).abs() < 1e-12, "phase {j}: {sum}");
    }
    // L_total continuous, including across the period boundary: no step larger than the
    // largest rate (slots / sin β_b per unit ξ) allows.
    let dxi = g.p_bt / c.samples as f64;
    let bound = c.slots as f64 * dxi / g.beta_b.sin() * (1.0 + 1e-9);
    for j in 0..c.samples {
        let next = if j + 1 < c.samples {
            c.l_total[j + 1]
        } else {
            total_length(g, g.p_bt)
        };
        assert!((next - c.l_total[j]).abs() <= bound, "jump at phase {j}");
    }
    assert!((total_length(g, g.p_bt) - c.l_total[0]).abs() < 1e-12 * c.l_total[0].max(1.0));
    // Helical lines enter at zero length: slot 0 at ξ = 0 has none.
    assert!(c.line(0, 0).length.abs() < 1e-15);
}

#[test]
fn table1_cycle_invariants() {
    let g = table1();
    let t = ToothStiffness::new(&g, &StiffnessConfig::default());
    check_cycle_invariants(&g, &MeshCycle::new(&g, &t, 997));
}

#[test]
fn pitch_point_has_no_sliding() {
    let g = table1();
    let k = kinematics::at(&g, g.s_pitch(), 100.0, Curvature::Transverse);
    assert!(k.u_s.abs() < 1e-12 * k.u_e && k.slide_roll.abs() < 1e-12);
}

fn arb_gear() -> impl Strategy<Value = GearConfig> {
    (
        12u32..60,
        1.0f64..4.0,
        1.0f64..10.0,
        17.0f64..25.0,
        (0.0f64..40.0, 5.0f64..150.0),
        (-0.3f64..0.6, -0.3f64..0.6),
    )
        .prop_map(|(z1, ratio, mn, an, (beta, bw), (x1, x2))| GearConfig {
            teeth_pinion: z1,
            teeth_gear: ((z1 as f64) * ratio).round() as u32,
            normal_module_mm: mn,
            normal_pressure_angle_deg: an,
            helix_angle_deg: beta,
            face_width_pinion_mm: bw + 5.0,
            face_width_gear_mm: bw,
            profile_shift_pinion: x1,
            profile_shift_gear: x2,
            ..GearConfig::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn invariants_hold_for_random_gear_pairs(cfg in arb_gear()) {
        let Ok(g) = GearPair::new(&cfg) else { return Ok(()); };
        prop_assume!(g.beta_b > 1e-3);
        prop_assert!(rel(g.eps_alpha, eps_alpha_from_tip_angles(&g)) < 1e-10);
        let t = ToothStiffness::new(&g, &StiffnessConfig::default());
        let c = MeshCycle::new(&g, &t, 360);
        check_cycle_invariants(&g, &c);
        // mean stiffness c_γ b (sampling error of a piecewise-smooth periodic signal)
        prop_assert!(rel(c.k_mean(), 20.0e9 * g.b) < 2e-3);
        // no sliding at the pitch point
        let k = kinematics::at(&g, g.s_pitch(), 50.0, Curvature::Transverse);
        prop_assert!(k.u_s.abs() < 1e-10 * k.u_e);
    }

    #[test]
    fn speeds_scale_linearly_and_slide_roll_does_not(cfg in arb_gear(), s_frac in 0.0f64..1.0, w in 1.0f64..500.0, f in 0.1f64..10.0) {
        let Ok(g) = GearPair::new(&cfg) else { return Ok(()); };
        let s = s_frac * g.g_alpha;
        let a = kinematics::at(&g, s, w, Curvature::Transverse);
        let b = kinematics::at(&g, s, w * f, Curvature::Transverse);
        prop_assert!((b.u_e - f * a.u_e).abs() < 1e-12 * b.u_e.abs().max(1.0));
        prop_assert!((b.u_s - f * a.u_s).abs() < 1e-12 * b.u_e.abs().max(1.0));
        prop_assert!((b.slide_roll - a.slide_roll).abs() < 1e-12);
        // sign of sliding follows the side of the pitch point
        if s < g.s_pitch() - 1e-9 { prop_assert!(a.u_s < 0.0); }
        if s > g.s_pitch() + 1e-9 { prop_assert!(a.u_s > 0.0); }
    }
}
