//! `gearsweep bench --section boundaries` (model §14): what the operating map's curves cost
//! against the brute-force grid that would locate the same boundaries to 1e-3 in Ω and 0.005
//! in the key, in integrator steps (deterministic; a step of the map's shooting carries the
//! monodromy's tangent vectors too, so the ratio of wall times, from the same run, is printed
//! beside it).
//!
//! The map is the low-Ω part of the docs' figure: `sweeps/boundaries-seed.toml` in (Ω, f_m)
//! over Ω 0.5–0.8 and f_m 0.01–0.12 from f_m 0.05. The grid is counted, not run whole: one of its lines (f_m
//! 0.05, Ω at steps of 1e-3 up and down across the window, each Ω from the previous one's
//! state, as a continuation sweep runs) is integrated, and its steps times the number of
//! lines, 0.11/0.005 + 1 = 23, is the grid's cost (the lines differ in cost only by their
//! transients).

use crate::continuation::boundaries::{map, CurveSettings, Request, Window};
use crate::dynamics::{initial_state, run_orbit, Model, OrbitSettings};
use std::time::Instant;

/// The window (the figure's low-Ω part): Ω, f_m.
const OMEGA: (f64, f64) = (0.5, 0.8);
/// The key range.
const VALUE: (f64, f64) = (0.01, 0.12);
/// The grid's resolution: Ω, key.
const GRID: (f64, f64) = (1e-3, 0.005);

/// Integrator steps of one brute-force line at `f_m`: up then down in Ω at [`GRID`]'s step.
fn line_steps(file: &crate::config::SweepFile, coeffs: &crate::mesh::Coefficients) -> u64 {
    let model = Model::new(coeffs, &file.dynamics);
    let settings = OrbitSettings::from_config(&file.dynamics);
    let n = ((OMEGA.1 - OMEGA.0) / GRID.0).round() as usize;
    let mut steps = 0;
    for up in [true, false] {
        let mut x = initial_state(&file.dynamics);
        for i in 0..=n {
            let k = if up { i } else { n - i };
            let o = run_orbit(&model, &settings, OMEGA.0 + k as f64 * GRID.0, &x);
            steps += o.steps_accepted + o.steps_rejected;
            x = o.final_state;
        }
    }
    steps
}

/// Run the section.
pub fn run() -> anyhow::Result<()> {
    let loaded = crate::config::load(std::path::Path::new("sweeps/boundaries-seed.toml"), &[])?;
    let mut file = loaded.file;
    file.grid.clear();
    file.dynamics.f_m = 0.05;
    let coeffs = crate::mesh::Coefficients::from_sweep(&file)?;
    let req = Request {
        key: "dynamics.f_m".into(),
        from_value: 0.05,
        window: Window {
            omega: OMEGA,
            value: VALUE,
        },
        slices: Vec::new(),
        max_period: 2,
        settings: CurveSettings::default(),
    };
    let t = Instant::now();
    let m = map(&coeffs, &file.dynamics, &req)?;
    let map_secs = t.elapsed().as_secs_f64();
    let map_steps = m.seed_steps() + m.curve_steps();
    let t = Instant::now();
    let line = line_steps(&file, &coeffs);
    let line_secs = t.elapsed().as_secs_f64();
    let lines = ((VALUE.1 - VALUE.0) / GRID.1).round() as u64 + 1;
    let grid = line * lines;
    println!(
        "operating map (Omega {}-{}, f_m {}-{}): {} curves, {} codim-2 points, {} seed + {} curve = {map_steps} integrator steps, {map_secs:.1} s",
        OMEGA.0, OMEGA.1, VALUE.0, VALUE.1,
        m.curves.len(),
        m.codim2.len(),
        m.seed_steps(),
        m.curve_steps()
    );
    println!(
        "brute-force grid at dOmega {} x df_m {}: one line (f_m 0.05, up and down) {line} steps, {line_secs:.1} s; x {lines} lines = {grid} steps",
        GRID.0, GRID.1
    );
    println!(
        "curves / grid = 1/{:.1} in integrator steps, 1/{:.1} in wall time (this run)",
        grid as f64 / map_steps.max(1) as f64,
        line_secs * lines as f64 / map_secs
    );
    Ok(())
}
