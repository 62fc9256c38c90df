//! The gear model of model §9 through `run_orbit`: a P-1 orbit is unique and stable, the
//! bearing modes decay at c̄/2 as the equations say, the tangent LLE agrees with the
//! two-trajectory estimate on a chaotic orbit, failures are values, and the recorded trace
//! and mesh statistics are the orbit's own samples (an independent integration at their τ).

use gearsweep::config::SweepFile;
use gearsweep::dynamics::lyapunov::{benettin_two_trajectory, tangent_lle, LleSchedule};
use gearsweep::dynamics::{
    initial_state, run_orbit, Model, OrbitClass, OrbitSettings, OrbitStatus, Tolerances,
};
use gearsweep::mesh::Coefficients;
use std::f64::consts::TAU;

fn setup(extra: &str) -> (Model, OrbitSettings, [f64; 10], SweepFile) {
    let sweep = SweepFile::from_toml_str(&format!("name = \"t\"\n{extra}")).unwrap();
    let c = Coefficients::from_sweep(&sweep).unwrap();
    let model = Model::new(&c, &sweep.dynamics);
    let s = OrbitSettings::from_config(&sweep.dynamics);
    (model, s, initial_state(&sweep.dynamics), sweep)
}

/// Ω = 1.2 with the seed defaults is P-1 (no contact loss). From the static deflection and
/// from a start inside the backlash with bearing motion, the Poincaré point is the same to
/// 1e-8; all multipliers lie inside the unit circle, and three pairs — the bearing modes
/// that the mesh force does not drive — are exactly e^{(−c̄/2 ± i√(k̄_s − c̄²/4)) T}
/// (compared to 1e-7, the integrator's accuracy on a multiplier).
#[test]
fn p1_orbit_is_unique_and_stable() {
    let (model, s, x0, sweep) = setup("");
    let omega = 1.2;
    let a = run_orbit(&model, &s, omega, &x0);
    let mut x1 = [0.0; 10];
    x1[0] = 0.3;
    x1[5] = 0.4;
    x1[1] = 0.05;
    x1[8] = -0.02;
    let b = run_orbit(&model, &s, omega, &x1);
    for o in [&a, &b] {
        assert_eq!(o.status, OrbitStatus::Ok);
        assert_eq!(
            (o.class, o.period),
            (OrbitClass::Periodic, 1),
            "{}",
            o.class_label()
        );
        assert_eq!(o.poincare.len(), s.record.recorded_periods as usize);
        assert!(o.floquet_max_abs < 1.0, "{}", o.floquet_max_abs);
        assert_eq!(o.floquet.len(), 10);
    }
    assert_ne!(
        a.transient_periods + a.steps_accepted,
        b.transient_periods + b.steps_accepted
    );
    let (pa, pb) = (a.poincare.last().unwrap(), b.poincare.last().unwrap());
    assert!(
        (pa[0] - pb[0]).abs() < 1e-8 && (pa[1] - pb[1]).abs() < 1e-8,
        "{pa:?} vs {pb:?}"
    );
    let (c, k) = (
        sweep.dynamics.support_damping,
        sweep.dynamics.support_stiffness,
    );
    let t = TAU / omega;
    let modulus = (-0.5 * c * t).exp();
    let angle = (k - 0.25 * c * c).sqrt() * t;
    let want = [modulus * angle.cos(), modulus * angle.sin().abs()];
    let matching = a
        .floquet
        .iter()
        .filter(|m| (m[0] - want[0]).abs() < 1e-7 && (m[1].abs() - want[1]).abs() < 1e-7)
        .count();
    assert_eq!(matching, 6, "{:?} vs ±{want:?}", a.floquet);
    // The LLE of a stable orbit is the slowest decay, the bearing modes' −c̄/2 (to 5 %).
    assert!(
        (a.lle_per_tau + 0.5 * c).abs() < 0.05 * 0.5 * c,
        "{}",
        a.lle_per_tau
    );
}

