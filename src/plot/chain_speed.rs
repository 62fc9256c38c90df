//! What the chain gives the dynamics across the sweep's Ω range (`gearsweep chain
//! --over-omega … --plot`): the mean of k̄, the largest flash temperature rise and the largest
//! harmonic amplitude of ḡ against Ω, one series per variant (no-flash, isothermal, thermal),
//! with the chain run at the physical speed of each Ω (model §7–9).

use super::{atomic_png, colour, draw_err, line_panel, Axes, PlotError, Series, FONT};
use crate::config::Variant;
use crate::mesh::speed::OmegaRow;
use std::path::Path;

/// A panel: its title, its y axis and the value of a row.
type Quantity = (&'static str, &'static str, fn(&OmegaRow) -> f64);

/// Draw the three panels into `path` (PNG).
pub fn draw(rows: &[OmegaRow], title: &str, path: &Path) -> Result<(), PlotError> {
    atomic_png(path, (1800, 600), |root| {
        let root = root.titled(title, (FONT, 24)).map_err(draw_err(path))?;
        let panels = root.split_evenly((1, 3));
        let quantities: [Quantity; 3] = [
            ("Mean mesh stiffness k̄", "k̄ mean", |r| r.kbar_mean),
            ("Largest flash temperature rise", "ΔT_max / K", |r| {
                r.dt_flash_max_k
            }),
            ("Friction excitation ḡ", "largest harmonic of ḡ", |r| {
                r.gbar_amplitude
            }),
        ];
        for (area, (title, y, value)) in panels.iter().zip(quantities) {
            let series = series_of(rows, value);
            line_panel(area, &Axes { title, x: "Ω", y }, &series, path)?;
        }
        Ok(())
    })
}

/// One series per variant present in `rows`, against Ω (the Ω where its chain failed left
/// out; the command prints them).
fn series_of(rows: &[OmegaRow], value: fn(&OmegaRow) -> f64) -> Vec<Series> {
    [Variant::NoFlash, Variant::Isothermal, Variant::Thermal]
        .iter()
        .enumerate()
        .filter_map(|(i, &v)| {
            let mut pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.variant == v && r.error.is_none())
                .map(|r| (r.omega, value(r)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            (!pts.is_empty()).then(|| Series::solid(v.name(), pts, colour(i)))
        })
        .collect()
}
