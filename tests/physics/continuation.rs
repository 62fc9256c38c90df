//! Periodic-orbit continuation (model §11) held to independent references: the Duffing
//! folds against harmonic balance and against brute-force up/down sweeps; the 1-DOF gear's
//! softening jump against the hysteresis of continuation sweeps, with the stable parts on the
//! sweep's Poincaré points; the 5-DOF period-doubling cascade and the P-2 fold against the
//! classes of a brute-force sweep; failures as statuses; the shooting sweep's fallback.

use gearsweep::config::SweepFile;
use gearsweep::continuation::newton::shoot;
use gearsweep::continuation::reference::{duffing, duffing_sweep, jump};
use gearsweep::continuation::sweep_step::{chain_transient, next_orbit};
use gearsweep::continuation::{
    follow, follow_cascade, orbit_at, start, BranchEnd, Family, GearFamily, Kind, NewtonSettings,
    Route, Settings,
};
use gearsweep::dynamics::modes::to_coupled;
use gearsweep::dynamics::{initial_state, run_orbit, Model, OrbitClass, OrbitSettings};
use gearsweep::mesh::Coefficients;

fn gear(extra: &str) -> (Model, OrbitSettings, [f64; 10]) {
    let sweep = SweepFile::from_toml_str(&format!("name = \"t\"\n{extra}")).unwrap();
    let c = Coefficients::from_sweep(&sweep).unwrap();
    let m = Model::new(&c, &sweep.dynamics);
    let s = OrbitSettings::from_config(&sweep.dynamics);
    (m, s, initial_state(&sweep.dynamics))
}

fn folds(b: &gearsweep::continuation::Branch) -> Vec<f64> {
    b.bifurcations
        .iter()
        .filter(|f| f.kind == Kind::Fold)
        .map(|f| f.point.omega)
        .collect()
}

/// Hardening Duffing x″ + 0.02x′ + x + 0.1x³ = 0.02 cos Ωτ: the branch from Ω = 0.9 to 1.15
/// passes both folds (Ω turns back twice); they agree with the one-harmonic balance to its
/// accuracy (the reference's relative tolerance, 1e-3: the neglected third harmonic is
/// γa²/32 ≈ 0.3 % of the response at a ≈ 1; measured 8e-5 and 9e-6), and each lies in the
/// Ω step where a brute-force sweep (step 0.002, 1000 periods of transient from the previous
/// state) jumps: the upper fold where the upward sweep falls off the resonant branch, the lower
/// where the downward sweep jumps onto it.
#[test]
fn duffing_folds_match_harmonic_balance_and_the_sweep_jumps() {
    let r = duffing();
    let s = Settings {
        to: Some(r.end_omega),
        ds: 0.02,
        ds_max: 0.05,
        ..Settings::default()
    };
    let first = start(&r.family, r.start_omega, &[0.0, 0.0], 1, 1.0, &s).unwrap();
    let b = follow(&r.family, first, &s, false);
    assert_eq!(b.end, BranchEnd::Reached);
    let mut f = folds(&b);
    assert_eq!(f.len(), 2, "{f:?}");
    f.sort_by(f64::total_cmp);
    for (got, want) in f.iter().zip(r.folds) {
        assert!(
            (got - want).abs() < r.rel_tol * want,
            "fold {got} vs harmonic balance {want}"
        );
    }
    // Unstable between the folds, stable outside.
    let mid = b
        .points
        .iter()
        .filter(|p| !p.stable)
        .map(|p| p.omega)
        .collect::<Vec<_>>();
    assert!(!mid.is_empty() && mid.iter().all(|w| *w > f[0] - 1e-6 && *w < f[1] + 1e-6));
    let up: Vec<f64> = (0..=40).map(|i| 1.0 + 0.002 * i as f64).collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let tol = r.family.tol;
    let (u0, u1) = jump(&up, &duffing_sweep(r.family.d, tol, &up, 1000));
    let (d1, d0) = jump(&down, &duffing_sweep(r.family.d, tol, &down, 1000));
    assert!(
        u0 < f[1] && f[1] < u1,
        "upper fold {} outside the up jump {u0}..{u1}",
        f[1]
    );
    assert!(
        d0 < f[0] && f[0] < d1,
        "lower fold {} outside the down jump {d0}..{d1}",
        f[0]
    );
}

