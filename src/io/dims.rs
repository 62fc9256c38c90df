//! Named dimensions of `results.h5`: HDF5 dimension scales following the netCDF-4 conventions
//! (the `CLASS`, `NAME`, `REFERENCE_LIST` attributes of a scale, the `DIMENSION_LIST` of each
//! dataset, as the HDF5 high-level H5DS library writes them), so that netCDF readers
//! (xarray + h5netcdf, netCDF-C) see `grid_point`, `branch`, `omega`, … with coordinates and
//! no glue code: `ds.lle_per_tau.sel(omega=1.2, method="nearest")`.
//!
//! Written after every dataset exists ([`attach_all`]); it only adds coordinate datasets and
//! attributes, so the data themselves are untouched. The dimension of each dataset comes from
//! its documented shape letters (`docs/results-layout.md`): G → `grid_point`, B → `branch`,
//! N → `omega`, R → `poincare_index`, M → `floquet_index`, the (p̄, p̄′) pair → `poincare_var`,
//! the (re, im) pair → `re_im`, the 10 states → `state`, K → `grid/key`, Hk, Hg →
//! `coefficients/kbar_order`, `coefficients/gbar_order`.
//!
//! Each grid key is also an auxiliary coordinate along `grid_point` ([`grid_coordinates`]):
//! a dataset `/<key>` at the root (f64, or UTF-8 text for an axis that is not numeric),
//! attached to `grid_point` but no dimension scale itself, and named in the `coordinates`
//! attribute of every root dataset along `grid_point` (the CF convention xarray reads), so
//! that `ds.sel(grid_point=ds["dynamics.f_m"] == 0.1)` selects by a key's value.

use super::columns::{Column, Values};
use super::results::GridAxis;
use super::{h5err, IoError};
use hdf5::types::{FixedAscii, VarLenArray, VarLenUnicode};
use hdf5::ObjectReference1;
use ndarray::Array1;
use std::path::Path;

/// Names of the ten state components, the `state` coordinate.
pub const STATE_NAMES: [&str; 10] = [
    "q", "y_p", "y_g", "z_p", "z_g", "dq", "dy_p", "dy_g", "dz_p", "dz_g",
];

/// One entry of a scale's `REFERENCE_LIST`: a dataset attached to it and at which dimension.
#[derive(hdf5::H5Type, Clone, Copy)]
#[repr(C)]
struct DimRef {
    dataset: ObjectReference1,
    dimension: i32,
}

/// Values of a coordinate dataset.
enum Coord {
    /// Already written (e.g. `/omega`).
    Existing,
    /// Integer index 0…n−1.
    Index(usize),
    /// Text labels.
    Text(Vec<String>),
    /// Numbers (a grid key's values).
    Number(Vec<f64>),
}

/// A coordinate (a dimension scale, or a grid key's auxiliary coordinate) by its path, and
/// what it holds.
struct Scale {
    path: String,
    coord: Coord,
}

fn scale(path: &str, coord: Coord) -> Scale {
    Scale {
        path: path.to_string(),
        coord,
    }
}

/// The datasets and the scales of each of their dimensions, by path.
type Attachments = Vec<(String, Vec<String>)>;

