//! The measurement harness behind `gearsweep bench [--section NAME]…`: measure the engine on
//! this machine, one core. The numerics are the library's (`dynamics::harness`,
//! `dynamics::reference`, the chain); this module only times them and prints. It sits above
//! every layer it measures and below `cli`, which only parses the section names and calls
//! [`run`].
//!
//! Sections are entries of [`SECTIONS`] (name, what it measures, function); a new section is
//! one more entry. Sections:
//! - `dynamics`: the 10-state gear model with its tangent vector under DP5 and DOP853 — steps
//!   per second, and the cost per forcing period at Poincaré-point accuracy 1e-8 and 1e-10
//!   (the loosest tolerance of a ladder whose Poincaré points over 50 periods stay within it
//!   of a 1e-13 reference), beside a lean fixed-step RK4 loop with tabulated forcing held to
//!   the same accuracy (its own step count), all in one run; and where a step's ns go: each
//!   part of a trial (forcing, right-hand sides, stage sums, error norm) timed on its own, the
//!   rest of the step what they leave.
//! - `orbit`: the cost of one Ω at the default settings, for a few Ω.
//! - `tehl`: one thermal line-contact solve at the study's 3-2 point load and radius, SR 0.5,
//!   from 2.65 to 50 m/s, cold (Hertzian start) and warm (from the solve at the next lower
//!   speed): wall time, Newton iterations, temperature updates, film layers, continuation.
//! - `basins`: one Ω's basins of 41 × 41 initial conditions with early stopping against the
//!   same starts each run to its end, one core: time, forcing periods per start, fractions.
//! - `chain`: one TEHL chain (isothermal and thermal) of the seed operating point.
//! - `point`: the example point contact, isothermal on 257 × 257 and thermal on
//!   129 × 129 × 11.
//! - `point-grids`: the point-contact validation's circle and ellipse (k1.0-M100-L10,
//!   k4.5-M100-L10, isothermal) on 129, 257 and 513 nodes, every other key at its default,
//!   with the load step and without (`tehl.point.load_step`): cycles, work units, the best
//!   of three wall times and its ratio to 129 nodes, h_c and h_min.
//! - `point-envelope`: the point-contact solver over a Moes chart of (M, L) against
//!   Hamrock–Dowson and Nijenbanning, and its figure (`point_envelope`; no wall times, so its
//!   output is a CI block of docs/tehl-point.md).
//! - `point-draws`: the point-contact solver on seeded random contacts of issue 34's range,
//!   each on a list of grids (`point_draws`): outcomes, cycles, the wall-time ratio of
//!   successive grids under the same load.
//! - `plot`: drawing a bifurcation figure of 10⁶ Poincaré points (4000 Ω × 250 points).
//! - `boundaries`: the operating map's curves against the brute-force grid that would locate
//!   the same boundaries (steps of 1e-3 in Ω, 0.005 in f_m), in integrator steps.
//! - `reference`: the reference problems' results (Lorenz, Ueda–Duffing, Floquet, Mathieu).

use crate::dynamics::floquet::eigenvalues;
use crate::dynamics::harness::{
    mathieu_boundary, multiplier_error, poincare_error, rk4_periods, run_periods, with_tangent,
    Part, TrialParts,
};
use crate::dynamics::lyapunov::{benettin_two_trajectory, tangent_lle, LleSchedule};
use crate::dynamics::reference::{self, gear_seed, GEAR_P1_OMEGA};
use crate::dynamics::{run_orbit, Method, Model, OrbitSettings, Tolerances};
use anyhow::{anyhow, bail};
use std::time::Instant;

mod boundaries;
mod env;
mod point_draws;
pub mod point_envelope;
mod point_fmg;
mod point_study;
mod scale;

/// A benchmark section: name, one line on what it measures, and the function.
pub struct Section {
    /// Name given to `--section`.
    pub name: &'static str,
    /// What it measures.
    pub about: &'static str,
    /// Runs it and prints its lines.
    pub run: fn() -> anyhow::Result<()>,
}

