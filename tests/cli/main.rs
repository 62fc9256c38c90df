//! Tests that drive the `gearsweep` binary as users and schedulers do: the sweep engine,
//! its files and their guarantees (kills, resume, damage, SLURM), every subcommand's output and
//! errors, the golden results, the architecture's import rules.
//!
//! One test binary (`cargo test --test cli`); each module is one subject. Slow cases carry
//! `#[ignore = "slow tier"]` and run with `scripts/test.sh --slow` (CI runs both tiers).

#[path = "../common/mod.rs"]
mod common;

mod architecture;
mod basins;
mod boundaries_cli;
mod cli_mesh;
mod cli_tehl;
mod config_keys;
mod continuation_cli;
mod event_problems;
mod flash;
mod fuzz_sweep_files;
mod golden_classes;
mod golden_results;
mod live_keys;
mod model_refs;
mod orbit_cli;
mod readme;
mod reliability;
mod report_events;
mod results_h5py;
mod results_xarray;
mod scale;
mod slurm_cluster;
mod sweep_engine;
