//! `gearsweep bench --section scale`: plan, run and reduce a large, cheap sweep (one transient
//! period, two recorded periods, no Floquet) in a temporary directory, and print for each
//! phase the wall time, the peak resident memory of the phase (VmHWM of /proc/self/status,
//! reset between phases through /proc/self/clear_refs; in brackets above the resident memory
//! the phase started from) and the bytes on disk; then `status`,
//! the compression ratio of `results.h5` and the two read patterns of its layout.
//!
//! Size: `GEARSWEEP_BENCH_SCALE_OMEGA` Ω points (default 100 000), units of
//! `GEARSWEEP_BENCH_SCALE_UNIT` Ω points (default 1000), one worker thread.

use crate::io::storage;
use crate::sweep::{self, reduce, Plan, PrepareOptions, Progress, RunOptions};
use std::path::Path;
use std::time::Instant;

struct Quiet;

impl Progress for Quiet {
    fn start(&self, _: usize, _: usize) {}
    fn point(&self) {}
    fn unit_written(&self, _: usize) {}
}

/// The cheap sweep: `n` Ω points over 0.40–2.80 in units of `unit` points.
fn sweep_text(n: usize, unit: usize) -> String {
    format!(
        "name = \"bench-scale\"\n[sweep]\nomega_min = 0.4\nomega_max = 2.8\n\
         omega_step = {}\nsegment_len = {unit}\n[dynamics.record]\n\
         transient_min_periods = 1\ntransient_max_periods = 1\nrecorded_periods = 2\n\
         n_max = 1\nlle_blocks = 2\nsamples_per_period = 4\nfloquet = false\n",
        2.4 / (n - 1) as f64
    )
}

/// A field of /proc/self/status in MB (`VmHWM`, `VmRSS`; None where /proc is not Linux's).
fn status_mb(field: &str) -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Reset the peak to the current resident memory (Linux ≥ 4.0; ignored elsewhere) and
/// return the resident memory the phase starts from, MB.
fn reset_peak() -> Option<f64> {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
    status_mb("VmRSS:")
}

fn dir_bytes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .map(|it| {
            it.filter_map(|e| e.ok()?.metadata().ok())
                .filter(|m| m.is_file())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0)
}

fn mb(bytes: u64) -> f64 {
    bytes as f64 / 1e6
}

fn phase_line(name: &str, t: Instant, start_mb: Option<f64>, extra: &str) {
    let peak = match (status_mb("VmHWM:"), start_mb) {
        (Some(p), Some(s)) => format!("{p:.0} MB (+{:.0} MB)", p - s),
        _ => "n/a".into(),
    };
    println!(
        "{name:>7}: {:8.2} s, peak memory {peak}{extra}",
        t.elapsed().as_secs_f64()
    );
}

/// Run the section.
pub fn scale() -> anyhow::Result<()> {
    let n = super::env::value("GEARSWEEP_BENCH_SCALE_OMEGA", 100_000)?.max(2);
    let unit = super::env::value("GEARSWEEP_BENCH_SCALE_UNIT", 1000)?.max(1);
    let tmp = std::env::temp_dir().join(format!("gearsweep-scale-{}", std::process::id()));
    std::fs::create_dir_all(&tmp)?;
    let result = measure(&tmp, n, unit);
    std::fs::remove_dir_all(&tmp)?;
    result
}

fn measure(tmp: &Path, n: usize, unit: usize) -> anyhow::Result<()> {
    let file = tmp.join("bench-scale.toml");
    std::fs::write(&file, sweep_text(n, unit))?;
    let dir = crate::sweep::ResultsDir::new(&tmp.join("out"))
        .with_job_check(crate::sweep::slurm::job_alive);
    let start = reset_peak();
    let t = Instant::now();
    let loaded = crate::config::load(&file, &[])?;
    let plan = Plan::new(&loaded)?;
    phase_line(
        "plan",
        t,
        start,
        &format!(
            ", {} Ω points in {} units",
            plan.total_points,
            plan.units.len()
        ),
    );
    run_and_reduce(&dir, &plan)?;
    status_and_reads(&dir, &plan)
}

fn run_and_reduce(dir: &crate::sweep::ResultsDir, plan: &Plan) -> anyhow::Result<()> {
    let opts = RunOptions {
        threads: 1,
        prepare: PrepareOptions::default(),
    };
    let start = reset_peak();
    let t = Instant::now();
    let (plan, summary) = sweep::run(dir, plan, opts, &Quiet)?;
    let chunks = dir_bytes(&dir.chunks_dir());
    phase_line(
        "run",
        t,
        start,
        &format!(
            ", {:.0} Ω/s, chunks {:.1} MB ({:.0} B per Ω)",
            summary.points as f64 / summary.wall_seconds.max(1e-9),
            mb(chunks),
            chunks as f64 / summary.points.max(1) as f64
        ),
    );
    let start = reset_peak();
    let t = Instant::now();
    let r = reduce::reduce(dir, &plan, reduce::ReduceOptions::default())?;
    let bytes = std::fs::metadata(&r.path)?.len();
    phase_line(
        "reduce",
        t,
        start,
        &format!(
            ", results.h5 {:.1} MB ({:.0} B per Ω)",
            mb(bytes),
            bytes as f64 / plan.total_points.max(1) as f64
        ),
    );
    Ok(())
}

fn status_and_reads(dir: &crate::sweep::ResultsDir, plan: &Plan) -> anyhow::Result<()> {
    let t = Instant::now();
    let states = dir.unit_states_quick(plan);
    println!(
        " status: {:8.3} s for {} units (directory listing + superblock check)",
        t.elapsed().as_secs_f64(),
        states.len()
    );
    let path = dir.results_path();
    let report = storage::storage_report(&path)?;
    let logical: u64 = report.iter().map(|d| d.logical_bytes).sum();
    let stored: u64 = report.iter().map(|d| d.stored_bytes).sum();
    println!(
        "  ratio: datasets {:.1} MB logical, {:.1} MB stored: {:.2}x",
        mb(logical),
        mb(stored),
        logical as f64 / stored.max(1) as f64
    );
    let t = Instant::now();
    let codes = storage::read_class_map(&path, 0)?;
    println!(
        "   read: /class of one grid point ({codes} codes) in {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    let t = Instant::now();
    let coords = storage::read_poincare_at(&path, 0, 0, plan.n_omega() / 2)?;
    println!(
        "   read: /poincare of one Ω ({coords} values) in {:.1} ms",
        t.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
