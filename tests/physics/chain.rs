//! The TEHL chain over one mesh period (issue 6): stiffness in series with the film,
//! friction sign at the pitch point, fits, variants, the cache, and a sweep driven by it.

use crate::common::*;
use gearsweep::config::{SweepFile, Variant};
use gearsweep::mesh::{chain, Coefficients};
use std::sync::OnceLock;

fn seed() -> SweepFile {
    SweepFile::from_toml_str("name = \"chain-test\"").unwrap()
}

fn thermal() -> &'static chain::ChainResult {
    static R: OnceLock<chain::ChainResult> = OnceLock::new();
    R.get_or_init(|| chain::run(&seed(), Variant::Thermal).unwrap())
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let m = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (m(a), m(b));
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

#[test]
fn film_lowers_the_stiffness_everywhere_without_changing_its_shape() {
    let r = thermal();
    assert_eq!(r.k_mesh_n_per_m.len(), r.k_tooth_n_per_m.len());
    for (kt, km) in r.k_tooth_n_per_m.iter().zip(&r.k_mesh_n_per_m) {
        assert!(km < kt && *km > 0.5 * kt, "{km} vs {kt}");
    }
    // the same periodic shape: the normalised curves correlate (same period, same phase)
    let c = correlation(&r.k_tooth_n_per_m, &r.k_mesh_n_per_m);
    assert!(c > 0.99, "shape correlation {c}");
    // the fits have the same dominant harmonic
    let dominant = |s: &gearsweep::fourier::FourierSeries| {
        let a = s.amplitudes();
        (0..a.len()).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap()
    };
    let tooth = gearsweep::fourier::fit_uniform(&r.k_tooth_n_per_m, 8).unwrap();
    assert_eq!(dominant(&tooth.series), dominant(&r.k_fit.series));
}

#[test]
fn friction_vanishes_at_the_pitch_point_and_changes_sign_there() {
    let r = thermal();
    let sp = gearsweep::gear::GearPair::new(&seed().gear)
        .unwrap()
        .s_pitch()
        * 1e3;
    let at = r
        .path
        .iter()
        .position(|p| (p.s_mm - sp).abs() < 1e-9)
        .expect("pitch point in the path");
    assert!(
        r.path[at].mu.abs() < 1e-12,
        "μ at the pitch point {}",
        r.path[at].mu
    );
    assert!(r.path[at - 1].mu < 0.0 && r.path[at + 1].mu > 0.0);
    for p in &r.path {
        assert!(p.mu * p.slide_roll >= 0.0, "sign of μ follows u_s");
    }
    // flash temperature is smallest near pure rolling and grows with sliding
    let dt_min = r
        .path
        .iter()
        .map(|p| p.dt_flash_k)
        .fold(f64::INFINITY, f64::min);
    assert!(
        (r.path[at].dt_flash_k - dt_min).abs() < 0.5,
        "ΔT not lowest at the pitch point"
    );
    assert!(r.path[0].dt_flash_k > 5.0 * r.path[at].dt_flash_k);
}

#[test]
fn fits_report_their_residuals_and_the_table_its_error() {
    let r = thermal();
    for f in [&r.k_fit, &r.t_fp_fit, &r.t_fg_fit] {
        assert!(f.rms.is_finite() && f.rms > 0.0);
    }
    assert_eq!(r.t_fp_fit.series.order(), 5);
    let scale = r.t_fg_nm.iter().map(|t| t.abs()).fold(0.0, f64::max);
    assert!(
        r.t_fg_fit.rms < 0.1 * scale,
        "friction torque fit rms {} of {scale}",
        r.t_fg_fit.rms
    );
    let check = r.table_check.expect("thermal chain checks its table");
    // 4 points on each side of the pitch point; the default chain.table_tolerance (1 %)
    // held (the run would have failed otherwise), and the issue's 0.5 % met on the seed pair
    assert_eq!(check.points, 8);
    assert!(
        check.k_oil_rel_err < 5e-3 && check.dt_flash_rel_err < 5e-3,
        "{check:?}"
    );
}

