//! Contact lines on the plane of action and load share (model §2, the general
//! construction for ε_α < ε_β and ε_α > ε_β alike).
//!
//! On the plane of action, s ∈ [0, g_α] runs along the transverse line of action from the
//! start of active contact and z ∈ [0, b] across the face. At mesh phase ξ ∈ [0, p_bt) the
//! contact line of tooth pair (slot) i covers s ∈ [c_i − b tan β_b, c_i], c_i = ξ + i p_bt;
//! its active length is the part inside [0, g_α], divided by sin β_b.

use super::GearPair;

/// The active part of one contact line at one mesh phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLine {
    /// Slot index i (c_i = ξ + i p_bt).
    pub slot: usize,
    /// Start of the active part on the path of contact, m.
    pub s_lo: f64,
    /// End of the active part, m (`s_hi >= s_lo`).
    pub s_hi: f64,
    /// Active length L_i = (s_hi − s_lo) / sin β_b, m.
    pub length: f64,
}

impl ContactLine {
    /// True when the line has a non-zero active length.
    pub fn active(&self) -> bool {
        self.s_hi > self.s_lo
    }
}

/// Number of slots that can carry a contact line at some phase: ceil((g_α + b tan β_b)/p_bt).
pub fn slot_count(g: &GearPair) -> usize {
    ((g.g_alpha + g.line_span()) / g.p_bt).ceil() as usize
}

/// Contact line of slot `slot` at mesh phase `xi` (m, in [0, p_bt)). For a spur gear
/// (β_b = 0) the "line" is the full face width at the single point s = c_i.
pub fn contact_line(g: &GearPair, xi: f64, slot: usize) -> ContactLine {
    let c = xi + slot as f64 * g.p_bt;
    let sin_bb = g.beta_b.sin();
    if sin_bb < 1e-12 {
        let inside = c > 0.0 && c <= g.g_alpha;
        return ContactLine {
            slot,
            s_lo: c.clamp(0.0, g.g_alpha),
            s_hi: c.clamp(0.0, g.g_alpha),
            length: if inside { g.b } else { 0.0 },
        };
    }
    let s_lo = (c - g.line_span()).clamp(0.0, g.g_alpha);
    let s_hi = c.clamp(0.0, g.g_alpha);
    ContactLine {
        slot,
        s_lo,
        s_hi,
        length: (s_hi - s_lo) / sin_bb,
    }
}

/// All slots' contact lines at phase `xi`, written into `out` (cleared first).
pub fn contact_lines(g: &GearPair, xi: f64, out: &mut Vec<ContactLine>) {
    out.clear();
    for slot in 0..slot_count(g) {
        out.push(contact_line(g, xi, slot));
    }
}

/// Total contact length L_total at phase `xi`, m.
pub fn total_length(g: &GearPair, xi: f64) -> f64 {
    (0..slot_count(g))
        .map(|i| contact_line(g, xi, i).length)
        .sum()
}
