//! Cluster-scale sweeps (issue 16): the streaming reducer writes exactly what the in-memory
//! merge wrote (tests/common/oracle.rs), adds only new units on a later reduce, and its peak
//! memory does not grow with the number of Ω points (measured with wait4's ru_maxrss at two
//! sizes, 2·10⁴ and 10⁵ Ω points).

use crate::common::oracle::{assert_equals_results, merge_in_memory};
use crate::common::*;
use gearsweep::sweep::ResultsDir;
use std::path::Path;

/// Up and down continuation at two grid points, in units of 7 Ω (some descending), one of
/// them with a longer record: hyperslabs at every offset and a Poincaré dataset that grows.
const MIXED: &str = r#"
name = "mixed"
[sweep]
omega_min = 0.9
omega_max = 1.3
omega_step = 0.02
mode = "continuation"
segment_len = 7
[dynamics.record]
transient_max_periods = 400
[grid]
"dynamics.record.recorded_periods" = [64, 80]
"#;

fn sweep(file: &str, out: &Path) {
    run_ok(&["sweep", file, "--out", out.to_str().unwrap(), "--no-plot"]);
}

#[test]
fn streaming_reduce_equals_the_in_memory_merge_and_extends_incrementally() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "mixed.toml", MIXED);
    let out = tmp.path().join("r");
    sweep(&file, &out);
    let dir = ResultsDir::new(&out);
    let plan = dir.load_plan().unwrap();
    assert!(plan.units.len() >= 12, "{} units", plan.units.len());
    let merged = merge_in_memory(&dir, &plan);
    assert_equals_results(&merged, &results_of(&out));
    // half of the chunks away: a partial merge, then the rest added to it
    let aside = tmp.path().join("aside");
    std::fs::create_dir_all(&aside).unwrap();
    let moved: Vec<usize> = (0..plan.units.len()).filter(|u| u % 2 == 1).collect();
    for &u in &moved {
        let name = format!("unit-{u:06}.h5");
        std::fs::rename(out.join("chunks").join(&name), aside.join(&name)).unwrap();
    }
    let o = run_ok(&["reduce", out.to_str().unwrap(), "--partial", "--full"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains(&format!("merged {} of", plan.units.len() - moved.len())),
        "{text}"
    );
    assert_equals_results(&merge_in_memory(&dir, &plan), &results_of(&out));
    for &u in &moved {
        let name = format!("unit-{u:06}.h5");
        std::fs::rename(aside.join(&name), out.join("chunks").join(&name)).unwrap();
    }
    let before = std::fs::metadata(results_of(&out)).unwrap().len();
    run_ok(&["reduce", out.to_str().unwrap()]);
    assert_equals_results(&merged, &results_of(&out));
    let f = hdf5::File::open(results_of(&out)).unwrap();
    let complete: u8 = f.attr("complete").unwrap().read_scalar().unwrap();
    assert_eq!(complete, 1);
    assert!(before > 0);
}

/// Cheap dynamics: one transient period, two recorded points, no Floquet.
fn cheap(points: usize) -> String {
    format!(
        "name = \"cheap\"\n[sweep]\nomega_min = 0.5\nomega_max = {}\nomega_step = 0.0001\n\
         segment_len = 1000\n[dynamics.record]\ntransient_min_periods = 1\n\
         transient_max_periods = 1\nrecorded_periods = 2\nn_max = 1\nlle_blocks = 2\n\
         samples_per_period = 4\nfloquet = false\n",
        0.5 + (points - 1) as f64 * 0.0001 + 1e-9
    )
}

/// Peak resident memory (kB) of `gearsweep args`, measured by a small python3 parent. Not by
/// wait4 on a child of this test process: Linux folds the spawning process's high-water RSS
/// into the child's `ru_maxrss` at exec, so with other tests running in this process the
/// figure was the harness's (58 MB once, against the reducer's 28 MB).
fn peak_kb(args: &[&str]) -> i64 {
    let script = "import resource, subprocess, sys\n\
                  r = subprocess.run(sys.argv[1:])\n\
                  print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n\
                  sys.exit(r.returncode)";
    let out = std::process::Command::new("python3")
        .args(["-c", script, env!("CARGO_BIN_EXE_gearsweep")])
        .args(args)
        .output()
        .expect("python3 runs");
    assert!(out.status.success(), "{args:?} failed");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .last()
        .and_then(|l| l.trim().parse().ok())
        .expect("a peak in kB")
}

/// The stated bound of the reducer's memory, MB: the binary and HDF5 (about 15 MB here),
/// one chunk cache of 1 MiB per dataset, one unit's columns — whatever the Ω count.
const REDUCER_BOUND_MB: i64 = 100;

#[test]
#[ignore = "slow tier: scripts/test.sh --slow"]
fn reducer_memory_does_not_grow_with_the_number_of_omega_points() {
    let tmp = tempfile::tempdir().unwrap();
    let mut peaks = Vec::new();
    for points in [20_000usize, 100_000] {
        let file = write_file(tmp.path(), &format!("cheap-{points}.toml"), &cheap(points));
        let out = tmp.path().join(format!("r{points}"));
        let o = out.to_str().unwrap();
        run_ok(&["sweep", &file, "--out", o, "--no-plot"]);
        let dir = ResultsDir::new(&out);
        let plan = dir.load_plan().unwrap();
        assert_eq!(plan.total_points, points);
        let peak = peak_kb(&["reduce", o, "--full"]);
        eprintln!("reduce of {points} Ω points: peak {} MB", peak / 1024);
        peaks.push(peak);
        if points == 100_000 {
            assert_equals_results(&merge_in_memory(&dir, &plan), &results_of(&out));
        }
    }
    let (small, large) = (peaks[0], peaks[1]);
    assert!(
        large < small + small / 4 + 8 * 1024,
        "peak memory grew from {small} kB to {large} kB with 5× the Ω points"
    );
    assert!(
        large < REDUCER_BOUND_MB * 1024,
        "peak {large} kB over the stated bound"
    );
}
