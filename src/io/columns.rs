//! Named typed columns: the per-Ω records of a work unit as arrays with a leading point
//! dimension and a fixed trailing row shape, written to and read from HDF5 datasets.
//! Chunks and the merged results share this one representation, so a field is named once.

use super::{h5err, IoError};
use ndarray::{ArrayD, IxDyn};
use std::path::Path;

/// Maximum number of Floquet multipliers stored per Ω (the 5-DOF state dimension): the row
/// width of every Floquet column, in chunks and in `results.h5`.
pub const FLOQUET_MAX: usize = 10;

/// Typed values of a column, flattened row-major.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// 64-bit floats (missing values NaN).
    F64(Vec<f64>),
    /// Unsigned bytes (codes; missing 0).
    U8(Vec<u8>),
    /// 32-bit unsigned (missing 0).
    U32(Vec<u32>),
    /// 64-bit unsigned (missing 0).
    U64(Vec<u64>),
    /// 32-bit signed (labels and ids; missing −1).
    I32(Vec<i32>),
}

impl Values {
    /// Number of elements.
    pub fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::U8(v) => v.len(),
            Values::U32(v) => v.len(),
            Values::U64(v) => v.len(),
            Values::I32(v) => v.len(),
        }
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A column of the same type filled with the missing value, `n` elements.
    pub fn missing_like(&self, n: usize) -> Values {
        match self {
            Values::F64(_) => Values::F64(vec![f64::NAN; n]),
            Values::U8(_) => Values::U8(vec![0; n]),
            Values::U32(_) => Values::U32(vec![0; n]),
            Values::U64(_) => Values::U64(vec![0; n]),
            Values::I32(_) => Values::I32(vec![-1; n]),
        }
    }

    /// Copy `len` elements from `src[src_at..]` into `self[dst_at..]` (same type).
    pub fn copy_from(&mut self, dst_at: usize, src: &Values, src_at: usize, len: usize) {
        match (self, src) {
            (Values::F64(d), Values::F64(s)) => {
                d[dst_at..dst_at + len].copy_from_slice(&s[src_at..src_at + len])
            }
            (Values::U8(d), Values::U8(s)) => {
                d[dst_at..dst_at + len].copy_from_slice(&s[src_at..src_at + len])
            }
            (Values::U32(d), Values::U32(s)) => {
                d[dst_at..dst_at + len].copy_from_slice(&s[src_at..src_at + len])
            }
            (Values::U64(d), Values::U64(s)) => {
                d[dst_at..dst_at + len].copy_from_slice(&s[src_at..src_at + len])
            }
            (Values::I32(d), Values::I32(s)) => {
                d[dst_at..dst_at + len].copy_from_slice(&s[src_at..src_at + len])
            }
            _ => panic!("column type mismatch in copy_from"),
        }
    }

    /// Fold the values into FNV-1a hash state `h`, element by element as little-endian bytes.
    pub fn digest(&self, h: u64) -> u64 {
        fn fold(h: u64, bytes: &[u8]) -> u64 {
            bytes.iter().fold(h, |h, &b| {
                (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
            })
        }
        match self {
            Values::F64(v) => v.iter().fold(h, |h, x| fold(h, &x.to_le_bytes())),
            Values::U8(v) => fold(h, v),
            Values::U32(v) => v.iter().fold(h, |h, x| fold(h, &x.to_le_bytes())),
            Values::U64(v) => v.iter().fold(h, |h, x| fold(h, &x.to_le_bytes())),
            Values::I32(v) => v.iter().fold(h, |h, x| fold(h, &x.to_le_bytes())),
        }
    }
}

/// A named column: `shape` is the full array shape (leading dimensions first, then the row).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Dataset name.
    pub name: String,
    /// Full shape.
    pub shape: Vec<usize>,
    /// Flattened values, row-major.
    pub values: Values,
}

impl Column {
    /// A column with leading dimension `n` and trailing `row` shape.
    pub fn new(name: &str, n: usize, row: &[usize], values: Values) -> Column {
        let mut shape = vec![n];
        shape.extend_from_slice(row);
        debug_assert_eq!(shape.iter().product::<usize>(), values.len(), "{name}");
        Column {
            name: name.to_string(),
            shape,
            values,
        }
    }

