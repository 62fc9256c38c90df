//! The sweep engine as a user drives it: determinism across thread counts, resume after
//! SIGKILL at different moments, truncated chunks and stale temporaries, refusals, status.

use crate::common::*;
use std::path::Path;
use std::time::{Duration, Instant};

/// A small continuation sweep (both directions) whose units take long enough to be killed.
const SMALL: &str = r#"
name = "small"
[sweep]
omega_min = 0.5
omega_max = 2.7
omega_step = 0.1
mode = "continuation"
direction = "both"
segment_len = 4
"#;

fn sweep(file: &str, out: &Path, extra: &[&str]) {
    let mut args = vec!["sweep", file, "--out", out.to_str().unwrap(), "--no-plot"];
    args.extend_from_slice(extra);
    run_ok(&args);
}

fn chunk_count(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("chunks"))
        .map(|rd| {
            rd.flatten()
                .filter(|e| e.file_name().to_string_lossy().starts_with("unit-"))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let (a, b) = (tmp.path().join("t1"), tmp.path().join("t2"));
    sweep(&file, &a, &["--threads", "1"]);
    sweep(&file, &b, &["--threads", "2"]);
    assert_same_datasets(&results_of(&a), &results_of(&b));
}

#[test]
fn killed_runs_resume_to_the_uninterrupted_result() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let reference = tmp.path().join("ref");
    sweep(&file, &reference, &["--threads", "2"]);
    let out = tmp.path().join("killed");
    let total = 2 * 23usize.div_ceil(4);
    // Kill very early (before any chunk), then after the first chunk, then midway.
    let mut kills = 0;
    for wait_for in [0usize, 1, total / 2] {
        let mut child = gearsweep()
            .args([
                "sweep",
                &file,
                "--out",
                out.to_str().unwrap(),
                "--no-plot",
                "--resume",
                "--threads",
                "2",
            ])
            .stderr(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        loop {
            let done = chunk_count(&out);
            let exited = child.try_wait().unwrap().is_some();
            if exited
                || (done >= wait_for
                    && (wait_for > 0 || start.elapsed() > Duration::from_millis(30)))
            {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap(); // SIGKILL
            kills += 1;
        }
        child.wait().unwrap();
    }
    assert!(
        kills >= 2,
        "the sweep finished before it could be killed: make SMALL slower"
    );
    sweep(&file, &out, &["--resume", "--threads", "1"]);
    assert_same_datasets(&results_of(&reference), &results_of(&out));
}

#[test]
fn resume_recomputes_a_truncated_chunk_and_removes_stale_temporaries() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let reference = tmp.path().join("ref");
    sweep(&file, &reference, &[]);
    let out = tmp.path().join("damaged");
    sweep(&file, &out, &[]);
    let chunk = out.join("chunks/unit-000003.h5");
    let bytes = std::fs::read(&chunk).unwrap();
    std::fs::write(&chunk, &bytes[..bytes.len() / 2]).unwrap();
    let stale = out.join("chunks/.tmp-somehost-999999-0-unit-000004.h5");
    std::fs::write(&stale, b"partial").unwrap();
    // our own host with a dead pid, too
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .replace('-', "_");
    let stale_local = out.join(format!("chunks/.tmp-{host}-4000000-0-unit-000005.h5"));
    std::fs::write(&stale_local, b"partial").unwrap();
    // a foreign host's temporary only goes stale with age: backdate it
    let old = std::time::SystemTime::now() - Duration::from_secs(7 * 3600);
    std::fs::File::options()
        .write(true)
        .open(&stale)
        .unwrap()
        .set_modified(old)
        .unwrap();

    let status = run_ok(&["status", out.to_str().unwrap()]);
    let s = String::from_utf8_lossy(&status.stdout);
    assert!(
        s.contains("1 invalid") && s.contains("unit 3 invalid"),
        "{s}"
    );
    let missing = run_ok(&["status", out.to_str().unwrap(), "--missing"]);
    assert_eq!(String::from_utf8_lossy(&missing.stdout).trim(), "3");

    let err = gearsweep()
        .args(["reduce", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!err.status.success());
    assert!(String::from_utf8_lossy(&err.stderr).contains("--partial"));

    let r = gearsweep()
        .args([
            "sweep",
            &file,
            "--out",
            out.to_str().unwrap(),
            "--no-plot",
            "--resume",
        ])
        .output()
        .unwrap();
    assert!(r.status.success());
    let msg = String::from_utf8_lossy(&r.stderr);
    assert!(msg.contains("1 units computed"), "{msg}");
    assert!(msg.contains("2 stale temporary files removed"), "{msg}");
    assert!(msg.contains("1 invalid chunks recomputed"), "{msg}");
    assert!(!stale.exists() && !stale_local.exists());
    assert_same_datasets(&results_of(&reference), &results_of(&out));
}

#[test]
fn another_sweeps_directory_is_refused_and_resume_is_asked_for() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let other = write_file(
        tmp.path(),
        "other.toml",
        &SMALL.replace("omega_step = 0.1", "omega_step = 0.2"),
    );
    let out = tmp.path().join("r");
    sweep(&file, &out, &[]);
    let e = gearsweep()
        .args(["sweep", &other, "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!e.status.success());
    let msg = String::from_utf8_lossy(&e.stderr);
    assert!(msg.contains("another sweep"), "{msg}");
    let e = gearsweep()
        .args(["sweep", &file, "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!e.status.success());
    assert!(String::from_utf8_lossy(&e.stderr).contains("--resume"));
    // --resume on a complete sweep computes nothing and re-reduces
    let r = gearsweep()
        .args([
            "sweep",
            &file,
            "--out",
            out.to_str().unwrap(),
            "--resume",
            "--no-plot",
        ])
        .output()
        .unwrap();
    assert!(r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("0 units computed"));
}

#[test]
fn plan_json_lists_every_unit() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let out = run_ok(&["plan", &file, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["omega_points"], 23);
    let units = v["units"].as_array().unwrap();
    assert_eq!(units.len(), 12);
    assert_eq!(units[6]["branch"], "down");
    assert!((units[6]["omega_first"].as_f64().unwrap() - 2.7).abs() < 1e-12);
    let points: u64 = units.iter().map(|u| u["points"].as_u64().unwrap()).sum();
    assert_eq!(points, 46);
}

#[test]
fn plot_writes_a_bifurcation_png() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let out = tmp.path().join("r");
    run_ok(&["sweep", &file, "--out", out.to_str().unwrap()]);
    let png = out.join("bifurcation.png");
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    let other = tmp.path().join("b.png");
    run_ok(&[
        "plot",
        out.to_str().unwrap(),
        "--out",
        other.to_str().unwrap(),
    ]);
    assert!(other.exists());
}

#[test]
fn two_processes_given_the_same_unit_leave_one_valid_chunk() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "small.toml", SMALL);
    let out = tmp.path().join("race");
    // --dry-run plans the sweep into the directory and prints the scripts, submitting nothing
    let dry = run_ok(&[
        "slurm",
        "submit",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--dry-run",
    ]);
    let text = String::from_utf8_lossy(&dry.stdout);
    assert!(
        text.contains("#SBATCH --time") && text.contains("sbatch --parsable --array=0-11"),
        "{text}"
    );
    assert!(text.contains("--dependency=afterany:"), "{text}");
    let dir = out.to_str().unwrap();
    let spawn = || {
        gearsweep()
            .args(["run-unit", dir, "--unit", "2"])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success() && b.status.success());
    let both = format!(
        "{}{}",
        String::from_utf8_lossy(&a.stderr),
        String::from_utf8_lossy(&b.stderr)
    );
    // each either won, lost the race, or found the unit already done
    assert!(both.contains("1 written"), "{both}");
    let status = run_ok(&["status", dir]);
    assert!(String::from_utf8_lossy(&status.stdout).contains("1 done"));
    let again = run_ok(&["run-unit", dir, "--unit", "2"]);
    assert!(String::from_utf8_lossy(&again.stderr).contains("unit 2 already done"));
    let bad = gearsweep()
        .args(["run-unit", dir, "--unit", "99"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("the plan has 12 units"));
}
