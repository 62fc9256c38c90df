//! `gearsweep basins` (issue 23): the coexisting attractors of one Ω and their basins. Inside
//! the main job's hysteresis loops (its no-flash model) the attractors are the up and the down
//! sweep's orbits, the P-2 beside the P-1 at f_m = 0.10 is the P-2 continued from where it is
//! the only attractor found from the initial state, and the fractions with early stopping agree
//! with the brute-force run of every initial condition to its end. Bad `[basins]` input is an
//! error naming the key.

use crate::common::*;
use serde_json::Value;

/// The main job's no-flash model (sweeps/seed-quick.toml, grid points 0 and 1) over a short Ω
/// range, swept up and down as the main job is, with a `[basins]` grid.
fn model_file(
    dir: &std::path::Path,
    f_m: f64,
    omega: (f64, f64),
    direction: &str,
    n: u32,
) -> String {
    let text = format!(
        "name = \"basins-test\"\n[dynamics]\ncoefficients = \"chain\"\nf_m = {f_m}\n\
         [chain]\nvariant = \"no-flash\"\n[sweep]\nomega_min = {}\nomega_max = {}\n\
         omega_step = 0.01\nmode = \"shooting\"\ndirection = \"{direction}\"\n\
         [basins]\npoints = [{n}, {n}]\n",
        omega.0, omega.1
    );
    write_file(dir, &format!("m-{f_m}-{}-{direction}.toml", omega.0), &text)
}

/// The section points of every branch at Ω = `omega` of a sweep of `file` without its
/// `[basins]` table (an up/down sweep; with it, the sweep is a basin sweep): (class, period,
/// the last `period` points) per branch.
fn sweep_points(file: &str, out: &std::path::Path, omega: f64) -> Vec<(u8, u32, Vec<[f64; 2]>)> {
    let text = std::fs::read_to_string(file).unwrap();
    let plain = format!("{}-plain.toml", file.trim_end_matches(".toml"));
    std::fs::write(&plain, text.split("[basins]").next().unwrap()).unwrap();
    run_ok(&["sweep", &plain, "--out", out.to_str().unwrap(), "--no-plot"]);
    let f = hdf5::File::open(results_of(out)).unwrap();
    let om = f.dataset("omega").unwrap().read_raw::<f64>().unwrap();
    let k = om.iter().position(|w| (w - omega).abs() < 1e-9).unwrap();
    let class = f.dataset("class").unwrap().read_raw::<u8>().unwrap();
    let period = f.dataset("period").unwrap().read_raw::<u32>().unwrap();
    let p = f.dataset("poincare").unwrap();
    let shape = p.shape();
    let (b, n, r) = (shape[1], shape[2], shape[3]);
    let pts = p.read_raw::<f64>().unwrap();
    (0..b)
        .map(|bi| {
            let at = bi * n + k;
            let m = period[at].max(1) as usize;
            let pt = |j: usize| {
                let o = (at * r + j) * 2;
                [pts[o], pts[o + 1]]
            };
            (class[at], period[at], (r - m..r).map(pt).collect())
        })
        .collect()
}

fn basins(file: &str, omega: f64, extra: &[&str]) -> Value {
    let w = omega.to_string();
    let mut args = vec!["basins", file, "--omega", &w, "--json"];
    args.extend_from_slice(extra);
    serde_json::from_slice(&run_ok(&args).stdout).unwrap()
}

fn points(a: &Value) -> Vec<[f64; 2]> {
    a["poincare"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect()
}

/// Whether two sets of section points are the same to `tol` (each point of one near a point
/// of the other, both ways).
fn same_points(a: &[[f64; 2]], b: &[[f64; 2]], tol: f64) -> bool {
    let near =
        |p: &[f64; 2], set: &[[f64; 2]]| set.iter().any(|q| (p[0] - q[0]).hypot(p[1] - q[1]) < tol);
    !a.is_empty() && a.iter().all(|p| near(p, b)) && b.iter().all(|p| near(p, a))
}

/// The attractor of `map` whose points are `pts` (to 1e-6: verified orbits are converged by
/// Newton to far below it).
fn attractor_at<'a>(map: &'a Value, pts: &[[f64; 2]]) -> &'a Value {
    map["attractors"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| same_points(&points(a), pts, 1e-6))
        .unwrap_or_else(|| panic!("no attractor at {pts:?}: {}", map["attractors"]))
}

