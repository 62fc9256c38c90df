//! Classes a user can trust (issue 22): on the seed model at f_m = 0.10 (tooth-only, the
//! 5-DOF reference model of docs/continuation.md) the default sweep — a shooting continuation
//! upward with every periodic label verified — calls Ω = 1.79, 2.77 and 2.78 the P-1 orbits
//! that continuation finds there (stable with a multiplier near the unit circle, so flagged
//! near-critical), where the unverified transient said P-3 and P-2; and every Ω it calls P-n
//! is a converged shooting orbit with its mesh-coupled multipliers inside the unit circle,
//! shot again here from the stored state.

use gearsweep::config::SweepFile;
use gearsweep::continuation::shot::shoot_orbit;
use gearsweep::continuation::sweep_step::chain_shooting;
use gearsweep::dynamics::{initial_state, Model, Orbit, OrbitClass, OrbitSettings, Verification};
use gearsweep::mesh::Coefficients;

fn setup() -> (Model, OrbitSettings, [f64; 10]) {
    let sweep = SweepFile::from_toml_str("name = \"t\"\n[dynamics]\nf_m = 0.1\n").unwrap();
    let c = Coefficients::from_sweep(&sweep).unwrap();
    let model = Model::new(&c, &sweep.dynamics);
    let s = OrbitSettings::from_config(&sweep.dynamics);
    (model, s, initial_state(&sweep.dynamics))
}

/// Ω_i = lo + i·0.01 up to hi.
fn grid(lo: f64, hi: f64) -> Vec<f64> {
    let n = ((hi - lo) / 0.01).round() as usize;
    (0..=n).map(|i| lo + i as f64 * 0.01).collect()
}

fn at(chain: &[Orbit], omega: f64) -> &Orbit {
    chain
        .iter()
        .find(|o| (o.omega - omega).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no Ω {omega} in the chain"))
}

/// Every P-n of `chain` shot again from its stored state: it converges, with the same period,
/// stable, on the stored Poincaré points (to 1e-6), and its verification says so.
fn every_periodic_label_is_a_stable_shooting_orbit(
    model: &Model,
    s: &OrbitSettings,
    chain: &[Orbit],
) -> usize {
    let mut periodic = 0;
    for o in chain.iter().filter(|o| o.class == OrbitClass::Periodic) {
        periodic += 1;
        let w = o.omega;
        assert!(
            matches!(
                o.verification,
                Verification::Verified | Verification::NearCritical
            ),
            "Ω {w}: {} is {:?}",
            o.class_label(),
            o.verification
        );
        assert!(o.floquet_max_abs < 1.0, "Ω {w}: |λ| {}", o.floquet_max_abs);
        let again = shoot_orbit(model, s, w, &o.final_state, o.period)
            .unwrap_or_else(|e| panic!("Ω {w} {}: {e}", o.class_label()));
        assert_eq!(again.period, o.period, "Ω {w}");
        let d = again
            .poincare
            .iter()
            .zip(&o.poincare)
            .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            .fold(0.0f64, f64::max);
        assert!(
            d < 1e-6,
            "Ω {w}: the stored points are {d:e} from the orbit"
        );
    }
    periodic
}

/// The labels of the issue: P-1 (near-critical) at 1.79, 2.77 and 2.78, a P-2 at 2.80.
#[test]
fn the_default_sweep_labels_the_slowly_decaying_p1_orbits_p1() {
    let (model, s, x0) = setup();
    for (lo, hi) in [(1.76, 1.82), (2.74, 2.80)] {
        let chain = chain_shooting(&model, &s, &grid(lo, hi), &x0);
        let n = every_periodic_label_is_a_stable_shooting_orbit(&model, &s, &chain);
        assert!(n >= 4, "{lo}–{hi}: only {n} periodic");
        if lo < 2.0 {
            let o = at(&chain, 1.79);
            assert_eq!(o.class_label(), "P-1");
            assert_eq!(o.verification, Verification::NearCritical);
        } else {
            for w in [2.77, 2.78] {
                assert_eq!(at(&chain, w).class_label(), "P-1", "Ω {w}");
            }
            assert_eq!(at(&chain, 2.80).class_label(), "P-2");
        }
    }
}

/// The whole upper range 1.70–2.80 (period doublings, P-3 windows, chaos, quasi-periodic
/// motion): every periodic label verified.
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn every_periodic_label_of_the_upper_range_is_a_stable_shooting_orbit() {
    let (model, s, x0) = setup();
    let chain = chain_shooting(&model, &s, &grid(1.70, 2.80), &x0);
    let n = every_periodic_label_is_a_stable_shooting_orbit(&model, &s, &chain);
    assert!(n >= 60, "only {n} periodic of {}", chain.len());
    assert!(
        chain.iter().any(|o| o.class == OrbitClass::Chaotic),
        "no chaos in the range: not the reference model"
    );
}
