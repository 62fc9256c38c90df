//! The dynamics machinery held to textbook answers (`gearsweep::dynamics::reference`):
//! Lorenz and Ueda–Duffing Lyapunov exponents (tangent system, and the two-trajectory
//! Benettin estimate as a cross-check), Floquet multipliers of a damped oscillator against
//! the closed form, and the Mathieu stability chart.

use gearsweep::dynamics::floquet::eigenvalues;
use gearsweep::dynamics::lyapunov::{benettin_two_trajectory, tangent_lle, LleSchedule};
use gearsweep::dynamics::reference::{
    damped_oscillator, lorenz, mathieu_characteristic_q1, mathieu_points, monodromy2, ueda_duffing,
    Mathieu, MATHIEU_PERIOD,
};
use gearsweep::dynamics::Tolerances;

#[test]
fn lorenz_lle_within_one_percent() {
    let r = lorenz();
    let x0: [f64; 6] = r.x0;
    let e = tangent_lle(&r.system, &x0, r.n, r.tol, &r.schedule).unwrap();
    let rel = (e.per_time - r.expected).abs() / r.expected;
    assert!(
        rel < r.rel_tol,
        "Lorenz LLE {} (expected {}), {e:?}",
        e.per_time,
        r.expected
    );
}

/// The two-trajectory estimate agrees with the tangent one to 1 % over the same 3000 time
/// units (both follow the same reference trajectory step for step, so their difference is
/// not the statistical error of either). d0 = 1e-6 keeps the pair linear over one interval
/// (growth e^0.9 on average, curvature scale O(1)) and far above the integration error
/// (rtol 1e-12 on |x| ≈ 20: about 1e-11), which at d0 = 1e-8 and rtol 1e-9 dominated the
/// separation and biased the estimate by +12 %.
#[test]
fn lorenz_tangent_and_two_trajectory_agree() {
    let r = lorenz();
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-12,
        ..Tolerances::default()
    };
    let t = tangent_lle(
        &r.system,
        &r.x0,
        r.n,
        tol,
        &LleSchedule {
            intervals: 3000,
            ..r.schedule
        },
    )
    .unwrap();
    let x3 = [r.x0[0], r.x0[1], r.x0[2]];
    let b = benettin_two_trajectory::<_, 3, 6>(
        &r.system,
        &x3,
        1e-6,
        tol,
        &LleSchedule {
            intervals: 3000,
            ..r.schedule
        },
    )
    .unwrap();
    assert!(
        (t.per_time - b.per_time).abs() < 0.01 * t.per_time,
        "tangent {t:?} vs two-trajectory {b:?}"
    );
}

#[test]
fn ueda_duffing_lle_within_five_percent() {
    let r = ueda_duffing();
    let x0: [f64; 4] = [r.x0[0], r.x0[1], r.x0[2], r.x0[3]];
    let e = tangent_lle(&r.system, &x0, r.n, r.tol, &r.schedule).unwrap();
    let rel = (e.per_time - r.expected).abs() / r.expected;
    assert!(
        rel < r.rel_tol,
        "Ueda LLE {} (expected {}), {e:?}",
        e.per_time,
        r.expected
    );
}

#[test]
fn damped_oscillator_floquet_multipliers_closed_form() {
    let r = damped_oscillator();
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-12,
        ..Tolerances::default()
    };
    let m = monodromy2(r.system, r.period, tol).unwrap();
    let mut ev = eigenvalues(2, &m).unwrap();
    ev.sort_by(|a, b| b[1].total_cmp(&a[1]));
    let mut want = r.expected;
    want.sort_by(|a, b| b[1].total_cmp(&a[1]));
    for (g, w) in ev.iter().zip(&want) {
        assert!(
            (g[0] - w[0]).abs() < r.tol && (g[1] - w[1]).abs() < r.tol,
            "{ev:?} vs {:?}",
            r.expected
        );
    }
}

fn mathieu_monodromy(a: f64, q: f64) -> [f64; 4] {
    let tol = Tolerances {
        rtol: 1e-12,
        atol: 1e-12,
        ..Tolerances::default()
    };
    monodromy2(Mathieu { a, q }, MATHIEU_PERIOD, tol).unwrap()
}

/// Stable points have both multipliers on the unit circle (det = 1, |λ| = 1 to 1e-7),
/// unstable ones one multiplier outside by more than 1e-3.
#[test]
fn mathieu_stability_chart_points() {
    for p in mathieu_points() {
        let m = mathieu_monodromy(p.a, p.q);
        let ev = eigenvalues(2, &m).unwrap();
        let max = ev.iter().map(|e| e[0].hypot(e[1])).fold(0.0, f64::max);
        if p.stable {
            assert!((max - 1.0).abs() < 1e-7, "{p:?}: |λ|max = {max}");
        } else {
            assert!(max > 1.0 + 1e-3, "{p:?}: |λ|max = {max}");
        }
    }
}