/// The early-stopped map and the brute-force one label the same attractors with fractions
/// that agree within their standard errors plus one initial condition's share.
fn agrees_with_brute_force(early: &Value, file: &str, omega: f64) {
    let brute = basins(file, omega, &["--set", "basins.early_stop=false"]);
    assert_eq!(
        brute["to_end"], brute["count"],
        "every start run to its end"
    );
    let n = early["count"].as_f64().unwrap();
    let (ea, ba) = (
        early["attractors"].as_array().unwrap(),
        brute["attractors"].as_array().unwrap(),
    );
    assert_eq!(ea.len(), ba.len(), "{ea:?}\n{ba:?}");
    for a in ea {
        let b = attractor_at(&brute, &points(a));
        assert_eq!(a["class"], b["class"]);
        let (fa, fb) = (
            a["fraction"].as_f64().unwrap(),
            b["fraction"].as_f64().unwrap(),
        );
        let se = a["fraction_error"].as_f64().unwrap() + b["fraction_error"].as_f64().unwrap();
        assert!(
            (fa - fb).abs() <= se + 1.0 / n,
            "{} {fa} vs brute force {fb} (± {se})",
            a["class"]
        );
    }
    let e = early["periods_per_start"].as_f64().unwrap();
    let b = brute["periods_per_start"].as_f64().unwrap();
    assert!(e < b / 5.0, "early stopping {e} periods per start vs {b}");
}

