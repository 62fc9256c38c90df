//! `gearsweep mesh FILE [--json] [--plot PNG]`.

use super::{print_json, OnePointArgs};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `gearsweep mesh`.
#[derive(Debug, Args)]
pub struct MeshArgs {
    #[command(flatten)]
    sweep: OnePointArgs,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Draw the mesh figure into this PNG file.
    #[arg(long, value_name = "PNG")]
    plot: Option<PathBuf>,
}

/// Run `gearsweep mesh`.
pub fn run(args: &MeshArgs) -> anyhow::Result<()> {
    let loaded = args.sweep.load(crate::config::live::Reader::Mesh)?;
    let report = crate::gear::MeshReport::new(&loaded.file)?;
    if let Some(png) = &args.plot {
        crate::plot::mesh::draw(&report, png)?;
        if !args.json {
            eprintln!("wrote {}", png.display());
        }
    }
    if args.json {
        print_json(&report)
    } else {
        println!("{}: {}", loaded.path.display(), loaded.file.name);
        print!("{report}");
        Ok(())
    }
}
