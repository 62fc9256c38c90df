//! Reading an HDF5 file whole, to tell a complete file from a damaged one: every group's
//! links, every attribute (variable-length strings and references included, which live in
//! the file's heaps) and every dataset element, block by block so memory stays bounded.
//! A file that opens but fails here is damaged; `gearsweep status --verify` says so and an
//! incremental `reduce` rebuilds such a `results.h5` from the chunks instead of copying it.
//!
//! The reads go through the HDF5 C library with each object's own (native) type, so no
//! type is left out; variable-length buffers the library allocates are given back.

use super::{h5err, IoError};
use hdf5_sys::h5a::{H5Aget_space, H5Aget_type, H5Aread};
use hdf5_sys::h5d::{H5Dread, H5Dvlen_reclaim};
use hdf5_sys::h5i::hid_t;
use hdf5_sys::h5p::H5P_DEFAULT;
use hdf5_sys::h5s::{H5Sclose, H5Sget_simple_extent_npoints};
use hdf5_sys::h5t::{
    H5T_class_t, H5T_direction_t, H5Tclose, H5Tget_class, H5Tget_native_type, H5Tget_size,
};
use std::path::Path;

/// Bytes read per dataset block (the memory a verification needs beyond HDF5's caches).
pub const BLOCK_BYTES: usize = 8 << 20;

/// What a whole read of a file saw.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Verified {
    /// Groups walked (the root included).
    pub groups: usize,
    /// Datasets read whole.
    pub datasets: usize,
    /// Attributes read.
    pub attributes: usize,
    /// Dataset bytes read (in memory types).
    pub bytes: u64,
}

/// Read every group, attribute and dataset element of the HDF5 file at `path`. An error
/// names the object that could not be read ([`IoError::Damaged`]); a file that does not
/// open is an [`IoError::Hdf5`].
pub fn verify_h5(path: &Path) -> Result<Verified, IoError> {
    let file = hdf5::File::open(path).map_err(h5err(path))?;
    let mut seen = Verified::default();
    walk(&file, "/", &mut seen, path)?;
    Ok(seen)
}

fn damaged(path: &Path, object: &str, e: impl std::fmt::Display) -> IoError {
    IoError::Damaged {
        path: path.display().to_string(),
        object: object.to_string(),
        message: e.to_string(),
    }
}

fn walk(g: &hdf5::Group, name: &str, seen: &mut Verified, path: &Path) -> Result<(), IoError> {
    seen.groups += 1;
    read_attributes(g, name, seen, path)?;
    let members = g.member_names().map_err(|e| damaged(path, name, e))?;
    for m in members {
        let full = format!("{}/{m}", name.trim_end_matches('/'));
        if let Ok(sub) = g.group(&m) {
            walk(&sub, &full, seen, path)?;
        } else {
            let ds = g.dataset(&m).map_err(|e| damaged(path, &full, e))?;
            read_attributes(&ds, &full, seen, path)?;
            seen.bytes += read_dataset(&ds).map_err(|e| damaged(path, &full, e))?;
            seen.datasets += 1;
        }
    }
    Ok(())
}

fn read_attributes(
    loc: &hdf5::Location,
    name: &str,
    seen: &mut Verified,
    path: &Path,
) -> Result<(), IoError> {
    let names = loc.attr_names().map_err(|e| damaged(path, name, e))?;
    for a in names {
        let what = format!("{name} attribute {a}");
        let attr = loc.attr(&a).map_err(|e| damaged(path, &what, e))?;
        read_attribute(&attr).map_err(|e| damaged(path, &what, e))?;
        seen.attributes += 1;
    }
    Ok(())
}

/// A type, space or other identifier closed when dropped.
struct Id(hid_t, unsafe extern "C" fn(hid_t) -> hdf5_sys::h5::herr_t);

impl Drop for Id {
    fn drop(&mut self) {
        // SAFETY: the identifier was returned open by the library and is closed once.
        unsafe {
            (self.1)(self.0);
        }
    }
}

