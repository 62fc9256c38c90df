//! The basin maps of a basin sweep in files (layout: `docs/results-layout.md`): the columns of
//! a basin unit's chunk (one row per Ω of the unit, the maps of its block of initial
//! conditions, [`chunk_columns`] and back [`maps_of_columns`]), the basin datasets of
//! `results.h5` ([`BasinResults`], written by the merge) and their read-back for the report
//! and the figures ([`read_basins`]).

use super::columns::{Column, Values};
use super::{h5err, read_attr_str_list, IoError};
use crate::basins::{Attractor, BasinMap};
use crate::dynamics::{OrbitClass, Verification};
use std::path::Path;

/// Most mesh-coupled Floquet multipliers stored per attractor.
const FLOQUET: usize = super::columns::FLOQUET_MAX;

/// Label of an initial condition no merged unit holds (a partial merge).
pub const LABEL_MISSING: i32 = -4;

/// The tallies of a map, in the order of the `basin_tally` chunk column.
fn tally(m: &BasinMap) -> [u64; 8] {
    [
        m.count,
        m.diverged,
        m.failed,
        m.unsettled,
        m.periods,
        m.steps,
        m.early,
        m.to_end,
    ]
}

/// Widths of a unit's attractor columns: attractors, section points and cells, the largest
/// over its maps.
fn widths(maps: &[BasinMap]) -> (usize, usize, usize) {
    let all = || maps.iter().flat_map(|m| &m.attractors);
    (
        maps.iter().map(|m| m.attractors.len()).max().unwrap_or(0),
        all().map(|a| a.poincare.len()).max().unwrap_or(0),
        all().map(|a| a.cells.len()).max().unwrap_or(0),
    )
}

/// The chunk columns of a basin unit: `maps` (one per Ω of the unit, in its order) of one block
/// of initial conditions.
pub fn chunk_columns(maps: &[BasinMap]) -> Vec<Column> {
    let n = maps.len();
    let (a_w, p_w, c_w) = widths(maps);
    let labels_w = maps.first().map_or(0, |m| m.labels.len());
    let per = |name: &str, get: &dyn Fn(&Attractor) -> f64| {
        let mut v = vec![f64::NAN; n * a_w];
        for (i, m) in maps.iter().enumerate() {
            for (k, a) in m.attractors.iter().enumerate() {
                v[i * a_w + k] = get(a);
            }
        }
        Column::new(name, n, &[a_w], Values::F64(v))
    };
    let mut class = vec![0u8; n * a_w];
    let mut verification = vec![0u8; n * a_w];
    let mut period = vec![0u32; n * a_w];
    let mut points = vec![0u32; n * a_w];
    let mut cells_n = vec![0u32; n * a_w];
    let mut count = vec![0u64; n * a_w];
    let mut poincare = vec![f64::NAN; n * a_w * p_w * 2];
    let mut floquet = vec![f64::NAN; n * a_w * FLOQUET * 2];
    let mut state = vec![f64::NAN; n * a_w * 10];
    let mut cells = vec![0i32; n * a_w * c_w * 2];
    for (i, m) in maps.iter().enumerate() {
        for (k, a) in m.attractors.iter().enumerate() {
            let at = i * a_w + k;
            class[at] = a.class.code();
            verification[at] = verification_code(a.verification);
            period[at] = a.period;
            points[at] = a.poincare.len() as u32;
            cells_n[at] = a.cells.len() as u32;
            count[at] = a.count;
            for (j, p) in a.poincare.iter().enumerate() {
                poincare[(at * p_w + j) * 2..][..2].copy_from_slice(p);
            }
            for (j, f) in a.floquet_coupled.iter().take(FLOQUET).enumerate() {
                floquet[(at * FLOQUET + j) * 2..][..2].copy_from_slice(f);
            }
            state[at * 10..][..10].copy_from_slice(&a.state);
            for (j, c) in a.cells.iter().enumerate() {
                let small =
                    |v: i64| i32::try_from(v).unwrap_or(if v < 0 { i32::MIN } else { i32::MAX });
                cells[(at * c_w + j) * 2] = small(c[0]);
                cells[(at * c_w + j) * 2 + 1] = small(c[1]);
            }
        }
    }
    let labels: Vec<i32> = maps.iter().flat_map(|m| m.labels.iter().copied()).collect();
    let tallies: Vec<u64> = maps.iter().flat_map(tally).collect();
    vec![
        Column::new(
            "omega",
            n,
            &[],
            Values::F64(maps.iter().map(|m| m.omega).collect()),
        ),
        Column::new("basin_labels", n, &[labels_w], Values::I32(labels)),
        Column::new("basin_tally", n, &[8], Values::U64(tallies)),
        Column::new("attractor_class", n, &[a_w], Values::U8(class)),
        Column::new(
            "attractor_verification",
            n,
            &[a_w],
            Values::U8(verification),
        ),
        Column::new("attractor_period", n, &[a_w], Values::U32(period)),
        Column::new("attractor_points", n, &[a_w], Values::U32(points)),
        Column::new("attractor_cell_count", n, &[a_w], Values::U32(cells_n)),
        Column::new("attractor_count", n, &[a_w], Values::U64(count)),
        per("attractor_lle", &|a| a.lle_per_period),
        per("attractor_floquet_max_abs", &|a| a.floquet_max_abs),
        Column::new(
            "attractor_poincare",
            n,
            &[a_w, p_w, 2],
            Values::F64(poincare),
        ),
        Column::new(
            "attractor_floquet",
            n,
            &[a_w, FLOQUET, 2],
            Values::F64(floquet),
        ),
        Column::new("attractor_state", n, &[a_w, 10], Values::F64(state)),
        Column::new("attractor_cells", n, &[a_w, c_w, 2], Values::I32(cells)),
    ]
}