/// Inside the low hysteresis loop of the main job (f_m 0.05; up jump 0.6496, down fold
/// 0.6134): two attractors at Ω = 0.63, the up and the down sweep's P-1.
fn hysteresis_loop_case(n: u32, omega: f64, range: (f64, f64)) {
    let tmp = tempfile::tempdir().unwrap();
    let file = model_file(tmp.path(), 0.05, range, "both", n);
    let branches = sweep_points(&file, &tmp.path().join("r"), omega);
    let map = basins(&file, omega, &[]);
    assert_eq!(map["count"], n * n);
    assert_eq!(map["labels"].as_array().unwrap().len(), (n * n) as usize);
    assert_ne!(
        branches[0].2, branches[1].2,
        "the up and down sweeps differ inside the loop"
    );
    for (class, period, pts) in &branches {
        assert_eq!((*class, *period), (1, 1));
        let a = attractor_at(&map, pts);
        assert_eq!(a["class"], "P-1");
        assert_eq!(a["verification"], "verified");
        assert!(a["fraction"].as_f64().unwrap() > 0.0);
    }
    let total: f64 = map["attractors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["fraction"].as_f64().unwrap())
        .sum();
    let lost = ["diverged", "failed", "unsettled"]
        .iter()
        .map(|k| map[k].as_f64().unwrap())
        .sum::<f64>();
    assert!((total + lost / (n * n) as f64 - 1.0).abs() < 1e-12);
    agrees_with_brute_force(&map, &file, omega);
}

#[test]
fn in_the_low_hysteresis_loop_the_attractors_are_the_up_and_down_branches() {
    hysteresis_loop_case(11, 0.63, (0.58, 0.68));
}

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn in_both_hysteresis_loops_41_x_41_basins_hold_the_branches_and_match_brute_force() {
    hysteresis_loop_case(41, 0.63, (0.58, 0.68));
    // the middle loop (up jump 1.4079, down fold 1.3983) also holds a P-2 that neither sweep
    // visits (measured: 5.8 % of the plane)
    hysteresis_loop_case(41, 1.40, (1.36, 1.44));
}

/// f_m = 0.10 between the P-2 fold (1.2314) and the loss of P-1: the up sweep's P-1 and the P-2
/// continued down from Ω = 1.31 (where the initial state reaches it) are the two attractors.
fn p1_p2_case(n: u32) {
    let tmp = tempfile::tempdir().unwrap();
    let up = model_file(tmp.path(), 0.10, (1.20, 1.30), "up", n);
    let down = model_file(tmp.path(), 0.10, (1.24, 1.31), "down", n);
    let p1 = sweep_points(&up, &tmp.path().join("up"), 1.28).remove(0);
    let p2 = sweep_points(&down, &tmp.path().join("down"), 1.28).remove(0);
    assert_eq!(
        (p1.0, p1.1, p2.0, p2.1),
        (1, 1, 1, 2),
        "P-1 up, P-2 continued down"
    );
    let map = basins(&up, 1.28, &[]);
    assert_eq!(
        map["attractors"].as_array().unwrap().len(),
        2,
        "{}",
        map["attractors"]
    );
    assert_eq!(attractor_at(&map, &p1.2)["class"], "P-1");
    let a2 = attractor_at(&map, &p2.2);
    assert_eq!(a2["class"], "P-2");
    assert!(a2["floquet_max_abs"].as_f64().unwrap() < 1.0);
    agrees_with_brute_force(&map, &up, 1.28);
}

#[test]
fn at_fm_0_10_the_p2_beside_the_p1_is_the_continued_p2_branch() {
    p1_p2_case(9);
}

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn at_fm_0_10_41_x_41_basins_of_p1_and_p2_match_brute_force() {
    p1_p2_case(41);
}

#[test]
fn bad_basins_input_is_an_error_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "components = [\"q\", \"x\"]\npoints = [5, 5]",
            "basins.components",
            "\"x\" is not a state component",
        ),
        (
            "ranges = [[1.0, 1.0], [-2.0, 2.0]]\npoints = [5, 5]",
            "basins.ranges",
            "lo < hi",
        ),
        (
            "samples = 1000000000",
            "basins.samples",
            "between 1 and 10000000",
        ),
        (
            "points = [5, 5]\nsamples = 10",
            "basins.samples",
            "not both",
        ),
        ("seed = 3", "basins.points", "give basins.points"),
        ("points = [5]", "basins.points", "1 counts for 2 components"),
        ("points = [5, 5]\ncell = 0.0", "basins.cell", "between"),
    ];
    for (i, (body, key, what)) in cases.iter().enumerate() {
        let f = write_file(
            tmp.path(),
            &format!("b{i}.toml"),
            &format!("name = \"b\"\n[basins]\n{body}\n"),
        );
        let out = gearsweep()
            .args(["basins", &f, "--omega", "1.2"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(key) && err.contains(what), "{body}: {err}");
    }
    let f = write_file(tmp.path(), "none.toml", "name = \"b\"\n");
    let out = gearsweep()
        .args(["basins", &f, "--omega", "1.2"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no [basins] table") && err.contains("basins.points=[41,41]"),
        "{err}"
    );
}

#[test]
fn the_basin_map_figure_is_drawn_for_a_grid_and_refused_for_samples() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write_file(
        tmp.path(),
        "g.toml",
        "name = \"b\"\n[basins]\npoints = [6, 5]\n",
    );
    let png = tmp.path().join("map.png");
    let out = succeeds(
        gearsweep()
            .args(["basins", &f, "--omega", "1.2", "--plot"])
            .arg(&png),
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("30 (a 6 x 5 grid)") && text.contains("P-1"),
        "{text}"
    );
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.len() > 10_000 && bytes.starts_with(b"\x89PNG"));
    let s = write_file(
        tmp.path(),
        "s.toml",
        "name = \"b\"\n[basins]\nsamples = 8\nseed = 4\n",
    );
    let out = gearsweep()
        .args(["basins", &s, "--omega", "1.2", "--plot"])
        .arg(&png)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("grid of two components"));
}

// ---- the basin sweep: `gearsweep sweep` with [basins] ----