    /// Elements per leading index (product of the trailing shape after `lead` dimensions).
    pub fn row_len(&self, lead: usize) -> usize {
        self.shape[lead..].iter().product()
    }

    /// Fold name, shape and values into FNV-1a hash state `h`.
    pub fn digest(&self, h: u64) -> u64 {
        let mut h = self.values.digest(fold_str(h, &self.name));
        for &d in &self.shape {
            h = fold_str(h, &d.to_string());
        }
        h
    }

    /// Write as a dataset in `group`.
    pub fn write(&self, group: &hdf5::Group, path: &Path) -> Result<(), IoError> {
        let shape = IxDyn(&self.shape);
        let b = group.new_dataset_builder();
        let r = match &self.values {
            Values::F64(v) => b
                .with_data(&ArrayD::from_shape_vec(shape, v.clone()).expect("shape"))
                .create(self.name.as_str()),
            Values::U8(v) => b
                .with_data(&ArrayD::from_shape_vec(shape, v.clone()).expect("shape"))
                .create(self.name.as_str()),
            Values::U32(v) => b
                .with_data(&ArrayD::from_shape_vec(shape, v.clone()).expect("shape"))
                .create(self.name.as_str()),
            Values::U64(v) => b
                .with_data(&ArrayD::from_shape_vec(shape, v.clone()).expect("shape"))
                .create(self.name.as_str()),
            Values::I32(v) => b
                .with_data(&ArrayD::from_shape_vec(shape, v.clone()).expect("shape"))
                .create(self.name.as_str()),
        };
        r.map(|_| ()).map_err(h5err(path))
    }

    /// Read dataset `name` of `group` as the type of `like`.
    ///
    /// (Whole datasets: chunk files, and coordinates of the results file.)
    pub fn read(
        group: &hdf5::Group,
        name: &str,
        like: &Values,
        path: &Path,
    ) -> Result<Column, IoError> {
        let ds = group.dataset(name).map_err(h5err(path))?;
        let shape = ds.shape();
        let values = match like {
            Values::F64(_) => Values::F64(ds.read_raw::<f64>().map_err(h5err(path))?),
            Values::U8(_) => Values::U8(ds.read_raw::<u8>().map_err(h5err(path))?),
            Values::U32(_) => Values::U32(ds.read_raw::<u32>().map_err(h5err(path))?),
            Values::U64(_) => Values::U64(ds.read_raw::<u64>().map_err(h5err(path))?),
            Values::I32(_) => Values::I32(ds.read_raw::<i32>().map_err(h5err(path))?),
        };
        Ok(Column {
            name: name.to_string(),
            shape,
            values,
        })
    }
}