/// Empty columns of a basin chunk: names and types, what a chunk is read against.
pub fn chunk_templates() -> Vec<Column> {
    chunk_columns(&[])
}

fn verification_code(label: &str) -> u8 {
    (0..=u8::MAX)
        .filter_map(Verification::from_code)
        .find(|v| v.label() == label)
        .map_or(0, Verification::code)
}

/// One column's values of a given type, or why not.
macro_rules! take {
    ($cols:expr, $name:expr, $variant:ident) => {
        match $cols
            .iter()
            .find(|c| c.name == $name)
            .map(|c| (&c.values, &c.shape))
        {
            Some((Values::$variant(v), shape)) => Ok((v, shape)),
            _ => Err(format!("no {} column of its type", $name)),
        }
    };
}

/// The maps of a basin chunk back from its columns (validated by the chunk reader: every
/// column present with the unit's rows). The error says which column does not fit.
pub fn maps_of_columns(cols: &[Column]) -> Result<Vec<BasinMap>, String> {
    let (omega, _) = take!(cols, "omega", F64)?;
    let (labels, ls) = take!(cols, "basin_labels", I32)?;
    let (tallies, _) = take!(cols, "basin_tally", U64)?;
    let (class, cs) = take!(cols, "attractor_class", U8)?;
    let a_w = cs.get(1).copied().unwrap_or(0);
    let l_w = ls.get(1).copied().unwrap_or(0);
    let t = |i: usize, k: usize| tallies[i * 8 + k];
    (0..omega.len())
        .map(|i| {
            let attractors = (0..a_w)
                .filter(|&k| class[i * a_w + k] != 0)
                .map(|k| attractor_of(cols, i * a_w + k, k as u32))
                .collect::<Result<Vec<_>, String>>()?;
            Ok(BasinMap {
                omega: omega[i],
                count: t(i, 0),
                attractors,
                labels: labels[i * l_w..(i + 1) * l_w].to_vec(),
                diverged: t(i, 1),
                failed: t(i, 2),
                unsettled: t(i, 3),
                periods: t(i, 4),
                steps: t(i, 5),
                early: t(i, 6),
                to_end: t(i, 7),
            })
        })
        .collect()
}

