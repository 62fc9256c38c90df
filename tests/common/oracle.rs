//! The reference the streaming reducer is held to: the in-memory merge as gearsweep did it
//! before `reduce` streamed (every chunk's columns placed into full [G, B, N, row…] arrays,
//! missing entries NaN or 0, the Poincaré rows as wide as the longest record).

use gearsweep::io::columns::Column;
use gearsweep::sweep::{Plan, ResultsDir};

/// The record columns of every valid chunk of `dir`, merged in memory.
pub fn merge_in_memory(dir: &ResultsDir, plan: &Plan) -> Vec<Column> {
    let lead = [plan.grid.len(), plan.branches.len(), plan.n_omega()];
    let mut columns: Vec<Column> = Vec::new();
    for u in 0..plan.units.len() {
        let Ok(chunk) = dir.read_unit(plan, u) else {
            continue;
        };
        let base = (chunk.meta.grid * lead[1] + plan.units[u].branch) * lead[2];
        for c in chunk.columns.iter().filter(|c| c.name != "omega") {
            let row = c.row_len(1);
            let pos = match columns.iter().position(|d| d.name == c.name) {
                Some(p) => p,
                None => {
                    let mut shape = lead.to_vec();
                    shape.extend_from_slice(&c.shape[1..]);
                    let n = shape.iter().product();
                    columns.push(Column {
                        name: c.name.clone(),
                        shape,
                        values: c.values.missing_like(n),
                    });
                    columns.len() - 1
                }
            };
            if columns[pos].row_len(3) < row {
                widen(&mut columns[pos], &c.shape[1..]);
            }
            let dst = &mut columns[pos];
            let dst_row = dst.row_len(3);
            for (k, &oi) in chunk.meta.omega_index.iter().enumerate() {
                let at = (base + oi as usize) * dst_row;
                dst.values
                    .copy_from(at, &c.values, k * row, row.min(dst_row));
            }
        }
    }
    columns
}

fn widen(col: &mut Column, row: &[usize]) {
    let old_row = col.row_len(3);
    let new_row: usize = row.iter().product();
    let n_lead: usize = col.shape[..3].iter().product();
    let mut fresh = col.values.missing_like(n_lead * new_row);
    for i in 0..n_lead {
        fresh.copy_from(i * new_row, &col.values, i * old_row, old_row);
    }
    col.values = fresh;
    col.shape.truncate(3);
    col.shape.extend_from_slice(row);
}

/// Every record column of `merged` equals the dataset of the same name in `results`, shape
/// and bits (NaN equal to NaN).
pub fn assert_equals_results(merged: &[Column], results: &std::path::Path) {
    use gearsweep::io::columns::Values;
    let f = hdf5::File::open(results).unwrap();
    assert!(merged.len() > 10, "only {} columns merged", merged.len());
    for c in merged {
        let ds = f.dataset(&c.name).unwrap();
        assert_eq!(ds.shape(), c.shape, "{}: shape", c.name);
        let same = match &c.values {
            Values::F64(v) => {
                let r = ds.read_raw::<f64>().unwrap();
                r.len() == v.len() && r.iter().zip(v).all(|(a, b)| a.to_bits() == b.to_bits())
            }
            Values::U8(v) => ds.read_raw::<u8>().unwrap() == *v,
            Values::U32(v) => ds.read_raw::<u32>().unwrap() == *v,
            Values::U64(v) => ds.read_raw::<u64>().unwrap() == *v,
            Values::I32(v) => ds.read_raw::<i32>().unwrap() == *v,
        };
        assert!(same, "{}: values differ from the in-memory merge", c.name);
    }
}