/// sweeps/basins-seed.toml at one f_m, 7 × 7, Ω 0.60–0.66 (inside and around the low
/// hysteresis loop), `block` initial conditions per unit.
fn basin_sweep_file(dir: &std::path::Path, block: u32) -> String {
    let seed = std::fs::read_to_string(format!(
        "{}/sweeps/basins-seed.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let text = seed
        .replace("omega_min = 0.50", "omega_min = 0.60")
        .replace("omega_max = 0.80", "omega_max = 0.66")
        .replace(
            "points = [41, 41]",
            &format!("points = [7, 7]\nblock = {block}"),
        )
        .replace(
            "\"dynamics.f_m\" = [0.05, 0.10]",
            "\"dynamics.f_m\" = [0.05]",
        );
    assert!(
        text.contains("block = ") && text.contains("[0.05]"),
        "{text}"
    );
    write_file(dir, &format!("basins-{block}.toml"), &text)
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).to_string()
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

fn basin_sweep(file: &str, out: &std::path::Path) {
    run_ok(&["sweep", file, "--out", out.to_str().unwrap(), "--no-plot"]);
}

fn i32s(f: &hdf5::File, name: &str) -> Vec<i32> {
    f.dataset(name).unwrap().read_raw::<i32>().unwrap()
}

fn f64s(f: &hdf5::File, name: &str) -> Vec<f64> {
    f.dataset(name).unwrap().read_raw::<f64>().unwrap()
}

/// The merged map of the sweep at Ω index `k` against the one-Ω command's map of the same
/// starts: the same attractors (class, section points to 1e-6, counts and fractions exactly)
/// and the same label for every initial condition, up to the renaming of ids (the sweep's are
/// kept across Ω).
fn same_as_one_omega(f: &hdf5::File, k: usize, one: &Value) {
    let labels = f.dataset("basin_labels").unwrap();
    let (n, i_w) = (labels.shape()[1], labels.shape()[2]);
    let a_w = f.dataset("attractor_id").unwrap().shape()[2];
    let p_w = f.dataset("attractor_poincare").unwrap().shape()[3];
    let (lab, ids, frac, pts) = (
        i32s(f, "basin_labels"),
        i32s(f, "attractor_id"),
        f64s(f, "attractor_fraction"),
        f64s(f, "attractor_poincare"),
    );
    let _ = n;
    let atts = one["attractors"].as_array().unwrap();
    let mine: Vec<usize> = (0..a_w).filter(|&j| ids[k * a_w + j] >= 0).collect();
    assert_eq!(mine.len(), atts.len(), "attractors at Ω index {k}");
    let mut rename = std::collections::HashMap::new();
    for &j in &mine {
        let at = k * a_w + j;
        let p: Vec<[f64; 2]> = (0..p_w)
            .map(|q| [pts[(at * p_w + q) * 2], pts[(at * p_w + q) * 2 + 1]])
            .filter(|p| p[0].is_finite())
            .collect();
        let a = attractor_at(one, &p);
        assert_eq!(
            frac[at],
            a["fraction"].as_f64().unwrap(),
            "fraction of {p:?}"
        );
        rename.insert(ids[at], a["id"].as_i64().unwrap() as i32);
    }
    let expect: Vec<i32> = one["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_i64().unwrap() as i32)
        .collect();
    let got: Vec<i32> = lab[k * i_w..(k + 1) * i_w]
        .iter()
        .map(|&l| if l >= 0 { rename[&l] } else { l })
        .collect();
    assert_eq!(got, expect, "labels at Ω index {k}");
}

#[test]
fn a_basin_sweep_merges_its_blocks_into_the_one_omega_map_whatever_the_block_size() {
    let tmp = tempfile::tempdir().unwrap();
    let (small, whole) = (
        basin_sweep_file(tmp.path(), 10),
        basin_sweep_file(tmp.path(), 49),
    );
    let (a, b) = (tmp.path().join("b10"), tmp.path().join("b49"));
    basin_sweep(&small, &a);
    basin_sweep(&whole, &b);
    let plan: Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("plan.json")).unwrap()).unwrap();
    assert_eq!(
        plan["units"].as_array().unwrap().len(),
        5,
        "7 Ω, 5 blocks of at most 10"
    );
    assert_eq!(plan["branches"], serde_json::json!(["basins"]));
    let (fa, fb) = (
        hdf5::File::open(results_of(&a)).unwrap(),
        hdf5::File::open(results_of(&b)).unwrap(),
    );
    for name in ["basin_labels", "attractor_id"] {
        assert_eq!(
            i32s(&fa, name),
            i32s(&fb, name),
            "{name}: blocks of 10 vs one block"
        );
    }
    let bits = |f: &hdf5::File| -> Vec<u64> {
        f64s(f, "attractor_fraction")
            .iter()
            .map(|v| v.to_bits())
            .collect()
    };
    assert_eq!(bits(&fa), bits(&fb), "fractions: blocks of 10 vs one block");
    assert!(
        !fa.link_exists("class"),
        "a basin sweep has no per-branch records"
    );
    let omega = f64s(&fa, "omega");
    for w in [0.61, 0.63, 0.65] {
        let k = omega.iter().position(|o| (o - w).abs() < 1e-9).unwrap();
        same_as_one_omega(&fa, k, &basins(&small, w, &["--point", "0"]));
    }
    // ids across Ω: two attractors coexist at 0.62–0.64; the one alone below the loop keeps
    // its id up to its death and the other one is born at 0.62 with a new id
    let ids = i32s(&fa, "attractor_id");
    let a_w = fa.dataset("attractor_id").unwrap().shape()[2];
    let at = |k: usize| -> Vec<i32> {
        let mut v: Vec<i32> = ids[k * a_w..(k + 1) * a_w]
            .iter()
            .copied()
            .filter(|&i| i >= 0)
            .collect();
        v.sort();
        v
    };
    assert_eq!(
        (at(0), at(1), at(2), at(4)),
        (vec![0], vec![0], vec![0, 1], vec![0, 1])
    );
    assert_eq!((at(5), at(6)), (vec![1], vec![1]));
    // the report: one entry per (grid point, Ω, attractor), births and deaths
    let r: Value =
        serde_json::from_slice(&run_ok(&["report", a.to_str().unwrap(), "--json"]).stdout).unwrap();
    let entries = r["attractors"].as_array().unwrap();
    assert_eq!(entries.len(), 1 + 1 + 2 + 2 + 2 + 1 + 1);
    for e in entries {
        for key in [
            "grid_point",
            "omega",
            "id",
            "class",
            "period",
            "fraction",
            "fraction_error",
            "poincare",
        ] {
            assert!(!e[key].is_null(), "{key} in {e}");
        }
        assert_eq!(e["class"], "P-1");
        assert_eq!(e["poincare"].as_array().unwrap().len(), 1);
    }
    let kinds: Vec<(String, i64, f64)> = r["attractor_events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["kind"].as_str().unwrap().to_string(),
                e["id"].as_i64().unwrap(),
                e["omega"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        kinds,
        vec![("born".into(), 1, 0.62), ("died".into(), 0, 0.65)]
    );
    let text = stdout(&run_ok(&["report", a.to_str().unwrap()]));
    assert!(
        text.contains("attractor 1 (P-1) born at Ω 0.6200, basin fraction"),
        "{text}"
    );
    assert!(text.contains("Ω 0.6200–0.6400 (3 Ω): 0 P-1"), "{text}");
}

#[test]
fn the_basin_figures_are_drawn_stacked_over_omega_and_as_the_map_at_one_omega() {
    let tmp = tempfile::tempdir().unwrap();
    let file = basin_sweep_file(tmp.path(), 25);
    let out = tmp.path().join("r");
    let o = run_ok(&["sweep", &file, "--out", out.to_str().unwrap()]);
    assert!(stdout(&o).contains("basins.png"));
    assert!(
        stderr(&o).contains("sweep.mode and sweep.direction do not apply"),
        "{}",
        stderr(&o)
    );
    let stacked = std::fs::read(out.join("basins.png")).unwrap();
    assert!(stacked.starts_with(b"\x89PNG") && stacked.len() > 10_000);
    let png = tmp.path().join("map.png");
    let d = out.to_str().unwrap();
    run_ok(&[
        "plot",
        d,
        "--basins",
        "--omega",
        "0.63",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(std::fs::read(&png).unwrap().len() > 10_000);
    let again = tmp.path().join("again.png");
    run_ok(&["plot", d, "--basins", "--out", again.to_str().unwrap()]);
    assert_eq!(std::fs::read(&again).unwrap(), stacked, "the same figure");
    let bad = gearsweep()
        .args(["plot", d, "--basins", "--omega", "0.63", "--point", "3"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn a_basin_sweep_s_results_match_the_documented_layout_and_open_in_xarray() {
    let tmp = tempfile::tempdir().unwrap();
    let file = basin_sweep_file(tmp.path(), 30);
    let out = tmp.path().join("r");
    basin_sweep(&file, &out);
    let results = results_of(&out);
    if python_with("h5py, numpy") {
        python_script_ok(
            "read_results.py",
            &[results.to_str().unwrap(), &layout_doc(), "1", "1", "7"],
        );
    }
    if python_with("xarray, h5netcdf, h5py") {
        python_script_ok(
            "read_basins_xarray.py",
            &[results.to_str().unwrap(), "1", "7", "49"],
        );
    }
}

/// A basin sweep killed at a few instants of its run (SIGKILL, SIGTERM) and right after it
/// commits a unit, then resumed: the same results.h5, dataset for dataset, as an
/// uninterrupted run (units map their blocks in order: nothing depends on timing).
#[test]
fn a_basin_sweep_killed_and_resumed_gives_the_uninterrupted_results() {
    let tmp = tempfile::tempdir().unwrap();
    let file = basin_sweep_file(tmp.path(), 10);
    let whole = tmp.path().join("whole");
    let t = std::time::Instant::now();
    basin_sweep(&file, &whole);
    let run_time = t.elapsed();
    for (k, signal) in [(1, libc::SIGKILL), (2, libc::SIGTERM)] {
        let out = tmp.path().join(format!("killed-{k}"));
        let args = ["sweep", &file, "--out", out.to_str().unwrap(), "--no-plot"];
        crate::reliability::kill_after(&args, run_time.mul_f64(0.3 * k as f64), signal);
        let args = [
            "sweep",
            &file,
            "--out",
            out.to_str().unwrap(),
            "--no-plot",
            "--resume",
        ];
        run_ok(&args);
        assert_same_datasets(&results_of(&whole), &results_of(&out));
    }
    let out = tmp.path().join("after-commit");
    let d = out.to_str().unwrap();
    crate::reliability::kill_right_after_commit(
        &["sweep", &file, "--out", d, "--no-plot"],
        "unit-000002.h5",
    );
    assert!(out.join("chunks/unit-000002.h5").exists());
    let o = run_ok(&["sweep", &file, "--out", d, "--no-plot", "--resume"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("already done"));
    assert_same_datasets(&results_of(&whole), &results_of(&out));
}

/// The SLURM array job covers a basin sweep: one array task per unit (`run-unit`, what each
/// task runs), then the reducer job: the same results.h5 as the workstation sweep.
#[test]
fn a_basin_sweep_runs_as_a_slurm_array_of_its_units() {
    let tmp = tempfile::tempdir().unwrap();
    let file = basin_sweep_file(tmp.path(), 10);
    let whole = tmp.path().join("whole");
    basin_sweep(&file, &whole);
    let out = tmp.path().join("slurm");
    let d = out.to_str().unwrap();
    let dry = run_ok(&["slurm", "submit", &file, "--out", d, "--dry-run"]);
    let text = String::from_utf8_lossy(&dry.stdout);
    assert!(text.contains("sbatch --parsable --array=0-4"), "{text}");
    assert!(
        text.contains("run-unit") && text.contains("reduce"),
        "{text}"
    );
    for u in (0..5).rev() {
        run_ok(&["run-unit", d, "--unit", &u.to_string()]);
    }
    run_ok(&["reduce", d]);
    assert_same_datasets(&results_of(&whole), &results_of(&out));
}