/// Attractor `at` (row × attractor index) of a basin chunk's columns, with id `id`.
fn attractor_of(cols: &[Column], at: usize, id: u32) -> Result<Attractor, String> {
    let (class, _) = take!(cols, "attractor_class", U8)?;
    let (ver, _) = take!(cols, "attractor_verification", U8)?;
    let (period, _) = take!(cols, "attractor_period", U32)?;
    let (points, _) = take!(cols, "attractor_points", U32)?;
    let (cells_n, _) = take!(cols, "attractor_cell_count", U32)?;
    let (count, _) = take!(cols, "attractor_count", U64)?;
    let (lle, _) = take!(cols, "attractor_lle", F64)?;
    let (fmax, _) = take!(cols, "attractor_floquet_max_abs", F64)?;
    let (poincare, ps) = take!(cols, "attractor_poincare", F64)?;
    let (floquet, _) = take!(cols, "attractor_floquet", F64)?;
    let (state, _) = take!(cols, "attractor_state", F64)?;
    let (cells, cls) = take!(cols, "attractor_cells", I32)?;
    let c = OrbitClass::from_code(class[at]).ok_or(format!("class code {}", class[at]))?;
    let p_w = ps.get(2).copied().unwrap_or(0);
    let c_w = cls.get(2).copied().unwrap_or(0);
    let pair = |v: &[f64], o: usize| [v[o], v[o + 1]];
    let floquet_coupled: Vec<[f64; 2]> = (0..FLOQUET)
        .map(|j| pair(floquet, (at * FLOQUET + j) * 2))
        .filter(|f| f[0].is_finite())
        .collect();
    Ok(Attractor {
        id,
        class: c,
        label: c.label(period[at]),
        period: period[at],
        lle_per_period: lle[at],
        floquet_coupled,
        floquet_max_abs: fmax[at],
        verification: Verification::from_code(ver[at])
            .unwrap_or(Verification::Unchecked)
            .label(),
        // counts read from a file never index past their arrays' widths
        poincare: (0..(points[at] as usize).min(p_w))
            .map(|j| pair(poincare, (at * p_w + j) * 2))
            .collect(),
        state: state[at * 10..][..10].try_into().expect("10 states"),
        count: count[at],
        fraction: f64::NAN,
        fraction_error: f64::NAN,
        cells: (0..(cells_n[at] as usize).min(c_w))
            .map(|j| {
                let o = (at * c_w + j) * 2;
                [i64::from(cells[o]), i64::from(cells[o + 1])]
            })
            .collect(),
    })
}

/// The basin datasets of a results file: every grid point's maps over Ω (ids kept across Ω;
/// None where an Ω was not merged) and the initial conditions' coordinates.
#[derive(Debug, Clone, Default)]
pub struct BasinResults {
    /// [G][N] maps.
    pub maps: Vec<Vec<Option<BasinMap>>>,
    /// Initial conditions per Ω, I.
    pub starts: usize,
    /// The spanned components' coordinates of every initial condition, [I][C].
    pub coordinates: Vec<Vec<f64>>,
    /// The spanned components' names, [C].
    pub components: Vec<String>,
}

/// Names of the `/basin_outcomes` entries.
pub const OUTCOMES: [&str; 3] = ["diverged", "failed", "unsettled"];

/// Names of the `/basin_cost` entries.
pub const COSTS: [&str; 4] = ["periods", "steps", "early", "to_end"];

impl BasinResults {
    fn dims(&self) -> (usize, usize, usize, usize) {
        let all = || self.maps.iter().flatten().flatten();
        (
            self.maps.len(),
            self.maps.first().map_or(0, Vec::len),
            all().map(|m| m.attractors.len()).max().unwrap_or(0),
            all()
                .flat_map(|m| &m.attractors)
                .map(|a| a.poincare.len())
                .max()
                .unwrap_or(0),
        )
    }