/// The stability boundaries at q = 1 found by bisection on tr M = ±2 match the tabulated
/// characteristic values to 1e-6.
#[test]
fn mathieu_characteristic_values_at_q1() {
    for (name, a_ref, sign) in mathieu_characteristic_q1() {
        let g = |a: f64| {
            let m = mathieu_monodromy(a, 1.0);
            (m[0] + m[3]) - 2.0 * sign
        };
        let (mut lo, mut hi) = (a_ref - 0.02, a_ref + 0.02);
        let glo = g(lo);
        assert!(glo * g(hi) < 0.0, "{name}: no sign change around {a_ref}");
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if g(mid) * glo > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let a = 0.5 * (lo + hi);
        assert!((a - a_ref).abs() < 1e-6, "{name}: {a} vs {a_ref}");
    }
}

/// Counts right-hand-side evaluations.
struct Counted<S>(S, std::cell::Cell<u64>);

impl<const N: usize, S: gearsweep::dynamics::System<N>> gearsweep::dynamics::System<N>
    for Counted<S>
{
    fn rhs(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.1.set(self.1.get() + 1);
        self.0.rhs(t, y, dy);
    }
}

/// What Hairer's drivers (`dr_dopri5.f`, `dr_dop853.f`) print: steps attempted, accepted,
/// rejected (those before the first accepted step not counted, as his codes count them),
/// right-hand-side evaluations, and the end state.
fn hairer_drive<const N: usize, S: gearsweep::dynamics::System<N>>(
    method: gearsweep::dynamics::Method,
    system: S,
    y0: &[f64; N],
    rtol: f64,
    t_end: f64,
    max_steps: u64,
) -> ((u64, u64, u64, u64), f64, [f64; N]) {
    let sys = Counted(system, std::cell::Cell::new(0));
    let tol = Tolerances {
        rtol,
        atol: rtol,
        h_min: 1e-14,
        h_max: t_end,
        max_steps,
    };
    // the automatic starting step, the last step shortened to land on t_end
    let mut dp = gearsweep::dynamics::Integrator::new(method, &sys, 0.0, y0, tol, N);
    let mut rejected_before_first = None;
    while dp.t() < t_end {
        if dp.t() + 1.01 * dp.next_step() > t_end {
            dp.set_step(t_end - dp.t());
        }
        dp.step(&sys).unwrap();
        rejected_before_first.get_or_insert(dp.rejected());
    }
    let c = dp.counts();
    let early = rejected_before_first.unwrap();
    (
        (c.total(), c.accepted, c.rejected - early, sys.1.get()),
        dp.t(),
        *dp.x(),
    )
}

/// The integrator is Hairer's DOPRI5 step for step: on the Arenstorf orbit at
/// rtol = atol = 1e-7, driven as `dr_dopri5.f` drives `dopri5.f` (automatic starting step,
/// the last step shortened to land on t_end, h_max = t_end), the attempted, accepted and
/// rejected steps and the right-hand-side evaluations are those `dopri5.f` prints, and the
/// end point agrees with its printed 10 digits.
#[test]
fn dp5_reproduces_hairer_dopri5_counts_on_arenstorf() {
    use gearsweep::dynamics::reference::arenstorf;
    use gearsweep::dynamics::Method;
    let r = arenstorf();
    let (counts, t, x) = hairer_drive(Method::Dp5, r.system, &r.y0, r.tol, r.t_end, 100_000);
    assert_eq!(
        counts,
        (r.steps, r.accepted, r.rejected, r.evaluations),
        "(steps, accepted, rejected, evaluations)"
    );
    assert_eq!(t, r.t_end);
    for (got, want) in x[..2].iter().zip(r.y_end) {
        assert!(
            (got - want).abs() < 1e-9,
            "y(t_end) {:?} vs {:?}",
            x,
            r.y_end
        );
    }
}

/// Hairer's published counts on Van der Pol (ε = 1e-3, rtol = atol = 1e-9, driven as
/// `dr_dop853.f` drives `dop853.f`): attempted, accepted and rejected steps and the
/// evaluations, exactly; the end point to the driver's printed digits.
#[test]
fn dop853_reproduces_hairer_dop853_counts_on_van_der_pol() {
    use gearsweep::dynamics::reference::vdpol;
    use gearsweep::dynamics::Method;
    let r = vdpol();
    let (counts, t, x) = hairer_drive(Method::Dop853, r.system, &r.y0, r.tol, r.t_end, 1_000_000);
    assert_eq!(
        counts,
        (r.steps, r.accepted, r.rejected, r.evaluations),
        "(steps, accepted, rejected, evaluations)"
    );
    assert_eq!(t, r.t_end);
    for (got, want) in x.iter().zip(r.y_end) {
        assert!(
            (got - want).abs() < 2e-9 * want.abs(),
            "y(t_end) {:?} vs {:?}",
            x,
            r.y_end
        );
    }
}
