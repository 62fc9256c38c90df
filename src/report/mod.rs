//! From diagrams to answers (model §19, from the records of §10–11): the bifurcation events of
//! one or more results directories, typed from the Floquet evidence on both sides and refined
//! to 1e-4 in Ω by bisection with orbit runs from the neighbouring final states; the Ω ranges
//! and counts of every class with their sensitivity; the grid points side by side by frequency
//! band (the study's Table 6, computed); the study's own §7 events against the nearest computed
//! ones; the movement of each event under the ±20 % changes of the assumed parameters; markdown
//! for the README. `gearsweep report` is its command.
//!
//! Sits above `sweep`/`io` (it reads `results.h5` through [`crate::io::records`]) and below
//! `plot`/`cli`.

pub mod basins;
pub mod events;
pub mod markdown;
pub mod ranges;
pub mod refine;
pub mod scuffing;
pub mod sensitivity;
pub mod series;
pub mod study;
pub mod table;

use crate::config::{CoefficientSource, SweepFile};
use crate::continuation::orbit_at;
use crate::dynamics::{initial_state, Model, Orbit, OrbitSettings};
use crate::io::records::{read_records, Records};
use crate::io::IoError;
use crate::mesh::speed::{follows_omega, OmegaCoefficients};
use crate::mesh::{Coefficients, CoefficientsError};
use events::{DetectSettings, Event, EventType};
use ranges::{ClassCounts, ClassRange};
use rayon::prelude::*;
use refine::Probe;
use serde::Serialize;
use series::{extent_of, BranchKind, Point, Series};
use std::path::{Path, PathBuf};

/// Errors of the report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A results file could not be read.
    #[error(transparent)]
    Io(#[from] IoError),
    /// `docs/study-events.toml` does not parse.
    #[error("study events data: {0}")]
    StudyData(String),
    /// Nothing to report.
    #[error("no results given")]
    NoInput,
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    ThreadPool(String),
    /// A grid point's resolved sweep or coefficients, stored as JSON, do not decode.
    #[error("{path}: {what} of grid point {grid} does not decode: {message}")]
    Undecodable {
        /// Results file.
        path: String,
        /// The dataset or attribute (`/grid` attribute `resolved_json`, …).
        what: &'static str,
        /// Grid point.
        grid: usize,
        /// The decoder's message.
        message: String,
    },
}

/// How the report is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportOptions {
    /// Bisect events to `tol` with orbit runs (default true).
    pub refine: bool,
    /// Refinement tolerance in Ω (default 1e-4).
    pub tol: f64,
    /// Detector thresholds.
    pub detect: DetectSettings,
    /// Add the study's §7 events.
    pub study: bool,
    /// Threads for the refinement (0: all cores).
    pub threads: usize,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            refine: true,
            tol: 1e-4,
            detect: DetectSettings::default(),
            study: false,
            threads: 0,
        }
    }
}

/// One input: a results file and what was read from it.
#[derive(Debug, Clone, Serialize)]
pub struct SourceSummary {
    /// Its name (the results directory's name).
    pub source: String,
    /// `results.h5` read.
    pub path: String,
    /// Sweep name.
    pub sweep_name: String,
    /// `--set` overrides of the sweep.
    pub overrides: Vec<String>,
    /// Ω range and points.
    pub omega: [f64; 2],
    /// Ω points per branch.
    pub omega_points: usize,
    /// Branches.
    pub branches: Vec<String>,
    /// Sum of the units' wall times, s (a fact of the run).
    pub wall_seconds_units: f64,
}

/// One grid point of one input: a column of the side-by-side table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    /// Source.
    pub source: String,
    /// Grid point index.
    pub grid: usize,
    /// Grid point label.
    pub grid_point: String,
    /// `no-flash`, `isothermal`, `thermal` (chain or tooth-only) or `explicit`.
    pub variant: String,
    /// Mean of k̄ (NaN when unknown).
    pub kbar_mean: f64,
    /// Heading.
    pub label: String,
}