    /// Every basin dataset as a whole column (leading dimension G).
    pub fn columns(&self) -> Vec<Column> {
        let (g, n, a_w, p_w) = self.dims();
        let i_w = self.starts;
        let mut labels = vec![LABEL_MISSING; g * n * i_w];
        let mut count = vec![0u64; g * n];
        let mut outcomes = vec![0u64; g * n * 3];
        let mut cost = vec![0u64; g * n * 4];
        let mut att = AttractorColumns::new(g * n, a_w, p_w);
        for (gi, row) in self.maps.iter().enumerate() {
            for (k, m) in row.iter().enumerate() {
                let Some(m) = m else { continue };
                let at = gi * n + k;
                labels[at * i_w..][..m.labels.len().min(i_w)]
                    .copy_from_slice(&m.labels[..m.labels.len().min(i_w)]);
                count[at] = m.count;
                outcomes[at * 3..][..3].copy_from_slice(&[m.diverged, m.failed, m.unsettled]);
                cost[at * 4..][..4].copy_from_slice(&[m.periods, m.steps, m.early, m.to_end]);
                for (j, a) in m.attractors.iter().enumerate() {
                    att.set(at * a_w + j, a);
                }
            }
        }
        let c_w = self.components.len();
        let starts: Vec<f64> = self.coordinates.iter().flatten().copied().collect();
        let mut cols = vec![
            Column::new("basin_labels", g, &[n, i_w], Values::I32(labels)),
            Column::new("basin_count", g, &[n], Values::U64(count)),
            Column::new("basin_outcomes", g, &[n, 3], Values::U64(outcomes)),
            Column::new("basin_cost", g, &[n, 4], Values::U64(cost)),
            Column::new("basin_starts", i_w, &[c_w], Values::F64(starts)),
        ];
        cols.extend(att.columns(g, n, a_w, p_w));
        cols
    }
}

/// The (G·N, A, …) attractor datasets being filled.
struct AttractorColumns {
    a_w: usize,
    p_w: usize,
    id: Vec<i32>,
    class: Vec<u8>,
    period: Vec<u32>,
    count: Vec<u64>,
    f64s: [Vec<f64>; 4],
    poincare: Vec<f64>,
    state: Vec<f64>,
}

/// The f64 attractor datasets, in [`AttractorColumns::f64s`] order.
const ATTRACTOR_F64: [&str; 4] = [
    "attractor_fraction",
    "attractor_fraction_error",
    "attractor_lle",
    "attractor_floquet_max_abs",
];

impl AttractorColumns {
    fn new(rows: usize, a_w: usize, p_w: usize) -> Self {
        let nan = || vec![f64::NAN; rows * a_w];
        AttractorColumns {
            a_w,
            p_w,
            id: vec![-1; rows * a_w],
            class: vec![0; rows * a_w],
            period: vec![0; rows * a_w],
            count: vec![0; rows * a_w],
            f64s: [nan(), nan(), nan(), nan()],
            poincare: vec![f64::NAN; rows * a_w * p_w * 2],
            state: vec![f64::NAN; rows * a_w * 10],
        }
    }

    fn set(&mut self, at: usize, a: &Attractor) {
        self.id[at] = a.id as i32;
        self.class[at] = a.class.code();
        self.period[at] = a.period;
        self.count[at] = a.count;
        let v = [
            a.fraction,
            a.fraction_error,
            a.lle_per_period,
            a.floquet_max_abs,
        ];
        for (col, x) in self.f64s.iter_mut().zip(v) {
            col[at] = x;
        }
        for (j, p) in a.poincare.iter().take(self.p_w).enumerate() {
            self.poincare[(at * self.p_w + j) * 2..][..2].copy_from_slice(p);
        }
        self.state[at * 10..][..10].copy_from_slice(&a.state);
    }