/// Write the dimension scales of a results file whose datasets are all written: the
/// coordinates (`grid_point`, `branch`, the index and name axes) and each grid key's
/// auxiliary coordinate (`grid_axes`, one per key of `grid_keys`), then `DIMENSION_LIST` on
/// every dataset, `REFERENCE_LIST` on every scale and `coordinates` on every root dataset
/// along `grid_point`.
pub fn attach_all(
    file: &hdf5::File,
    branches: &[String],
    grid_keys: &[String],
    grid_axes: &[GridAxis],
    basin_components: &[String],
    path: &Path,
) -> Result<(), IoError> {
    let shape = |name: &str| -> Result<Vec<usize>, IoError> {
        Ok(file.dataset(name).map_err(h5err(path))?.shape())
    };
    let g = shape("grid/values")?[0];
    let hk = shape("coefficients/kbar_a")?[1];
    let hg = shape("coefficients/gbar_a")?[1];
    let text = |v: &[&str]| Coord::Text(v.iter().map(|s| s.to_string()).collect());
    let orbit = file.link_exists("poincare");
    let mut scales = vec![
        scale("omega", Coord::Existing),
        scale("grid_point", Coord::Index(g)),
    ];
    if orbit {
        scales.extend([
            scale("branch", Coord::Text(branches.to_vec())),
            scale("poincare_index", Coord::Index(shape("poincare")?[3])),
            scale("floquet_index", Coord::Index(shape("floquet")?[3])),
        ]);
    }
    scales.push(scale("poincare_var", text(&["p", "dp"])));
    if orbit {
        scales.push(scale("re_im", text(&["re", "im"])));
    }
    scales.extend([
        scale("state", text(&STATE_NAMES)),
        scale("grid/key", Coord::Text(grid_keys.to_vec())),
        scale("coefficients/kbar_order", Coord::Index(hk)),
        scale("coefficients/gbar_order", Coord::Index(hg)),
    ]);
    if file.link_exists("basin_labels") {
        let a = shape("attractor_poincare")?;
        scales.extend([
            scale("start", Coord::Index(shape("basin_labels")?[2])),
            scale("basin_component", Coord::Text(basin_components.to_vec())),
            scale("attractor", Coord::Index(a[2])),
            scale("attractor_point", Coord::Index(a[3])),
            scale("outcome", text(&super::basins::OUTCOMES)),
            scale("cost", text(&super::basins::COSTS)),
        ]);
    }
    for s in &scales {
        write_coord(file, s, path)?;
        mark_scale(file, &s.path, path)?;
    }
    let aux = grid_coordinates(file, grid_keys, grid_axes, g, path)?;
    for s in &aux {
        write_coord(file, s, path)?;
    }
    let mut attached = attachments(file, path)?;
    attached.extend(
        aux.iter()
            .map(|s| (s.path.clone(), vec!["grid_point".into()])),
    );
    for (ds, dims) in &attached {
        write_dimension_list(file, ds, dims, path)?;
    }
    for s in &scales {
        write_reference_list(file, &s.path, &attached, path)?;
    }
    write_coordinates_attr(file, grid_keys, &attached, path)
}

/// The auxiliary coordinates of the grid keys, `/<key>` [G] each: checked to be one per key,
/// G long, and a name that is a plain root dataset not taken by another.
fn grid_coordinates(
    file: &hdf5::File,
    keys: &[String],
    axes: &[GridAxis],
    g: usize,
    path: &Path,
) -> Result<Vec<Scale>, IoError> {
    let bad = |message: String| IoError::Layout {
        path: path.display().to_string(),
        message,
    };
    if keys.len() != axes.len() {
        return Err(bad(format!(
            "{} grid keys but {} grid axes",
            keys.len(),
            axes.len()
        )));
    }
    keys.iter()
        .zip(axes)
        .map(|(key, axis)| {
            let (coord, n) = match axis {
                GridAxis::Number(v) => (Coord::Number(v.clone()), v.len()),
                GridAxis::Text(v) => (Coord::Text(v.clone()), v.len()),
            };
            if n != g {
                return Err(bad(format!(
                    "grid key {key:?}: {n} values for {g} grid points"
                )));
            }
            let plain = !key.is_empty() && !key.contains(['/', ' ', '\t', '\0']) && key != ".";
            if !plain || file.link_exists(key) {
                return Err(bad(format!(
                    "grid key {key:?} cannot name a coordinate dataset at the root"
                )));
            }
            Ok(scale(key, coord))
        })
        .collect()
}

/// `coordinates` = the grid keys, space-separated, on every root dataset along `grid_point`
/// but the keys' own coordinates (none without a grid).
fn write_coordinates_attr(
    file: &hdf5::File,
    grid_keys: &[String],
    attached: &Attachments,
    path: &Path,
) -> Result<(), IoError> {
    if grid_keys.is_empty() {
        return Ok(());
    }
    let names = grid_keys.join(" ");
    for (ds, dims) in attached {
        let at_root = !ds.contains('/');
        if at_root && !grid_keys.contains(ds) && dims.iter().any(|d| d == "grid_point") {
            let d = file.dataset(ds).map_err(h5err(path))?;
            super::attr_str(&d, "coordinates", &names, path)?;
        }
    }
    Ok(())
}