/// The memory (native) type of a file type, and whether it holds buffers the library
/// allocates on read (variable-length data, strings, or compounds that may hold them).
fn native(file_type: hid_t) -> hdf5::Result<(Id, usize, bool)> {
    // SAFETY: `file_type` is an open datatype identifier.
    unsafe {
        let t = hdf5::h5check(H5Tget_native_type(
            file_type,
            H5T_direction_t::H5T_DIR_DEFAULT,
        ))?;
        let t = Id(t, H5Tclose);
        let size = H5Tget_size(t.0);
        let class = H5Tget_class(t.0);
        let plain = matches!(
            class,
            H5T_class_t::H5T_INTEGER
                | H5T_class_t::H5T_FLOAT
                | H5T_class_t::H5T_BITFIELD
                | H5T_class_t::H5T_OPAQUE
                | H5T_class_t::H5T_REFERENCE
                | H5T_class_t::H5T_ENUM
        );
        Ok((t, size, !plain))
    }
}

/// An 8-byte aligned buffer of at least `bytes` bytes (variable-length records hold pointers).
fn buffer(bytes: usize) -> Vec<u64> {
    vec![0u64; bytes.div_ceil(8).max(1)]
}

fn read_attribute(attr: &hdf5::Attribute) -> hdf5::Result<()> {
    hdf5::sync::sync(|| {
        // SAFETY: identifiers come open from the library and are closed by `Id`; the buffer
        // holds npoints × size bytes of the memory type, as H5Aread writes.
        unsafe {
            let ft = Id(hdf5::h5check(H5Aget_type(attr.id()))?, H5Tclose);
            let space = Id(hdf5::h5check(H5Aget_space(attr.id()))?, H5Sclose);
            let (mt, size, reclaim) = native(ft.0)?;
            let n = hdf5::h5check(H5Sget_simple_extent_npoints(space.0))? as usize;
            let mut buf = buffer(n * size);
            hdf5::h5check(H5Aread(attr.id(), mt.0, buf.as_mut_ptr().cast()))?;
            if reclaim {
                hdf5::h5check(H5Dvlen_reclaim(
                    mt.0,
                    space.0,
                    H5P_DEFAULT,
                    buf.as_mut_ptr().cast(),
                ))?;
            }
            Ok(())
        }
    })
}

/// Read every element of `ds`, in blocks of about [`BLOCK_BYTES`]; returns the bytes read.
fn read_dataset(ds: &hdf5::Dataset) -> hdf5::Result<u64> {
    let shape = ds.shape();
    let dtype = ds.dtype()?;
    let (mt, size, reclaim) = hdf5::sync::sync(|| native(dtype.id()))?;
    if shape.contains(&0) {
        return Ok(0);
    }
    if shape.is_empty() {
        read_block(ds, &mt, size, reclaim, &[], &[])?;
        return Ok(size as u64);
    }
    let (axis, along) = block_shape(&shape, size);
    let mut count = shape.clone();
    count[..axis].fill(1);
    count[axis] = along;
    let outer: usize = shape[..axis].iter().product();
    let mut bytes = 0u64;
    for o in 0..outer {
        let mut start = unflatten(o, &shape[..axis]);
        start.extend(std::iter::repeat_n(0, shape.len() - axis));
        let mut at = 0;
        while at < shape[axis] {
            start[axis] = at;
            count[axis] = along.min(shape[axis] - at);
            bytes += read_block(ds, &mt, size, reclaim, &start, &count)?;
            at += count[axis];
        }
    }
    Ok(bytes)
}

/// The axis a block splits and its length along it: the first axis whose rows (everything
/// after it) fit in [`BLOCK_BYTES`], as many of those rows as fit (at least one).
fn block_shape(shape: &[usize], size: usize) -> (usize, usize) {
    let last = shape.len() - 1;
    let axis = (0..=last)
        .find(|&k| shape[k + 1..].iter().product::<usize>() * size.max(1) <= BLOCK_BYTES)
        .unwrap_or(last);
    let row = shape[axis + 1..].iter().product::<usize>() * size.max(1);
    (axis, (BLOCK_BYTES / row.max(1)).clamp(1, shape[axis]))
}

