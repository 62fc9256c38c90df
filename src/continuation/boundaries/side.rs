//! Which side of a boundary curve its orbit is stable on (model §14), probed at the curve's
//! middle point: across the curve along Ω at the fixed key value where the curve is steeper
//! than the window's diagonal, along the key at fixed Ω where it is flatter, a step
//! [`PROBE`] of the window's width either way, the curve's P-N orbit shot there by Newton
//! from the curve's orbit (model §11).
//!
//! - period doubling, Neimark–Sacker, grazing: the side(s) where the orbit shot is stable;
//! - fold: the two orbits meeting at a fold exist on one side only; the side where Newton
//!   converges, when the fold's other multipliers lie inside the unit circle (one of its two
//!   orbits is then stable there), else neither.

use super::curve::Curve;
use super::plane::{Plane, Window};
use super::system::CurveKind;
use crate::continuation::newton::{shoot, NewtonSettings};
use crate::dynamics::floquet::eigenvalues;
use crate::dynamics::modes::max_abs;

pub use super::curve::StableSide;

/// The probe's step, as a fraction of the window's width in the probed direction.
pub const PROBE: f64 = 1e-3;

/// What the shot orbit at one probe is: None when Newton failed or went further than a tenth
/// of the orbit's size (another orbit), else whether it is stable.
fn probe(plane: &Plane, omega: f64, value: f64, x: &[f64], period: u32) -> Option<bool> {
    let family = plane.at(value).ok()?;
    let c = shoot(&family, omega, x, period, &NewtonSettings::default()).ok()?;
    let scale = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let moved =
        c.x.iter()
            .zip(x)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if moved > 0.1 * scale {
        return None;
    }
    let m = eigenvalues(x.len(), &c.monodromy).ok()?;
    Some(max_abs(&m) < 1.0)
}

/// The stable side of `curve` in `window`.
pub fn stable_side(plane: &Plane, curve: &Curve, window: &Window) -> StableSide {
    let Some(p) = curve.points.get(curve.points.len() / 2) else {
        return StableSide::Unknown;
    };
    let n = p.z.len() - 2;
    let (t_omega, t_u) = (p.tangent[n], p.tangent[n + 1]);
    let along_omega = t_u.abs() >= t_omega.abs();
    let x = &p.z[..n];
    let at = |sign: f64| {
        if along_omega {
            let d = sign * PROBE * (window.omega.1 - window.omega.0);
            probe(plane, p.omega + d, p.value, x, curve.period)
        } else {
            let d = sign * PROBE * (window.value.1 - window.value.0);
            probe(plane, p.omega, p.value + d, x, curve.period)
        }
    };
    let (below, above) = (at(-1.0), at(1.0));
    let (lo, hi) = if along_omega {
        (StableSide::OmegaBelow, StableSide::OmegaAbove)
    } else {
        (StableSide::ValueBelow, StableSide::ValueAbove)
    };
    if curve.kind == CurveKind::Fold {
        return match (below.is_some(), above.is_some(), p.stable) {
            (_, _, false) => StableSide::Neither,
            (true, false, true) => lo,
            (false, true, true) => hi,
            _ => StableSide::Unknown,
        };
    }
    match (below, above) {
        (Some(true), Some(true)) => StableSide::Both,
        (Some(true), _) => lo,
        (_, Some(true)) => hi,
        (Some(false), Some(false)) => StableSide::Neither,
        _ => StableSide::Unknown,
    }
}