/// The coordinates [`attach_all`] creates (besides `omega`, which it only marks).
const CREATED: [&str; 16] = [
    "start",
    "basin_component",
    "attractor",
    "attractor_point",
    "outcome",
    "cost",
    "grid_point",
    "branch",
    "poincare_index",
    "floquet_index",
    "poincare_var",
    "re_im",
    "state",
    "grid/key",
    "coefficients/kbar_order",
    "coefficients/gbar_order",
];

/// Undo [`attach_all`] on a file being merged into again (its shapes may have changed): the
/// created coordinates and those of `grid_keys` go, `omega` is a plain dataset again, no
/// dataset keeps its `DIMENSION_LIST` or `coordinates`. Then [`attach_all`] can run afresh.
pub fn detach_all(file: &hdf5::File, grid_keys: &[String], path: &Path) -> Result<(), IoError> {
    let keys = grid_keys.iter().map(String::as_str);
    for c in CREATED.into_iter().chain(keys) {
        if link_exists(file, c) {
            file.unlink(c).map_err(h5err(path))?;
        }
    }
    let mut names: Vec<String> = file.member_names().map_err(h5err(path))?;
    if let Ok(g) = file.group("grid") {
        names.extend(
            g.member_names()
                .map_err(h5err(path))?
                .iter()
                .map(|n| format!("grid/{n}")),
        );
    }
    if let Ok(g) = file.group("coefficients") {
        names.extend(
            g.member_names()
                .map_err(h5err(path))?
                .iter()
                .map(|n| format!("coefficients/{n}")),
        );
    }
    for name in names {
        let Ok(ds) = file.dataset(&name) else {
            continue;
        };
        for a in [
            "DIMENSION_LIST",
            "REFERENCE_LIST",
            "CLASS",
            "NAME",
            "coordinates",
        ] {
            if ds.attr_names().map_err(h5err(path))?.iter().any(|n| n == a) {
                ds.delete_attr(a).map_err(h5err(path))?;
            }
        }
    }
    Ok(())
}

/// Whether `p` (a path with at most one group) exists in `file`.
fn link_exists(file: &hdf5::File, p: &str) -> bool {
    match split(p) {
        ("", name) => file.link_exists(name),
        (group, name) => file.group(group).is_ok_and(|g| g.link_exists(name)),
    }
}

fn write_coord(file: &hdf5::File, s: &Scale, path: &Path) -> Result<(), IoError> {
    let (group, name) = split(&s.path);
    let loc = if group.is_empty() {
        file.group("/")
    } else {
        file.group(group)
    }
    .map_err(h5err(path))?;
    match &s.coord {
        Coord::Existing => Ok(()),
        Coord::Index(n) => {
            let v: Vec<u32> = (0..*n as u32).collect();
            Column::new(name, *n, &[], Values::U32(v)).write(&loc, path)
        }
        Coord::Number(v) => {
            Column::new(name, v.len(), &[], Values::F64(v.clone())).write(&loc, path)
        }
        Coord::Text(labels) => {
            let v: Vec<VarLenUnicode> = labels
                .iter()
                .map(|l| l.replace('\0', "").parse().expect("NUL removed"))
                .collect();
            loc.new_dataset_builder()
                .with_data(&Array1::from_vec(v))
                .create(name)
                .map(|_| ())
                .map_err(h5err(path))
        }
    }
}

/// `CLASS = "DIMENSION_SCALE"` and `NAME` = the dimension's name (fixed-length ASCII, as H5DS).
fn mark_scale(file: &hdf5::File, ds_path: &str, path: &Path) -> Result<(), IoError> {
    let ds = file.dataset(ds_path).map_err(h5err(path))?;
    let class = FixedAscii::<16>::from_ascii("DIMENSION_SCALE").expect("ascii");
    ds.new_attr::<FixedAscii<16>>()
        .shape(())
        .create("CLASS")
        .and_then(|a| a.write_scalar(&class))
        .map_err(h5err(path))?;
    let name = FixedAscii::<64>::from_ascii(split(ds_path).1).map_err(|_| IoError::Layout {
        path: path.display().to_string(),
        message: format!("dimension name {ds_path:?} is not short ASCII"),
    })?;
    ds.new_attr::<FixedAscii<64>>()
        .shape(())
        .create("NAME")
        .and_then(|a| a.write_scalar(&name))
        .map_err(h5err(path))
}

