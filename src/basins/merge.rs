//! The basins of one Ω from blocks of its initial conditions, and the attractors of a sweep
//! followed across Ω (model §12; the basin sweep of `gearsweep sweep`, docs/basins.md).
//!
//! **Blocks.** A basin sweep cuts the initial conditions of an Ω into blocks mapped one by one
//! ([`super::map_basins_in_order`]). Their maps are merged by the identification rule
//! itself ([`super::mapper::same_attractor`]): an attractor of a later block is an attractor
//! already merged when it has its period and every point on its cells (or both are aperiodic
//! with half the points on them); the cells grow by the matched block's cells, the counts add,
//! and the merged attractors are renumbered canonically ([`super::map::canonical_order`]) over
//! the whole set — the ids, labels and fractions of one map of the whole set.
//!
//! **Across Ω.** The attractors of neighbouring Ω (in increasing Ω) are matched by the
//! Hausdorff distance between their section point sets, nearest pairs first (at equal
//! distance the same class first), a pair farther apart than `basins.match_distance` never; a
//! matched attractor keeps its id, an unmatched one gets the next new id (ids are never
//! reused): it is born there, and one left unmatched at the Ω before dies.

use super::cells::CellSet;
use super::map::{canonical_order, fraction_of, Attractor, BasinMap, OrderKey};
use super::mapper::same_attractor;

/// One merged attractor while blocks are added.
struct Merged {
    first: Attractor,
    cells: CellSet,
    count: u64,
}

/// The map of the whole set of one Ω from the maps of its consecutive blocks `parts` (in the
/// order of their starts), cells of side `cell`.
pub fn merge_blocks(omega: f64, cell: f64, parts: &[BasinMap]) -> BasinMap {
    let mut merged: Vec<Merged> = Vec::new();
    // labels by merged index (≥ 0) or their outcome code (< 0)
    let mut labels: Vec<i32> = Vec::new();
    for part in parts {
        let to_merged: Vec<i32> = part
            .attractors
            .iter()
            .map(|a| add_attractor(&mut merged, a, cell) as i32)
            .collect();
        labels.extend(part.labels.iter().map(|&l| match usize::try_from(l) {
            Ok(id) => to_merged[id],
            Err(_) => l,
        }));
    }
    let n = labels.len() as u64;
    let keys: Vec<OrderKey> = merged
        .iter()
        .map(|m| OrderKey::new(m.count, m.first.class, m.first.period, &m.first.poincare))
        .collect();
    let order = canonical_order(&keys);
    let mut new_id = vec![0i32; merged.len()];
    for (rank, &old) in order.iter().enumerate() {
        new_id[old] = rank as i32;
    }
    let sum = |get: fn(&BasinMap) -> u64| parts.iter().map(get).sum::<u64>();
    BasinMap {
        omega,
        count: n,
        attractors: order
            .iter()
            .enumerate()
            .map(|(rank, &old)| merged_attractor(rank as u32, &merged[old], n))
            .collect(),
        labels: labels
            .iter()
            .map(|&l| if l >= 0 { new_id[l as usize] } else { l })
            .collect(),
        diverged: sum(|m| m.diverged),
        failed: sum(|m| m.failed),
        unsettled: sum(|m| m.unsettled),
        periods: sum(|m| m.periods),
        steps: sum(|m| m.steps),
        early: sum(|m| m.early),
        to_end: sum(|m| m.to_end),
    }
}

/// The merged index of block attractor `a`: a merged one it matches (grown by its cells and
/// count), or a new one.
fn add_attractor(merged: &mut Vec<Merged>, a: &Attractor, cell: f64) -> usize {
    let cells = CellSet::from_cells(cell, &a.cells);
    let known = merged.iter().position(|m| {
        same_attractor(
            (m.first.class, m.first.period, &m.cells),
            a.class,
            a.period,
            &a.poincare,
        )
    });
    match known {
        Some(k) => {
            merged[k].cells.extend(&cells);
            merged[k].count += a.count;
            k
        }
        None => {
            merged.push(Merged {
                first: a.clone(),
                cells,
                count: a.count,
            });
            merged.len() - 1
        }
    }
}