/// The 1-DOF gear (seed parameters): the P-1 branch from Ω = 0.70 to 0.90 turns at two folds
/// that bracket the hysteresis of continuation sweeps (step 0.01): the upward sweep jumps in
/// the step containing the upper fold, the downward one in the step containing the lower
/// (docs/continuation.md: 0.741–0.829). At every Ω of both sweeps the stable branch orbit, shot at
/// that Ω from the nearest stable branch point, has the sweep's last Poincaré point to 1e-8.
#[test]
fn one_dof_softening_jump_folds_bracket_the_sweep_hysteresis() {
    let (model, settings, x0) = gear("[dynamics]\nmodel = \"1dof\"\n");
    let family = GearFamily::in_omega(&model, &settings);
    let s = Settings {
        to: Some(0.9),
        ..Settings::default()
    };
    let o = run_orbit(&model, &settings, 0.7, &x0);
    let x = to_coupled(&model, &o.final_state)[..2].to_vec();
    let b = follow(
        &family,
        start(&family, 0.7, &x, 1, 1.0, &s).unwrap(),
        &s,
        false,
    );
    let f = folds(&b);
    assert_eq!(f.len(), 2, "{f:?}");
    let (hi, lo) = (f[0].max(f[1]), f[0].min(f[1]));
    let up: Vec<f64> = (0..=20).map(|i| 0.70 + 0.01 * i as f64).collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let a = chain_transient(&model, &settings, &up, &x0);
    let d = chain_transient(&model, &settings, &down, &x0);
    let last_p = |v: &[gearsweep::dynamics::Orbit]| -> Vec<f64> {
        v.iter().map(|o| o.poincare.last().unwrap()[0]).collect()
    };
    let (u0, u1) = jump(&up, &last_p(&a));
    let (d1, d0) = jump(&down, &last_p(&d));
    assert!(
        u0 < hi && hi < u1,
        "upper fold {hi} outside the up jump {u0}..{u1}"
    );
    assert!(
        d0 < lo && lo < d1,
        "lower fold {lo} outside the down jump {d0}..{d1}"
    );
    let newton = NewtonSettings::default();
    let mut compared = 0;
    for o in a.iter().chain(&d) {
        assert_eq!((o.class, o.period), (OrbitClass::Periodic, 1));
        let want = o.poincare.last().unwrap();
        let near = b
            .points
            .iter()
            .filter(|p| p.stable)
            .min_by(|p, q| {
                let dp = (p.omega - o.omega).abs() + (p.measures.sections[0][0] - want[0]).abs();
                let dq = (q.omega - o.omega).abs() + (q.measures.sections[0][0] - want[0]).abs();
                dp.total_cmp(&dq)
            })
            .unwrap();
        let c = shoot(&family, o.omega, &near.x, 1, &newton).unwrap();
        let got = family.measures(o.omega, &c.x, 1).unwrap().sections[0];
        let err = (got[0] - want[0]).abs().max((got[1] - want[1]).abs());
        assert!(
            err < 1e-8,
            "Omega {}: {got:?} vs sweep {want:?} ({err:.1e})",
            o.omega
        );
        compared += 1;
    }
    assert_eq!(compared, 42);
}

/// 5-DOF, f_m = 0.10: from the P-1 attractor at Ω = 1.45 downward with branch switching, the
/// doublings P-1→2, 2→4, 4→8 lie where a brute-force downward continuation sweep (step 0.005,
/// `gearsweep sweep` over 1.10–1.50, docs/continuation.md) changes class: P-1 at 1.38 and P-2 at 1.37;
/// P-2 at 1.355 and P-4 at 1.35; P-4 at 1.34 and P-8 at 1.335. The P-2 branch through the
/// attractor at Ω = 1.36 ends (turns back, unstable) in a fold between 1.230 and 1.235, where
/// that sweep falls from P-2 to P-1.
#[test]
fn five_dof_cascade_and_the_p2_fold() {
    let sweep = SweepFile::from_toml_str("name = \"t\"\n[dynamics]\nf_m = 0.1\n").unwrap();
    let c = Coefficients::from_sweep(&sweep).unwrap();
    let (model, settings, x0) = gear("[dynamics]\nf_m = 0.1\n");
    let family = GearFamily::new(
        &c,
        &sweep.dynamics,
        gearsweep::continuation::Parameter::Omega,
    );
    let s = Settings {
        to: Some(1.2),
        stop_at_doubling: true,
        ..Settings::default()
    };
    let o = run_orbit(&model, &settings, 1.45, &x0);
    let x = to_coupled(&model, &o.final_state)[..4].to_vec();
    let first = start(&family, 1.45, &x, 1, -1.0, &s).unwrap();
    let cascade = follow_cascade(&family, first, &s, 8);
    let d = &cascade.doublings;
    assert!(d.len() >= 3, "{d:?} ({})", cascade.stopped);
    for (got, (lo, hi)) in d
        .iter()
        .zip([(1.370, 1.380), (1.350, 1.355), (1.335, 1.340)])
    {
        assert!(
            *got > lo && *got < hi,
            "doubling {got} outside {lo}..{hi}: {d:?}"
        );
    }
    assert_eq!(cascade.feigenbaum_ratios().len(), d.len() - 2);
    let o2 = run_orbit(&model, &settings, 1.36, &x0);
    assert_eq!((o2.class, o2.period), (OrbitClass::Periodic, 2));
    let x2 = to_coupled(&model, &o2.final_state)[..4].to_vec();
    let s2 = Settings {
        to: Some(1.2),
        ..Settings::default()
    };
    let b = follow(
        &family,
        start(&family, 1.36, &x2, 2, -1.0, &s2).unwrap(),
        &s2,
        false,
    );
    let low = folds(&b).into_iter().fold(f64::INFINITY, f64::min);
    assert!(
        low > 1.230 && low < 1.235,
        "lowest P-2 fold {low}: {:?}",
        folds(&b)
    );
}