/// A table tolerance tighter than the interpolation can meet stops the chain with a typed
/// error naming the check point and its error; the default passes (isothermal seed pair).
#[test]
fn a_table_error_above_the_tolerance_is_an_error() {
    let mut s = seed();
    let ok = chain::run(&s, Variant::Isothermal).unwrap();
    let check = ok.table_check.unwrap();
    assert!(check.k_oil_rel_err > 1e-7 && check.k_oil_rel_err < s.chain.table_tolerance);
    s.chain.table_tolerance = 1e-7;
    s.chain.max_table_nodes_per_side = s.chain.table_nodes_per_side;
    match chain::run(&s, Variant::Isothermal) {
        Err(e @ chain::ChainError::TableTolerance { .. }) => {
            let chain::ChainError::TableTolerance {
                error,
                tolerance,
                s_mm,
                w_n_per_mm,
                ..
            } = &e
            else {
                unreachable!()
            };
            assert!(*error > 1e-7 && *tolerance == 1e-7);
            assert!(*s_mm > 0.0 && *w_n_per_mm > 0.0);
            let text = e.to_string();
            assert!(text.contains("chain.table_tolerance"), "{text}");
        }
        other => panic!("expected TableTolerance, got {other:?}"),
    }
}

/// A table whose check fails is solved again with 2n − 1 nodes per side
/// (`chain.max_table_nodes_per_side`), and the check of the table that passed says so
/// (isothermal seed pair: no finer film to try first).
#[test]
fn a_table_that_fails_its_check_is_solved_again_with_more_nodes() {
    let mut s = seed();
    let coarse = chain::run(&s, Variant::Isothermal).unwrap();
    let c7 = coarse.table_check.unwrap();
    assert_eq!((c7.nodes_per_side, c7.film_layers), (7, 0));
    s.chain.table_tolerance = 0.5 * c7.k_oil_rel_err;
    let fine = chain::run(&s, Variant::Isothermal).unwrap();
    let c13 = fine.table_check.unwrap();
    assert_eq!(c13.nodes_per_side, 13, "{c13:?}");
    assert!(
        c13.k_oil_rel_err <= s.chain.table_tolerance,
        "{c13:?} vs {c7:?}"
    );
    // every solve is counted, those of the table given up included: 2 sides × nodes × loads,
    // the 8 checks of the table kept and 1 to 8 of the one given up — whose nodes the
    // 13-node table holds (Lobatto nodes nest) and takes instead of solving them again
    let table = |per_side: usize| 2 * per_side * s.chain.table_load_nodes;
    assert_eq!(coarse.table_solves, table(7) + 8);
    let given_up = fine.table_solves - table(13) - 8;
    assert!((1..=8).contains(&given_up), "{}", fine.table_solves);
}

#[test]
fn no_flash_reproduces_the_tooth_only_coefficients_exactly() {
    let s = seed();
    let nf = chain::run(&s, Variant::NoFlash).unwrap();
    assert_eq!(nf.table_solves, 0);
    let a = Coefficients::from_chain(&s, &nf).unwrap();
    let b = Coefficients::tooth_only(&s).unwrap();
    assert_eq!(a.kbar, b.kbar);
    assert_eq!(a.gbar, b.gbar);
    assert_eq!(
        (a.backlash_half_m, a.omega_n_rad_per_s),
        (b.backlash_half_m, b.omega_n_rad_per_s)
    );
}

#[test]
fn thermal_coefficients_have_mean_stiffness_below_one_and_friction() {
    let s = seed();
    let c = Coefficients::from_chain(&s, thermal()).unwrap();
    assert!(c.kbar.a0 < 0.99 && c.kbar.a0 > 0.8, "{}", c.kbar.a0);
    assert_eq!(c.gbar.order(), 5);
    assert!(c.gbar.amplitudes().iter().any(|a| *a > 0.0));
}