/// The multi-index of linear index `i` over `dims` (row-major).
fn unflatten(mut i: usize, dims: &[usize]) -> Vec<usize> {
    let mut out = vec![0; dims.len()];
    for (k, &d) in dims.iter().enumerate().rev() {
        out[k] = i % d;
        i /= d;
    }
    out
}

fn read_block(
    ds: &hdf5::Dataset,
    mt: &Id,
    size: usize,
    reclaim: bool,
    start: &[usize],
    count: &[usize],
) -> hdf5::Result<u64> {
    let n: usize = count.iter().product();
    let fspace = if start.is_empty() {
        ds.space()?
    } else {
        ds.space()?.select(super::columns::slab(start, count))?
    };
    let mspace = hdf5::Dataspace::try_new(count.to_vec())?;
    hdf5::sync::sync(|| {
        let mut buf = buffer(n * size);
        // SAFETY: the memory space has n elements of the memory type's size, as the buffer.
        unsafe {
            hdf5::h5check(H5Dread(
                ds.id(),
                mt.0,
                mspace.id(),
                fspace.id(),
                H5P_DEFAULT,
                buf.as_mut_ptr().cast(),
            ))?;
            if reclaim {
                hdf5::h5check(H5Dvlen_reclaim(
                    mt.0,
                    mspace.id(),
                    H5P_DEFAULT,
                    buf.as_mut_ptr().cast(),
                ))?;
            }
        }
        Ok((n * size) as u64)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_each_shape() {
        assert_eq!(block_shape(&[10], 8), (0, 10));
        assert_eq!(block_shape(&[4, 3000], 8), (0, 4));
        // a [1, 1, 10^6, 64, 2] Poincaré record: rows of 1 KiB, 8192 of them per block
        assert_eq!(block_shape(&[1, 1, 1_000_000, 64, 2], 8), (2, 8192));
        // one row larger than a block is read one row at a time along the last axis
        assert_eq!(block_shape(&[3, 2_000_000], 8), (1, BLOCK_BYTES / 8));
        assert_eq!(unflatten(5, &[2, 3]), vec![1, 2]);
    }

    #[test]
    fn a_whole_file_is_read_and_a_damaged_one_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("v.h5");
        {
            let f = hdf5::File::create(&path).unwrap();
            let ds = f
                .new_dataset::<f64>()
                .shape([4, 3000])
                .chunk([1, 1000])
                .deflate(4)
                .create("x")
                .unwrap();
            let v: Vec<f64> = (0..12_000).map(|i| (i as f64).sin()).collect();
            ds.write_raw(&v).unwrap();
            super::super::attr_str(&f, "note", "a string on the heap", &path).unwrap();
            super::super::attr_str_list(&f, "list", &["a".into(), "b".into()], &path).unwrap();
            let g = f.create_group("g").unwrap();
            super::super::attr_num(&g, "n", 7u64, &path).unwrap();
        }
        let seen = verify_h5(&path).unwrap();
        assert_eq!((seen.groups, seen.datasets, seen.attributes), (2, 1, 3));
        assert_eq!(seen.bytes, 12_000 * 8);
        // damage the middle of the file: a compressed chunk or metadata
        let mut bytes = std::fs::read(&path).unwrap();
        let mid = bytes.len() / 2;
        for b in &mut bytes[mid..mid + 64] {
            *b ^= 0x5a;
        }
        std::fs::write(&path, &bytes).unwrap();
        let err = verify_h5(&path).unwrap_err();
        assert!(
            matches!(err, IoError::Damaged { .. } | IoError::Hdf5 { .. }),
            "{err}"
        );
    }
}
