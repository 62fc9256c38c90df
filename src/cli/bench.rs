//! `gearsweep bench [--section NAME]…`: parse the section names and run them through the
//! library's measurement harness ([`crate::bench`]).

use super::UsageError;
use clap::Args;

/// Arguments of `gearsweep bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Run only these sections (repeatable); all when absent.
    #[arg(long = "section", value_name = "NAME")]
    sections: Vec<String>,
}

/// Run `gearsweep bench`: an unknown section name is an input error (exit code 2).
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let known = crate::bench::SECTIONS;
    if let Some(name) = args
        .sections
        .iter()
        .find(|n| !known.iter().any(|s| s.name == n.as_str()))
    {
        let names: Vec<&str> = known.iter().map(|s| s.name).collect();
        return Err(UsageError(format!(
            "unknown section {name:?}; sections: {}",
            names.join(", ")
        ))
        .into());
    }
    crate::bench::run(&args.sections)
}
