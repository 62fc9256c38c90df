//! The kink-event rule both embedded integrators ([`super::dp5`], [`super::dop853`]) use for
//! the contact kinks p̄ = ±1 of model §9 (switching function p̄² − 1): a trial step across
//! a sign change is replaced by one that ends just past it, found on the trial's own dense
//! output; a step heading for a zero is capped so that it does not jump over a graze; every
//! stage of a step is evaluated on its start's [`Piece`], and a step that ends on another
//! piece without a sign change (over the whole backlash) is halved ([`traversed`]). One
//! place, so the two methods cannot locate a kink differently.

use super::system::{Piece, System};

/// Retries of a step towards a located kink before it is taken as it is.
pub const MAX_EVENT_REFINEMENTS: u32 = 4;
/// A step heading for a kink ends at most this many times the switching function's secant
/// time to zero ahead ([`look_ahead`]): 2 lands a parabolic graze's step inside its dip
/// whatever its depth.
pub const EVENT_LOOKAHEAD: f64 = 2.0;
/// How far past zero the switching function is when an event step ends (p̄² − 1 = 1e-10
/// is p̄ − 1 = 5e-11 half backlashes).
pub const EVENT_DEPTH: f64 = 1e-10;

/// Whether a trial step from g0 to g1 crosses a zero of the switching function and does not
/// already end within twice [`EVENT_DEPTH`] past it (what an integrator checks before it
/// makes the trial's interpolant for [`past_crossing`]). Twice: a retry aimed at the depth
/// lands on it to round-off, on either side, and is taken.
pub fn crosses(g0: f64, g1: f64) -> bool {
    g0 * g1 < 0.0 && (g0 * g1).is_finite() && g1.abs() > 2.0 * EVENT_DEPTH
}

/// Whether a trial step that began on `piece` ended on another one without the switching
/// function changing sign (g0 to g1): a jump over the whole backlash inside one step, which a
/// step evaluated on its start's piece must not take (the integrators halve it).
pub fn traversed(piece: Piece, end_piece: Piece, g0: f64, g1: f64) -> bool {
    end_piece != piece && g0 * g1 > 0.0
}

/// The fraction s ∈ (0, 1] of a trial step at which the switching function g, read on the
/// trial's interpolant `g_at(s)`, has gone [`EVENT_DEPTH`] past the zero between g0 (step
/// start) and g1 (trial end), by Illinois regula falsi; None when the trial does not cross
/// (or already ends within the depth).
#[inline(always)]
pub fn past_crossing(mut g_at: impl FnMut(f64) -> f64, g0: f64, g1: f64) -> Option<f64> {
    if !crosses(g0, g1) {
        return None;
    }
    let level = EVENT_DEPTH.copysign(g1);
    let mut g = |s: f64| g_at(s) - level;
    let (mut a, mut b, mut ga, mut gb) = (0.0, 1.0, g0 - level, g1 - level);
    let mut same_side = false;
    for _ in 0..60 {
        let c = (a * gb - b * ga) / (gb - ga);
        let gc = g(c);
        if gc * gb < 0.0 {
            (a, ga) = (b, gb);
            same_side = false;
        } else {
            if same_side {
                ga *= 0.5;
            }
            same_side = true;
        }
        (b, gb) = (c, gc);
        if (b - a).abs() < 1e-12 || gc == 0.0 {
            break;
        }
    }
    // the end of the bracket on g1's side
    Some(if gb * (g1 - level) >= 0.0 { b } else { a })
}

/// The next step size `h_next`, capped when g went from `g_start` to `g_end` over the last
/// step `h` heading for zero: at most [`EVENT_LOOKAHEAD`] times the secant time to zero, no
/// shorter than `h_floor`.
pub fn look_ahead(h_next: f64, h: f64, g_start: f64, g_end: f64, h_floor: f64) -> f64 {
    let rate = (g_end - g_start) / h;
    if g_end.abs() > EVENT_DEPTH && g_end * rate < 0.0 && rate.is_finite() {
        let t_zero = -g_end / rate;
        h_next.min((EVENT_LOOKAHEAD * t_zero).max(h_floor))
    } else {
        h_next
    }
}

/// The piece of the point (t, x), with its derivative `f` re-evaluated on that piece (what a
/// step on it takes as its first stage): for an integrator that does not know its current
/// point's piece (after its start, a reset, or events switched on).
pub fn enter_piece<S: System<N>, const N: usize>(
    sys: &S,
    t: f64,
    x: &[f64; N],
    f: &mut [f64; N],
) -> Piece {
    let forcing = sys.forcing(t);
    let piece = sys.piece(t, &forcing, x);
    sys.rhs_on(t, &forcing, piece, x, f);
    piece
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_ends_just_past_the_zero_on_the_far_side() {
        // g(s) = s − 0.3 over the step: the zero at 0.3, the end EVENT_DEPTH past it
        let s = past_crossing(|s| s - 0.3, -0.3, 0.7).unwrap();
        assert!(s - 0.3 > 0.0 && s - 0.3 < 10.0 * EVENT_DEPTH, "{s}");
        assert_eq!(past_crossing(|s| s + 0.1, 0.1, 1.1), None, "no sign change");
        assert_eq!(
            past_crossing(|s| s - 1.0, -1.0, 0.5 * EVENT_DEPTH),
            None,
            "already there"
        );
        assert_eq!(
            past_crossing(|s| s - 1.0, -1.0, EVENT_DEPTH * (1.0 + 1e-6)),
            None,
            "a retry that landed on the depth"
        );
        assert!(traversed(2, 3, 1.0, 1.0) && !traversed(2, 2, 1.0, 1.0));
        assert!(!traversed(1, 2, -1.0, 1.0), "a crossing, not a traverse");
    }

    #[test]
    fn a_step_heading_for_zero_is_capped_at_twice_the_secant_time() {
        // g from 1 to 0.5 over h = 1: the secant reaches zero 1.0 ahead, the next step at
        // most 2.0
        assert_eq!(look_ahead(3.0, 1.0, 1.0, 0.5, 1e-9), 2.0);
        assert_eq!(
            look_ahead(3.0, 1.0, 1.0, 0.5, 2.5),
            2.5,
            "no shorter than the floor"
        );
        assert_eq!(look_ahead(3.0, 1.0, 0.5, 1.0, 1e-9), 3.0, "moving away");
        assert_eq!(
            look_ahead(3.0, 1.0, 1.0, 0.999_999, 1e-9),
            3.0,
            "zero far ahead"
        );
    }
}