/// Failures are statuses: a corrector that cannot converge ends the branch with
/// `step-size underflow` and the corrector's message; a parameter outside the model's range
/// is a typed error naming it.
#[test]
fn failures_are_statuses() {
    let r = duffing();
    let s = Settings {
        to: Some(1.1),
        ds_min: 2e-3,
        ..Settings::default()
    };
    let first = start(&r.family, 0.95, &[0.0, 0.0], 1, 1.0, &s).unwrap();
    let tight = Settings {
        newton: NewtonSettings {
            max_iterations: 1,
            ..s.newton
        },
        ..s
    };
    let b = follow(&r.family, first, &tight, false);
    match &b.end {
        BranchEnd::StepSizeUnderflow { message, .. } => {
            assert!(
                message.contains("did not converge") || message.contains("turned"),
                "{message}"
            )
        }
        e => panic!("{e:?}"),
    }
    let (model, settings, _) = gear("");
    let f = GearFamily::in_omega(&model, &settings);
    let e = f.flow(-1.0, &[1.1, 0.0, 0.0, 0.0], 1, false).unwrap_err();
    assert!(e.to_string().contains("omega = -1"), "{e}");
}

/// The shooting sweep's step: from a stable P-1 orbit at Ω = 1.40 Newton gives the P-1 orbit
/// at 1.39 (no transient, the transient run's Poincaré point to 1e-8); at 1.37, past the
/// period doubling at 1.3735, the P-1 orbit it finds is unstable, so the step falls back to
/// the transient, which finds the P-2 attractor.
#[test]
fn shooting_step_falls_back_past_the_period_doubling() {
    let (model, settings, x0) = gear("[dynamics]\nf_m = 0.1\n");
    let prev = run_orbit(&model, &settings, 1.40, &x0);
    let (o, route) = next_orbit(&model, &settings, 1.39, &prev.final_state, Some(&prev));
    assert_eq!(route, Route::Shooting);
    assert_eq!(
        (o.class, o.period, o.transient_periods),
        (OrbitClass::Periodic, 1, 0)
    );
    let t = run_orbit(&model, &settings, 1.39, &prev.final_state);
    let (a, b) = (o.poincare.last().unwrap(), t.poincare.last().unwrap());
    assert!(
        (a[0] - b[0]).abs() < 1e-8 && (a[1] - b[1]).abs() < 1e-8,
        "{a:?} vs {b:?}"
    );
    assert_eq!(o.floquet.len(), 10);
    assert_eq!(o.floquet_coupled, 4);
    assert!((o.lle_per_tau + 0.005).abs() < 1e-6, "{}", o.lle_per_tau);
    let (p, route) = next_orbit(&model, &settings, 1.37, &o.final_state, Some(&o));
    match route {
        Route::Fallback(why) => assert!(why.contains("unstable"), "{why}"),
        r => panic!("{r:?}"),
    }
    assert_eq!((p.class, p.period), (OrbitClass::Periodic, 2));
    assert!(p.transient_periods > 0);
    let (_, route) = next_orbit(&model, &settings, 1.37, &x0, None);
    assert_eq!(route, Route::NoPrevious);
}

