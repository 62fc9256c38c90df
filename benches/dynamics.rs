//! Criterion benchmarks of the dynamics core (model §9–10): one forcing period of the
//! 10-state gear model with its tangent vector under DP5 (throughput in accepted steps),
//! one Ω at the default settings, and a short Lorenz exponent. Run with
//! `cargo bench --bench dynamics`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gearsweep::dynamics::harness::run_periods;
use gearsweep::dynamics::lyapunov::{tangent_lle, LleSchedule};
use gearsweep::dynamics::reference::{gear_seed, lorenz, GEAR_P1_OMEGA};
use gearsweep::dynamics::{run_orbit, OrbitSettings};
use std::hint::black_box;

fn gear_period(c: &mut Criterion) {
    let (model, cfg, x0) = gear_seed("").expect("seed model");
    let settings = OrbitSettings::from_config(&cfg);
    let omega = GEAR_P1_OMEGA;
    let sys = model.at(omega);
    // Start on the settled P-1 orbit.
    let settled = run_orbit(&model, &settings, omega, &x0).final_state;
    let periods = 20u64;
    let run = |x: &[f64; 10]| {
        run_periods(
            &sys,
            settings.method,
            settings.tol,
            x,
            periods,
            settings.events,
        )
    };
    let probe = run(&settled).expect("settled orbit integrates");
    let mut group = c.benchmark_group("gear_10_state_tangent");
    group.throughput(Throughput::Elements(probe.steps.accepted));
    group.bench_function("dp5_20_periods_omega_1.2", |b| {
        b.iter(|| black_box(run(black_box(&settled)).map(|r| r.sections[0][0])))
    });
    group.finish();
}

fn one_omega(c: &mut Criterion) {
    let (model, cfg, x0) = gear_seed("").expect("seed model");
    let settings = OrbitSettings::from_config(&cfg);
    let mut group = c.benchmark_group("orbit");
    group.sample_size(10);
    group.bench_function("run_orbit_seed_omega_1.2", |b| {
        b.iter(|| black_box(run_orbit(&model, &settings, GEAR_P1_OMEGA, &x0).lle_per_tau))
    });
    group.finish();
}

fn lorenz_short(c: &mut Criterion) {
    let r = lorenz();
    let mut group = c.benchmark_group("reference");
    group.sample_size(10);
    group.bench_function("lorenz_lle_1000_time_units", |b| {
        b.iter(|| {
            let schedule = LleSchedule {
                transient: 10.0,
                intervals: 1000,
                ..r.schedule
            };
            tangent_lle(&r.system, &r.x0, r.n, r.tol, &schedule)
                .unwrap()
                .per_time
        })
    });
    group.finish();
}

criterion_group!(benches, gear_period, one_omega, lorenz_short);
criterion_main!(benches);