/// All sections, in the order they run.
pub const SECTIONS: &[Section] = &[
    Section {
        name: "dynamics",
        about: "10-state gear model + tangent vector under DP5 and DOP853: steps/s, cost per period at equal Poincare accuracy, beside a lean RK4 loop",
        run: dynamics,
    },
    Section {
        name: "events",
        about: "locating the contact kinks p = +-1 as events, on and off",
        run: events,
    },
    Section {
        name: "orbit",
        about: "one Omega at the default settings, with each integrator",
        run: orbit,
    },
    Section {
        name: "tehl",
        about: "one thermal line-contact solve from 2.65 to 50 m/s, cold and warm; the cold ones against 2.65 m/s",
        run: tehl_speeds,
    },
    Section {
        name: "floquet",
        about: "Floquet multipliers of the seed P-1 monodromy: eigenvalues, the coupled split",
        run: floquet,
    },
    Section {
        name: "continuation",
        about:
            "cost per point of a continued P-1 branch; the Duffing folds against harmonic balance",
        run: continuation,
    },
    Section {
        name: "boundaries",
        about: "the operating map's curves (Omega 0.5-0.8 x f_m 0.01-0.12) against the brute-force grid locating them to 1e-3 x 0.005, in integrator steps",
        run: boundaries::run,
    },
    Section {
        name: "shooting",
        about: "the main job's verified shooting sweep against the unverified continuation (the previous default) on seed-quick (one core)",
        run: shooting,
    },
    Section {
        name: "flash",
        about: "the flash temperature under the dynamic load: its film table, and the post-processing per Omega against the orbit itself",
        run: flash,
    },
    Section {
        name: "basins",
        about: "one Omega's basins of 41 x 41 initial conditions with early stopping against every one run to its end (one core)",
        run: basins,
    },
    Section {
        name: "chain",
        about: "the TEHL chain of the seed operating point over one mesh period",
        run: chain,
    },
    Section {
        name: "point",
        about: "point-contact TEHL: isothermal 257 x 257, thermal 129 x 129 x 11",
        run: point,
    },
    Section {
        name: "point-grids",
        about: "point-contact TEHL on 129, 257, 513 nodes at the defaults (the validation's circle and ellipse, isothermal), with and without the load step",
        run: point_grids,
    },
    Section {
        name: "point-fmg",
        about: "point-contact TEHL: the full-multigrid start and each cycle after it on the validation's ellipse k4.5-M100-L10 (129 nodes, isothermal): residual, load defect, h_c/H_ref, work units",
        run: point_fmg::run,
    },
    Section {
        name: "point-study",
        about: "point-contact TEHL at the study's two points (Table 4, the load read as newtons) at R_y = 10 R_x and at the R_y of the study's p_max, thermal and isothermal on 129 nodes, against its Table 5, Hamrock-Dowson and the line solver",
        run: point_study::run,
    },
    Section {
        name: "point-envelope",
        about: "point-contact TEHL over a Moes chart (coarse: M 5-500 x L 2-20, circle, 65 nodes, isothermal; GEARSWEEP_POINT_ENVELOPE=full: M 1-2000 x L 1-25, R_y/R_x 1, 4, 8, 65-513 nodes, isothermal and thermal): converged fraction, h_c and h_min against Hamrock-Dowson and Nijenbanning, the figure",
        run: point_envelope::run,
    },
    Section {
        name: "point-draws",
        about: "point-contact TEHL on random contacts (40 by default) of the issue's range (F 50-3000 N, R_x 5-50 mm, R_y/R_x 1-8, u_e 0.5-20 m/s, SRR 0-1), each on every grid of GEARSWEEP_POINT_DRAWS_NODES (default 129 and 257; also _COUNT, _SEED, _THERMAL): converged fraction, cycles, the wall-time ratio of successive grids",
        run: point_draws::run,
    },
    Section {
        name: "scale",
        about: "plan, run (one thread) and reduce 10^5 cheap Omega points: time, peak memory, bytes, status, reads",
        run: scale::scale,
    },
    Section {
        name: "plot",
        about: "bifurcation figure with 10^6 Poincare points",
        run: plot_million,
    },
    Section {
        name: "reference",
        about: "reference problems: Lorenz, Ueda-Duffing, damped oscillator, Mathieu",
        run: reference_problems,
    },
];

/// Run the sections named in `sections` (every section when it is empty), in the order of
/// [`SECTIONS`]; an unknown name is refused before anything runs.
pub fn run(sections: &[String]) -> anyhow::Result<()> {
    for name in sections {
        if !SECTIONS.iter().any(|s| s.name == name) {
            let names: Vec<&str> = SECTIONS.iter().map(|s| s.name).collect();
            bail!("unknown section {name:?}; sections: {}", names.join(", "));
        }
    }
    for s in SECTIONS {
        if sections.is_empty() || sections.iter().any(|n| n == s.name) {
            println!("== {}: {}", s.name, s.about);
            (s.run)()?;
        }
    }
    Ok(())
}

fn seed(extra: &str) -> anyhow::Result<(Model, crate::config::DynamicsConfig, [f64; 10])> {
    gear_seed(extra).map_err(|e| anyhow!(e))
}

/// Seconds of the fastest call of `f`, repeated until at least `min_s` have passed.
fn time_per_call<F: FnMut()>(min_s: f64, mut f: F) -> f64 {
    // the fastest of the calls made within min_s: another process taking the core slows some
    // calls, never speeds one up, so the minimum is what the code costs on a shared machine
    let start = Instant::now();
    let mut fastest = f64::INFINITY;
    while fastest.is_infinite() || start.elapsed().as_secs_f64() < min_s {
        let t = Instant::now();
        f();
        fastest = fastest.min(t.elapsed().as_secs_f64());
    }
    fastest
}

/// Poincaré-point accuracies at which the cost per period is compared.
const ACCURACIES: [f64; 2] = [1e-8, 1e-10];
const CHECK_PERIODS: u64 = 50;

/// One integrator setting on the accuracy ladder: error, steps per period (accepted, total)
/// and time per period.
struct Rung {
    what: String,
    err: f64,
    accepted: f64,
    total: f64,
    us: f64,
}

impl Rung {
    fn ns_per_step(&self) -> f64 {
        self.us * 1e3 / self.total
    }

    fn line(&self) -> String {
        format!(
            "{}: error {:.2e}, {:.1} steps/period ({:.1} accepted), {:.0} ns/step, {:.1} us/period",
            self.what,
            self.err,
            self.total,
            self.accepted,
            self.ns_per_step(),
            self.us
        )
    }
}

/// Where the ns of a step of `rung` go: each part of a trial timed on its own
/// ([`TrialParts`]), the rest of the step (step control, event checks, copies, dense output)
/// what they leave.
fn step_parts(
    sys: &crate::dynamics::model::Forced,
    method: Method,
    x0: &[f64; 10],
    rung: &Rung,
) -> String {
    const REPS: usize = 1000;
    let h = std::f64::consts::TAU / sys.omega() / rung.total;
    let mut parts = TrialParts::new(sys, method, 0.0, &with_tangent(x0), h);
    let step = rung.ns_per_step();
    let mut line = format!("  {:>6}: a step's {step:.0} ns:", method.name());
    let mut rest = step;
    for part in Part::ALL {
        let ns = time_per_call(0.05, || {
            for _ in 0..REPS {
                std::hint::black_box(parts.run(part));
            }
        }) * 1e9
            / REPS as f64;
        rest -= ns;
        line += &format!(" {} {ns:.0} ({:.0}%),", part.name(), 100.0 * ns / step);
    }
    line += &format!(
        " the rest (step control, events, copies, dense output) {rest:.0} ({:.0}%)",
        100.0 * rest / step
    );
    line
}

