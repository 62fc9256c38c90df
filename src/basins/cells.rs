//! Cells of the Poincaré section (p̄, p̄′) (model §12): the square grid of side `basins.cell` on which
//! an attractor's section points are recorded and a trajectory's points are recognised.

use std::collections::HashSet;

/// The cells a set of section points covers.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSet {
    side: f64,
    cells: HashSet<(i64, i64)>,
}

impl CellSet {
    /// An empty set of cells of side `side` (> 0).
    pub fn new(side: f64) -> Self {
        CellSet {
            side,
            cells: HashSet::new(),
        }
    }

    /// The cell of `p`.
    pub fn cell_of(&self, p: [f64; 2]) -> (i64, i64) {
        (
            (p[0] / self.side).floor() as i64,
            (p[1] / self.side).floor() as i64,
        )
    }

    /// A set of side `side` holding the cells `cells` (as [`CellSet::cells`] lists them).
    pub fn from_cells(side: f64, cells: &[[i64; 2]]) -> Self {
        CellSet {
            side,
            cells: cells.iter().map(|c| (c[0], c[1])).collect(),
        }
    }

    /// Side of a cell.
    pub fn side(&self) -> f64 {
        self.side
    }

    /// The recorded cells, sorted.
    pub fn cells(&self) -> Vec<[i64; 2]> {
        let mut v: Vec<[i64; 2]> = self.cells.iter().map(|&(i, j)| [i, j]).collect();
        v.sort_unstable();
        v
    }

    /// Record every cell of `other` (of the same side) too.
    pub fn extend(&mut self, other: &CellSet) {
        self.cells.extend(other.cells.iter().copied());
    }

    /// Record the cell of `p`; a non-finite point is ignored.
    pub fn insert(&mut self, p: [f64; 2]) {
        if p[0].is_finite() && p[1].is_finite() {
            let c = self.cell_of(p);
            self.cells.insert(c);
        }
    }

    /// Whether `p` lies in a recorded cell or one of the 8 around it (within one to two cell
    /// sides of a recorded point).
    pub fn near(&self, p: [f64; 2]) -> bool {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return false;
        }
        let (i, j) = self.cell_of(p);
        (-1..=1).any(|di| (-1..=1).any(|dj| self.cells.contains(&(i + di, j + dj))))
    }

    /// Number of recorded cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when no cell is recorded.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_is_near_its_own_cell_and_the_eight_around_it_only() {
        let mut s = CellSet::new(0.1);
        s.insert([0.05, -0.05]);
        assert_eq!(s.len(), 1);
        assert!(s.near([0.05, -0.05]));
        assert!(s.near([0.19, 0.09]), "a neighbour cell");
        assert!(s.near([-0.09, -0.19]), "the opposite neighbour");
        assert!(!s.near([0.21, 0.0]), "two cells away");
        assert!(!s.near([0.0, -0.21]));
        assert!(!s.near([f64::NAN, 0.0]));
        s.insert([f64::INFINITY, 0.0]);
        assert_eq!(s.len(), 1, "non-finite points are not recorded");
    }
}