/// The report of one or more results files.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The inputs.
    pub sources: Vec<SourceSummary>,
    /// Their grid points.
    pub columns: Vec<Column>,
    /// Every event, by source, grid point, branch and Ω.
    pub events: Vec<Event>,
    /// The Ω intervals of every class, per grid point and branch.
    pub ranges: Vec<ClassRange>,
    /// Counts per class with their sensitivity, per grid point and branch.
    pub counts: Vec<ClassCounts>,
    /// The side-by-side table by frequency band.
    pub table: Vec<table::TableRow>,
    /// The study's events against the computed ones (with `--study`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study: Option<Vec<study::StudyRow>>,
    /// The Ω ranges whose scuffing safety falls below `flash.safety_threshold` (sweeps with
    /// `dynamics.record.flash`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scuffing: Vec<scuffing::ScuffingRange>,
    /// The extremes of the flash records per grid point and branch (sweeps with
    /// `dynamics.record.flash`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub flash: Vec<scuffing::FlashExtremes>,
    /// Every attractor at every (grid point, Ω) of a basin sweep (`[basins]`), its id kept
    /// across Ω.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub attractors: Vec<basins::AttractorEntry>,
    /// Births, deaths and class changes of a basin sweep's attractors along Ω.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub attractor_events: Vec<basins::AttractorEvent>,
    /// The Ω ranges over which a basin sweep's attractors are the same, with their fractions.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub attractor_ranges: Vec<basins::AttractorRange>,
    /// Orbit runs spent refining.
    pub probes: usize,
    /// Refinement tolerance in Ω (0 when not refined).
    pub tol: f64,
}

/// The variant of a resolved sweep: what its k̄ and ḡ come from.
pub fn variant_of(s: &SweepFile) -> String {
    match s.dynamics.coefficients {
        CoefficientSource::ToothOnly => "no-flash".into(),
        CoefficientSource::Explicit => "explicit".into(),
        CoefficientSource::Chain => serde_json::to_value(s.chain.variant)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default(),
    }
}

/// `results.h5` of a directory, or the file itself.
pub fn results_file(p: &Path) -> PathBuf {
    if p.is_dir() {
        p.join("results.h5")
    } else {
        p.to_path_buf()
    }
}

/// The name of an input: the directory's name.
fn source_name(p: &Path) -> String {
    let d = if p.is_dir() {
        p
    } else {
        p.parent().unwrap_or(p)
    };
    d.file_name()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| d.display().to_string())
}

/// A read input.
struct Input {
    name: String,
    /// The results directory's chain cache.
    cache_dir: PathBuf,
    records: Records,
    sweeps: Vec<Option<SweepFile>>,
    coefficients: Vec<Option<Coefficients>>,
    series: Vec<Series>,
}

fn read_input(p: &Path) -> Result<Input, ReportError> {
    let records = read_records(&results_file(p))?;
    let sweeps = decode_all(
        &records,
        &records.resolved_json,
        "/grid attribute resolved_json",
    )?;
    let coefficients = decode_all(
        &records,
        &records.coefficients_json,
        "/grid attribute coefficients_json",
    )?;
    let series = series::series_of(&records);
    let file = results_file(p);
    Ok(Input {
        cache_dir: file.parent().unwrap_or(Path::new(".")).join("cache"),
        name: source_name(p),
        records,
        sweeps,
        coefficients,
        series,
    })
}

/// Decode every grid point's JSON of `what`: None where nothing was stored (a grid point no
/// unit of which is merged), an error naming the file and the attribute where it does not
/// decode.
fn decode_all<T: serde::de::DeserializeOwned>(
    records: &Records,
    texts: &[String],
    what: &'static str,
) -> Result<Vec<Option<T>>, ReportError> {
    texts
        .iter()
        .enumerate()
        .map(|(grid, j)| {
            if j.is_empty() {
                return Ok(None);
            }
            serde_json::from_str(j)
                .map(Some)
                .map_err(|e| ReportError::Undecodable {
                    path: records.path.display().to_string(),
                    what,
                    grid,
                    message: e.to_string(),
                })
        })
        .collect()
}