/// FNV-1a 64 over a string and a separator, continuing from `h`.
pub fn fold_str(h: u64, s: &str) -> u64 {
    s.bytes()
        .chain([0u8])
        .fold(h, |h, b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The FNV-1a 64 offset basis: the state a digest starts from.
pub const DIGEST_START: u64 = 0xcbf2_9ce4_8422_2325;

/// Storage of a dataset in the results file: its full shape, the HDF5 chunk shape, whether
/// one dimension may grow later (the Poincaré record length), and compression.
#[derive(Debug, Clone, PartialEq)]
pub struct Storage {
    /// Full shape.
    pub shape: Vec<usize>,
    /// HDF5 chunk shape (same rank).
    pub chunk: Vec<usize>,
    /// A dimension that may be resized (unlimited maximum).
    pub growable: Option<usize>,
    /// Shuffle + deflate at this level (none when the HDF5 build lacks deflate).
    pub deflate: Option<u8>,
}

/// A selection of whole ranges `start..start + count` per dimension.
pub(super) fn slab(start: &[usize], count: &[usize]) -> hdf5::Hyperslab {
    hdf5::Hyperslab::from(
        start
            .iter()
            .zip(count)
            .map(|(&start, &count)| hdf5::SliceOrIndex::SliceCount {
                start,
                step: 1,
                count,
                block: 1,
            })
            .collect::<Vec<_>>(),
    )
}

/// Create an empty chunked dataset of the type of `like` (filled with its missing value: NaN
/// or 0, never written to disk until data arrive).
pub fn create_dataset(
    group: &hdf5::Group,
    name: &str,
    like: &Values,
    st: &Storage,
    path: &Path,
) -> Result<hdf5::Dataset, IoError> {
    fn build<T: hdf5::H5Type + Into<hdf5::types::OwnedDynValue>>(
        group: &hdf5::Group,
        name: &str,
        fill: T,
        st: &Storage,
    ) -> hdf5::Result<hdf5::Dataset> {
        let extents = hdf5::SimpleExtents::new(
            st.shape
                .iter()
                .enumerate()
                .map(|(i, &n)| {
                    if st.growable == Some(i) {
                        hdf5::Extent::resizable(n)
                    } else {
                        hdf5::Extent::from(n)
                    }
                })
                .collect::<Vec<_>>(),
        );
        let mut b = group
            .new_dataset::<T>()
            .chunk(st.chunk.clone())
            .fill_value(fill);
        if let Some(level) = st.deflate {
            b = b.shuffle().deflate(level);
        }
        b.shape(extents).create(name)
    }
    match like {
        Values::F64(_) => build(group, name, f64::NAN, st),
        Values::U8(_) => build(group, name, 0u8, st),
        Values::U32(_) => build(group, name, 0u32, st),
        Values::U64(_) => build(group, name, 0u64, st),
        Values::I32(_) => build(group, name, -1i32, st),
    }
    .map_err(h5err(path))
}

/// Write `values` (row-major, shape `count`) into `ds` at `start`.
pub fn write_block(
    ds: &hdf5::Dataset,
    start: &[usize],
    count: &[usize],
    values: &Values,
    path: &Path,
) -> Result<(), IoError> {
    let shape = IxDyn(count);
    let sel = slab(start, count);
    let r = match values {
        Values::F64(v) => ds.write_slice(
            &ndarray::ArrayViewD::from_shape(shape, v).expect("shape"),
            sel,
        ),
        Values::U8(v) => ds.write_slice(
            &ndarray::ArrayViewD::from_shape(shape, v).expect("shape"),
            sel,
        ),
        Values::U32(v) => ds.write_slice(
            &ndarray::ArrayViewD::from_shape(shape, v).expect("shape"),
            sel,
        ),
        Values::U64(v) => ds.write_slice(
            &ndarray::ArrayViewD::from_shape(shape, v).expect("shape"),
            sel,
        ),
        Values::I32(v) => ds.write_slice(
            &ndarray::ArrayViewD::from_shape(shape, v).expect("shape"),
            sel,
        ),
    };
    r.map_err(h5err(path))
}

/// Read the block of `ds` at `start` of shape `count`, as the type of `like`.
pub fn read_block(
    ds: &hdf5::Dataset,
    start: &[usize],
    count: &[usize],
    like: &Values,
    path: &Path,
) -> Result<Values, IoError> {
    let sel = slab(start, count);
    let flat = |a: ArrayD<f64>| a.into_raw_vec_and_offset().0;
    Ok(match like {
        Values::F64(_) => Values::F64(flat(ds.read_slice(sel).map_err(h5err(path))?)),
        Values::U8(_) => {
            let a: ArrayD<u8> = ds.read_slice(sel).map_err(h5err(path))?;
            Values::U8(a.into_raw_vec_and_offset().0)
        }
        Values::U32(_) => {
            let a: ArrayD<u32> = ds.read_slice(sel).map_err(h5err(path))?;
            Values::U32(a.into_raw_vec_and_offset().0)
        }
        Values::U64(_) => {
            let a: ArrayD<u64> = ds.read_slice(sel).map_err(h5err(path))?;
            Values::U64(a.into_raw_vec_and_offset().0)
        }
        Values::I32(_) => {
            let a: ArrayD<i32> = ds.read_slice(sel).map_err(h5err(path))?;
            Values::I32(a.into_raw_vec_and_offset().0)
        }
    })
}

impl Values {
    /// The rows in reverse order (rows of `row` elements).
    pub fn rows_reversed(&self, row: usize) -> Values {
        fn rev<T: Copy>(v: &[T], row: usize) -> Vec<T> {
            v.chunks(row.max(1)).rev().flatten().copied().collect()
        }
        match self {
            Values::F64(v) => Values::F64(rev(v, row)),
            Values::U8(v) => Values::U8(rev(v, row)),
            Values::U32(v) => Values::U32(rev(v, row)),
            Values::U64(v) => Values::U64(rev(v, row)),
            Values::I32(v) => Values::I32(rev(v, row)),
        }
    }
}