fn merged_attractor(id: u32, m: &Merged, n: u64) -> Attractor {
    let (fraction, fraction_error) = fraction_of(m.count, n);
    Attractor {
        id,
        count: m.count,
        fraction,
        fraction_error,
        cells: m.cells.cells(),
        ..m.first.clone()
    }
}

/// The Hausdorff distance between two sets of section points (non-finite points ignored;
/// infinite when either set is empty).
pub fn hausdorff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let one_way = |x: &[[f64; 2]], y: &[[f64; 2]]| {
        x.iter()
            .filter(finite)
            .map(|p| {
                y.iter()
                    .filter(finite)
                    .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let d = one_way(a, b).max(one_way(b, a));
    if d.is_finite() {
        d
    } else {
        f64::INFINITY
    }
}

/// Which attractor of `prev` each of `cur` continues (its index in `prev`), by the rule of the
/// module doc.
pub fn match_across(
    prev: &[Attractor],
    cur: &[Attractor],
    max_distance: f64,
) -> Vec<Option<usize>> {
    let mut pairs: Vec<(f64, bool, usize, usize)> = Vec::new();
    for (i, a) in prev.iter().enumerate() {
        for (j, b) in cur.iter().enumerate() {
            let d = hausdorff(&a.poincare, &b.poincare);
            if d <= max_distance {
                pairs.push((d, a.label != b.label, i, j));
            }
        }
    }
    pairs.sort_by(|x, y| {
        x.0.total_cmp(&y.0)
            .then(x.1.cmp(&y.1))
            .then((x.2, x.3).cmp(&(y.2, y.3)))
    });
    let mut taken = vec![false; prev.len()];
    let mut out = vec![None; cur.len()];
    for (_, _, i, j) in pairs {
        if !taken[i] && out[j].is_none() {
            taken[i] = true;
            out[j] = Some(i);
        }
    }
    out
}

/// Give the attractors of the maps of one grid point (in increasing Ω; None for an Ω not
/// mapped, skipped) ids kept across Ω, and relabel every map's initial conditions with them.
/// Before, each map's ids are its canonical ones (`attractors[k].id == k`); after, an
/// attractor continued from the Ω before keeps that one's id and a new one gets the next id.
pub fn continue_ids(maps: &mut [Option<BasinMap>], max_distance: f64) {
    let mut next = 0u32;
    let mut prev: Vec<Attractor> = Vec::new();
    for map in maps.iter_mut().flatten() {
        let matched = match_across(&prev, &map.attractors, max_distance);
        let ids: Vec<u32> = matched
            .iter()
            .map(|m| match m {
                Some(i) => prev[*i].id,
                None => {
                    next += 1;
                    next - 1
                }
            })
            .collect();
        for l in map.labels.iter_mut() {
            if let Ok(k) = usize::try_from(*l) {
                *l = ids[k] as i32;
            }
        }
        for (a, &id) in map.attractors.iter_mut().zip(&ids) {
            a.id = id;
        }
        prev = map.attractors.clone();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::OrbitClass;

    fn attractor(id: u32, period: u32, points: Vec<[f64; 2]>, count: u64) -> Attractor {
        let mut cells = CellSet::new(0.01);
        for p in &points {
            cells.insert(*p);
        }
        Attractor {
            id,
            class: OrbitClass::Periodic,
            label: format!("P-{period}"),
            period,
            lle_per_period: -0.05,
            floquet_coupled: Vec::new(),
            floquet_max_abs: 0.5,
            verification: "verified",
            poincare: points,
            state: [0.0; 10],
            count,
            fraction: 0.0,
            fraction_error: 0.0,
            cells: cells.cells(),
        }
    }

    fn map(omega: f64, attractors: Vec<Attractor>, labels: Vec<i32>) -> BasinMap {
        BasinMap {
            omega,
            count: labels.len() as u64,
            attractors,
            diverged: labels.iter().filter(|&&l| l == -1).count() as u64,
            labels,
            failed: 0,
            unsettled: 0,
            periods: 10,
            steps: 100,
            early: 1,
            to_end: 1,
        }
    }

    #[test]
    fn blocks_merge_into_the_map_of_the_whole_set() {
        let (a, b) = ([1.0, 0.2], [1.2, 0.0]);
        // block 1 sees a (2 starts) and b (1); block 2 sees b as its id 0 (2) and a (1), at
        // points a cell apart, and one diverged start
        let p1 = map(
            0.6,
            vec![attractor(0, 1, vec![a], 2), attractor(1, 1, vec![b], 1)],
            vec![0, 1, 0],
        );
        let p2 = map(
            0.6,
            vec![
                attractor(0, 1, vec![[1.2005, 0.0]], 2),
                attractor(1, 1, vec![[1.0, 0.205]], 1),
            ],
            vec![0, -1, 0, 1],
        );
        let m = merge_blocks(0.6, 0.01, &[p1, p2]);
        assert_eq!(m.count, 7);
        assert_eq!(m.attractors.len(), 2);
        // a and b both have 3 starts: the tie goes to the smaller p̄, a
        assert_eq!(m.attractors[0].poincare, vec![a]);
        assert_eq!((m.attractors[0].count, m.attractors[1].count), (3, 3));
        assert_eq!(m.labels, vec![0, 1, 0, 1, -1, 1, 0]);
        assert_eq!((m.diverged, m.periods, m.early), (1, 20, 2));
        assert!((m.attractors[1].fraction - 3.0 / 7.0).abs() < 1e-15);
        // a P-2 is never a P-1, however near
        let p3 = map(0.6, vec![attractor(0, 2, vec![a, b], 1)], vec![0]);
        let m = merge_blocks(0.6, 0.01, &[m.clone(), p3]);
        assert_eq!(m.attractors.len(), 3);
    }

    #[test]
    fn ids_follow_the_nearest_attractor_across_omega_births_get_new_ids() {
        let at = |x: f64| vec![[x, 0.0]];
        let mut maps = vec![
            Some(map(0.60, vec![attractor(0, 1, at(1.0), 3)], vec![0, 0, 0])),
            // a second attractor is born far away, and it has the larger basin
            Some(map(
                0.61,
                vec![attractor(0, 1, at(2.0), 2), attractor(1, 1, at(1.02), 1)],
                vec![0, 1, 0],
            )),
            None,
            // the first dies; the second moves a little
            Some(map(0.63, vec![attractor(0, 1, at(2.05), 3)], vec![0, 0, 0])),
        ];
        continue_ids(&mut maps, 0.1);
        let ids = |k: usize| -> Vec<u32> {
            maps[k]
                .as_ref()
                .unwrap()
                .attractors
                .iter()
                .map(|a| a.id)
                .collect()
        };
        assert_eq!(ids(0), vec![0]);
        assert_eq!(ids(1), vec![1, 0]);
        assert_eq!(maps[1].as_ref().unwrap().labels, vec![1, 0, 1]);
        assert_eq!(ids(3), vec![1]);
        assert_eq!(maps[3].as_ref().unwrap().labels, vec![1, 1, 1]);
    }

    #[test]
    fn hausdorff_is_the_largest_nearest_distance_both_ways() {
        let a = [[0.0, 0.0], [1.0, 0.0]];
        let b = [[0.0, 0.1]];
        assert!((hausdorff(&a, &b) - 1.0f64.hypot(0.1)).abs() < 1e-15);
        assert_eq!(hausdorff(&a, &[]), f64::INFINITY);
    }
}