/// The point of an orbit, with its mesh-coupled multipliers (the dynamics' exact split).
pub fn point_of_orbit(o: &Orbit) -> Point {
    Point {
        omega: o.omega,
        class: o.class,
        period: o.period,
        lle: o.lle_per_tau,
        lle_spread: o.lle_spread,
        multipliers: o.coupled_multipliers().to_vec(),
        amplitude: o.f_mesh_rms,
        extent: extent_of(&o.poincare),
        contact_loss: o.contact_loss_fraction,
        backside: o.backside_fraction,
        check: o.check,
        verification: o.verification,
        safety: f64::NAN,
        flash_k: f64::NAN,
        load_factor: f64::NAN,
        state: o.final_state,
    }
}

/// Orbit runs of one grid point, with the coefficients and settings its sweep used (the
/// sensitivity rerun off): the stored coefficients when they are fixed, the follow-omega
/// table over the sweep's Ω range ([`OmegaCoefficients`], as the sweep built it) otherwise.
pub struct GearProbe {
    model: Model,
    table: OmegaCoefficients,
    dynamics: crate::config::DynamicsConfig,
    settings: OrbitSettings,
    x0: [f64; 10],
}

impl GearProbe {
    /// The probe of a grid point: its sweep, the coefficients stored with it, and the cache of
    /// its results directory (where a follow-omega sweep's chains are).
    pub fn new(
        sweep: &SweepFile,
        coefficients: &Coefficients,
        cache_dir: Option<&Path>,
    ) -> Result<GearProbe, CoefficientsError> {
        let table = if follows_omega(sweep) {
            OmegaCoefficients::new(sweep, cache_dir)?
        } else {
            OmegaCoefficients::Fixed(coefficients.clone())
        };
        let mut settings = OrbitSettings::from_config(&sweep.dynamics);
        settings.record.sensitivity = false;
        Ok(GearProbe {
            model: Model::new(coefficients, &sweep.dynamics),
            table,
            dynamics: sweep.dynamics.clone(),
            settings,
            x0: initial_state(&sweep.dynamics),
        })
    }

    /// The model at Ω.
    fn model_at(&self, omega: f64) -> std::borrow::Cow<'_, Model> {
        match &self.table {
            OmegaCoefficients::Fixed(_) => std::borrow::Cow::Borrowed(&self.model),
            OmegaCoefficients::Follow(_) => {
                let c = self
                    .table
                    .at(omega)
                    .expect("refinement brackets lie between two Ω of the sweep, inside its table");
                std::borrow::Cow::Owned(Model::new(&c, &self.dynamics))
            }
        }
    }
}

impl Probe for GearProbe {
    fn run(&self, omega: f64, start: &[f64; 10]) -> Point {
        let o = orbit_at(&self.model_at(omega), &self.settings, omega, start);
        point_of_orbit(&o)
    }

    fn initial(&self) -> [f64; 10] {
        self.x0
    }
}

/// Every event of an input's series, sources filled in.
fn detect_all(input: &Input, s: &DetectSettings) -> Vec<Event> {
    let mut out = Vec::new();
    for se in &input.series {
        out.extend(events::detect(se, s));
    }
    for g in 0..input.records.grid_labels.len() {
        let find = |b| input.series.iter().find(|x| x.grid == g && x.branch == b);
        if let (Some(up), Some(down)) = (find(BranchKind::Up), find(BranchKind::Down)) {
            out.extend(events::hysteresis(up, down, s));
        }
    }
    for e in &mut out {
        e.source = input.name.clone();
    }
    out
}

/// The two points that bracket `e` on its series.
fn bracket<'a>(input: &'a Input, e: &Event) -> Option<(&'a Point, &'a Point, BranchKind)> {
    let se = input
        .series
        .iter()
        .find(|s| s.grid == e.grid && s.branch == e.branch)?;
    let i = se
        .points
        .windows(2)
        .position(|w| w[0].omega == e.bracket[0] && w[1].omega == e.bracket[1])?;
    Some((&se.points[i], &se.points[i + 1], se.branch))
}

