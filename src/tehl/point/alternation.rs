//! The period-2 cycle of a direct solve (docs/tehl-point.md "Light loads on 257 nodes"):
//! the central film alternating from cycle to cycle while the residual stands, which the
//! retry's third form (the coarse grids' correction of H00 damped) cures in a few cycles and
//! its first two forms do not (the fourth, more sweeps, does too, more slowly: 149 cycles in
//! all at `max_cycles` 40 with the third form left undamped, measured on M 2, L 10). Told from the cycles' records as they come, so the direct solve can stop as soon
//! as the cycle has formed and the retry can start with the form that cures it.
//!
//! Measured on R_y/R_x 4, M 2, L 10, 257 nodes: the central film alternated between 0.76879
//! and 0.77055 of Nijenbanning's from the first cycle of the direct solve to its 150th (a
//! relative swing of 2.3e-3), the residual at 5e-4 throughout, the relaxation factor down at
//! its floor from cycle 18 on; the retry's first two forms circled the same way.

/// Cycles over which the central film must alternate (and the residual stand) before the
/// direct solve is stopped.
pub const ALTERNATION_CYCLES: usize = 24;

/// The smallest swing of the central film from one cycle to the next, relative to it, that
/// counts as a move (below it the film has settled, whatever its sign).
const MIN_SWING: f64 = 1.0e-4;

/// A residual that fell below this fraction of the window's first is converging, whatever
/// the film does.
const FALLING: f64 = 0.5;

/// The central films and residuals of the last [`ALTERNATION_CYCLES`] + 1 cycles (a ring;
/// no allocation).
#[derive(Debug, Clone, Copy)]
pub struct Alternation {
    h_c: [f64; ALTERNATION_CYCLES + 1],
    residual: [f64; ALTERNATION_CYCLES + 1],
    seen: usize,
}

impl Default for Alternation {
    fn default() -> Self {
        Alternation {
            h_c: [f64::NAN; ALTERNATION_CYCLES + 1],
            residual: [f64::NAN; ALTERNATION_CYCLES + 1],
            seen: 0,
        }
    }
}

impl Alternation {
    /// Record one cycle's central film (relative to any fixed reference) and residual.
    pub fn record(&mut self, h_c: f64, residual: f64) {
        let at = self.seen % (ALTERNATION_CYCLES + 1);
        self.h_c[at] = h_c;
        self.residual[at] = residual;
        self.seen += 1;
    }

    /// Value `back` cycles before the last (0: the last).
    fn at(v: &[f64; ALTERNATION_CYCLES + 1], seen: usize, back: usize) -> f64 {
        v[(seen - 1 - back) % (ALTERNATION_CYCLES + 1)]
    }

    /// Whether the last [`ALTERNATION_CYCLES`] moves of the central film alternated in sign,
    /// each larger than [`MIN_SWING`] of the film, while no residual of the window fell below
    /// [`FALLING`] of its first.
    pub fn formed(&self) -> bool {
        if self.seen < ALTERNATION_CYCLES + 1 {
            return false;
        }
        let (h, r, n) = (&self.h_c, &self.residual, self.seen);
        let first = Self::at(r, n, ALTERNATION_CYCLES);
        let mut last_move = 0.0;
        for back in (0..ALTERNATION_CYCLES).rev() {
            let (older, newer) = (Self::at(h, n, back + 1), Self::at(h, n, back));
            let step = newer - older;
            let alternates = last_move == 0.0 || step * last_move < 0.0;
            let standing = Self::at(r, n, back) >= FALLING * first;
            if !(step.abs() > MIN_SWING * newer.abs() && alternates && standing) {
                return false;
            }
            last_move = step;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feed(films: impl Iterator<Item = (f64, f64)>) -> Alternation {
        let mut a = Alternation::default();
        for (h, r) in films {
            a.record(h, r);
        }
        a
    }

    #[test]
    fn a_standing_period_two_cycle_is_told() {
        // the measured swing: 0.76879 / 0.77055, the residual at 5e-4
        let a = feed((0..40).map(|k| (if k % 2 == 0 { 0.76879 } else { 0.77055 }, 5e-4)));
        assert!(a.formed());
        // not before the window is full
        let early = feed((0..ALTERNATION_CYCLES).map(|k| (0.77 + 1e-3 * (k % 2) as f64, 5e-4)));
        assert!(!early.formed());
    }

    #[test]
    fn a_converging_or_settled_film_is_not() {
        // alternating, but the residual falls: a damped oscillation converging
        let damped = feed((0..40).map(|k| {
            let s = if k % 2 == 0 { 1.0 } else { -1.0 };
            (0.77 + 1e-3 * s * 0.9f64.powi(k), 1e-3 * 0.9f64.powi(k))
        }));
        assert!(!damped.formed());
        // monotone approach at a standing residual
        let monotone = feed((0..40).map(|k| (0.77 - 0.01 * 0.95f64.powi(k), 5e-4)));
        assert!(!monotone.formed());
        // alternating below the smallest swing: settled
        let settled = feed((0..40).map(|k| (0.77 + 1e-6 * (k % 2) as f64, 5e-4)));
        assert!(!settled.formed());
        // one move of the same sign breaks the window: 0.770 → 0.771 → 0.7715 at cycle 30
        // (+1e-3, then +5e-4), alternating by 1e-3 before and after
        let film = |k: usize| match k {
            30 => 0.7715,
            _ => 0.77 + 1e-3 * (k % 2) as f64,
        };
        let broken = feed((0..40).map(|k| (film(k), 5e-4)));
        assert!(!broken.formed());
        // the same sequence alternates again once the move has left the window
        let healed = feed((0..30 + ALTERNATION_CYCLES + 2).map(|k| (film(k), 5e-4)));
        assert!(healed.formed());
    }
}
