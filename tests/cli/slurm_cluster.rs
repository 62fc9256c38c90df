//! A sweep on a real SLURM: submitted as an array of at least 4 tasks plus a reducer, one
//! running task cancelled, the missing unit resubmitted, and the merged results.h5 compared
//! dataset for dataset with the workstation sweep of the same file — an ordinary sweep and a
//! basin sweep (`[basins]`: units of Ω segments × blocks of initial conditions).
//!
//! Needs `sbatch` (CI starts a one-node cluster with scripts/slurm/local-cluster.sh up and
//! sets GEARSWEEP_EXPECT_SLURM=1, so a missing SLURM fails there). Elsewhere, without SLURM,
//! the test prints that it was skipped.

use crate::common::*;
use std::process::Command;
use std::time::{Duration, Instant};

/// Four units (continuation, one branch) slow enough to cancel one while it runs: 20 000
/// transient periods per Ω make a unit about 1.2 s (measured; at the default 200 a unit took
/// 0.05 s, and a cancel sent when squeue showed the task running once came after it had
/// written its chunk: CI failed with nothing missing).
const CLUSTER_SWEEP: &str = r#"
name = "cluster"
[sweep]
omega_min = 0.8
omega_max = 2.3
omega_step = 0.1
mode = "continuation"
direction = "up"
segment_len = 4
[dynamics.record]
transient_min_periods = 20000
transient_max_periods = 20000
"#;

/// Six units (two Ω segments × three blocks of 12 initial conditions), each run to its end
/// (`early_stop = false`) so that a unit lasts about a second.
const CLUSTER_BASINS: &str = r#"
name = "cluster-basins"
[dynamics]
f_m = 0.05
[sweep]
omega_min = 0.60
omega_max = 0.63
omega_step = 0.01
segment_len = 2
[basins]
points = [6, 6]
block = 12
early_stop = false
"#;

fn have(cmd: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {cmd}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn squeue(jobs: &str, states: &str) -> Vec<String> {
    let out = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i", "-t", states, "-j", jobs])
        .output()
        .expect("squeue");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

fn wait_until_gone(jobs: &str, limit: Duration) {
    let start = Instant::now();
    while !squeue(jobs, "PD,R,CG,CF,S,RQ,RF,RS,SI,SO").is_empty() {
        assert!(
            start.elapsed() < limit,
            "jobs {jobs} still queued after {limit:?}"
        );
        std::thread::sleep(Duration::from_millis(300));
    }
}

fn job_ids(stdout: &[u8]) -> (String, String) {
    let text = String::from_utf8_lossy(stdout);
    let words: Vec<&str> = text.split_whitespace().collect();
    let after = |w: &str| {
        let i = words
            .iter()
            .position(|x| *x == w)
            .expect("job id in output");
        words[i + 1].to_string()
    };
    let array = after("job");
    let i = words.iter().position(|x| *x == "reducer").unwrap();
    (array, words[i + 2].to_string())
}

#[test]
fn a_sweep_survives_a_cancelled_task_on_a_real_slurm() {
    if slurm_answers() {
        survives_a_cancelled_task(CLUSTER_SWEEP, "bifurcation.png");
        survives_a_cancelled_task(CLUSTER_BASINS, "basins.png");
    }
}

/// Whether a SLURM answers here; without one, CI (GEARSWEEP_EXPECT_SLURM) fails, elsewhere the
/// test says it was skipped.
fn slurm_answers() -> bool {
    let up = have("sbatch")
        && Command::new("sinfo")
            .arg("-h")
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false);
    if !up {
        assert!(
            std::env::var_os("GEARSWEEP_EXPECT_SLURM").is_none(),
            "GEARSWEEP_EXPECT_SLURM is set but no SLURM answers (sbatch missing or sinfo fails)"
        );
        eprintln!("SKIPPED: no SLURM answers here (sbatch not found or sinfo fails); run scripts/slurm/local-cluster.sh up to test against one");
    }
    up
}

/// Submit `sweep`, cancel a running task, resubmit what is missing, and compare with the
/// workstation run; the reducer draws `figure`.
fn survives_a_cancelled_task(sweep: &str, figure: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let file = write_file(tmp.path(), "cluster.toml", sweep);
    let local = tmp.path().join("workstation");
    run_ok(&[
        "sweep",
        &file,
        "--out",
        local.to_str().unwrap(),
        "--no-plot",
    ]);

    let out = tmp.path().join("cluster");
    let mut submit = vec!["slurm", "submit", &file, "--out", out.to_str().unwrap()];
    let partition = std::env::var("GEARSWEEP_SLURM_PARTITION").ok();
    if let Some(p) = &partition {
        submit.extend(["--partition", p]);
    }
    let s = run_ok(&submit);
    let (array, reducer) = job_ids(&s.stdout);
    let tasks = run_ok(&["plan", &file, "--json"]);
    let plan: serde_json::Value = serde_json::from_slice(&tasks.stdout).unwrap();
    assert!(plan["units"].as_array().unwrap().len() >= 4);

    // cancel the first task seen running
    let start = Instant::now();
    let victim = loop {
        if let Some(t) = squeue(&array, "R").first() {
            break t.clone();
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no array task started"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(Command::new("scancel")
        .arg(&victim)
        .status()
        .unwrap()
        .success());
    wait_until_gone(&format!("{array},{reducer}"), Duration::from_secs(300));

    let missing = run_ok(&["status", out.to_str().unwrap(), "--missing"]);
    let missing = String::from_utf8_lossy(&missing.stdout).trim().to_string();
    assert!(
        !missing.is_empty(),
        "the cancelled task {victim} left nothing missing"
    );
    assert!(
        !results_of(&out).exists(),
        "the reducer merged an incomplete sweep"
    );

    let mut resubmit = vec!["slurm", "resubmit", out.to_str().unwrap()];
    if let Some(p) = &partition {
        resubmit.extend(["--partition", p]);
    }
    let r = run_ok(&resubmit);
    let (array2, reducer2) = job_ids(&r.stdout);
    wait_until_gone(&format!("{array2},{reducer2}"), Duration::from_secs(300));
    let status = run_ok(&["status", out.to_str().unwrap()]);
    let st = String::from_utf8_lossy(&status.stdout);
    assert!(
        st.contains("0 missing") && st.contains("results.h5 up to date"),
        "{st}"
    );
    assert_same_datasets(&results_of(&local), &results_of(&out));
    assert!(out.join(figure).exists(), "the reducer drew no {figure}");
}