/// Refine the events of `input` in parallel; returns the probes spent.
fn refine_all(input: &Input, evs: &mut [Event], opts: &ReportOptions) -> usize {
    let probes: Vec<Option<GearProbe>> = (0..input.records.grid_labels.len())
        .map(|g| match (&input.sweeps[g], &input.coefficients[g]) {
            (Some(s), Some(c)) => GearProbe::new(s, c, Some(&input.cache_dir)).ok(),
            _ => None,
        })
        .collect();
    evs.par_iter_mut()
        .map(|e| {
            let Some(probe) = probes.get(e.grid).and_then(|p| p.as_ref()) else {
                return 0;
            };
            match bracket(input, e) {
                Some((a, b, br)) if refine::refinable(e, a, b) => {
                    refine::refine(e, a, b, br.continues(), probe, opts.tol, &opts.detect)
                }
                _ => 0,
            }
        })
        .sum()
}

/// Hysteresis ends moved to the refined events (of either branch, grazing onsets aside) that
/// bound them.
fn settle_hysteresis(evs: &mut [Event], step: f64) {
    let bounds: Vec<(usize, String, [f64; 2], f64)> = evs
        .iter()
        .filter(|e| e.refined && !matches!(e.kind, EventType::Hysteresis | EventType::Grazing))
        .map(|e| {
            let lo = e.bracket[0].min(e.bracket[1]);
            (e.grid, e.source.clone(), [lo, lo + step], e.omega)
        })
        .collect();
    for e in evs.iter_mut().filter(|e| e.kind == EventType::Hysteresis) {
        let near = |x: f64| {
            bounds
                .iter()
                .filter(|b| b.0 == e.grid && b.1 == e.source)
                .filter(|b| (b.2[0] - x).abs() <= step * 1.01 || (b.2[1] - x).abs() <= step * 1.01)
                .map(|b| b.3)
                .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
        };
        if let Some(lo) = near(e.omega) {
            e.omega = lo;
            e.refined = true;
        }
        if let Some(hi) = e.omega_end.and_then(near) {
            e.omega_end = Some(hi);
        }
    }
}

/// The report of the results files (or directories) `paths`.
pub fn build(paths: &[PathBuf], opts: &ReportOptions) -> Result<Report, ReportError> {
    if paths.is_empty() {
        return Err(ReportError::NoInput);
    }
    let inputs = paths
        .iter()
        .map(|p| read_input(p))
        .collect::<Result<Vec<_>, _>>()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| ReportError::ThreadPool(e.to_string()))?;
    let mut events = Vec::new();
    let mut probes = 0;
    for input in &inputs {
        let mut evs = detect_all(input, &opts.detect);
        if opts.refine {
            probes += pool.install(|| refine_all(input, &mut evs, opts));
            let o = &input.records.omega;
            let step = if o.len() > 1 {
                (o[1] - o[0]).abs()
            } else {
                0.0
            };
            settle_hysteresis(&mut evs, step);
        }
        events.extend(evs);
    }
    let columns = columns(&inputs);
    let mut ranges = Vec::new();
    let mut counts = Vec::new();
    for input in &inputs {
        for se in &input.series {
            ranges.extend(ranges::ranges(se, &input.name));
            counts.push(ranges::counts(se, &input.name));
        }
    }
    let study = if opts.study {
        let variant = |e: &Event| {
            columns
                .iter()
                .find(|c| c.source == e.source && c.grid == e.grid)
                .map(|c| c.variant.clone())
                .unwrap_or_default()
        };
        Some(study::compare(&study::study_events()?, &events, &variant))
    } else {
        None
    };
    let labels: Vec<table::Labelled> = inputs
        .iter()
        .flat_map(|i| {
            i.series.iter().flat_map(move |se| {
                se.points.iter().map(move |p| table::Labelled {
                    source: i.name.clone(),
                    grid: se.grid,
                    branch: se.branch,
                    omega: p.omega,
                    label: p.label(),
                })
            })
        })
        .collect();
    let table = table::table(&columns, &events, &labels);
    let scuffing = inputs.iter().flat_map(scuffing_of).collect();
    let flash = inputs.iter().flat_map(flash_of).collect();
    let mut b = basins::BasinReport::default();
    for (p, i) in paths.iter().zip(&inputs) {
        let r = basins::basin_report(&results_file(p), &i.name)?;
        b.entries.extend(r.entries);
        b.events.extend(r.events);
        b.ranges.extend(r.ranges);
    }
    Ok(Report {
        attractors: b.entries,
        attractor_events: b.events,
        attractor_ranges: b.ranges,
        scuffing,
        flash,
        sources: inputs.iter().map(summary).collect(),
        columns,
        events,
        ranges,
        counts,
        table,
        study,
        probes,
        tol: if opts.refine { opts.tol } else { 0.0 },
    })
}

