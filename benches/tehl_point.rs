//! Point-contact TEHL solve times (model §6): the example contact (F = 1500 N,
//! R_x = 27.9 mm, R_y = 279 mm, u_e = 2.6502 m/s, u_s = 1.1992 m/s) from a Hertzian start —
//! isothermal Newtonian on 257 × 257 nodes and thermal Ree–Eyring on the default
//! 129 × 129 × 11.
//!
//! `cargo bench --bench tehl_point`; targets on one core: isothermal 257 × 257 < 3 s,
//! thermal 129 × 129 < 20 s.

use criterion::{criterion_group, criterion_main, Criterion};
use gearsweep::config::{LubricantConfig, Rheology, SolidsConfig, TehlConfig};
use gearsweep::tehl::{Lubricant, PointContact, PointSolver};
use std::hint::black_box;

const CONTACT: PointContact = PointContact {
    load_n: 1500.0,
    rx_m: 0.0279,
    ry_m: 0.279,
    u_e: 2.6502,
    u_s: 1.1992,
};

fn point_solve(cr: &mut Criterion) {
    let newtonian = LubricantConfig {
        rheology: Rheology::Newtonian,
        ..LubricantConfig::default()
    };
    let iso = Lubricant::new(&newtonian, &SolidsConfig::default());
    let eyring = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut fine = TehlConfig::default();
    fine.point.nodes = 257;
    let mut s257 = PointSolver::new(&fine);
    let mut s129 = PointSolver::new(&TehlConfig::default());
    let mut group = cr.benchmark_group("tehl_point");
    group.sample_size(10);
    group.bench_function("isothermal_newtonian_257x257", |b| {
        b.iter(|| black_box(s257.solve(black_box(&CONTACT), &iso, false).unwrap()))
    });
    group.bench_function("thermal_eyring_129x129x11", |b| {
        b.iter(|| black_box(s129.solve(black_box(&CONTACT), &eyring, true).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, point_solve);
criterion_main!(benches);
