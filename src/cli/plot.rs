//! `gearsweep plot DIR [--out PNG]`: the bifurcation diagram of a reduced sweep.

use crate::sweep::ResultsDir;
use clap::Args;
use std::path::PathBuf;

/// Arguments of `gearsweep plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Results directory (or a results.h5 file).
    dir: PathBuf,
    /// Output PNG (default `<dir>/bifurcation.png`, with `--flash` `<dir>/flash.png`).
    #[arg(long, value_name = "PNG")]
    out: Option<PathBuf>,
    /// Draw the dynamic load factor and the flash temperature under the dynamic load against
    /// Ω instead (a sweep with `dynamics.record.flash = true`).
    #[arg(long)]
    flash: bool,
}

/// Run `gearsweep plot`.
pub fn run(args: &PlotArgs) -> anyhow::Result<()> {
    let (h5, default_png) = if args.dir.is_file() {
        (args.dir.clone(), args.dir.with_extension("png"))
    } else {
        let d = ResultsDir::new(&args.dir);
        (d.results_path(), d.figure_path())
    };
    if args.flash {
        let png = args
            .out
            .clone()
            .unwrap_or_else(|| default_png.with_file_name("flash.png"));
        let data = crate::io::results::read_flash(&h5)?;
        crate::plot::flash::draw(&data, &png)?;
        println!("figure: {}", png.display());
        return Ok(());
    }
    let data = crate::io::results::read_bifurcation(&h5)?;
    let png = args.out.clone().unwrap_or(default_png);
    crate::plot::bifurcation::draw(&data, &png)?;
    println!("figure: {}", png.display());
    Ok(())
}