/// The 1-DOF model keeps the bearing coordinates at zero and has two multipliers.
#[test]
fn one_dof_model_runs() {
    let (model, s, x0, _) = setup("[dynamics]\nmodel = \"1dof\"\n");
    let o = run_orbit(&model, &s, 1.2, &x0);
    assert_eq!((o.class, o.period), (OrbitClass::Periodic, 1));
    assert_eq!(o.floquet.len(), 2);
    assert!(o.floquet_max_abs < 1.0);
    assert!(o.final_state[1..5]
        .iter()
        .chain(&o.final_state[6..])
        .all(|v| *v == 0.0));
}

/// f_m = 0.1, Ω = 1.8 is chaotic. Along the same trajectory (identical steps: the error
/// norm sees only the state in both) the tangent-system estimate and the two-trajectory
/// estimate (d0 = 1e-7) agree to 2 % over 600 forcing periods; what is left is the
/// linearisation error O(d0) and the companion's integration error.
#[test]
fn chaotic_lle_tangent_and_two_trajectory_agree() {
    let (model, _, x0, _) = setup("[dynamics]\nf_m = 0.1\n");
    let omega = 1.8;
    let sys = model.at(omega);
    let tol = Tolerances {
        rtol: 1e-11,
        atol: 1e-12,
        h_max: 1.0,
        ..Tolerances::default()
    };
    let t = TAU / omega;
    let mut z = [0.0; 20];
    z[..10].copy_from_slice(&x0);
    for v in &mut z[10..] {
        *v = 1.0 / 10f64.sqrt();
    }
    let schedule = LleSchedule {
        transient: 300.0 * t,
        interval: t,
        intervals: 600,
        blocks: 6,
    };
    let tan = tangent_lle(&sys, &z, 10, tol, &schedule).unwrap();
    let ben = benettin_two_trajectory::<_, 10, 20>(&sys, &x0, 1e-7, tol, &schedule).unwrap();
    assert!(tan.per_time > 0.005, "{tan:?}");
    assert!(
        (tan.per_time - ben.per_time).abs() < 0.02 * tan.per_time,
        "tangent {tan:?} vs two-trajectory {ben:?}"
    );
}

/// The chaotic Ω through `run_orbit`: class chaotic, LLE above the threshold, the whole
/// transient used (no repetition), no Floquet multipliers.
#[test]
fn chaotic_orbit_is_labelled_chaotic() {
    let (model, s, x0, _) = setup("[dynamics]\nf_m = 0.1\n");
    let o = run_orbit(&model, &s, 1.8, &x0);
    assert_eq!(
        o.class,
        OrbitClass::Chaotic,
        "{} {}",
        o.class_label(),
        o.lle_per_tau
    );
    assert!(o.lle_per_tau > s.record.chaos_lle);
    assert_eq!(o.transient_periods, s.record.transient_max_periods as u64);
    assert!(o.floquet.is_empty() && o.floquet_max_abs.is_nan());
    assert!(o.contact_loss_fraction > 0.0 && o.contact_loss_fraction < 1.0);
}

/// Failures are a status, never a panic: a step budget of 1000 steps, h_min above every
/// usable step, and a non-finite start.
#[test]
fn failures_are_values() {
    let (model, mut s, x0, _) = setup("");
    s.tol.max_steps = 1000;
    let o = run_orbit(&model, &s, 1.2, &x0);
    assert_eq!(o.class, OrbitClass::Failed);
    assert_eq!(o.status, OrbitStatus::StepBudget { steps: 1000 });
    assert_eq!(o.status.code(), 3);
    let (model, mut s, x0, _) = setup("");
    s.tol.h_min = 0.9;
    s.tol.h_max = 1.0;
    let o = run_orbit(&model, &s, 1.2, &x0);
    assert!(
        matches!(o.status, OrbitStatus::StepSizeUnderflow { .. }),
        "{:?}",
        o.status
    );
    let mut bad = x0;
    bad[3] = f64::NAN;
    let o = run_orbit(
        &model,
        &OrbitSettings::from_config(&Default::default()),
        1.2,
        &bad,
    );
    assert_eq!(o.status.code(), 2);
    assert_eq!(o.class.code(), 5);
}