/// The scuffing ranges of an input's series (none when it did not record the flash
/// temperature), each grid point against its own `flash.safety_threshold`.
fn scuffing_of(i: &Input) -> Vec<scuffing::ScuffingRange> {
    let mut out = Vec::new();
    for se in &i.series {
        let threshold = i
            .sweeps
            .get(se.grid)
            .and_then(|s| s.as_ref())
            .map_or(1.5, |s| s.flash.safety_threshold);
        let omega: Vec<f64> = se.points.iter().map(|p| p.omega).collect();
        let safety: Vec<f64> = se.points.iter().map(|p| p.safety).collect();
        let flash: Vec<f64> = se.points.iter().map(|p| p.flash_k).collect();
        for r in scuffing::ranges_below(&omega, &safety, threshold) {
            out.push(scuffing::range(
                &i.name,
                se.grid,
                &se.grid_label,
                se.branch,
                &omega,
                &safety,
                &flash,
                r,
                threshold,
            ));
        }
    }
    out
}

/// The flash extremes of an input's series (none when it did not record them).
fn flash_of(i: &Input) -> Vec<scuffing::FlashExtremes> {
    i.series
        .iter()
        .filter_map(|se| {
            let col = |get: fn(&Point) -> f64| -> Vec<f64> { se.points.iter().map(get).collect() };
            let omega = col(|p| p.omega);
            Some(scuffing::FlashExtremes {
                source: i.name.clone(),
                grid: se.grid,
                branch: se.branch,
                load_factor: scuffing::extreme(&omega, &col(|p| p.load_factor), true)?,
                flash_k: scuffing::extreme(&omega, &col(|p| p.flash_k), true)?,
                safety: scuffing::extreme(&omega, &col(|p| p.safety), false)?,
            })
        })
        .collect()
}

fn summary(i: &Input) -> SourceSummary {
    let o = &i.records.omega;
    SourceSummary {
        source: i.name.clone(),
        path: i.records.path.display().to_string(),
        sweep_name: i.records.name.clone(),
        overrides: i.records.overrides.clone(),
        omega: [
            o.first().copied().unwrap_or(f64::NAN),
            o.last().copied().unwrap_or(f64::NAN),
        ],
        omega_points: o.len(),
        branches: i.records.branches.clone(),
        wall_seconds_units: i.records.wall_seconds_units,
    }
}

fn columns(inputs: &[Input]) -> Vec<Column> {
    let single = inputs.len() == 1;
    let mut out = Vec::new();
    for i in inputs {
        let g_n = i.records.grid_labels.len();
        for g in 0..g_n {
            let gl = &i.records.grid_labels[g];
            let label = match (single, g_n == 1 || gl.is_empty()) {
                (_, true) => i.name.clone(),
                (true, false) => gl.clone(),
                (false, false) => format!("{}: {gl}", i.name),
            };
            out.push(Column {
                source: i.name.clone(),
                grid: g,
                grid_point: gl.clone(),
                variant: i.sweeps[g].as_ref().map(variant_of).unwrap_or_default(),
                kbar_mean: i.coefficients[g].as_ref().map_or(f64::NAN, |c| c.kbar.a0),
                label,
            });
        }
    }
    out
}