    fn columns(self, g: usize, n: usize, a_w: usize, p_w: usize) -> Vec<Column> {
        debug_assert_eq!((a_w, p_w), (self.a_w, self.p_w));
        let mut cols = vec![
            Column::new("attractor_id", g, &[n, a_w], Values::I32(self.id)),
            Column::new("attractor_class", g, &[n, a_w], Values::U8(self.class)),
            Column::new("attractor_period", g, &[n, a_w], Values::U32(self.period)),
            Column::new("attractor_count", g, &[n, a_w], Values::U64(self.count)),
        ];
        for (name, v) in ATTRACTOR_F64.iter().zip(self.f64s) {
            cols.push(Column::new(name, g, &[n, a_w], Values::F64(v)));
        }
        cols.push(Column::new(
            "attractor_poincare",
            g,
            &[n, a_w, p_w, 2],
            Values::F64(self.poincare),
        ));
        cols.push(Column::new(
            "attractor_state",
            g,
            &[n, a_w, 10],
            Values::F64(self.state),
        ));
        cols
    }
}

/// One attractor at one (grid point, Ω) of a results file.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredAttractor {
    /// Id, kept across Ω.
    pub id: u32,
    /// Class.
    pub class: OrbitClass,
    /// Period (0 unless periodic).
    pub period: u32,
    /// Initial conditions on it.
    pub count: u64,
    /// Basin fraction.
    pub fraction: f64,
    /// Its standard error.
    pub fraction_error: f64,
    /// LLE per forcing period.
    pub lle_per_period: f64,
    /// Largest mesh-coupled |λ| (NaN unless periodic).
    pub floquet_max_abs: f64,
    /// Section points (p̄, p̄′).
    pub poincare: Vec<[f64; 2]>,
}

/// The basin datasets of a results file read back.
#[derive(Debug, Clone)]
pub struct BasinData {
    /// Ω [N].
    pub omega: Vec<f64>,
    /// Grid labels [G].
    pub grid_labels: Vec<String>,
    /// The attractors of every (grid point, Ω), [G][N] (empty where not merged).
    pub attractors: Vec<Vec<Vec<StoredAttractor>>>,
    /// Initial conditions merged at every (grid point, Ω), [G][N].
    pub count: Vec<Vec<u64>>,
    /// Diverged, failed, unsettled at every (grid point, Ω), [G][N].
    pub outcomes: Vec<Vec<[u64; 3]>>,
    /// Labels [G][N][I].
    pub labels: Vec<Vec<Vec<i32>>>,
    /// The spanned components' names [C].
    pub components: Vec<String>,
    /// Coordinates of the initial conditions [I][C].
    pub starts: Vec<Vec<f64>>,
}

impl BasinData {
    /// The map of grid point `g` at Ω index `k` as the basin figure draws it (ids kept across
    /// Ω; what the file does not store — states, multipliers, cells — left empty), None where
    /// nothing was merged.
    pub fn map_at(&self, g: usize, k: usize) -> Option<BasinMap> {
        let count = *self.count.get(g)?.get(k)?;
        if count == 0 {
            return None;
        }
        let [diverged, failed, unsettled] = self.outcomes[g][k];
        Some(BasinMap {
            omega: self.omega[k],
            count,
            attractors: self.attractors[g][k]
                .iter()
                .map(|a| Attractor {
                    id: a.id,
                    class: a.class,
                    label: a.class.label(a.period),
                    period: a.period,
                    lle_per_period: a.lle_per_period,
                    floquet_coupled: Vec::new(),
                    floquet_max_abs: a.floquet_max_abs,
                    verification: "unchecked",
                    poincare: a.poincare.clone(),
                    state: [f64::NAN; 10],
                    count: a.count,
                    fraction: a.fraction,
                    fraction_error: a.fraction_error,
                    cells: Vec::new(),
                })
                .collect(),
            labels: self.labels[g][k].clone(),
            diverged,
            failed,
            unsettled,
            periods: 0,
            steps: 0,
            early: 0,
            to_end: 0,
        })
    }
}

