//! The Floquet evidence an event is typed from (MODEL.md §11): only the multipliers of the
//! mesh-coupled subsystem decide stability and bifurcation type. In the 5-DOF model three
//! bearing-mode pairs obey η″ + c̄η′ + k̄_s η = 0 whatever the mesh does; their multipliers are
//! exactly e^{(−c̄/2 ± i√(k̄_s − c̄²/4)) T}, T = 2πn/Ω, and are never the cause of a
//! bifurcation. [`mesh_coupled`] is the one function that drops them (the six multipliers
//! nearest that known pair); everything in `report` reads multipliers through it.

use crate::dynamics::Critical;
use std::f64::consts::TAU;

/// The undriven bearing-mode multiplier e^{(−c̄/2 + i√(k̄_s − c̄²/4)) T} of a P-n orbit at Ω.
pub fn bearing_multiplier(
    omega: f64,
    period: u32,
    support_stiffness: f64,
    support_damping: f64,
) -> [f64; 2] {
    let t = TAU * period.max(1) as f64 / omega;
    let decay = (-0.5 * support_damping * t).exp();
    let w2 = support_stiffness - 0.25 * support_damping * support_damping;
    if w2 >= 0.0 {
        let ph = w2.sqrt() * t;
        [decay * ph.cos(), decay * ph.sin()]
    } else {
        // overdamped bearings: the slower real exponent
        [(-0.5 * support_damping * t + (-w2).sqrt() * t).exp(), 0.0]
    }
}

/// The mesh-coupled multipliers of a P-n orbit at Ω: of the 10 multipliers of the 5-DOF
/// model, the 4 left after the 6 nearest the undriven bearing pair (λ_b and its conjugate) are
/// dropped; any other count (1-DOF: 2) is returned as it is. Sorted by decreasing modulus.
pub fn mesh_coupled(
    multipliers: &[[f64; 2]],
    omega: f64,
    period: u32,
    support_stiffness: f64,
    support_damping: f64,
) -> Vec<[f64; 2]> {
    let mut m: Vec<[f64; 2]> = multipliers.to_vec();
    if m.len() == 10 {
        let b = bearing_multiplier(omega, period, support_stiffness, support_damping);
        let d = |x: &[f64; 2]| {
            let d1 = (x[0] - b[0]).hypot(x[1] - b[1]);
            let d2 = (x[0] - b[0]).hypot(x[1] + b[1]);
            d1.min(d2)
        };
        m.sort_by(|x, y| d(x).total_cmp(&d(y)));
        m.drain(..6);
    }
    m.sort_by(|x, y| y[0].hypot(y[1]).total_cmp(&x[0].hypot(x[1])));
    m
}

/// The dominant multiplier: its modulus and kind (None for an empty list).
pub fn dominant(multipliers: &[[f64; 2]]) -> Option<(f64, Critical)> {
    let m = multipliers
        .iter()
        .max_by(|a, b| a[0].hypot(a[1]).total_cmp(&b[0].hypot(b[1])))?;
    let r = m[0].hypot(m[1]);
    let kind = if m[1].abs() > 1e-6 * r.max(1e-300) {
        Critical::ComplexPair
    } else if m[0] >= 0.0 {
        Critical::PlusOne
    } else {
        Critical::MinusOne
    };
    Some((r, kind))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_undriven_pair_is_dropped() {
        // docs/dynamics.md, `gearsweep orbit sweeps/seed.toml --omega 1.2`: three pairs at
        // 0.831761 ± 0.507110i are the bearing modes
        let b = bearing_multiplier(1.2, 1, 1.2, 0.01);
        assert!(
            (b[0] - 0.831761).abs() < 1e-5 && (b[1].abs() - 0.507110).abs() < 1e-5,
            "{b:?}"
        );
        let mut all = vec![[b[0], b[1]], [b[0], -b[1]]];
        all = all.repeat(3);
        all.extend([
            [-0.792873, 0.500139],
            [-0.792873, -0.500139],
            [-0.142783, 0.592025],
            [-0.142783, -0.592025],
        ]);
        let m = mesh_coupled(&all, 1.2, 1, 1.2, 0.01);
        assert_eq!(m.len(), 4);
        assert!((m[0][0] + 0.792873).abs() < 1e-12);
        assert_eq!(dominant(&m).unwrap().1, Critical::ComplexPair);
        assert_eq!(
            dominant(&[[-0.9, 0.0], [0.2, 0.0]]).unwrap().1,
            Critical::MinusOne
        );
    }
}
