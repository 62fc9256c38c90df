//! Line-contact TEHL solve times (the chain calls the solver thousands of times per
//! operating point): the study's 3-2 point on the default grid, cold (Hertzian start) and
//! warm (`_warm_pair`: two solves per iteration, each started from the other of two
//! neighbouring contacts, 2 % apart in load and radius), isothermal and thermal.
//!
//! `cargo bench --bench tehl`; targets: isothermal < 20 ms, thermal < 200 ms on one core. The
//! `tehl_line_high_speed` group: thermal solves of the same contact at SR 0.5 and u_e = 10,
//! 30 and 50 m/s from a Hertzian start (the cost the chain pays at the top of a follow-omega
//! sweep; `gearsweep bench --section tehl` prints iterations and fallbacks beside the times).

use criterion::{criterion_group, criterion_main, Criterion};
use gearsweep::config::{LubricantConfig, SolidsConfig, TehlConfig};
use gearsweep::tehl::reference::study_cases;
use gearsweep::tehl::{LineContact, LineSolver, Lubricant, Temperature};
use std::hint::black_box;

fn neighbour(c: &LineContact) -> LineContact {
    LineContact {
        load_n_per_m: c.load_n_per_m * 0.98,
        radius_m: c.radius_m * 1.02,
        u_e: c.u_e * 1.01,
        u_s: c.u_s * 0.97,
    }
}

fn line_solve(cr: &mut Criterion) {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let c = study_cases()[0].contact;
    let d = neighbour(&c);
    let mut s = LineSolver::new(&TehlConfig::default());
    let mut group = cr.benchmark_group("tehl_line_193x11");
    group.sample_size(20);
    for temperature in [Temperature::Isothermal, Temperature::Thermal] {
        let tag = temperature.name();
        group.bench_function(format!("{tag}_cold"), |b| {
            b.iter(|| black_box(s.solve(black_box(&c), &lub, temperature).unwrap()))
        });
        // two warm solves per iteration, each started from the other neighbour's solution
        s.solve(&c, &lub, temperature).unwrap();
        group.bench_function(format!("{tag}_warm_pair"), |b| {
            b.iter(|| {
                black_box(s.solve_warm(black_box(&d), &lub, temperature).unwrap());
                black_box(s.solve_warm(black_box(&c), &lub, temperature).unwrap())
            })
        });
    }
    group.finish();
}

fn high_speed(cr: &mut Criterion) {
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let base = study_cases()[0].contact;
    let mut s = LineSolver::new(&TehlConfig::default());
    let mut group = cr.benchmark_group("tehl_line_high_speed");
    group.sample_size(10);
    for u_e in [10.0, 30.0, 50.0] {
        let c = LineContact {
            u_e,
            u_s: 0.5 * u_e,
            ..base
        };
        group.bench_function(format!("thermal_cold_{u_e}_m_per_s"), |b| {
            b.iter(|| black_box(s.solve(black_box(&c), &lub, Temperature::Thermal).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, line_solve, high_speed);
criterion_main!(benches);