/// The adaptive transient at work (issue 3, fact b): with f_m = 0.1 at Ω = 1.875 the motion
/// is chaotic for about 1264 periods and then settles on P-3. A fixed 1000-period transient
/// labels it chaotic; the default (up to 3000, ended by the repetition test) finds P-3 with
/// the stable orbit's exponent −c̄/2. (How long a chaotic transient lasts depends on the
/// exact step sequence: when the integrator's kink look-ahead changed it, Ω = 1.85 — chaotic
/// for 2688 periods before — stayed chaotic past 3000, so the test moved to 1.865; when the
/// forcing became a table (issue 24: the same k̄, ḡ to round-off) the transient at 1.865
/// fell from 1744 to 832 periods, so it moved to 1.845: 1728; with DOP853 the default and
/// every stage on its step's piece 1.845 settles after 1312 periods but a fixed 1000 calls it
/// unsettled, not chaotic, so it moved to 1.88: 1760; with the fused multiply-adds and one
/// argument reduction per step (issue 37, third round: round-off only) 1.88 settles after
/// 304 periods, so it moved to 1.875: 1264, and a fixed 1000 calls it chaotic.)
#[test]
fn adaptive_transient_outlasts_transient_chaos() {
    let (model, mut s, x0, _) = setup("[dynamics]\nf_m = 0.1\n");
    let o = run_orbit(&model, &s, 1.875, &x0);
    assert_eq!(
        (o.class, o.period),
        (OrbitClass::Periodic, 3),
        "{}",
        o.class_label()
    );
    assert!(
        o.transient_periods > 1000 && o.transient_periods < s.record.transient_max_periods as u64
    );
    assert!((o.lle_per_tau + 0.005).abs() < 0.001, "{}", o.lle_per_tau);
    assert!(o.floquet_max_abs < 1.0);
    s.record.transient_max_periods = 1000;
    let fixed = run_orbit(&model, &s, 1.875, &x0);
    assert_eq!(fixed.class, OrbitClass::Chaotic, "{}", fixed.class_label());
}

/// Across contact loss (f_m = 0.1, Ω = 0.70: a P-2 orbit whose teeth separate twice a
/// period), both integrators follow their tolerance: at rtol 1e-10 the Poincaré points of the
/// first 20 periods lie within 3e-9 of the other method's rtol-1e-13 run (DOP853 1.1e-9, DP5
/// 4.7e-10 measured; the error of one point is rtol times the ~10 steps' growth along the
/// orbit), and the two rtol-1e-13 runs agree to 5e-12 (6e-13 measured). Before the stages of
/// a step were evaluated on the piece of its start, DOP853's stages saw the far side of the
/// kink its step ends on: 2.9e-8 and 1.3e-11, the test's failure.
#[test]
fn both_integrators_follow_rtol_across_contact_loss() {
    use gearsweep::dynamics::harness::{poincare_error, run_periods};
    use gearsweep::dynamics::integrator::Method;
    let (model, s, x0, _) = setup("[dynamics]\nf_m = 0.1");
    let (omega, periods) = (0.70, 20);
    let sys = model.at(omega);
    let tol = |rtol: f64, atol: f64| Tolerances {
        rtol,
        atol,
        ..s.tol
    };
    let run = |m: Method, t: Tolerances| run_periods(&sys, m, t, &x0, periods, true).unwrap();
    let fine = [Method::Dp5, Method::Dop853].map(|m| run(m, tol(1e-13, 1e-15)).sections);
    let agree = poincare_error(&model, omega, &fine[0], &fine[1]);
    assert!(agree < 5e-12, "the two references differ by {agree:e}");
    for (m, other) in [(Method::Dp5, &fine[1]), (Method::Dop853, &fine[0])] {
        let loose = run(m, tol(1e-10, 1e-11)).sections;
        let err = poincare_error(&model, omega, &loose, other);
        assert!(err < 3e-9, "{}: error {err:e} at rtol 1e-10", m.name());
    }
}

