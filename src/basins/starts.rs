//! The initial conditions of a basin study (model §12), each from its index (never by repeated adding):
//! a regular grid over the box of `[basins]` (ends included, the first component varying
//! fastest) or pseudo-random points in it (SplitMix64 of the seed and the index, so a sample
//! does not depend on which worker draws it or in what order).

use crate::config::BasinsConfig;

/// The initial conditions of one basin study: the box, the grid or the sampling, and the state
/// every component not spanned keeps.
#[derive(Debug, Clone, PartialEq)]
pub struct Starts {
    indices: Vec<usize>,
    ranges: Vec<[f64; 2]>,
    points: Option<Vec<u64>>,
    count: u64,
    /// Index in the whole set of this set's first start (a block of [`Starts::block`]).
    offset: u64,
    seed: u64,
    base: [f64; 10],
}

impl Starts {
    /// The starts of `cfg` (validated) around `base` (the `[dynamics.initial]` state).
    pub fn new(cfg: &BasinsConfig, base: [f64; 10]) -> Self {
        Starts {
            indices: cfg.component_indices(),
            ranges: cfg.ranges.clone(),
            points: cfg.points.clone(),
            count: cfg.count(),
            offset: 0,
            seed: cfg.seed,
            base,
        }
    }

    /// Starts `lo..hi` of this set (clamped to it) as a set of their own: start `i` of the
    /// block is start `lo + i` of this one, drawn from its index in the whole set, so a block's
    /// starts do not depend on how the set is cut.
    pub fn block(&self, lo: u64, hi: u64) -> Starts {
        let hi = hi.min(self.count);
        let lo = lo.min(hi);
        Starts {
            offset: self.offset + lo,
            count: hi - lo,
            ..self.clone()
        }
    }

    /// Index in the whole set of this set's first start (0 unless a block).
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// Number of initial conditions.
    pub fn len(&self) -> u64 {
        self.count
    }

    /// True when there are none (never for a validated `[basins]`).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The grid's shape (points per component), None for random sampling.
    pub fn shape(&self) -> Option<&[u64]> {
        self.points.as_deref()
    }

    /// The values of the spanned components of start `i`.
    pub fn coordinates(&self, i: u64) -> Vec<f64> {
        (0..self.indices.len())
            .map(|c| self.coordinate(i, c))
            .collect()
    }

    /// The whole state of start `i`.
    pub fn state(&self, i: u64) -> [f64; 10] {
        let mut x = self.base;
        for (c, &idx) in self.indices.iter().enumerate() {
            x[idx] = self.coordinate(i, c);
        }
        x
    }

    fn coordinate(&self, i: u64, c: usize) -> f64 {
        let i = i + self.offset;
        let [lo, hi] = self.ranges[c];
        let u = match &self.points {
            Some(p) => {
                let stride: u64 = p[..c].iter().product();
                let j = (i / stride) % p[c];
                j as f64 / (p[c] - 1) as f64
            }
            None => unit(self.seed, i * self.indices.len() as u64 + c as u64),
        };
        lo + u * (hi - lo)
    }
}

/// A uniform number in [0, 1) from the seed and a counter (SplitMix64's finaliser).
fn unit(seed: u64, counter: u64) -> f64 {
    let mut z = seed
        .wrapping_mul(0xD1B5_4A32_D192_ED03)
        .wrapping_add(counter.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg(points: Option<Vec<u64>>, samples: Option<u64>) -> BasinsConfig {
        BasinsConfig {
            points,
            samples,
            ..BasinsConfig::default()
        }
    }

    #[test]
    fn the_grid_spans_the_box_ends_included_first_component_fastest() {
        let s = Starts::new(&cfg(Some(vec![41, 41]), None), [0.5; 10]);
        assert_eq!(s.len(), 1681);
        assert_eq!(s.coordinates(0), vec![-1.0, -2.0]);
        assert_eq!(s.coordinates(40), vec![3.0, -2.0]);
        assert_eq!(s.coordinates(41), vec![-1.0, -1.9]);
        assert_eq!(s.coordinates(1680), vec![3.0, 2.0]);
        // grid points from their index: the 21st of 41 over [-1, 3] is exactly 1
        assert_eq!(s.coordinates(20)[0], 1.0);
        let x = s.state(41);
        assert_eq!((x[0], x[5], x[1], x[9]), (-1.0, -1.9, 0.5, 0.5));
    }

    #[test]
    fn a_block_holds_the_starts_of_its_indices_in_the_whole_set() {
        for c in [cfg(Some(vec![7, 7]), None), cfg(None, Some(49))] {
            let s = Starts::new(&c, [0.5; 10]);
            let b = s.block(10, 20);
            assert_eq!((b.len(), b.offset()), (10, 10));
            for i in 0..10 {
                assert_eq!(b.state(i), s.state(10 + i));
            }
            assert_eq!(s.block(40, 100).len(), 9, "clamped to the set");
            assert_eq!(b.block(5, 7).state(0), s.state(15), "a block of a block");
        }
    }

    #[test]
    fn samples_lie_in_the_box_follow_the_seed_and_fill_it_evenly() {
        let s = Starts::new(&cfg(None, Some(20_000)), [0.0; 10]);
        let again = Starts::new(&cfg(None, Some(20_000)), [0.0; 10]);
        let other = Starts::new(
            &BasinsConfig {
                seed: 2,
                ..cfg(None, Some(20_000))
            },
            [0.0; 10],
        );
        assert_eq!(s.coordinates(7), again.coordinates(7));
        assert_ne!(s.coordinates(7), other.coordinates(7));
        let mut mean = [0.0; 2];
        let mut below = 0u64;
        for i in 0..s.len() {
            let c = s.coordinates(i);
            assert!((-1.0..3.0).contains(&c[0]) && (-2.0..2.0).contains(&c[1]));
            mean[0] += c[0] / 20_000.0;
            mean[1] += c[1] / 20_000.0;
            below += u64::from(c[0] < 0.0 && c[1] < 0.0);
        }
        // uniform: mean (1, 0) to a few standard errors (σ/√n = 1.15/141 = 0.008)
        assert!(
            (mean[0] - 1.0).abs() < 0.03 && mean[1].abs() < 0.03,
            "{mean:?}"
        );
        // the quarter-by-half corner holds 1/8 of the samples (σ = 47 samples)
        assert!((below as f64 - 2500.0).abs() < 200.0, "{below}");
    }
}
