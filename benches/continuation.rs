//! Criterion benchmarks of continuation (model §11): one Newton–shooting solve of the
//! seed's P-1 orbit at Ω = 1.2 from the orbit at Ω = 1.19, and one pseudo-arclength step of
//! that branch. `gearsweep bench --section continuation` prints the cost per branch point in
//! forcing-period equivalents. Run with `cargo bench --bench continuation`.

use criterion::{criterion_group, criterion_main, Criterion};
use gearsweep::continuation::newton::{shoot, NewtonSettings};
use gearsweep::continuation::{follow, start, Family, GearFamily, Settings};
use gearsweep::dynamics::modes::to_coupled;
use gearsweep::dynamics::reference::{gear_seed, GEAR_P1_OMEGA};
use gearsweep::dynamics::{run_orbit, OrbitSettings};
use std::hint::black_box;

fn shooting(c: &mut Criterion) {
    let (model, cfg, x0) = gear_seed("").expect("seed model");
    let settings = OrbitSettings::from_config(&cfg);
    let before = run_orbit(&model, &settings, GEAR_P1_OMEGA - 0.01, &x0);
    let family = GearFamily::in_omega(&model, &settings);
    let x = to_coupled(&model, &before.final_state)[..family.dim()].to_vec();
    let newton = NewtonSettings::default();
    let s = Settings {
        max_points: 2,
        ..Settings::default()
    };
    let first = start(&family, GEAR_P1_OMEGA, &x, 1, 1.0, &s).expect("converges");
    let mut group = c.benchmark_group("continuation");
    group.sample_size(10);
    group.bench_function("newton_shooting_p1_omega_1.2", |b| {
        b.iter(|| black_box(shoot(&family, GEAR_P1_OMEGA, &x, 1, &newton).map(|c| c.x[0])))
    });
    group.bench_function("arclength_step_p1_omega_1.2", |b| {
        b.iter(|| black_box(follow(&family, first.clone(), &s, false).points.len()))
    });
    group.finish();
}

criterion_group!(benches, shooting);
criterion_main!(benches);