/// Whether the results file at `path` is a basin sweep's (it has `/basin_labels`).
pub fn is_basin_results(path: &Path) -> bool {
    hdf5::File::open(path).is_ok_and(|f| f.link_exists("basin_labels"))
}

/// Read the basin datasets of the results file at `path`.
pub fn read_basins(path: &Path) -> Result<BasinData, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    let read = |name: &str, like: Values| Column::read(&file, name, &like, path);
    let omega = match read("omega", Values::F64(vec![]))?.values {
        Values::F64(v) => v,
        _ => unreachable!("read as f64"),
    };
    let grid = file.group("grid").map_err(h5err(path))?;
    let grid_labels = read_attr_str_list(&grid, "labels", path)?;
    let labels = read("basin_labels", Values::I32(vec![]))?;
    let (g, n, i_w) = (labels.shape[0], labels.shape[1], labels.shape[2]);
    let starts = read("basin_starts", Values::F64(vec![]))?;
    let c_w = starts.shape.get(1).copied().unwrap_or(0);
    let cols: Vec<Column> = [
        ("attractor_id", Values::I32(vec![])),
        ("attractor_class", Values::U8(vec![])),
        ("attractor_period", Values::U32(vec![])),
        ("attractor_count", Values::U64(vec![])),
        ("attractor_fraction", Values::F64(vec![])),
        ("attractor_fraction_error", Values::F64(vec![])),
        ("attractor_lle", Values::F64(vec![])),
        ("attractor_floquet_max_abs", Values::F64(vec![])),
        ("attractor_poincare", Values::F64(vec![])),
        ("basin_count", Values::U64(vec![])),
        ("basin_outcomes", Values::U64(vec![])),
    ]
    .into_iter()
    .map(|(name, like)| read(name, like))
    .collect::<Result<_, _>>()?;
    let bad = |m: String| IoError::Layout {
        path: path.display().to_string(),
        message: m,
    };
    let stored = stored_attractors(&cols, g, n).map_err(bad)?;
    let (count, _) = take!(cols, "basin_count", U64).map_err(bad)?;
    let (outcomes, _) = take!(cols, "basin_outcomes", U64).map_err(bad)?;
    let (Values::I32(lv), Values::F64(sv)) = (&labels.values, &starts.values) else {
        unreachable!("read as their types")
    };
    let components = if file.link_exists("basin_component") {
        read_text(&file, "basin_component", path)?
    } else {
        Vec::new()
    };
    Ok(BasinData {
        omega,
        grid_labels,
        attractors: stored,
        count: (0..g)
            .map(|gi| count[gi * n..(gi + 1) * n].to_vec())
            .collect(),
        outcomes: (0..g)
            .map(|gi| {
                (0..n)
                    .map(|k| outcomes[(gi * n + k) * 3..][..3].try_into().expect("3"))
                    .collect()
            })
            .collect(),
        labels: (0..g)
            .map(|gi| {
                (0..n)
                    .map(|k| lv[(gi * n + k) * i_w..][..i_w].to_vec())
                    .collect()
            })
            .collect(),
        components,
        starts: sv.chunks(c_w.max(1)).map(<[f64]>::to_vec).collect(),
    })
}

fn read_text(file: &hdf5::File, name: &str, path: &Path) -> Result<Vec<String>, IoError> {
    let v = file
        .dataset(name)
        .and_then(|d| d.read_raw::<hdf5::types::VarLenUnicode>())
        .map_err(h5err(path))?;
    Ok(v.iter().map(|s| s.as_str().to_string()).collect())
}

