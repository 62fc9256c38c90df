//! `gearsweep plot DIR [--out PNG] [--flash | --basins [--omega W] [--point K]]`: the
//! bifurcation diagram of a reduced sweep, its flash records, or a basin sweep's basin
//! fractions against Ω (the default for a basin sweep) and its basin map at one Ω.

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
    #[arg(long, conflicts_with = "basins")]
    flash: bool,
    /// A basin sweep (`[basins]`): the basin fraction of every attractor against Ω, stacked
    /// (`<dir>/basins.png`); with `--omega` the basin map of the grid at that Ω.
    #[arg(long)]
    basins: bool,
    /// With `--basins`: draw the basin map at the Ω of the sweep nearest to this one
    /// (`<dir>/basins-<Ω>.png`).
    #[arg(long, value_name = "OMEGA", requires = "basins")]
    omega: Option<f64>,
    /// With `--basins --omega`: the grid point (default 0).
    #[arg(long, value_name = "K", default_value_t = 0, requires = "omega")]
    point: usize,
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
    if args.basins || crate::io::basins::is_basin_results(&h5) {
        return basins(args, &h5, &default_png);
    }
    let data = crate::io::results::read_bifurcation(&h5)?;
    let png = args.out.clone().unwrap_or(default_png);
    crate::plot::bifurcation::draw(&data, &png)?;
    println!("figure: {}", png.display());
    Ok(())
}

/// `--basins`: the stacked fractions, or with `--omega` the basin map at one Ω.
fn basins(
    args: &PlotArgs,
    h5: &std::path::Path,
    default_png: &std::path::Path,
) -> anyhow::Result<()> {
    if !crate::io::basins::is_basin_results(h5) {
        return Err(super::UsageError(format!(
            "{}: not a basin sweep's results (no /basin_labels): --basins needs a sweep with [basins]",
            h5.display()
        ))
        .into());
    }
    let data = crate::io::basins::read_basins(h5)?;
    let records = crate::io::records::read_records(h5)?;
    let Some(omega) = args.omega else {
        let png = args
            .out
            .clone()
            .unwrap_or_else(|| default_png.with_file_name("basins.png"));
        crate::plot::basin_fractions::draw(&data, &records.name, &png)?;
        println!("figure: {}", png.display());
        return Ok(());
    };
    let g = args.point;
    if g >= data.grid_labels.len() {
        return Err(super::UsageError(format!(
            "--point {g}: the sweep has {} grid points",
            data.grid_labels.len()
        ))
        .into());
    }
    let k = (0..data.omega.len())
        .min_by(|&a, &b| {
            (data.omega[a] - omega)
                .abs()
                .total_cmp(&(data.omega[b] - omega).abs())
        })
        .ok_or_else(|| anyhow::anyhow!("{}: no Ω", h5.display()))?;
    let map = data
        .map_at(g, k)
        .ok_or_else(|| anyhow::anyhow!("grid point {g}, Ω {}: not merged", data.omega[k]))?;
    let sweep: crate::config::SweepFile = serde_json::from_str(&records.resolved_json[g])?;
    let rule = sweep
        .basins
        .ok_or_else(|| anyhow::anyhow!("grid point {g} has no [basins]"))?;
    let Some(&[nx, ny]) = rule.points.as_deref() else {
        return Err(super::UsageError(
            "--basins --omega draws the basin map of a grid of two components (basins.points with two counts); this sweep samples".into(),
        )
        .into());
    };
    let png = args
        .out
        .clone()
        .unwrap_or_else(|| default_png.with_file_name(format!("basins-{:.4}.png", data.omega[k])));
    let title = format!(
        "{}: attractors and their basins at Ω = {:.4}",
        records.name, data.omega[k]
    );
    let axes = crate::plot::basins::BasinAxes {
        shape: [nx, ny],
        ranges: [rule.ranges[0], rule.ranges[1]],
        names: [&rule.components[0], &rule.components[1]],
        title: &title,
    };
    crate::plot::basins::draw(&map, &axes, &png)?;
    println!("figure: {}", png.display());
    Ok(())
}