#[test]
fn the_cache_hits_on_a_second_run_and_misses_after_a_change() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "c.toml",
        "name = \"c\"\n[chain]\nvariant = \"isothermal\"\n",
    );
    let cache = tmp.path().join("cache");
    let json = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["chain", &file, "--json", "--out", cache.to_str().unwrap()];
        args.extend_from_slice(extra);
        serde_json::from_slice(&run_ok(&args).stdout).unwrap()
    };
    let first = json(&[]);
    assert_eq!(first["cache"], "miss");
    for key in [
        "variant",
        "speed_rpm",
        "torque_nm",
        "wall_ms",
        "phase",
        "k_tooth_n_per_m",
        "k_mesh_n_per_m",
        "t_fp_nm",
        "t_fg_nm",
        "dt_flash_max_k",
        "mu_max",
        "k_fourier",
        "t_fp_fourier",
        "t_fg_fourier",
        "kbar_fourier",
        "gbar_fourier",
    ] {
        assert!(!first[key].is_null(), "missing {key}");
    }
    let n = first["phase"].as_array().unwrap().len();
    assert_eq!(first["k_mesh_n_per_m"].as_array().unwrap().len(), n);
    let second = json(&[]);
    assert_eq!(second["cache"], "hit");
    assert_eq!(second["k_mesh_n_per_m"], first["k_mesh_n_per_m"]);
    assert_eq!(
        json(&["--set", "operating.torque_nm=4000"])["cache"],
        "miss"
    );
    // dynamics keys are not chain inputs: written in the file they leave the cache's key
    // alone; given with --set the chain command refuses them (config::live)
    let other = write_file(
        tmp.path(),
        "d.toml",
        "name = \"c\"\n[chain]\nvariant = \"isothermal\"\n[dynamics]\nf_m = 0.2\n",
    );
    let args = ["chain", &other, "--json", "--out", cache.to_str().unwrap()];
    let hit: serde_json::Value = serde_json::from_slice(&run_ok(&args).stdout).unwrap();
    assert_eq!(hit["cache"], "hit", "dynamics keys are not chain inputs");
    let refused = gearsweep()
        .args(["chain", &file, "--set", "dynamics.f_m=0.2"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
}

#[test]
fn a_sweep_runs_on_chain_coefficients_with_the_variant_as_a_grid_axis() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(
        tmp.path(),
        "s.toml",
        "name = \"s\"\n[dynamics]\ncoefficients = \"chain\"\n[sweep]\nomega_min = 1.0\nomega_max = 1.4\n\
         omega_step = 0.2\n[grid]\n\"chain.variant\" = [\"no-flash\", \"isothermal\"]\n",
    );
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"]);
    let f = hdf5::File::open(results_of(&out)).unwrap();
    let kbar = f
        .dataset("coefficients/kbar_a0")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    assert_eq!(kbar.len(), 2);
    assert!((kbar[0] - 1.0).abs() < 1e-12 && kbar[1] < 0.99, "{kbar:?}");
    let labels: Vec<String> = f
        .group("grid")
        .unwrap()
        .attr("labels")
        .unwrap()
        .read_raw::<hdf5::types::VarLenUnicode>()
        .unwrap()
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert!(labels[1].contains("isothermal"), "{labels:?}");
}

#[test]
fn follow_omega_runs_the_chain_at_the_speed_of_each_omega() {
    use gearsweep::mesh::speed::{coefficients_at_omega, rpm_at};
    use gearsweep::mesh::SpeedCoefficients;
    let s = SweepFile::from_toml_str(
        "name = \"f\"\n[dynamics]\ncoefficients = \"chain\"\n[chain]\nvariant = \"isothermal\"\n\
         speed = \"follow-omega\"\nspeed_nodes = 3\n[sweep]\nomega_min = 0.2\nomega_max = 0.3\nomega_step = 0.05\n",
    )
    .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let table = SpeedCoefficients::new(&s, Some(tmp.path()), (0.2, 0.3)).unwrap();
    // at a node (Ω_min) the interpolation is the chain at that speed, exactly
    let direct = coefficients_at_omega(&s, Some(tmp.path()), 0.2).unwrap();
    assert!((table.at_omega(0.2).unwrap().kbar.a0 - direct.kbar.a0).abs() < 1e-12);
    // faster entrainment gives a thicker, softer film: k̄ depends on Ω
    let (lo, hi) = (
        table.at_omega(0.2).unwrap().kbar.a0,
        table.at_omega(0.3).unwrap().kbar.a0,
    );
    assert!(lo != hi && lo < 1.0 && hi < 1.0, "{lo} {hi}");
    // outside the tabulated speeds: an error naming the range, never an extrapolation
    let e = table.at_omega(0.31).unwrap_err().to_string();
    assert!(e.contains("outside the follow-omega table"), "{e}");
    let base = Coefficients::tooth_only(&s).unwrap();
    let rpm = rpm_at(0.25, base.omega_n_rad_per_s, 29);
    assert!(
        (rpm - 0.25 * base.omega_n_rad_per_s / 29.0 * 60.0 / std::f64::consts::TAU).abs() < 1e-9
    );
    // and a sweep runs on it
    let file = write_file(tmp.path(), "f.toml", "name = \"f\"\n[dynamics]\ncoefficients = \"chain\"\n[chain]\nvariant = \"isothermal\"\nspeed = \"follow-omega\"\nspeed_nodes = 3\n[sweep]\nomega_min = 0.2\nomega_max = 0.3\nomega_step = 0.05\n");
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"]);
    assert!(results_of(&out).exists());
}