/// The attractors of every (grid point, Ω) from the attractor datasets.
fn stored_attractors(
    cols: &[Column],
    g: usize,
    n: usize,
) -> Result<Vec<Vec<Vec<StoredAttractor>>>, String> {
    let (id, shape) = take!(cols, "attractor_id", I32)?;
    let (class, _) = take!(cols, "attractor_class", U8)?;
    let (period, _) = take!(cols, "attractor_period", U32)?;
    let (count, _) = take!(cols, "attractor_count", U64)?;
    let f = |name: &str| take!(cols, name, F64).map(|(v, _)| v);
    let (fr, fe, lle, fm) = (
        f("attractor_fraction")?,
        f("attractor_fraction_error")?,
        f("attractor_lle")?,
        f("attractor_floquet_max_abs")?,
    );
    let (pc, ps) = take!(cols, "attractor_poincare", F64)?;
    let a_w = shape.get(2).copied().unwrap_or(0);
    let p_w = ps.get(3).copied().unwrap_or(0);
    let one = |at: usize| -> Option<StoredAttractor> {
        let c = OrbitClass::from_code(class[at])?;
        let id = u32::try_from(id[at]).ok()?;
        Some(StoredAttractor {
            id,
            class: c,
            period: period[at],
            count: count[at],
            fraction: fr[at],
            fraction_error: fe[at],
            lle_per_period: lle[at],
            floquet_max_abs: fm[at],
            poincare: (0..p_w)
                .map(|j| [pc[(at * p_w + j) * 2], pc[(at * p_w + j) * 2 + 1]])
                .filter(|p| p[0].is_finite())
                .collect(),
        })
    };
    Ok((0..g)
        .map(|gi| {
            (0..n)
                .map(|k| {
                    (0..a_w)
                        .filter_map(|j| one((gi * n + k) * a_w + j))
                        .collect()
                })
                .collect()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chunk_s_maps_read_back_as_written() {
        let a = Attractor {
            id: 0,
            class: OrbitClass::Periodic,
            label: "P-2".into(),
            period: 2,
            lle_per_period: -0.1,
            floquet_coupled: vec![[0.5, 0.1], [0.5, -0.1]],
            floquet_max_abs: 0.51,
            verification: "verified",
            poincare: vec![[1.0, 0.2], [1.1, -0.2]],
            state: [0.25; 10],
            count: 2,
            fraction: f64::NAN,
            fraction_error: f64::NAN,
            cells: vec![[-3, 7], [100, 20]],
        };
        let b = Attractor {
            id: 1,
            class: OrbitClass::Chaotic,
            label: "chaotic".into(),
            period: 0,
            floquet_coupled: vec![],
            floquet_max_abs: f64::NAN,
            verification: "unchecked",
            poincare: vec![[0.0, 0.0]; 5],
            cells: vec![[0, 0]],
            count: 1,
            ..a.clone()
        };
        let m = |omega: f64, att: Vec<Attractor>, labels: Vec<i32>| BasinMap {
            omega,
            count: labels.len() as u64,
            attractors: att,
            labels,
            diverged: 1,
            failed: 0,
            unsettled: 0,
            periods: 77,
            steps: 999,
            early: 2,
            to_end: 2,
        };
        let maps = vec![
            m(0.6, vec![a.clone(), b.clone()], vec![0, 1, 0, -1]),
            m(0.61, vec![a.clone()], vec![0, -1, 0, -3]),
        ];
        let back = maps_of_columns(&chunk_columns(&maps)).unwrap();
        let same = |x: &Attractor, y: &Attractor| {
            x.poincare == y.poincare
                && x.cells == y.cells
                && x.floquet_coupled == y.floquet_coupled
                && x.label == y.label
                && x.verification == y.verification
                && x.count == y.count
                && x.state == y.state
        };
        assert_eq!(back.len(), 2);
        assert_eq!(back[0].labels, maps[0].labels);
        assert_eq!(back[1].attractors.len(), 1);
        assert!(same(&back[0].attractors[0], &a) && same(&back[0].attractors[1], &b));
        assert_eq!(
            (back[1].periods, back[1].steps, back[1].to_end),
            (77, 999, 2)
        );
    }
}
