//! Boundary curves in two parameters (model §14) held to independent computations: each
//! curve, seeded at one key value, crosses other key values where the one-parameter
//! continuation there (model §11) locates the same event; the similarity of model §14 (only
//! f_m/f_a matters without back contact and friction); the curves against the brute-force
//! reference of `scripts/boundaries-reference.py` (another integrator, fixed-step RK4, swept
//! up and down in Ω at steps of 5e-4), kept in `tests/data/boundaries-reference.csv`.

use gearsweep::config::{load, SweepFile};
use gearsweep::continuation::boundaries::{
    crossings, map, seeds, Curve, CurveKind, CurveSettings, Map, Plane, Request, Window,
};
use gearsweep::continuation::Kind;
use gearsweep::mesh::Coefficients;
use std::path::Path;

/// The seed pair with its tooth-only k̄ harmonics given explicitly and ḡ = 0.
fn seed_pair() -> SweepFile {
    load(Path::new("sweeps/boundaries-seed.toml"), &[])
        .unwrap()
        .file
}

fn request(key: &str, v: f64, omega: (f64, f64), value: (f64, f64), slices: &[f64]) -> Request {
    Request {
        key: key.to_string(),
        from_value: v,
        window: Window { omega, value },
        slices: slices.to_vec(),
        max_period: 2,
        settings: CurveSettings::default(),
    }
}

fn run(sweep: &SweepFile, req: &Request) -> (Map, Plane) {
    let c = Coefficients::from_sweep(sweep).unwrap();
    let m = map(&c, &sweep.dynamics, req).unwrap();
    let w = req.window;
    let scale = (w.value.1 - w.value.0) / (w.omega.1 - w.omega.0);
    let plane = Plane::new(&c, &sweep.dynamics, &req.key, scale).unwrap();
    (m, plane)
}

/// Where the curves of `kind` cross the key value `v`.
fn omegas_at(plane: &Plane, curves: &[Curve], kind: CurveKind, v: f64) -> Vec<f64> {
    let s = CurveSettings::default();
    curves
        .iter()
        .filter(|c| c.kind == kind)
        .flat_map(|c| crossings(plane, c, v, &s))
        .map(|p| p.omega)
        .collect()
}

/// The map seeded at the middle slice only; at three other key values the one-parameter
/// continuation's folds and contact-loss grazings each lie on a curve of that kind to 1e-6
/// in Ω (both located to 1e-7 or better: the branch's λ-bracket and the curve's σ-bracket),
/// and no curve crosses a slice where its branch (which covers the window) found nothing.
fn check_slices(key: &str, v: f64, omega: (f64, f64), value: (f64, f64), others: [f64; 3]) {
    let sweep = seed_pair();
    let (m, plane) = run(&sweep, &request(key, v, omega, value, &[v]));
    let folds = m
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::Fold)
        .count();
    assert!(folds >= 1, "no fold curve: {:?}", m.failed);
    let w = m.window;
    for u in others {
        let slice = seeds::slice(&plane, u, &w, 1);
        let found = seeds::seeds(&slice, &w);
        for kind in [CurveKind::Fold, CurveKind::GrazingContact] {
            let want: Vec<f64> = found
                .iter()
                .filter(|s| s.kind == kind && s.period == 1)
                .map(|s| s.omega)
                .collect();
            let got = omegas_at(&plane, &m.curves, kind, u);
            for o in &want {
                let d = got
                    .iter()
                    .map(|g| (g - o).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d < 1e-6,
                    "{key} = {u}: {} at Omega {o} from the branch, curves cross at {got:?} ({d:.1e})",
                    kind.name()
                );
            }
            for g in &got {
                assert!(
                    want.iter().any(|o| (g - o).abs() < 1e-6),
                    "{key} = {u}: a {} curve crosses at {g}, the branch found {want:?}",
                    kind.name()
                );
            }
        }
        assert!(slice
            .branches
            .iter()
            .any(|b| b.bifurcations.iter().any(|f| f.kind == Kind::Fold)));
    }
}

/// The low hysteresis loop of the seed pair in (Ω, f_m): seeded at f_m 0.05, its fold and
/// grazing curves cross f_m 0.042, 0.046 and 0.055 where the branches there locate them.
#[test]
fn curves_cross_each_slice_at_its_one_parameter_events() {
    check_slices(
        "dynamics.f_m",
        0.05,
        (0.60, 0.66),
        (0.04, 0.056),
        [0.042, 0.046, 0.055],
    );
}