fn dynamics() -> anyhow::Result<()> {
    let (model, cfg, x0) = seed("")?;
    let omega = GEAR_P1_OMEGA;
    let sys = model.at(omega);
    let settings = OrbitSettings::from_config(&cfg);
    let (default_tol, events) = (settings.tol, settings.events);
    let methods = [Method::Dp5, Method::Dop853];
    // Steps per second at the default tolerances, 2000 periods from the initial state.
    for method in methods {
        let mut steps = 0;
        let secs = time_per_call(1.0, || {
            steps = run_periods(&sys, method, default_tol, &x0, 2000, events)
                .map(|r| r.steps.total())
                .unwrap_or(0);
        });
        let rate = steps as f64 / secs;
        println!(
            "{}, 10 states + tangent, Omega = {omega}, rtol = {:e}: {:.2} M steps/s ({:.0} ns/step, {:.1} steps/period, {:.1} us/period)",
            method.name(),
            default_tol.rtol,
            rate / 1e6,
            1e9 / rate,
            steps as f64 / 2000.0,
            secs / 2000.0 * 1e6
        );
    }
    println!(
        "forcing: a table of {} pieces over the mesh period (degree {}), no sin_cos per evaluation",
        model.forcing_intervals(),
        crate::dynamics::forcing::DEGREE
    );
    let reference_tol = Tolerances {
        rtol: 1e-13,
        atol: 1e-15,
        ..default_tol
    };
    let reference_pts =
        run_periods(&sys, Method::Dp5, reference_tol, &x0, CHECK_PERIODS, true)?.sections;
    let other = run_periods(
        &sys,
        Method::Dop853,
        reference_tol,
        &x0,
        CHECK_PERIODS,
        true,
    )?;
    println!(
        "Poincare-point error over the first {CHECK_PERIODS} periods from the initial state, vs DP5 at rtol 1e-13 (DOP853 at 1e-13 is within {:.1e} of it):",
        poincare_error(&model, omega, &other.sections, &reference_pts)
    );
    // rtol from 1e-6 to 1e-11 in steps of 10^(1/4).
    let ladder: Vec<f64> = (0..=20)
        .map(|i| 1e-6 * 10f64.powf(-0.25 * i as f64))
        .collect();
    let mut rungs: Vec<(Method, Vec<Rung>)> = Vec::new();
    for method in methods {
        let mut list = Vec::new();
        for &rtol in &ladder {
            let tol = Tolerances {
                rtol,
                atol: rtol * 0.1,
                ..default_tol
            };
            let run = run_periods(&sys, method, tol, &x0, CHECK_PERIODS, events)?;
            let err = poincare_error(&model, omega, &run.sections, &reference_pts);
            let secs = time_per_call(0.2, || {
                let _ = run_periods(&sys, method, tol, &x0, CHECK_PERIODS, events);
            });
            let rung = Rung {
                what: format!("  {:>6} rtol {rtol:.1e}", method.name()),
                err,
                accepted: run.steps.accepted as f64 / CHECK_PERIODS as f64,
                total: run.steps.total() as f64 / CHECK_PERIODS as f64,
                us: secs / CHECK_PERIODS as f64 * 1e6,
            };
            println!("{}", rung.line());
            list.push(rung);
        }
        rungs.push((method, list));
    }
    // The lean RK4 loop: every step count from 96 to 1024 in steps of 16 (errors only), timed
    // at the first to reach each accuracy.
    let mut rk4 = Vec::new();
    for &target in &ACCURACIES {
        for m in (96u32..=1024).step_by(16) {
            let pts = rk4_periods(&sys, &x0, CHECK_PERIODS, m);
            let err = poincare_error(&model, omega, &pts, &reference_pts);
            if err <= target {
                let secs = time_per_call(0.2, || {
                    let _ = rk4_periods(&sys, &x0, CHECK_PERIODS, m);
                });
                let rung = Rung {
                    what: format!("  lean RK4 {m} steps/period"),
                    err,
                    accepted: m as f64,
                    total: m as f64,
                    us: secs / CHECK_PERIODS as f64 * 1e6,
                };
                println!("{}", rung.line());
                rk4.push(Some(rung));
                break;
            }
            if m + 16 > 1024 {
                rk4.push(None);
            }
        }
    }
    for (a, &target) in ACCURACIES.iter().enumerate() {
        println!("cost per forcing period at Poincare accuracy {target:e} (the loosest rtol of the ladder that reaches it):");
        let mut engine = None;
        for (method, list) in &rungs {
            match list.iter().find(|r| r.err <= target) {
                Some(r) => {
                    println!(
                        "  {:>6}: {:.1} us ({}; {:.1} steps/period, {:.0} ns/step)",
                        method.name(),
                        r.us,
                        r.what.trim(),
                        r.total,
                        r.ns_per_step()
                    );
                    if *method == settings.method {
                        engine = Some(r.us);
                    }
                }
                None => println!("  {:>6}: the ladder does not reach it", method.name()),
            }
        }
        for (method, list) in &rungs {
            if let Some(r) = list.iter().find(|r| r.err <= target) {
                println!("{}", step_parts(&sys, *method, &x0, r));
            }
        }
        if let Some(Some(r)) = rk4.get(a) {
            println!(
                "  lean RK4: {:.1} us ({:.0} steps/period, {:.0} ns/step)",
                r.us,
                r.total,
                r.ns_per_step()
            );
            if let Some(us) = engine {
                println!(
                    "  engine ({}, the configured method) / lean RK4 = {:.2}",
                    settings.method.name(),
                    us / r.us
                );
            }
        }
    }
    Ok(())
}