/// Every data dataset of the file with the scale of each dimension.
fn attachments(file: &hdf5::File, path: &Path) -> Result<Attachments, IoError> {
    let mut out = Vec::new();
    let lead = ["grid_point", "branch", "omega"];
    for name in file.member_names().map_err(h5err(path))? {
        let Ok(ds) = file.dataset(&name) else {
            continue;
        };
        let shape = ds.shape();
        if shape.len() < 3 || is_scale(&ds) || is_basin_dataset(&name) {
            continue;
        }
        let mut dims: Vec<String> = lead.iter().map(|s| s.to_string()).collect();
        match (name.as_str(), &shape[3..]) {
            ("poincare", [_, 2]) => dims.extend(["poincare_index".into(), "poincare_var".into()]),
            ("floquet", [_, 2]) => dims.extend(["floquet_index".into(), "re_im".into()]),
            ("final_state", [10]) => dims.push("state".into()),
            ("floquet_coupled", [_]) => dims.push("floquet_index".into()),
            (_, []) => {}
            (other, rest) => {
                return Err(IoError::Layout {
                    path: path.display().to_string(),
                    message: format!("dataset {other}: no dimension names for row {rest:?}"),
                })
            }
        }
        out.push((name, dims));
    }
    out.extend(basin_attachments(file));
    out.push((
        "grid/values".into(),
        vec!["grid_point".into(), "grid/key".into()],
    ));
    if file.link_exists("speed_rpm") {
        out.push((
            "speed_rpm".into(),
            vec!["grid_point".into(), "omega".into()],
        ));
    }
    let coeffs = file.group("coefficients").map_err(h5err(path))?;
    for name in coeffs.member_names().map_err(h5err(path))? {
        let full = format!("coefficients/{name}");
        let ds = file.dataset(&full).map_err(h5err(path))?;
        if is_scale(&ds) {
            continue;
        }
        let mut dims = vec!["grid_point".to_string()];
        if ds.shape().len() == 2 {
            let h = if name.starts_with("kbar") {
                "kbar_order"
            } else {
                "gbar_order"
            };
            dims.push(format!("coefficients/{h}"));
        }
        out.push((full, dims));
    }
    Ok(out)
}

/// A basin sweep's dataset (`basin_*`, `attractor_*`): dimensions of its own.
fn is_basin_dataset(name: &str) -> bool {
    name.starts_with("basin_") || name.starts_with("attractor_")
}

/// The dimensions of a basin sweep's datasets (none in another file).
fn basin_attachments(file: &hdf5::File) -> Attachments {
    let dims = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let per_attractor = [
        "attractor_id",
        "attractor_class",
        "attractor_period",
        "attractor_count",
        "attractor_fraction",
        "attractor_fraction_error",
        "attractor_lle",
        "attractor_floquet_max_abs",
    ];
    let mut out: Attachments = per_attractor
        .iter()
        .map(|n| (n.to_string(), dims(&["grid_point", "omega", "attractor"])))
        .collect();
    out.extend([
        (
            "basin_labels".into(),
            dims(&["grid_point", "omega", "start"]),
        ),
        ("basin_count".into(), dims(&["grid_point", "omega"])),
        (
            "basin_outcomes".into(),
            dims(&["grid_point", "omega", "outcome"]),
        ),
        ("basin_cost".into(), dims(&["grid_point", "omega", "cost"])),
        ("basin_starts".into(), dims(&["start", "basin_component"])),
        (
            "attractor_poincare".into(),
            dims(&[
                "grid_point",
                "omega",
                "attractor",
                "attractor_point",
                "poincare_var",
            ]),
        ),
        (
            "attractor_state".into(),
            dims(&["grid_point", "omega", "attractor", "state"]),
        ),
    ]);
    out.retain(|(n, _)| file.link_exists(n));
    out
}

fn is_scale(ds: &hdf5::Dataset) -> bool {
    ds.attr("CLASS").is_ok()
}

