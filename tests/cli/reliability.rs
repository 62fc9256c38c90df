//! Nothing stale, nothing silent (issue 14): every item a hostile user found, as a test that
//! failed before the fix. Builds are played with `GEARSWEEP_BUILD_ID` (the build identity
//! that keys caches and sweep identities).

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// Three P-1 Ω of the seed model, tooth-only: a sweep of about a second.
const SMALL: &str = "name = \"small\"\n[sweep]\nomega_min = 0.8\nomega_max = 1.6\nomega_step = 0.4\nsegment_len = 1\n";

fn run(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = gearsweep();
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("spawn gearsweep")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn small_sweep(dir: &Path, out: &str, env: &[(&str, &str)], extra: &[&str]) -> Output {
    let file = write_file(dir, "small.toml", SMALL);
    let mut args = vec!["sweep", file.as_str(), "--out", out, "--no-plot"];
    args.extend_from_slice(extra);
    run(&args, env)
}

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

/// Exit 2 (bad input) with a message naming `key`.
fn refused_naming(o: &Output, key: &str) {
    assert_eq!(
        code(o),
        2,
        "expected exit 2, got {:?}: {}",
        o.status,
        stderr(o)
    );
    assert!(
        stderr(o).contains(key),
        "message does not name {key}: {}",
        stderr(o)
    );
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
}

#[test]
fn a_cache_entry_of_another_build_or_damaged_is_recomputed() {
    let tmp = tempfile::tempdir().unwrap();
    let cache = tmp.path().join("cache");
    let file = write_file(
        tmp.path(),
        "c.toml",
        "name = \"c\"\n[chain]\nvariant = \"isothermal\"\ntable_nodes_per_side = 3\ntable_load_nodes = 2\n",
    );
    let outcome = |build: &str| {
        let o = run(
            &["chain", &file, "--out", cache.to_str().unwrap(), "--json"],
            &[("GEARSWEEP_BUILD_ID", build)],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
        v["cache"].as_str().unwrap().to_string()
    };
    assert_eq!(outcome("build-a"), "miss");
    assert_eq!(outcome("build-a"), "hit");
    assert_eq!(
        outcome("build-b"),
        "miss",
        "an entry of build-a was used by build-b"
    );
    // flip bytes in the middle of every entry: recomputed, not used
    for e in std::fs::read_dir(&cache).unwrap().flatten() {
        let mut bytes = std::fs::read(e.path()).unwrap();
        let mid = bytes.len() / 2;
        for b in &mut bytes[mid..mid + 8] {
            *b ^= 0x5a;
        }
        std::fs::write(e.path(), bytes).unwrap();
    }
    assert_eq!(outcome("build-b"), "miss", "a damaged entry was used");
    assert_eq!(outcome("build-b"), "hit");
}

#[test]
fn resume_of_another_build_is_refused_naming_both() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    let o = small_sweep(
        tmp.path(),
        out_s,
        &[("GEARSWEEP_BUILD_ID", "old-build-1")],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = small_sweep(tmp.path(), out_s, &[], &["--resume"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("another build") && e.contains("old-build-1"),
        "{e}"
    );
    assert!(
        e.contains("this is build ") && e.contains("--allow-other-build"),
        "{e}"
    );
    let o = small_sweep(tmp.path(), out_s, &[], &["--resume", "--allow-other-build"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // run-unit (what a SLURM task runs) refuses too
    let o = run(&["run-unit", out_s, "--unit", "0"], &[]);
    assert!(
        !o.status.success() && stderr(&o).contains("old-build-1"),
        "{}",
        stderr(&o)
    );
}

/// A directory planned by older code whose plan this build makes differently (after an
/// upgrade that added a key, say; played here by a plan of another build that does not
/// replan to itself) is refused as another build's, with --fresh as the way on, not as a
/// damaged plan.
#[test]
fn a_plan_of_older_code_is_refused_as_another_build_not_as_damaged() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    let old = [("GEARSWEEP_BUILD_ID", "old-build-2")];
    assert!(small_sweep(tmp.path(), out_s, &old, &[]).status.success());
    let plan_path = out.join("plan.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan_path).unwrap()).unwrap();
    v["omega"][1] = serde_json::json!(1.2000001);
    std::fs::write(&plan_path, serde_json::to_string(&v).unwrap()).unwrap();
    let o = small_sweep(tmp.path(), out_s, &[], &["--resume"]);
    let e = stderr(&o);
    assert!(!o.status.success(), "{e}");
    assert!(
        e.contains("another build") && e.contains("old-build-2") && e.contains("--fresh"),
        "{e}"
    );
    assert!(!e.contains("edited or damaged"), "{e}");
    // the same edit under the build that planned it is damage
    let o = small_sweep(tmp.path(), out_s, &old, &["--resume"]);
    assert!(stderr(&o).contains("edited or damaged"), "{}", stderr(&o));
    let o = small_sweep(tmp.path(), out_s, &[], &["--fresh"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn counts_past_validation_are_refused_before_anything_is_allocated() {
    let tmp = tempfile::tempdir().unwrap();
    let seed = seed();
    refused_naming(
        &run(&["plan", &seed, "--set", "sweep.omega_step=1e-300"], &[]),
        "sweep.omega_step",
    );
    let out = tmp.path().join("r");
    let o = run(
        &[
            "sweep",
            &seed,
            "--set",
            "sweep.omega_step=1e-300",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    refused_naming(&o, "sweep.omega_step");
    assert!(
        !results_of(&out).exists(),
        "an empty results.h5 was written"
    );
    refused_naming(
        &run(
            &[
                "plan",
                &seed,
                "--set",
                "dynamics.record.recorded_periods=1000000000",
            ],
            &[],
        ),
        "dynamics.record.recorded_periods",
    );
    // a 1000 × 1000 grid: refused at once (it used to hang)
    let axis: Vec<String> = (0..1000)
        .map(|i| format!("{}", 0.01 + i as f64 * 1e-5))
        .collect();
    let text = format!(
        "name = \"g\"\n[grid]\n\"dynamics.f_m\" = [{}]\n\"dynamics.zeta_m\" = [{}]\n",
        axis.join(", "),
        axis.join(", ")
    );
    let big = write_file(tmp.path(), "big.toml", &text);
    let start = std::time::Instant::now();
    refused_naming(&run(&["plan", &big], &[]), "grid.dynamics");
    assert!(
        start.elapsed().as_secs() < 30,
        "planning a huge grid took {:?}",
        start.elapsed()
    );
}

#[test]
fn the_omega_grid_never_passes_omega_max_and_says_where_it_ends() {
    let o = run(
        &["plan", &seed(), "--set", "sweep.omega_step=0.25", "--json"],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    let last = v["units"][0]["omega_last"].as_f64().unwrap();
    assert!(last <= 2.8 && (last - 2.65).abs() < 1e-12, "last Ω {last}");
    assert!(v["note"].as_str().unwrap().contains("ends at 2.65"), "{v}");
    // and the default grid still reaches 2.80 exactly
    let o = run(&["plan", &seed(), "--json"], &[]);
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(v["omega_points"], 241);
    assert!(v["note"].is_null());
}

#[test]
fn bad_values_are_named_errors() {
    let seed = seed();
    for (set, key) in [
        (
            "lubricant.roelands_ln_inv_eta_inf=nan",
            "lubricant.roelands_ln_inv_eta_inf",
        ),
        ("dynamics.f_m=inf", "dynamics.f_m"),
        ("name=\"..\"", "name"),
        ("name=\".hidden\"", "name"),
        ("dynamics.f_a=1e300", "dynamics.f_a"),
        ("tehl.film_layers=12", "tehl.film_layers"),
    ] {
        refused_naming(&run(&["plan", &seed, "--set", set], &[]), key);
    }
    // an explicit stiffness that is not positive
    refused_naming(
        &run(
            &[
                "plan",
                &seed,
                "--set",
                "dynamics.coefficients=explicit",
                "--set",
                "dynamics.explicit.kbar.a0=-0.5",
            ],
            &[],
        ),
        "dynamics.explicit.kbar",
    );
    let tmp = tempfile::tempdir().unwrap();
    let o = small_sweep(
        tmp.path(),
        tmp.path().join("r").to_str().unwrap(),
        &[],
        &["--threads", "10000"],
    );
    assert!(
        !o.status.success() && stderr(&o).contains("--threads 10000"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn one_point_commands_refuse_a_grid_without_point() {
    let quick = format!("{}/sweeps/seed-quick.toml", env!("CARGO_MANIFEST_DIR"));
    let o = run(&["orbit", &quick, "--omega", "1"], &[]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--point 3") && stderr(&o).contains("dynamics.f_m=0.1"),
        "{}",
        stderr(&o)
    );
    let o = run(&["mesh", &quick], &[]);
    assert_eq!(code(&o), 2);
    let o = run(
        &[
            "mesh",
            &quick,
            "--point",
            "chain.variant=thermal,dynamics.f_m=0.1",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["mesh", &quick, "--point", "9"], &[]);
    assert_eq!(code(&o), 2);
}

fn chunk(out: &Path, unit: usize) -> PathBuf {
    out.join("chunks").join(format!("unit-{unit:06}.h5"))
}

#[test]
fn a_changed_float_in_a_chunk_is_caught_and_recomputed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    assert!(small_sweep(tmp.path(), out_s, &[], &[]).status.success());
    let reference = tmp.path().join("reference.h5");
    std::fs::copy(results_of(&out), &reference).unwrap();
    for name in ["lle_per_tau", "poincare"] {
        {
            let f = hdf5::File::open_rw(chunk(&out, 1)).unwrap();
            let ds = f.dataset(name).unwrap();
            let mut v = ds.read_raw::<f64>().unwrap();
            v[0] *= 1.0 + 1e-12;
            ds.write_raw(&v).unwrap();
        }
        let o = run(&["status", out_s, "--verify"], &[]);
        assert!(
            stdout(&o).contains("1 invalid") && stdout(&o).contains("checksum"),
            "{}",
            stdout(&o)
        );
        let o = run(&["reduce", out_s, "--full"], &[]);
        assert!(
            !o.status.success() && stderr(&o).contains("checksum"),
            "{}",
            stderr(&o)
        );
        assert!(small_sweep(tmp.path(), out_s, &[], &["--resume"])
            .status
            .success());
        assert_same_datasets(&reference, &results_of(&out));
    }
}

#[test]
fn chunks_of_one_grid_point_with_other_coefficients_are_refused() {
    use gearsweep::io::chunk::{read_chunk, write_chunk, ChunkData, RunFacts};
    use gearsweep::sweep::ResultsDir;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    assert!(small_sweep(tmp.path(), out.to_str().unwrap(), &[], &[])
        .status
        .success());
    let dir = ResultsDir::new(&out);
    let plan = dir.load_plan().unwrap();
    let path = chunk(&out, 2);
    let c = read_chunk(&path, &ResultsDir::expected_meta(&plan, 2), &plan.omega).unwrap();
    // a valid chunk (own checksum) computed with a different stiffness
    let mut coefficients = c.coefficients.clone();
    coefficients.kbar.a0 *= 0.99;
    let orbits = {
        use gearsweep::config::SweepFile;
        use gearsweep::dynamics::{initial_state, run_orbit, Model, OrbitSettings};
        let s = SweepFile::from_toml_str(SMALL).unwrap();
        let m = Model::new(&coefficients, &s.dynamics);
        vec![run_orbit(
            &m,
            &OrbitSettings::from_config(&s.dynamics),
            1.6,
            &initial_state(&s.dynamics),
        )]
    };
    std::fs::remove_file(&path).unwrap();
    let data = ChunkData {
        meta: ResultsDir::expected_meta(&plan, 2),
        coefficients,
        orbits,
        flash: Vec::new(),
        facts: RunFacts {
            wall_seconds: 0.0,
            threads: 1,
        },
    };
    assert!(write_chunk(&path, &data).unwrap());
    // The chunk was written in this process. HDF5 opens files without O_CLOEXEC, so a
    // `gearsweep` child that another test thread forks while the file is open inherits the
    // descriptor and its lock. The reducer then failed to lock the chunk (errno 11, seen once
    // in CI). Only this reader runs without file locking: the other holder never writes.
    let o = run(
        &["reduce", out.to_str().unwrap(), "--full"],
        &[("HDF5_USE_FILE_LOCKING", "FALSE")],
    );
    assert!(!o.status.success(), "mixed coefficients were merged");
    assert!(
        stderr(&o).contains("other model coefficients"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn an_edited_or_shortened_plan_is_refused_with_a_recovery_hint() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    assert!(small_sweep(tmp.path(), out_s, &[], &[]).status.success());
    let plan_path = out.join("plan.json");
    let original = std::fs::read_to_string(&plan_path).unwrap();
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 4] = [
        ("an Ω value", |p| {
            p["omega"][1] = serde_json::json!(1.2000001)
        }),
        ("a shortened Ω list", |p| {
            p["omega"].as_array_mut().unwrap().pop();
        }),
        ("a shortened branch list", |p| {
            p["branches"].as_array_mut().unwrap().clear();
        }),
        ("the sweep text", |p| {
            let t = p["sweep_text"].as_str().unwrap().replace("0.8", "0.7");
            p["sweep_text"] = serde_json::json!(t);
        }),
    ];
    for (what, edit) in edits {
        let mut v: serde_json::Value = serde_json::from_str(&original).unwrap();
        edit(&mut v);
        std::fs::write(&plan_path, serde_json::to_string(&v).unwrap()).unwrap();
        for args in [vec!["status", out_s], vec!["reduce", out_s]] {
            let o = run(&args, &[]);
            assert!(
                !o.status.success(),
                "{what}: {args:?} accepted an edited plan"
            );
            assert!(!stderr(&o).contains("panicked"), "{what}: {}", stderr(&o));
            assert!(
                stderr(&o).contains("Delete it and rerun"),
                "{what}: {}",
                stderr(&o)
            );
        }
    }
    // the hint works: without the plan, a resume re-plans and keeps the chunks
    std::fs::remove_file(&plan_path).unwrap();
    let o = small_sweep(tmp.path(), out_s, &[], &["--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("0 units computed, 3 already done"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn two_different_sweeps_on_one_empty_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let a = write_file(tmp.path(), "a.toml", SMALL);
    let b = write_file(
        tmp.path(),
        "b.toml",
        &SMALL
            .replace("\"small\"", "\"other\"")
            .replace("0.4", "0.2"),
    );
    for attempt in 0..4 {
        let out = tmp.path().join(format!("shared-{attempt}"));
        let spawn = |f: &str| {
            gearsweep()
                .args(["sweep", f, "--out", out.to_str().unwrap(), "--no-plot"])
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (pa, pb) = (spawn(&a), spawn(&b));
        let (oa, ob) = (
            pa.wait_with_output().unwrap(),
            pb.wait_with_output().unwrap(),
        );
        let wins = [&oa, &ob].iter().filter(|o| o.status.success()).count();
        assert_eq!(
            wins,
            1,
            "attempt {attempt}: both or neither won:\n{}\n{}",
            stderr(&oa),
            stderr(&ob)
        );
        let (winner, loser) = if oa.status.success() {
            ("small", &ob)
        } else {
            ("other", &oa)
        };
        assert!(stderr(loser).contains("another sweep"), "{}", stderr(loser));
        let f = hdf5::File::open(results_of(&out)).unwrap();
        let name: hdf5::types::VarLenUnicode = f.attr("sweep_name").unwrap().read_scalar().unwrap();
        assert_eq!(
            name.as_str(),
            winner,
            "attempt {attempt}: results.h5 reports the loser"
        );
    }
}

#[test]
fn a_closed_pipe_ends_the_output_without_a_panic() {
    let full = format!("{}/sweeps/seed-full.toml", env!("CARGO_MANIFEST_DIR"));
    let mut child = gearsweep()
        .args(["plan", &full])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    use std::io::Read;
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then closed
    let o = child.wait_with_output().unwrap();
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert_ne!(o.status.code(), Some(101));
}

#[test]
fn stale_temporaries_are_removed_and_status_checks_results_against_chunks() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let out_s = out.to_str().unwrap();
    assert!(small_sweep(tmp.path(), out_s, &[], &[]).status.success());
    let o = run(&["status", out_s], &[]);
    assert!(
        stdout(&o).contains("results.h5 up to date (3 units merged)"),
        "{}",
        stdout(&o)
    );
    // a temporary of a dead reducer on this host
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .replace('-', "_");
    let stale = out.join(format!(".tmp-{host}-4000000-0-results.h5"));
    std::fs::write(&stale, b"partial").unwrap();
    assert!(run(&["reduce", out_s], &[]).status.success());
    assert!(!stale.exists(), "reduce left a stale temporary");
    std::fs::remove_file(chunk(&out, 0)).unwrap();
    let o = run(&["status", out_s], &[]);
    assert!(
        stdout(&o).contains("results.h5 is stale (3 units merged, 2 done now)"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn a_full_disk_stops_the_sweep_and_clears_its_markers() {
    let mnt = tempfile::tempdir().unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1200k", "tmpfs"])
        .arg(mnt.path())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!(
            "SKIPPED: cannot mount a tmpfs here (needs root); the full-disk test did not run"
        );
        return;
    }
    struct Unmount<'a>(&'a Path);
    impl Drop for Unmount<'_> {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(self.0).status();
        }
    }
    let _guard = Unmount(mnt.path());
    let out = mnt.path().join("r");
    // 40 units of one Ω each, 200 recorded points: about 10 kB a chunk
    let text = "name = \"full\"\n[sweep]\nomega_min = 1.0\nomega_max = 1.39\nomega_step = 0.01\nsegment_len = 1\n[dynamics.record]\nrecorded_periods = 200\ntransient_max_periods = 400\n";
    let file = write_file(mnt.path(), "full.toml", text);
    let child = gearsweep()
        .args([
            "sweep",
            &file,
            "--out",
            out.to_str().unwrap(),
            "--no-plot",
            "--threads",
            "1",
        ])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // fill the disk once the first chunk is there
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while !chunk(&out, 0).exists() && std::time::Instant::now() < deadline {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let _ = Command::new("dd")
        .args(["if=/dev/zero", "bs=4k"])
        .arg(format!("of={}", mnt.path().join("filler").display()))
        .stderr(Stdio::null())
        .status();
    let o = child.wait_with_output().unwrap();
    eprintln!("full-disk sweep said: {}", stderr(&o));
    assert!(
        !o.status.success(),
        "the sweep claimed success on a full disk"
    );
    let chunks = std::fs::read_dir(out.join("chunks")).unwrap().count();
    assert!(
        chunks < 40,
        "the workers ran on to the end ({chunks} chunks)"
    );
    let markers = std::fs::read_dir(out.join("running"))
        .map(|d| d.count())
        .unwrap_or(0);
    assert_eq!(markers, 0, "running markers left behind: {}", stderr(&o));
    let temps = std::fs::read_dir(out.join("chunks"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(".tmp-"))
        .count();
    assert_eq!(temps, 0, "temporaries left behind");
}

// ---- kills at any instant (issue 26): a file committed by rename is the old one, absent or
// the complete new one, read whole by h5py, whatever instant a process is killed at ----

/// The signals a user or a scheduler ends a process with.
const SIGNALS: [(i32, &str); 3] = [
    (libc::SIGTERM, "SIGTERM"),
    (libc::SIGINT, "SIGINT"),
    (libc::SIGKILL, "SIGKILL"),
];

/// Instants spread over `run` (a little past its end), one per kill.
const KILLS: usize = 18;

/// Spawn gearsweep with `args`, send `signal` after `after`; true if it was still running.
fn kill_after(args: &[&str], after: std::time::Duration, signal: i32) -> bool {
    let mut child = gearsweep()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let running = child.try_wait().unwrap().is_none();
    if running {
        // SAFETY: kill(2) on our own child's pid, which has not been reaped yet.
        unsafe {
            libc::kill(child.id() as i32, signal);
        }
    }
    let _ = child.wait();
    running
}

/// Spawn gearsweep with `args` and the test hook that holds it right after it commits a file
/// named `name`; SIGKILL it there.
fn kill_right_after_commit(args: &[&str], name: &str) {
    use std::io::BufRead;
    let mut child = gearsweep()
        .args(args)
        .env(gearsweep::durable::HOLD_AFTER_COMMIT_ENV, name)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let err = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut said = Vec::new();
    for line in err.lines() {
        let line = line.unwrap();
        if line.contains(gearsweep::durable::HOLD_AFTER_COMMIT_SAYS) {
            child.kill().unwrap(); // SIGKILL
            let _ = child.wait();
            return;
        }
        said.push(line);
    }
    let _ = child.wait();
    panic!("{args:?} never committed {name}: {}", said.join("\n"));
}

/// Time of one uninterrupted run of `args`.
fn timed(args: &[&str]) -> std::time::Duration {
    let t = std::time::Instant::now();
    run_ok(args);
    t.elapsed()
}

/// Read `path` whole with h5py; Err with what h5py said.
fn h5py_reads_whole(path: &Path) -> Result<(), String> {
    let script = format!("{}/tests/read_whole.py", env!("CARGO_MANIFEST_DIR"));
    let o = Command::new("python3")
        .arg(script)
        .arg(path)
        .output()
        .unwrap();
    if o.status.success() {
        Ok(())
    } else {
        Err(format!("{}{}", stdout(&o), stderr(&o)))
    }
}

/// After a kill: the file at `path` is absent, byte for byte `old`, or complete (read whole
/// by h5py and accepted by `complete`). Returns which.
fn old_absent_or_complete(
    path: &Path,
    old: Option<&[u8]>,
    complete: &dyn Fn() -> bool,
    what: &str,
) -> &'static str {
    let Ok(bytes) = std::fs::read(path) else {
        return "absent";
    };
    if old == Some(bytes.as_slice()) {
        return "old";
    }
    if let Err(e) = h5py_reads_whole(path) {
        panic!(
            "{what}: {} is damaged under its final name: {e}",
            path.display()
        );
    }
    assert!(
        complete(),
        "{what}: {} is not the complete new file",
        path.display()
    );
    "new"
}

/// A results directory of the 12-unit continuation sweep, with a `results.h5` that lacks
/// unit 3 (so an incremental reduce has one unit to add). Returns the directory and those
/// partial bytes.
fn partially_reduced(tmp: &Path) -> (PathBuf, Vec<u8>) {
    const BOTH: &str = "name = \"both\"\n[sweep]\nomega_min = 0.5\nomega_max = 2.7\n\
        omega_step = 0.1\nmode = \"continuation\"\ndirection = \"both\"\nsegment_len = 4\n";
    let file = write_file(tmp, "both.toml", BOTH);
    let out = tmp.join("r");
    let out_s = out.to_str().unwrap();
    run_ok(&["sweep", &file, "--out", out_s, "--no-plot"]);
    let aside = tmp.join("unit-3.h5");
    std::fs::rename(chunk(&out, 3), &aside).unwrap();
    run_ok(&["reduce", out_s, "--partial"]);
    std::fs::rename(&aside, chunk(&out, 3)).unwrap();
    let partial = std::fs::read(out.join("results.h5")).unwrap();
    (out, partial)
}

fn results_complete(out: &Path) -> bool {
    let o = run(&["status", out.to_str().unwrap(), "--verify"], &[]);
    stdout(&o).contains("results.h5 up to date (12 units merged, read whole)")
}

/// The file one command commits, and what it is before each run of the command.
struct Committed<'a> {
    /// The file.
    path: &'a Path,
    /// Its bytes before each run (None: absent).
    old: Option<&'a [u8]>,
    /// Whether the file there now is the complete new one (after h5py has read it whole).
    complete: &'a dyn Fn() -> bool,
}

impl Committed<'_> {
    /// Put the file back as it was before the command.
    fn reset(&self) {
        match self.old {
            Some(b) => std::fs::write(self.path, b).unwrap(),
            None => {
                let _ = std::fs::remove_file(self.path);
            }
        }
    }
}

/// Kill `args` at [`KILLS`] instants spread over an uninterrupted run (cycling through the
/// signals), then right after its commit of `file`; after each kill the file must be old,
/// absent or complete. Returns the kills that landed while it ran.
fn kill_series(args: &[&str], file: &Committed, name: &str) -> usize {
    // the shortest of three uninterrupted runs (the first may pay for a cold page cache)
    let run_time = (0..3)
        .map(|_| {
            file.reset();
            timed(args)
        })
        .min()
        .unwrap();
    let (mut seen, mut landed) = (std::collections::BTreeMap::new(), 0);
    for k in 0..KILLS {
        file.reset();
        let (signal, sig) = SIGNALS[k % 3];
        let at = run_time.mul_f64(1.2 * k as f64 / KILLS as f64);
        landed += usize::from(kill_after(args, at, signal));
        let what = format!("{args:?} killed by {sig} at {at:?}");
        let state = old_absent_or_complete(file.path, file.old, file.complete, &what);
        *seen.entry(state).or_insert(0) += 1;
    }
    // and right after the rename, the one instant a timer rarely hits
    file.reset();
    kill_right_after_commit(args, name);
    let what = format!("{args:?} killed right after its commit");
    let state = old_absent_or_complete(file.path, file.old, file.complete, &what);
    assert_eq!(state, "new", "{what}");
    eprintln!("{args:?}: {KILLS} kills, {landed} during the run: {seen:?}");
    landed
}

#[test]
fn a_reduce_killed_at_any_instant_leaves_the_old_results_absent_or_the_new() {
    if !python_with("h5py") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (out, partial) = partially_reduced(tmp.path());
    let out_s = out.to_str().unwrap();
    let results = out.join("results.h5");
    let file = Committed {
        path: &results,
        old: Some(&partial),
        complete: &|| results_complete(&out),
    };
    let landed = kill_series(&["reduce", out_s], &file, "results.h5")
        + kill_series(&["reduce", out_s, "--full"], &file, "results.h5");
    assert!(landed >= KILLS, "most kills came after the end: {landed}");
}

#[test]
fn a_unit_killed_at_any_instant_leaves_no_chunk_or_a_complete_one() {
    if !python_with("h5py") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let (out, _) = partially_reduced(tmp.path());
    let out_s = out.to_str().unwrap();
    let unit = chunk(&out, 5);
    let file = Committed {
        path: &unit,
        old: None,
        complete: &|| {
            stdout(&run(&["status", out_s, "--verify"], &[])).contains("12 done (verified)")
        },
    };
    kill_series(&["run-unit", out_s, "--unit", "5"], &file, "unit-000005.h5");
}

#[test]
fn a_continuation_killed_at_any_instant_leaves_no_file_or_a_complete_one() {
    if !python_with("h5py") {
        return;
    }
    const ONE_DOF: &str = "name = \"one\"\n[dynamics]\nmodel = \"1dof\"\n[sweep]\n\
        omega_min = 0.70\nomega_max = 0.90\nomega_step = 0.02\n";
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write_file(tmp.path(), "one.toml", ONE_DOF);
    let out = tmp.path().join("cont");
    let h5 = out.join("continuation.h5");
    let complete = || {
        let script = "import h5py,sys; f=h5py.File(sys.argv[1],'r'); \
            assert f.attrs['format']=='gearsweep-continuation-1' and len(f['branches'])>0";
        Command::new("python3")
            .args(["-c", script])
            .arg(&h5)
            .status()
            .is_ok_and(|s| s.success())
    };
    let file = Committed {
        path: &h5,
        old: None,
        complete: &complete,
    };
    let args = [
        "continue",
        &sweep,
        "--from",
        "0.7",
        "--to",
        "0.9",
        "--out",
        out.to_str().unwrap(),
    ];
    kill_series(&args, &file, "continuation.h5");
}

/// `results.h5` with `bytes` flipped at `offset`.
fn damage(path: &Path, offset: usize, bytes: usize) {
    let mut b = std::fs::read(path).unwrap();
    for x in &mut b[offset..offset + bytes] {
        *x ^= 0x5a;
    }
    std::fs::write(path, b).unwrap();
}

/// Where a byte string first occurs in a file.
fn find_bytes(path: &Path, what: &[u8]) -> usize {
    let b = std::fs::read(path).unwrap();
    b.windows(what.len())
        .position(|w| w == what)
        .unwrap_or_else(|| panic!("{} holds no {what:?}", path.display()))
}

#[test]
fn a_results_file_damaged_inside_is_reported_and_rebuilt() {
    let tmp = tempfile::tempdir().unwrap();
    let (out, _) = partially_reduced(tmp.path());
    let out_s = out.to_str().unwrap();
    run_ok(&["reduce", out_s]);
    let results = out.join("results.h5");
    let good = tmp.path().join("good.h5");
    std::fs::copy(&results, &good).unwrap();
    // the global heap of the string attributes (HDF5's "GCOL" collection), then the middle
    // of a chunk of deflated Poincaré points
    let heap = find_bytes(&good, b"GCOL");
    let points = {
        let f = hdf5::File::open(&good).unwrap();
        let c = f.dataset("poincare").unwrap().chunk_info(0).unwrap();
        (c.addr + c.size / 2) as usize
    };
    for (offset, object) in [(heap, "attribute"), (points, "/poincare")] {
        std::fs::copy(&good, &results).unwrap();
        damage(&results, offset, 8);
        let o = run(&["status", out_s, "--verify"], &[]);
        let said = stdout(&o);
        assert!(
            said.contains("is damaged") && said.contains(object),
            "{said}"
        );
        assert!(said.contains("run gearsweep reduce"), "{said}");
        let r = run(&["reduce", out_s], &[]);
        assert!(r.status.success(), "{}", stderr(&r));
        assert!(
            stderr(&r).contains("rebuilt from the chunks"),
            "{}",
            stderr(&r)
        );
        assert!(
            results_complete(&out),
            "{}",
            stdout(&run(&["status", out_s, "--verify"], &[]))
        );
        assert_same_datasets(&results, &good);
    }
}