fn events() -> anyhow::Result<()> {
    let cases: [(&str, f64); 4] = [
        ("", 1.2),
        ("", 2.6),
        ("[dynamics]\nf_m = 0.1", 0.7),
        ("[dynamics]\nf_m = 0.1", 1.8),
    ];
    println!("Poincare error over {CHECK_PERIODS} periods from the initial state vs events on at rtol 1e-13:");
    for (extra, omega) in cases {
        let (model, cfg, x0) = seed(extra)?;
        let sys = model.at(omega);
        let settings = OrbitSettings::from_config(&cfg);
        let base = settings.tol;
        let reference_tol = Tolerances {
            rtol: 1e-13,
            atol: 1e-15,
            ..base
        };
        let reference_pts =
            run_periods(&sys, Method::Dp5, reference_tol, &x0, CHECK_PERIODS, true)?.sections;
        let what = if extra.is_empty() {
            "seed".to_string()
        } else {
            extra.replace("[dynamics]\n", "")
        };
        for method in [Method::Dp5, Method::Dop853] {
            for rtol in [1e-8, 1e-9, 1e-10] {
                for ev in [false, true] {
                    let tol = Tolerances {
                        rtol,
                        atol: rtol * 0.1,
                        ..base
                    };
                    let run = run_periods(&sys, method, tol, &x0, CHECK_PERIODS, ev)?;
                    let (acc, rej) = (run.steps.accepted, run.steps.rejected);
                    let err = poincare_error(&model, omega, &run.sections, &reference_pts);
                    let secs = time_per_call(0.2, || {
                        let _ = run_periods(&sys, method, tol, &x0, CHECK_PERIODS, ev);
                    });
                    println!(
                        "  {what:>9}, Omega = {omega:.2}, {:>6} rtol {rtol:.0e}, events {:>3}: error {err:.2e}, {:.1} + {:.1} rejected steps/period, {:.1} us/period",
                        method.name(),
                        if ev { "on" } else { "off" },
                        acc as f64 / CHECK_PERIODS as f64,
                        rej as f64 / CHECK_PERIODS as f64,
                        secs / CHECK_PERIODS as f64 * 1e6
                    );
                }
            }
        }
    }
    Ok(())
}

fn orbit() -> anyhow::Result<()> {
    let cases: [(&str, f64); 6] = [
        ("", 0.5),
        ("", 1.2),
        ("", 2.0),
        ("", 2.6),
        ("[dynamics]\nf_m = 0.1", 0.7),
        ("[dynamics]\nf_m = 0.1", 1.8),
    ];
    for (extra, omega) in cases {
        let (model, cfg, x0) = seed(extra)?;
        let configured = OrbitSettings::from_config(&cfg);
        for method in [Method::Dp5, Method::Dop853] {
            let settings = OrbitSettings {
                method,
                ..configured.clone()
            };
            let start = Instant::now();
            let o = run_orbit(&model, &settings, omega, &x0);
            let secs = start.elapsed().as_secs_f64();
            let what = if extra.is_empty() {
                "seed".to_string()
            } else {
                extra.replace("[dynamics]\n", "")
            };
            println!(
            "{what:>9}, Omega = {omega:.2}, {:>6}: {:>14}, LLE {:+.5}/tau, {} + {} periods, {} steps ({} rejected), {:.3} s",
            method.name(),
            o.class_label(),
            o.lle_per_tau,
            o.transient_periods,
            o.poincare.len(),
            o.steps_accepted,
            o.steps_rejected,
            secs
        );
        }
    }
    Ok(())
}

fn floquet() -> anyhow::Result<()> {
    use crate::dynamics::harness::nalgebra_eigenvalues;
    use crate::dynamics::modes::{coupled_block, split_multipliers};
    use crate::dynamics::orbit::gear_monodromy;
    let (model, cfg, x0) = seed("")?;
    let settings = OrbitSettings::from_config(&cfg);
    let o = run_orbit(&model, &settings, GEAR_P1_OMEGA, &x0);
    let m = gear_monodromy(
        &model,
        GEAR_P1_OMEGA,
        settings.method,
        settings.tol,
        0.0,
        &o.final_state,
        1,
        settings.events,
    )?;
    let c = coupled_block(&model, &m).ok_or_else(|| anyhow!("singular transform"))?;
    for (what, mm) in [("10x10 monodromy", &m), ("4x4 mesh-coupled block", &c)] {
        let mut sink = 0.0;
        let ours = time_per_call(1.0, || {
            sink += eigenvalues(mm.n, &mm.matrix).map_or(0.0, |e| e[0][0]);
        });
        let lib = time_per_call(1.0, || {
            sink += nalgebra_eigenvalues(mm.n, &mm.matrix).map_or(0.0, |e| e[0][0]);
        });
        let a = eigenvalues(mm.n, &mm.matrix)?;
        let b = nalgebra_eigenvalues(mm.n, &mm.matrix).ok_or_else(|| anyhow!("no convergence"))?;
        println!(
            "{what}, Omega = {GEAR_P1_OMEGA}: floquet::eigenvalues {:.2} us per call, nalgebra Schur {:.2} us; largest difference {:.1e} ({sink:.0})",
            ours * 1e6,
            lib * 1e6,
            multiplier_error(&a, &b)
        );
    }
    let split = time_per_call(1.0, || {
        let _ = split_multipliers(&model, &m);
    });
    println!(
        "coupled split (transform, 4x4 and 6x6 eigenvalues): {:.2} us per call",
        split * 1e6
    );
    Ok(())
}