/// A TEHL failure in the chain names the contact: pinion speed, position on the path,
/// radius, speeds, slide-to-roll ratio and load (a Newton budget of 2 iterations fails the
/// first solve, the continuation too).
#[test]
fn a_failed_tehl_solve_names_its_contact() {
    let s = SweepFile::from_toml_str("name = \"f\"\n[tehl]\nmax_iterations = 2\n").unwrap();
    let e = chain::run(&s, Variant::Thermal).unwrap_err().to_string();
    for part in [
        "thermal TEHL failed",
        "555.6 r/min",
        "s = ",
        "R = ",
        "u_e = ",
        "SR = ",
        "w' = ",
    ] {
        assert!(e.contains(part), "missing {part:?} in: {e}");
    }
}

/// The thermal chain at the top of the seed sweep's Ω range (Ω = 2.8: 10 170 r/min, u_e up to
/// about 60 m/s) runs, on a coarse table (3 points per side, one load, 97 grid nodes) to keep
/// the test short; its mean stiffness is below the 555.56 r/min value (a thicker, softer film).
#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn the_thermal_chain_runs_at_the_top_of_the_seed_omega_range() {
    use gearsweep::mesh::speed::rpm_at;
    // the coarse table interpolates ΔT to about 20 % here (measured 0.21): its check is
    // loosened, the bound itself is tested in `a_table_error_above_the_tolerance_is_an_error`
    let coarse = "name = \"top\"\n[chain]\ntable_nodes_per_side = 3\ntable_load_nodes = 1\n\
                  table_tolerance = 0.5\n[tehl]\ngrid_nodes = 97\n";
    let mut s = SweepFile::from_toml_str(coarse).unwrap();
    let base = Coefficients::tooth_only(&s).unwrap();
    s.operating.speed_rpm = rpm_at(2.8, base.omega_n_rad_per_s, s.gear.teeth_pinion);
    assert!((s.operating.speed_rpm - 10170.0).abs() < 10.0);
    let r = chain::run(&s, Variant::Thermal).unwrap_or_else(|e| panic!("{e}"));
    let c = Coefficients::from_chain(&s, &r).unwrap();
    let slow = Coefficients::from_chain(&seed(), thermal()).unwrap();
    assert!(c.kbar.a0 < slow.kbar.a0 && c.kbar.a0 > 0.5, "{}", c.kbar.a0);
    assert!(r.dt_flash_max_k.iter().all(|t| t.is_finite() && *t >= 0.0));
}

/// `chain --over-omega`: a chain that fails is a row with its message (naming the contact)
/// and NaN values, not a missing row or a stop; the other variants still run.
#[test]
fn over_omega_records_a_failed_chain_as_a_row() {
    use gearsweep::mesh::speed::over_omega;
    let text = "name = \"fail\"\n[tehl]\nmax_iterations = 1\ncontinuation = false\n\
                fallback_film_layers = 0\nfallback_grid_nodes = 0\n";
    let s = SweepFile::from_toml_str(text).unwrap();
    let rows = over_omega(&s, None, &[0.5], &[Variant::NoFlash, Variant::Isothermal]).unwrap();
    assert_eq!(rows.len(), 2);
    assert!(rows[0].error.is_none() && rows[0].kbar_mean.is_finite());
    let e = rows[1]
        .error
        .as_deref()
        .expect("the isothermal chain fails");
    assert!(
        e.contains("isothermal TEHL failed") && e.contains("u_e = "),
        "{e}"
    );
    assert!(rows[1].kbar_mean.is_nan());
}
