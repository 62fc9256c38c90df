//! The operating point of one contact as the solvers take it (model §3, §5): load per
//! unit length, equivalent radius and the two surface speeds. Input only: no solver state.

use serde::{Deserialize, Serialize};

/// One contact: load per unit length, equivalent radius and speeds (u_e = (u1 + u2)/2,
/// u_s = u1 − u2; surface 1 is the pinion's, moving at u1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LineContact {
    /// Load per unit length of contact line w′, N/m.
    pub load_n_per_m: f64,
    /// Equivalent radius R, m.
    pub radius_m: f64,
    /// Entrainment speed u_e, m/s.
    pub u_e: f64,
    /// Sliding speed u_s = u1 − u2, m/s.
    pub u_s: f64,
}

impl LineContact {
    /// A contact from the two surface speeds.
    pub fn from_surface_speeds(load_n_per_m: f64, radius_m: f64, u1: f64, u2: f64) -> Self {
        LineContact {
            load_n_per_m,
            radius_m,
            u_e: 0.5 * (u1 + u2),
            u_s: u1 - u2,
        }
    }

    /// Speed of surface 1, m/s.
    pub fn u1(&self) -> f64 {
        self.u_e + 0.5 * self.u_s
    }

    /// Speed of surface 2, m/s.
    pub fn u2(&self) -> f64 {
        self.u_e - 0.5 * self.u_s
    }

    /// Slide-to-roll ratio u_s/u_e.
    pub fn slide_roll(&self) -> f64 {
        self.u_s / self.u_e
    }

    /// The same contact at another load.
    pub fn with_load(mut self, load_n_per_m: f64) -> Self {
        self.load_n_per_m = load_n_per_m;
        self
    }
}

/// One point (elliptical) contact (model §6): normal load, the two principal radii of the
/// gap h = x²/2R_x + y²/2R_y (x the rolling direction) and the surface speeds along x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PointContact {
    /// Normal load F, N.
    pub load_n: f64,
    /// Equivalent radius along the rolling direction R_x, m.
    pub rx_m: f64,
    /// Equivalent radius across it R_y, m (a stated parameter at the study's critical
    /// points, which give only R).
    pub ry_m: f64,
    /// Entrainment speed u_e, m/s.
    pub u_e: f64,
    /// Sliding speed u_s = u1 − u2, m/s.
    pub u_s: f64,
}

impl PointContact {
    /// Speed of surface 1, m/s.
    pub fn u1(&self) -> f64 {
        self.u_e + 0.5 * self.u_s
    }

    /// Speed of surface 2, m/s.
    pub fn u2(&self) -> f64 {
        self.u_e - 0.5 * self.u_s
    }

    /// Slide-to-roll ratio u_s/u_e.
    pub fn slide_roll(&self) -> f64 {
        self.u_s / self.u_e
    }

    /// R_y/R_x.
    pub fn radius_ratio(&self) -> f64 {
        self.ry_m / self.rx_m
    }

    /// The line contact of its centre line: radius R_x, the same speeds, at load per unit
    /// length `load_n_per_m`.
    pub fn centre_line(&self, load_n_per_m: f64) -> LineContact {
        LineContact {
            load_n_per_m,
            radius_m: self.rx_m,
            u_e: self.u_e,
            u_s: self.u_s,
        }
    }
}