/// The most negative real multiplier of the P-1 orbit shot at fixed Ω from `x` (Newton at
/// fixed Ω and the monodromy's eigenvalues: no arclength, no location).
fn p1_flip_multiplier(family: &GearFamily, omega: f64, x: &[f64]) -> f64 {
    let c = shoot(family, omega, x, 1, &NewtonSettings::default()).unwrap();
    gearsweep::dynamics::floquet::eigenvalues(x.len(), &c.monodromy)
        .unwrap()
        .iter()
        .filter(|m| m[1] == 0.0)
        .map(|m| m[0])
        .fold(f64::INFINITY, f64::min)
}

/// The period-doubling bubble of the 5-DOF model at f_m = 0.1 (issue 39; an independent
/// integrator puts it at Ω 0.690–0.7906): from a stable P-2 at Ω = `from`, continued toward
/// `to`, the branch is one closed curve from the lower to the upper period doubling of the
/// P-1. It passes both pitchforks (its two section points swap there), closes back at its
/// first orbit with them in order, and covers exactly the Ω between them. Each pitchfork is
/// where the P-1 orbit, shot at fixed Ω 2e-7 either side of it, has its multiplier on either
/// side of −1 (μ + 1 ≈ 1e-6 there, far above the multipliers' ~1e-8 integrator noise): the
/// location to twice the continuation's 1e-7 tolerance by another route; and the verified
/// attractor 0.005 inside the bubble is P-2, 0.005 outside P-1.
fn check_bubble(starts: &[(f64, f64)]) {
    let (model, settings, x0) = gear("[dynamics]\nf_m = 0.1\n");
    let family = GearFamily::in_omega(&model, &settings);
    for &(from, to) in starts {
        let o = run_orbit(&model, &settings, from, &x0);
        assert_eq!((o.class, o.period), (OrbitClass::Periodic, 2), "Ω = {from}");
        let x = to_coupled(&model, &o.final_state)[..4].to_vec();
        let s = Settings {
            to: Some(to),
            ..Settings::default()
        };
        let dir = (to - from).signum();
        let b = follow(
            &family,
            start(&family, from, &x, 2, dir, &s).unwrap(),
            &s,
            false,
        );
        assert_eq!(b.end, BranchEnd::Closed, "from {from} toward {to}");
        let mut forks: Vec<_> = b
            .bifurcations
            .iter()
            .filter(|f| f.kind == Kind::Pitchfork)
            .collect();
        assert_eq!(forks.len(), 2, "from {from}: {:?}", b.bifurcations);
        assert_eq!(forks.len(), b.bifurcations.len());
        // continued toward `to`, the branch passes the pitchfork on that side first
        assert_eq!((forks[0].point.omega - from).signum(), dir);
        forks.sort_by(|a, b| a.point.omega.total_cmp(&b.point.omega));
        let (lo, hi) = b.lambda_range();
        let (w0, w1) = (forks[0].point.omega, forks[1].point.omega);
        assert!(
            (lo - w0).abs() < 1e-7 && (hi - w1).abs() < 1e-7,
            "{lo}..{hi}"
        );
        assert!(
            (w0 - 0.690).abs() < 5e-4 && (w1 - 0.7906).abs() < 5e-4,
            "{w0}..{w1}"
        );
        for (f, inward) in forks.iter().zip([1.0, -1.0]) {
            let w = f.point.omega;
            assert_eq!(f.point.period, 1);
            assert!(f.bracket < 1e-7, "bracket {}", f.bracket);
            let inside = p1_flip_multiplier(&family, w + inward * 2e-7, &f.point.x);
            let outside = p1_flip_multiplier(&family, w - inward * 2e-7, &f.point.x);
            assert!(inside < -1.0 && outside > -1.0, "{w}: {inside}, {outside}");
            for (dw, n) in [(0.005, 2), (-0.005, 1)] {
                let a = orbit_at(&model, &settings, w + inward * dw, &o.final_state);
                assert_eq!(
                    (a.class, a.period),
                    (OrbitClass::Periodic, n),
                    "Ω = {w} + {dw}"
                );
            }
        }
    }
}

/// The bubble from its middle and from near either end, both ways (3 s on the loaded
/// machine, in the fast tier).
#[test]
fn period_doubling_bubble_is_one_closed_branch() {
    check_bubble(&[
        (0.75, 0.80),
        (0.75, 0.60),
        (0.72, 0.80),
        (0.72, 0.60),
        (0.78, 0.80),
        (0.78, 0.60),
    ]);
}