fn continuation() -> anyhow::Result<()> {
    use crate::continuation::reference::duffing;
    use crate::continuation::{follow, start, Family, GearFamily, Kind, Settings};
    use crate::dynamics::modes::to_coupled;
    let (model, cfg, x0) = seed("")?;
    let settings = OrbitSettings::from_config(&cfg);
    let (w0, w1) = (1.0, 1.3);
    let o = run_orbit(&model, &settings, w0, &x0);
    let family = GearFamily::in_omega(&model, &settings);
    let s = Settings {
        to: Some(w1),
        ..Settings::default()
    };
    let x = to_coupled(&model, &o.final_state)[..family.dim()].to_vec();
    let t = Instant::now();
    let first = start(&family, w0, &x, 1, 1.0, &s)?;
    let branch = follow(&family, first, &s, false);
    let secs = t.elapsed().as_secs_f64();
    let n = branch.points.len() as f64;
    let steps: u64 = branch.points.iter().map(|p| p.steps.total()).sum();
    let iters: u32 = branch.points.iter().map(|p| p.iterations).sum();
    let sys = model.at(GEAR_P1_OMEGA);
    let periods = 500;
    let mut period_steps = 0;
    let per_period = time_per_call(0.5, || {
        period_steps = run_periods(
            &sys,
            settings.method,
            settings.tol,
            &o.final_state,
            periods,
            settings.events,
        )
        .map(|r| r.steps.total())
        .unwrap_or(0);
    }) / periods as f64;
    let steps_per_period = period_steps as f64 / periods as f64;
    println!(
        "seed P-1 branch, Omega {w0} -> {w1}: {} points, {:.2} corrector iterations per point, {:.0} steps per point, {:.2} ms per point",
        branch.points.len(),
        iters as f64 / n,
        steps as f64 / n,
        secs / n * 1e3
    );
    println!(
        "  = {:.0} forcing-period equivalents by steps (a period of state + tangent: {steps_per_period:.1} steps), {:.0} by time (a period: {:.1} us); a default run_orbit is {} + {} periods",
        steps as f64 / n / steps_per_period,
        secs / n / per_period,
        per_period * 1e6,
        o.transient_periods,
        o.poincare.len()
    );
    let r = duffing();
    let f = r.family;
    let t = Instant::now();
    let sd = Settings {
        to: Some(r.end_omega),
        ds: 0.02,
        ds_max: 0.05,
        ..Settings::default()
    };
    let first = start(&f, r.start_omega, &[0.0, 0.0], 1, 1.0, &sd)?;
    let b = follow(&f, first, &sd, false);
    let folds: Vec<f64> = b
        .bifurcations
        .iter()
        .filter(|x| x.kind == Kind::Fold)
        .map(|x| x.point.omega)
        .collect();
    println!(
        "Duffing (c = {}, gamma = {}, F = {}): folds {:?} by continuation ({} points, {:.2} s), {:?} by harmonic balance",
        f.d.c,
        f.d.gamma,
        f.d.force,
        folds,
        b.points.len(),
        t.elapsed().as_secs_f64(),
        r.folds
    );
    Ok(())
}

fn shooting() -> anyhow::Result<()> {
    use crate::continuation::sweep_step::{chain_shooting, chain_transient, compare_chains};
    use crate::mesh::Coefficients;
    let path = std::path::Path::new("sweeps/seed-quick.toml");
    let loaded = crate::config::load(path, &[])?;
    let plan = crate::sweep::plan::Plan::new(&loaded)?;
    let cache = std::path::PathBuf::from("results/seed-quick/cache");
    let (mut t_default, mut t_shoot, mut n) = (0.0, 0.0, 0usize);
    for gp in &plan.grid {
        let sweep = &gp.sweep;
        let coeffs = Coefficients::from_sweep_in(sweep, Some(&cache))?.0;
        let model = Model::new(&coeffs, &sweep.dynamics);
        let settings = OrbitSettings::from_config(&sweep.dynamics);
        let mut unverified = settings.clone();
        unverified.record.verify = false;
        let x0 = crate::dynamics::initial_state(&sweep.dynamics);
        let up: Vec<f64> = (0..sweep.sweep.points())
            .map(|i| sweep.sweep.omega(i))
            .collect();
        let down: Vec<f64> = up.iter().rev().copied().collect();
        for (dir, omegas) in [("up", up), ("down", down)] {
            let t = Instant::now();
            let a = chain_transient(&model, &unverified, &omegas, &x0);
            let ta = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let b = chain_shooting(&model, &settings, &omegas, &x0);
            let tb = t.elapsed().as_secs_f64();
            let c = compare_chains(&a, &b);
            println!(
                "{} {dir}: unverified continuation {ta:.2} s, verified shooting {tb:.2} s ({:.1}x); {} of {} Omega shot; {} near-critical; {} periodic before; class differences {:?}; Poincare points within {:.1e} (worst at Omega = {:.2})",
                gp.label,
                ta / tb,
                c.shot,
                c.points,
                b.iter()
                    .filter(|o| o.verification == crate::dynamics::Verification::NearCritical)
                    .count(),
                c.periodic,
                c.class_differences,
                c.max_poincare_difference,
                c.worst_omega
            );
            t_default += ta;
            t_shoot += tb;
            n += c.points;
        }
    }
    println!(
        "seed-quick, {n} Omega on one core: unverified continuation {t_default:.1} s, verified shooting {t_shoot:.1} s: speed-up {:.1}x",
        t_default / t_shoot
    );
    Ok(())
}