fn write_dimension_list(
    file: &hdf5::File,
    ds_path: &str,
    dims: &[String],
    path: &Path,
) -> Result<(), IoError> {
    let ds = file.dataset(ds_path).map_err(h5err(path))?;
    let refs = dims
        .iter()
        .map(|d| {
            file.reference::<ObjectReference1>(d)
                .map(|r| VarLenArray::from_slice(&[r]))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(h5err(path))?;
    ds.new_attr::<VarLenArray<ObjectReference1>>()
        .shape([refs.len()])
        .create("DIMENSION_LIST")
        .and_then(|a| a.write_raw(&refs))
        .map_err(h5err(path))
}

fn write_reference_list(
    file: &hdf5::File,
    scale_path: &str,
    attached: &Attachments,
    path: &Path,
) -> Result<(), IoError> {
    let mut list = Vec::new();
    for (ds, dims) in attached {
        for (i, d) in dims.iter().enumerate() {
            if d == scale_path {
                list.push(DimRef {
                    dataset: file
                        .reference::<ObjectReference1>(ds)
                        .map_err(h5err(path))?,
                    dimension: i as i32,
                });
            }
        }
    }
    if list.is_empty() {
        return Ok(());
    }
    let sc = file.dataset(scale_path).map_err(h5err(path))?;
    sc.new_attr::<DimRef>()
        .shape([list.len()])
        .create("REFERENCE_LIST")
        .and_then(|a| a.write_raw(&list))
        .map_err(h5err(path))
}

fn split(p: &str) -> (&str, &str) {
    p.rsplit_once('/').unwrap_or(("", p))
}

/// The values of a named dimension of a file with a layout of its own ([`attach_named`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Coordinate {
    /// Integer index 0…n−1.
    Index(usize),
    /// Text labels.
    Text(Vec<String>),
}

/// Write the named dimensions `coords` (a coordinate dataset each, at the root) of a file
/// whose datasets are all written, and attach each of `datasets` to the dimensions listed
/// with it, in order (netCDF-4 conventions, as [`attach_all`] does for `results.h5`).
pub fn attach_named(
    file: &hdf5::File,
    coords: &[(&str, Coordinate)],
    datasets: &[(&str, &[&str])],
    path: &Path,
) -> Result<(), IoError> {
    let scales: Vec<Scale> = coords
        .iter()
        .map(|(name, c)| {
            scale(
                name,
                match c {
                    Coordinate::Index(n) => Coord::Index(*n),
                    Coordinate::Text(t) => Coord::Text(t.clone()),
                },
            )
        })
        .collect();
    for s in &scales {
        write_coord(file, s, path)?;
        mark_scale(file, &s.path, path)?;
    }
    let attached: Attachments = datasets
        .iter()
        .map(|(ds, dims)| (ds.to_string(), dims.iter().map(|d| d.to_string()).collect()))
        .collect();
    for (ds, dims) in &attached {
        write_dimension_list(file, ds, dims, path)?;
    }
    for s in &scales {
        write_reference_list(file, &s.path, &attached, path)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(k: &[&str]) -> Vec<String> {
        k.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn grid_key_coordinates_are_checked_before_anything_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.h5");
        let file = hdf5::File::create(&path).unwrap();
        Column::new("omega", 2, &[], Values::F64(vec![1.0, 2.0]))
            .write(&file, &path)
            .unwrap();
        let fm = GridAxis::Number(vec![0.05, 0.1]);
        let variant = GridAxis::Text(vec!["no-flash".into(), "thermal".into()]);
        let ok = grid_coordinates(
            &file,
            &keys(&["chain.variant", "dynamics.f_m"]),
            &[variant.clone(), fm.clone()],
            2,
            &path,
        )
        .unwrap();
        assert_eq!(ok.len(), 2);
        assert_eq!(ok[1].path, "dynamics.f_m");
        assert!(matches!(&ok[0].coord, Coord::Text(t) if t[1] == "thermal"));
        let one = std::slice::from_ref(&fm);
        let refused = |k: &[&str], axes: &[GridAxis], g: usize| {
            matches!(
                grid_coordinates(&file, &keys(k), axes, g, &path),
                Err(IoError::Layout { .. })
            )
        };
        assert!(refused(&["dynamics.f_m"], one, 3), "G values");
        assert!(refused(&["dynamics.f_m", "x.y"], one, 2), "one per key");
        assert!(refused(&["omega"], one, 2), "a name taken");
        assert!(refused(&["a/b"], one, 2), "not at the root");
        assert!(refused(&["a b"], one, 2), "not one CF name");
    }
}
