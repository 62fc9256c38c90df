//! The finer-film ladder (MODEL.md §5): the layer counts across the film a thermal solve
//! moves to when a film fails — each film of the ladder has 2L − 1 layers (the layers of the
//! one before kept, one more between each pair), up to a largest count. With the defaults
//! 11 → 21 → 41: where the shear heating concentrates in a band a few layers thick, the
//! coarser film leaves the outer iteration circling or a station without a root
//! (`continuation.rs`).
//!
//! One policy, two users: the line solver's finer-film fallbacks (`line.rs` builds the
//! ladder of solvers, `tehl.fallback_film_layers` up to `tehl.max_fallback_film_layers`;
//! `continuation.rs` walks it) and the chain's table refinement (`mesh/chain.rs`, up to
//! `chain.max_film_layers`).
//!
//! ```
//! use gearsweep::tehl::film_ladder;
//! assert_eq!(film_ladder(11, 41).collect::<Vec<_>>(), [11, 21, 41]);
//! assert_eq!(film_ladder(21, 31).collect::<Vec<_>>(), [21, 31]);
//! assert_eq!(film_ladder(41, 41).collect::<Vec<_>>(), [41]);
//! ```

use crate::config::TehlConfig;

/// The film of the ladder after one of `layers` layers: 2·`layers` − 1 layers, at most
/// `max`; None when that is no finer than `layers`.
pub fn finer_film(layers: usize, max: usize) -> Option<usize> {
    let next = (2 * layers).saturating_sub(1).min(max);
    (next > layers).then_some(next)
}

/// The films of the ladder from `first` layers up to `max`: `first`, then each
/// [`finer_film`] in turn.
pub fn film_ladder(first: usize, max: usize) -> impl Iterator<Item = usize> {
    std::iter::successors(Some(first), move |&layers| finer_film(layers, max))
}

/// `settings` on a film of `layers` layers whose own fallback is the next film of the
/// ladder up to `max` (`fallback_film_layers` 0 at its top).
pub fn on_film(settings: &TehlConfig, layers: usize, max: usize) -> TehlConfig {
    TehlConfig {
        film_layers: layers,
        fallback_film_layers: finer_film(layers, max).unwrap_or(0),
        ..settings.clone()
    }
}