/// The basins of 41 × 41 initial conditions on (q̄(0), q̄′(0)) ∈ [−1, 3] × [−2, 2] of the main
/// job's no-flash model inside its low hysteresis loop (f_m 0.05, Ω 0.63) and where P-1 and P-2
/// coexist (f_m 0.10, Ω 1.28), with and without early stopping, on one core.
fn basins() -> anyhow::Result<()> {
    use crate::basins::{map_basins, Starts};
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    for (f_m, omega) in [(0.05, 0.63), (0.10, 1.28)] {
        let sweep = crate::config::SweepFile::from_toml_str(&format!(
            "name = \"bench\"\n[dynamics]\ncoefficients = \"chain\"\nf_m = {f_m}\n\
             [chain]\nvariant = \"no-flash\"\n[basins]\npoints = [41, 41]\n"
        ))?;
        let coeffs = crate::mesh::Coefficients::from_sweep(&sweep)?;
        let model = Model::new(&coeffs, &sweep.dynamics);
        let settings = OrbitSettings::from_config(&sweep.dynamics);
        let mut rule = sweep.basins.clone().ok_or_else(|| anyhow!("no [basins]"))?;
        let starts = Starts::new(&rule, crate::dynamics::initial_state(&sweep.dynamics));
        let mut runs = Vec::new();
        for early in [true, false] {
            rule.early_stop = early;
            let t = Instant::now();
            let m = pool.install(|| map_basins(&model, &settings, omega, &rule, &starts, &|| {}));
            runs.push((m, t.elapsed().as_secs_f64()));
        }
        let fractions = |m: &crate::basins::BasinMap| {
            m.attractors
                .iter()
                .map(|a| format!("{} {:.4}", a.label, a.fraction))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let differ = runs[0]
            .0
            .labels
            .iter()
            .zip(&runs[1].0.labels)
            .filter(|(a, b)| a != b)
            .count();
        for ((m, secs), what) in runs
            .iter()
            .zip(["early stopping", "every start to its end"])
        {
            println!(
                "f_m {f_m}, Omega {omega}, {} starts, {what}: {secs:.1} s, {:.1} forcing periods and {:.0} steps per start, {} run to the end; {}",
                m.count,
                m.periods_per_start(),
                m.steps as f64 / m.count as f64,
                m.to_end,
                fractions(m)
            );
        }
        println!(
            "f_m {f_m}, Omega {omega}: early stopping {:.1}x cheaper in time, {:.1}x in forcing periods; {differ} of {} labels differ",
            runs[1].1 / runs[0].1,
            runs[1].0.periods_per_start() / runs[0].0.periods_per_start(),
            runs[0].0.count
        );
    }
    Ok(())
}

fn flash() -> anyhow::Result<()> {
    use crate::mesh::flash::FlashModel;
    let sweep = crate::config::SweepFile::from_toml_str(
        "name = \"bench\"\n[dynamics]\ncoefficients = \"chain\"\nf_m = 0.1\n",
    )?;
    let t = Instant::now();
    let fm = FlashModel::new(&sweep)?;
    println!(
        "film table over load factors {:?} ({} film table check: dT {:.2e}): {:.1} s",
        fm.load_factors,
        fm.check.points,
        fm.check.dt_flash_rel_err,
        t.elapsed().as_secs_f64()
    );
    let coeffs = crate::mesh::Coefficients::from_sweep(&sweep)?;
    let model = Model::new(&coeffs, &sweep.dynamics);
    let settings = OrbitSettings::from_config(&sweep.dynamics);
    let x0 = crate::dynamics::initial_state(&sweep.dynamics);
    for omega in [1.2, 1.35, 1.82, 2.0] {
        let t = Instant::now();
        let o = crate::continuation::orbit_at(&model, &settings, omega, &x0);
        let t_orbit = t.elapsed().as_secs_f64();
        let periods = if o.class == crate::dynamics::OrbitClass::Periodic {
            o.period.max(1)
        } else {
            settings.record.recorded_periods
        };
        let t = Instant::now();
        let tr =
            crate::dynamics::mesh_force_samples(&model, &settings, omega, &o.final_state, periods)
                .map_err(|e| anyhow!(e))?;
        let t_samples = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let r = fm.record(omega, sweep.dynamics.f_a, &tr.tau, &tr.force);
        let t_read = t.elapsed().as_secs_f64();
        println!(
            "Omega {omega}: {} orbit {:.1} ms; flash {:.1} ms ({periods} periods integrated {:.1} ms, {} samples read {:.1} ms) = {:.0} % of the orbit; peak load factor {:.2}, dT flash {:.1} K",
            o.class_label(),
            t_orbit * 1e3,
            (t_samples + t_read) * 1e3,
            t_samples * 1e3,
            tr.force.len(),
            t_read * 1e3,
            100.0 * (t_samples + t_read) / t_orbit,
            r.load_factor_peak,
            r.flash_peak_k
        );
    }
    Ok(())
}

fn reference_problems() -> anyhow::Result<()> {
    let hs = [0.2, 0.1, 0.05, 0.025];
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| reference::smooth_fixed_step_error(h, 4.0))
        .collect();
    let orders: Vec<String> = errs
        .windows(2)
        .map(|w| format!("{:.2}", (w[0] / w[1]).log2()))
        .collect();
    println!(
        "DP5 fixed-step global error at h = 0.2 ... 0.025: {}; observed orders {}",
        errs.iter()
            .map(|e| format!("{e:.2e}"))
            .collect::<Vec<_>>()
            .join(", "),
        orders.join(", ")
    );
    let r = reference::lorenz();
    let start = Instant::now();
    let e = tangent_lle(&r.system, &r.x0, r.n, r.tol, &r.schedule)?;
    println!(
        "Lorenz LLE {:.4} (expected {}, {:+.2} %), spread {:.1e}, {} time units, {:.2} s",
        e.per_time,
        r.expected,
        100.0 * (e.per_time / r.expected - 1.0),
        e.spread,
        r.schedule.intervals as f64 * r.schedule.interval,
        start.elapsed().as_secs_f64()
    );
    let tight = Tolerances {
        rtol: 1e-12,
        atol: 1e-12,
        ..Tolerances::default()
    };
    let schedule = LleSchedule {
        intervals: 3000,
        ..r.schedule
    };
    let t = tangent_lle(&r.system, &r.x0, r.n, tight, &schedule)?;
    let x3 = [r.x0[0], r.x0[1], r.x0[2]];
    let b = benettin_two_trajectory::<_, 3, 6>(&r.system, &x3, 1e-6, tight, &schedule)?;
    println!(
        "Lorenz over 3000 time units, same trajectory: tangent {:.6}, two-trajectory {:.6} (relative {:+.1e})",
        t.per_time,
        b.per_time,
        b.per_time / t.per_time - 1.0
    );
    let u = reference::ueda_duffing();
    let start = Instant::now();
    let x0 = [u.x0[0], u.x0[1], u.x0[2], u.x0[3]];
    let e = tangent_lle(&u.system, &x0, u.n, u.tol, &u.schedule)?;
    println!(
        "Ueda-Duffing LLE {:.4} (expected {}, {:+.2} %), spread {:.1e}, {} periods, {:.2} s",
        e.per_time,
        u.expected,
        100.0 * (e.per_time / u.expected - 1.0),
        e.spread,
        u.schedule.intervals,
        start.elapsed().as_secs_f64()
    );
    let d = reference::damped_oscillator();
    let m = reference::monodromy2(d.system, d.period, tight)?;
    let ev = eigenvalues(2, &m)?;
    let err = multiplier_error(&ev, &d.expected);
    println!("damped oscillator Floquet multipliers: error {err:.1e} against the closed form");
    for (name, a_ref, sign) in reference::mathieu_characteristic_q1() {
        let a = mathieu_boundary(a_ref, sign, tight)?;
        println!(
            "Mathieu {name}(q = 1) = {a:.8} (A&S {a_ref:.8}, {:+.1e})",
            a - a_ref
        );
    }
    Ok(())
}