/// The independent sampling of the orbit of `x0` at Ω: the other integrator, state only (no
/// tangent vector, nothing renormalised), at rtol 1e-12, its dense output read at each `tau`
/// (increasing): (p̄, p̄′, F̄) there.
fn sampled_independently(
    model: &Model,
    s: &OrbitSettings,
    omega: f64,
    x0: &[f64; 10],
    tau: &[f64],
) -> Vec<[f64; 3]> {
    use gearsweep::dynamics::integrator::{Integrator, Method};
    let other = match s.method {
        Method::Dop853 => Method::Dp5,
        Method::Dp5 => Method::Dop853,
    };
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-13,
        ..s.tol
    };
    let sys = model.at(omega);
    let mut dp = Integrator::new(other, &sys, 0.0, x0, tol, 10);
    dp.set_events(s.events);
    dp.set_norm_count(model.active().len());
    let mut out = *x0;
    tau.iter()
        .map(|&t| {
            dp.advance_to(&sys, t, &mut out, 10).unwrap();
            let m = model.mesh(omega, t, &out);
            [m.p, m.dp, m.force]
        })
        .collect()
}

/// The figures of `orbit --plot` are drawn from the orbit: at f_m = 0.1, Ω = 1.5 (a P-1 in
/// contact loss 47 % of the time, issue 39) every sample of the recorded trace — 256 a period
/// over the 256 recorded periods — is the state at its τ, held to the other integrator's
/// rtol-1e-12 state-only integration from the same start at the same τ within 1e-7 in p̄ and
/// p̄′ (measured 2.9e-9 with DOP853, 1.5e-9 with DP5: the orbit is stable, so the record's
/// error, rtol 1e-9 times the growth over a period, does not accumulate). The record's mesh
/// statistics, read from every fourth of those samples, are the independent samples' RMS and
/// peak of F̄ to 1e-8 relative (measured 2.5e-10) and their contact-loss fraction exactly.
/// Before the renormalisation of the tangent vector was put off until the next step, DOP853's
/// samples in the step that crossed each section repeated that step's end state (DOP853 has
/// no dense output after a rescaling): the trace was off by 0.063, and the RMS, which read
/// one such sample a period, by 3.0e-4 relative.
#[test]
fn the_recorded_trace_is_the_orbit() {
    use gearsweep::dynamics::integrator::Method;
    use gearsweep::dynamics::orbit::TRACE_SAMPLES;
    use gearsweep::dynamics::{run_orbit_traced, Trace};
    for method in [Method::Dop853, Method::Dp5] {
        let (model, mut s, x0, _) = setup("[dynamics]\nf_m = 0.1");
        s.method = method;
        s.record.sensitivity = false;
        let omega = 1.5;
        let mut tr = Trace::default();
        let o = run_orbit_traced(&model, &s, omega, &x0, Some(&mut tr));
        assert_eq!((o.class, o.period), (OrbitClass::Periodic, 1), "{method:?}");
        assert!(o.contact_loss_fraction > 0.4, "{}", o.contact_loss_fraction);
        let per = TRACE_SAMPLES.div_ceil(s.record.samples_per_period) * s.record.samples_per_period;
        assert_eq!(tr.tau.len(), (per as u64 * o.recorded_periods) as usize);
        let want = sampled_independently(&model, &s, omega, &x0, &tr.tau);
        let mut worst = (0.0f64, 0.0);
        for (i, w) in want.iter().enumerate() {
            let e = (tr.p[i] - w[0]).abs().max((tr.dp[i] - w[1]).abs());
            if e > worst.0 {
                worst = (e, tr.tau[i]);
            }
        }
        assert!(
            worst.0 < 1e-7,
            "{method:?}: trace off by {:e} at tau {}",
            worst.0,
            worst.1
        );
        let fine = (per / s.record.samples_per_period) as usize;
        let stats: Vec<&[f64; 3]> = want.iter().step_by(fine).collect();
        let n = stats.len() as f64;
        let rms = (stats.iter().map(|w| w[2] * w[2]).sum::<f64>() / n).sqrt();
        let peak = stats.iter().map(|w| w[2].abs()).fold(0.0, f64::max);
        let loss = stats.iter().filter(|w| w[0].abs() <= 1.0).count() as f64 / n;
        assert!(
            (o.f_mesh_rms / rms - 1.0).abs() < 1e-8,
            "{method:?}: RMS {} vs {rms}",
            o.f_mesh_rms
        );
        assert!(
            (o.f_mesh_peak / peak - 1.0).abs() < 1e-8,
            "{method:?}: peak {} vs {peak}",
            o.f_mesh_peak
        );
        assert_eq!(o.contact_loss_fraction, loss, "{method:?}");
    }
}