/// Draw a bifurcation figure of 10⁶ Poincaré points (a logistic-map cloud over 4000 Ω, one
/// branch) into a temporary file and report the time.
fn plot_million() -> anyhow::Result<()> {
    use crate::io::columns::{Column, Values};
    let (n, r) = (4000usize, 250usize);
    let omega: Vec<f64> = (0..n)
        .map(|i| 0.4 + i as f64 * 2.4 / (n - 1) as f64)
        .collect();
    let mut pts = Vec::with_capacity(n * r * 2);
    for &w in &omega {
        let a = 2.9 + 1.1 * (w - 0.4) / 2.4;
        let mut x = 0.3;
        for _ in 0..r {
            x = a * x * (1.0 - x);
            pts.extend([x, 0.0]);
        }
    }
    let data = crate::io::results::BifurcationData {
        name: "bench".into(),
        omega: omega.clone(),
        branches: vec!["up".into()],
        grid_labels: vec![String::new()],
        poincare: crate::io::results::Poincare::Memory(Column::new(
            "poincare",
            1,
            &[1, n, r, 2],
            Values::F64(pts),
        )),
        lle: omega.iter().map(|w| w - 1.5).collect(),
        class: vec![1; n],
        period: vec![1; n],
    };
    let dir = std::env::temp_dir().join(format!("gearsweep-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let png = dir.join("million.png");
    let t = Instant::now();
    crate::plot::bifurcation::draw(&data, &png)?;
    let secs = t.elapsed().as_secs_f64();
    std::fs::remove_dir_all(&dir)?;
    println!(
        "{} Poincare points drawn into a 1400x950 PNG in {:.3} s",
        n * r,
        secs
    );
    Ok(())
}

/// Cold solves per speed in [`tehl_speeds`]; the best is printed.
const COLD_REPEATS: usize = 3;

/// Time thermal line solves of the study's 3-2 point (531 N/mm, R = 27.9 mm) at SR 0.5 over
/// the speed range, cold (best of [`COLD_REPEATS`]) and warm-started from the next lower speed.
fn tehl_speeds() -> anyhow::Result<()> {
    use crate::config::{LubricantConfig, SolidsConfig, TehlConfig};
    use crate::tehl::{LineContact, LineSolver, Lubricant, Temperature::Thermal};
    let lub = Lubricant::new(&LubricantConfig::default(), &SolidsConfig::default());
    let mut cold = LineSolver::new(&TehlConfig::default());
    let mut warm = LineSolver::new(&TehlConfig::default());
    let at = |u_e: f64| LineContact {
        load_n_per_m: 531e3,
        radius_m: 0.0279,
        u_e,
        u_s: 0.5 * u_e,
    };
    warm.solve(&at(1.0), &lub, Thermal)?;
    // untimed: the first solve of the process pays for its pages and caches (measured: the
    // first 2.65 m/s solves 1.4 × the later ones)
    cold.solve(&at(2.65), &lub, Thermal)?;
    let mut cold_ms = Vec::new();
    for u_e in [2.65, 10.0, 30.0, 50.0] {
        for (name, solver) in [("cold", &mut cold), ("warm", &mut warm)] {
            // a cold solve is the same solve each time: the best of COLD_REPEATS (the
            // machine's other load moved one solve by up to 1.4 ×, measured); the warm one
            // once (it moves the solver along the speeds)
            let repeats = if name == "cold" { COLD_REPEATS } else { 1 };
            let mut best = f64::INFINITY;
            let mut f = None;
            for _ in 0..repeats {
                let t = Instant::now();
                f = Some(if name == "cold" {
                    solver.solve(&at(u_e), &lub, Thermal)?
                } else {
                    solver.solve_warm(&at(u_e), &lub, Thermal)?
                });
                best = best.min(t.elapsed().as_secs_f64() * 1e3);
            }
            let f = f.expect("at least one solve");
            println!(
                "tehl thermal u_e {u_e:5.2} m/s SR 0.5 {name}: {best:8.1} ms, {} Newton iterations, {} temperature updates, {} film layers, {} continuation solves",
                f.iterations,
                f.thermal_updates,
                f.nodes[1],
                f.continuation_steps
            );
            if name == "cold" {
                cold_ms.push((u_e, best));
            }
        }
    }
    let base = cold_ms[0].1;
    let ratios: Vec<String> = (cold_ms.iter().skip(1))
        .map(|(u, ms)| format!("{u} m/s {:.1}x", ms / base))
        .collect();
    println!(
        "tehl thermal cold solve against the cold one at 2.65 m/s (same run): {}",
        ratios.join(", ")
    );
    Ok(())
}

/// Time the TEHL chain of the seed operating point (no cache), isothermal and thermal.
fn chain() -> anyhow::Result<()> {
    use crate::config::{SweepFile, Variant};
    let sweep = SweepFile::from_toml_str("name = \"bench\"")?;
    for v in [Variant::Isothermal, Variant::Thermal] {
        let t = Instant::now();
        let r = crate::mesh::chain::run(&sweep, v)?;
        println!(
            "chain {:>10}: {:.2} s for {} TEHL solves and {} mesh phases ({:.0} ms per solve)",
            v.name(),
            t.elapsed().as_secs_f64(),
            r.table_solves,
            r.phase.len(),
            t.elapsed().as_secs_f64() * 1e3 / r.table_solves as f64
        );
    }
    Ok(())
}

fn point() -> anyhow::Result<()> {
    use crate::config::{LubricantConfig, Rheology, SolidsConfig, TehlConfig};
    use crate::tehl::{Lubricant, PointContact, PointSolver, Temperature};
    let c = PointContact {
        load_n: 1500.0,
        rx_m: 0.0279,
        ry_m: 0.279,
        u_e: 2.6502,
        u_s: 1.1992,
    };
    let newtonian = LubricantConfig {
        rheology: Rheology::Newtonian,
        ..LubricantConfig::default()
    };
    let mut fine = TehlConfig::default();
    fine.point.nodes = 257;
    let runs = [
        ("isothermal, Newtonian, 257 x 257", fine, newtonian, false),
        (
            "thermal, Eyring, 129 x 129 x 11",
            TehlConfig::default(),
            LubricantConfig::default(),
            true,
        ),
    ];
    for (what, cfg, lub, thermal) in runs {
        let lub = Lubricant::new(&lub, &SolidsConfig::default());
        let mut s = PointSolver::new(&cfg);
        let t = Instant::now();
        let f = s.solve(&c, &lub, Temperature::from_thermal(thermal))?;
        println!(
            "point {what}: {:.2} s, {} cycles, {:.0} work units, {} temperature updates (target {})",
            t.elapsed().as_secs_f64(),
            f.cycles,
            f.work_units,
            f.thermal_updates,
            if thermal { "< 20 s" } else { "< 3 s" }
        );
    }
    Ok(())
}

fn point_grids() -> anyhow::Result<()> {
    use crate::config::TehlConfig;
    use crate::tehl::reference::point_isothermal_cases;
    use crate::tehl::{Lubricant, PointSolver, Temperature::Isothermal};
    const REPEATS: usize = 3;
    let cases = point_isothermal_cases();
    for name in ["k1.0-M100-L10", "k4.5-M100-L10"] {
        let c = cases
            .iter()
            .find(|c| c.name == name)
            .ok_or_else(|| anyhow!("no validation case {name}"))?;
        let lub = Lubricant::new(&c.lubricant, &c.solids);
        for load_step in [true, false] {
            let mut coarse = None;
            for nodes in [129, 257, 513] {
                let mut cfg = TehlConfig::default();
                cfg.point.nodes = nodes;
                cfg.point.load_step = load_step;
                let mut s = PointSolver::new(&cfg);
                let mut best = f64::INFINITY;
                let mut f = s.solve(&c.contact, &lub, Isothermal)?;
                for _ in 0..REPEATS {
                    let t = Instant::now();
                    f = s.solve(&c.contact, &lub, Isothermal)?;
                    best = best.min(t.elapsed().as_secs_f64());
                }
                let base = *coarse.get_or_insert(best);
                println!(
                    "point {name}, {nodes} nodes, load step {}: {} cycles, {:.0} work units, \
                     {best:.3} s (best of {REPEATS}), {:.2}x 129 nodes, h_c {:.5} um, h_min {:.5} um \
                     (between the nodes {:.5} um), p_max {:.5} GPa (between the nodes {:.5} GPa)",
                    if load_step { "on " } else { "off" },
                    f.cycles,
                    f.work_units,
                    best / base,
                    f.h_c_m * 1e6,
                    f.h_min_m * 1e6,
                    f.h_min_refined_m * 1e6,
                    f.p_max_pa * 1e-9,
                    f.p_max_refined_pa * 1e-9
                );
            }
        }
    }
    Ok(())
}
